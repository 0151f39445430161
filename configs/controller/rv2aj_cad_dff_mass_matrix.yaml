# The DFF variant on the CAD plant: the PD scaled by the nominal M(q_d) on the desired path
# (dff_law.h), CTC's gains as calibrated there (rv2aj_cad_ctc.yaml).
based_on: rv2aj_cad_dff.yaml
dff:
  servo: mass_matrix
