description: >
  The DOB-DPF arm on the circle of experiments/circle.yaml (r = 100 mm, 50 mm/s): RMS and
  peak contour error from ground truth against the DPF time constant tau and the payload
  at the flange. The paper's tau is 0.05 s (section 4.1); 2.2 kg is Table 1's weight.
experiment: circle
file: ../experiments/circle.yaml
controller: ../controller/dobdpf_dob_dpf.yaml
parameters:
  dpf_tau_s: {unit: s, set: "controller:dob.dpf_tau_s", values: [0.01, 0.05, 0.2]}
  payload_kg: {unit: kg, set: "experiment:cases[0].payload_kg", values: [0.0, 1.1, 2.2]}
figures:
  contour_rms_mm: {unit: mm, from: "cases[0].contour_error_mm.rms"}
  contour_peak_mm: {unit: mm, from: "cases[0].contour_error_mm.peak"}
table: [dpf_tau_s, payload_kg]
plots:
  - {kind: lines, x: payload_kg, y: contour_rms_mm, series: dpf_tau_s}
