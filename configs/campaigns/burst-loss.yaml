description: >
  The DOB-DPF arm on the circle under 1 % Gilbert-Elliott command loss (bursts of 5
  periods on average) over the whole run, 100 fault seeds: the distribution of the RMS
  contour error from ground truth, and how often the controller stops the arm safely
  (the drive watchdog trips after 20 lost periods and the controller disables its
  drives).
experiment: circle
file: ../experiments/circle.yaml
controller: ../controller/dobdpf_dob_dpf.yaml
faults: ../faults/burst_loss_1pct.yaml
parameters:
  fault_seed: {unit: "1", set: "emulator:faults.seed", range: [1, 101]}
figures:
  contour_rms_mm: {unit: mm, from: "cases[0].contour_error_mm.rms"}
  contour_peak_mm: {unit: mm, from: "cases[0].contour_error_mm.peak"}
table: []
plots:
  - {kind: histogram, of: contour_rms_mm, bins: 20}
