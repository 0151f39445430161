# The DPF's limits under a constant 20 N at the flange: with a very large tau it is the
# semi-closed loop (the reference here).
emulator_config: ../../configs/emulator/dobdpf_simulation.yaml
tracker_calibration: ../../configs/experiments/calibrate.yaml
controller: ../../configs/controller/dobdpf_tracker_dpf.yaml
reference_controller: ../../configs/controller/dobdpf_conventional.yaml
taus_s: [1000]
disturbances:
  - {name: constant, shape: constant, force_n: [0, 0, -20]}
settle_s: 1.0
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 3.0}
