# Identified by `hilctl experiment stiffness` (configs/experiments/stiffness.yaml) on the
# emulated DOB-DPF testbed, 2026-12-14: 5 repeats of loads 1-5 kg, joints in URDF order.
# The controllers read these instead of their data-sheet figures (identified_stiffness).
identified_by: hilctl experiment stiffness
stiffness_nm_per_rad: [4829, 4761, 3137, 686, 817]
