# The benchmark's campaign (bench/campaign_bench.py): the DOB-DPF circle of
# experiments/circle.yaml with its last dwell lengthened from 0.3 to 2.067 s, so that a
# run is 20.000 s of emulated time (20000 cycles at 1 kHz), at 8 payloads.
description: DOB-DPF circle, 20 s of emulated time per run, 8 payloads (the campaign benchmark)
experiment: circle
file: ../configs/experiments/circle.yaml
controller: ../configs/controller/dobdpf_dob_dpf.yaml
parameters:
  last_dwell_s: {unit: s, set: "experiment:program.segments[4].duration_s", values: [2.067]}
  payload_kg: {unit: kg, set: "experiment:cases[0].payload_kg", values: [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8, 2.1]}
figures:
  contour_rms_mm: {unit: mm, from: "cases[0].contour_error_mm.rms"}
table: [payload_kg]
