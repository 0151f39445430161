# CTC on the CAD plant with one sample of compute time (ctc_law.h): seed 001 computes
# CTC online where DFF reads a table; the omega stays the one calibrated without it.
based_on: rv2aj_cad_ctc.yaml
ctc:
  compute_delay_samples: 1
