description: >
  DOB-DPF paper, section 4.1 and Figs. 6-7: the arm holds its position while a 20 N force
  acts at the flange, first as a sinusoid, then as a square wave; the peak position error
  and the peak end-effector acceleration against the DPF time constant tau. The paper's
  figures come from a simulation of the DPF with an external position sensor; so here:
  the DPF fed by tracker T1 (calibrated first, as in section 4.2), on the emulated arm. The disturbance frequency is not
  in the paper; 1 Hz is low enough for the DPF (its bandwidth is 1/(2 pi tau)) and high
  enough to excite the loop within a few seconds.
emulator_config: ../emulator/dobdpf_simulation.yaml   # the paper simulated Figs. 6-7
tracker_calibration: calibrate.yaml
controller: ../controller/dobdpf_tracker_dpf.yaml
taus_s: [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5]
disturbances:
  - {name: sinusoid, shape: sinusoid, force_n: [0, 0, -20], frequency_hz: 1.0}
  - {name: square, shape: square, force_n: [0, 0, -20], frequency_hz: 1.0}
settle_s: 1.5          # the force starts after this, with the arm at rest
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 4.5}
# The semi-closed loop without DPF (tau -> infinity), for reference.
reference_controller: ../controller/dobdpf_conventional.yaml
