# The wiring of example.yaml on the fake back end: a simple plant per joint (a rigid
# load with viscous damping, its brake, its encoder) instead of the board, for running
# a controller against hil-bridge without hardware and for the bridge's own tests.
based_on: example.yaml
backend: fake
fake:
  # Link side, rotor included: the reflected rotors (N^2 J_m = 2, 2, 0.6, 0.05, 0.05
  # kg m^2) plus a link share, about what the conventional controller's velocity gains
  # were set for (configs/controller/dobdpf_conventional.yaml).
  inertia_kgm2: [2.6, 2.6, 0.85, 0.06, 0.06]
  damping_nms_per_rad: [2.0, 2.0, 1.0, 0.1, 0.1]
  # The emulator's home (configs/emulator/dobdpf.yaml): the counters' zero is there.
  start_rad: [-0.133732, 1.47254, -0.816078, 0.0, -2.22726]
