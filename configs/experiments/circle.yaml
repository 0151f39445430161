description: >
  DOB-DPF paper, section 4.3 and Table 1: a circle of r = 100 mm in the xy plane with the
  tool pointing down, without and with a 2.2 kg weight at the end effector. Contour
  error = distance from the flange to the commanded circle. The feed is not in the
  paper; 50 mm/s (3 m/min) is a usual finishing feed for robot machining.
emulator_config: ../emulator/dobdpf.yaml
# Measured as the paper measured it: through the tracker, calibrated first (section 4.2);
# ground truth, which also holds the arm's absolute error, in its own columns.
tracker_calibration: calibrate.yaml
controllers:
  conventional: ../controller/dobdpf_conventional.yaml
cases:
  - {controller: conventional, payload_kg: 0.0}
  - {controller: conventional, payload_kg: 2.2}
paper:   # Table 1
  # tolerance: how far the emulator's figure (as the paper measured it: the calibrated
  # tracker) may be from the paper's, the calibration's targets for the conventional rows
  # (README, "A unit as imperfect as the real one"); a prediction's, a quarter of the figure.
  # A figure beyond it is printed with its remark.
  - {controller: conventional, payload_kg: 0.0, peak: 1.80, rms: 0.59, std: 0.31,
     tolerance: {peak: 0.4, rms: 0.1, std: 0.1}}
  - {controller: conventional, payload_kg: 2.2, peak: 3.60, rms: 2.30, std: 0.55,
     tolerance: {peak: 0.4, rms: 0.2, std: 0.15}}
  - {controller: dob-dpf, payload_kg: 2.2, peak: 1.08, rms: 0.71, std: 0.32,
     tolerance: {peak: 0.27, rms: 0.18, std: 0.08},
     remark: "the DOB reads the motor-side friction's reversal, which does not bend the spring, as load and moves the motor by F / k for it: with the motor-side friction off the peak is 2.20 mm (README, A unit as imperfect as the real one)"}
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.3}
    - {type: linear, to_mm: [500, 0, 200], feed_mm_s: 50}
    - {type: dwell, duration_s: 0.5}
    - {type: circle, center_mm: [400, 0, 200], radius_mm: 100, feed_mm_s: 50, turns: 1, tag: contour}
    - {type: dwell, duration_s: 0.3}
