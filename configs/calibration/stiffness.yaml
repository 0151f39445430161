# Identified by `hilctl experiment stiffness` (configs/experiments/stiffness.yaml) on the
# emulated DOB-DPF testbed, 2026-12-22 (the unit with its error sources, the link-side
# friction of joints 2-3 and the motor sides' bristle friction, issue 13): 5 repeats of
# loads 1-5 kg, joints in URDF order; identified again with these figures in the
# controller: 0.7, -1.4, 0.5, 0.5 and 2.0 % from the as-built ones. Joint 5's figure
# depends on the controller's own for it (it sets the wrist's deflection feedforward, and
# the wrist's stall torques carry its friction): 655 identified 671 (4.4 %), 668 655; this
# file holds 663, with which it identifies 656.
# The controllers read these instead of their data-sheet figures (identified_stiffness).
identified_by: hilctl experiment stiffness
stiffness_nm_per_rad: [3833, 3799, 2539, 559, 663]
