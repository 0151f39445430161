# Identified by `hilctl experiment stiffness` (configs/experiments/stiffness.yaml) on the
# emulated DOB-DPF testbed, 2026-12-18 (the unit with its error sources and the motor-side
# stiction, issue 13): 5 repeats of loads 1-5 kg, joints in URDF order.
# The controllers read these instead of their data-sheet figures (identified_stiffness).
identified_by: hilctl experiment stiffness
stiffness_nm_per_rad: [3854, 3751, 2564, 544, 656]
