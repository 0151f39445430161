# The tau sweep at its two ends only, for the integration test: the DPF fed by the tracker.
emulator_config: ../../configs/emulator/dobdpf_simulation.yaml
tracker_calibration: ../../configs/experiments/calibrate.yaml
controller: ../../configs/controller/dobdpf_tracker_dpf.yaml
reference_controller: ../../configs/controller/dobdpf_conventional.yaml
taus_s: [0.005, 0.5]
disturbances:
  - {name: sinusoid, shape: sinusoid, force_n: [0, 0, -20], frequency_hz: 1.0}
settle_s: 1.5
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 3.5}
