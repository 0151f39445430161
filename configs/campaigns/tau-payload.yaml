description: >
  The DOB-DPF arm on Table 1's circle (r = 100 mm, 50 mm/s): RMS and peak contour error
  against the DPF time constant tau and the payload at the flange, measured through the
  tracker as the paper did (its HTMs calibrated first in each run, from T1-T4) and from
  ground truth (which also sees the arm's ~3 mm absolute error: its as-built geometry
  against the nominal kinematics). The paper's tau is 0.05 s (section 4.1); 2.2 kg is
  Table 1's weight.
experiment: circle
file: ../experiments/table1.yaml           # the circle, with tracker_calibration
controller: ../controller/dobdpf_dob_dpf.yaml
parameters:
  dpf_tau_s: {unit: s, set: "controller:dob.dpf_tau_s", values: [0.01, 0.05, 0.2]}
  payload_kg: {unit: kg, set: "experiment:cases[0].payload_kg", values: [0.0, 1.1, 2.2]}
figures:
  tracker_rms_mm: {unit: mm, from: "cases[0].tracker_contour_error_mm.rms"}
  tracker_peak_mm: {unit: mm, from: "cases[0].tracker_contour_error_mm.peak"}
  truth_rms_mm: {unit: mm, from: "cases[0].contour_error_mm.rms"}
table: [dpf_tau_s, payload_kg]
plots:
  - {kind: lines, x: payload_kg, y: tracker_rms_mm, series: dpf_tau_s}
