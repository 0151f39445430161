# The tests' campaign (tests/python/test_campaign.py): the DOB-DPF circle cut to a
# quarter turn, two DPF time constants times two payloads, 4 short lockstep runs.
description: DOB-DPF, a quarter of the circle, tau x payload (a test)
experiment: circle
file: ../../configs/experiments/circle.yaml
controller: ../../configs/controller/dobdpf_dob_dpf.yaml
parameters:
  turns: {unit: "1", set: "experiment:program.segments[3].turns", values: [0.25]}
  dpf_tau_s: {unit: s, set: "controller:dob.dpf_tau_s", values: [0.02, 0.1]}
  payload_kg: {unit: kg, set: "experiment:cases[0].payload_kg", values: [0.0, 2.2]}
figures:
  contour_rms_mm: {unit: mm, from: "cases[0].contour_error_mm.rms"}
  contour_peak_mm: {unit: mm, from: "cases[0].contour_error_mm.peak"}
table: [dpf_tau_s, payload_kg]
plots:
  - {kind: lines, x: payload_kg, y: contour_rms_mm, series: dpf_tau_s}
