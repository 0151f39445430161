# The DFF variant on the real-arm reading: the PD scaled by the nominal M(q_d) on the
# desired path (dff_law.h), CTC's gains as calibrated there (rv2aj_ctc.yaml).
based_on: rv2aj_dff.yaml
dff:
  servo: mass_matrix
