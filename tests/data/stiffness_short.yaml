# The stiffness measurement with two repeats, for the integration test.
emulator_config: ../../configs/emulator/dobdpf.yaml
controller: ../../configs/controller/dobdpf_conventional.yaml
load_step_kg: 1.0
steps: 5
step_s: 1.5
settle_s: 1.0
average_s: 0.5
dither: {amplitude_rad: 0.001, frequency_hz: 4}
repeats: 2
probe: {range_m: 2.0e-3, noise_m: 2.0e-8}
tests:
  - {joint: 1, posture_rad: [0, 0, 1.5708, 0, 0], link: 2, point_in_link_m: [0.30, 0, -0.04], direction: [0, 1, 0]}
  - {joint: 2, posture_rad: [0, 0, 1.5708, 0, 0], link: 2, point_in_link_m: [0.30, 0, -0.04], direction: [0, 0, -1]}
  - {joint: 3, posture_rad: [0, 1.5708, 0, 0, 0], link: 4, point_in_link_m: [0, 0, 0.20], direction: [0, 0, -1]}
  - {joint: 5, posture_rad: [0, 1.5708, 1.5708, 0, 0], link: 5, point_in_link_m: [0.10, 0, 0], direction: [0, 0, -1]}
  - {joint: 4, posture_rad: [0, 1.5708, 1.5708, 0, 0], link: 5, point_in_link_m: [0.10, 0, 0], direction: [0, 1, 0]}
