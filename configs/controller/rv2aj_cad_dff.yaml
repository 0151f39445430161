# Dynamic feedforward (rv2aj_dff.yaml) on the CAD plant, with the omega calibrated there
# for computed torque (rv2aj_cad_ctc.yaml): the same gains for both laws, as in the paper.
based_on: rv2aj_cad_ctc.yaml
law: dff
