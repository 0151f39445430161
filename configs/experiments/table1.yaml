description: >
  DOB-DPF paper, Table 1: the circle of experiments/circle.yaml with the conventional and
  the DOB-DPF controller, each without and with the 2.2 kg weight. The conventional rows
  are the baseline the joint stiffness was calibrated on; the DOB-DPF rows are the
  prediction: no emulator parameter is tuned on them.
emulator_config: ../emulator/dobdpf.yaml
# Measured as the paper does (section 4.2) as well as from ground truth: the tracker's
# HTMs are found first, by the moves of calibrate.yaml.
tracker_calibration: calibrate.yaml
controllers:
  conventional: ../controller/dobdpf_conventional.yaml
  dob-dpf: ../controller/dobdpf_dob_dpf.yaml
  tracker-dpf: ../controller/dobdpf_tracker_dpf.yaml
  fully-closed: ../controller/dobdpf_fully_closed.yaml
cases:
  - {controller: conventional, payload_kg: 0.0}
  - {controller: conventional, payload_kg: 2.2}
  - {controller: dob-dpf, payload_kg: 0.0}
  - {controller: dob-dpf, payload_kg: 2.2}
  # For reference, not in the paper's table: the DPF fed by the tracker (Fig. 1c) and
  # the fully closed loop on the tracker (Fig. 1b). With the weight the fully closed loop
  # falls into a limit cycle (about 25 mm RMS): its position loop is closed through the
  # elastic joints and the reducers' backlash on a sensor 4-8 ms late (the instability of
  # the paper's section 2 that DPF avoids). Without it the link-side friction of joints 2-3
  # keeps the oscillation small (about 1.2 mm RMS through the tracker, up to 3.4 mm).
  - {controller: tracker-dpf, payload_kg: 0.0}
  - {controller: tracker-dpf, payload_kg: 2.2}
  - {controller: fully-closed, payload_kg: 0.0}
  - {controller: fully-closed, payload_kg: 2.2}
paper:   # Table 1; the paper gives 0.59 mm RMS for both controllers without the weight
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
