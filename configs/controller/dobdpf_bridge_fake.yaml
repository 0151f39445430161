# The conventional controller of dobdpf_conventional.yaml for hil-bridge's fake back end
# (configs/bridge/fake.yaml): that plant is rigid, decoupled and without gravity, so the
# model's feedforward and the deflection compensation are off and its gravity is zero.
# Everything else (gains, kinematics, limits) is the conventional controller's.
based_on: dobdpf_conventional.yaml
gravity_mps2: [0.0, 0.0, 0.0]
feedforward:
  dynamics: false
  deflection_compensation: false
