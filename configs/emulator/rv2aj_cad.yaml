# The RV-2AJ as the DFF paper's own plant: its SimMechanics model from CAD (seed 001,
# section Mathematical Model), which the paper's controllers were evaluated on. Rigid
# links and drive trains, the motors' rotor inertia through the gears (a SimMechanics
# model built with the motors has it; the controllers' Newton-Euler model, from the
# links alone, does not: the model error DFF's precomputed torques carry), no friction
# (CAD knows none), the same +-5 % as-built deviations of masses, COMs and inertias as
# rv2aj.yaml, at 1 ms. rv2aj.yaml, with the reducers' friction a real arm has, is the
# "real" reading of the same experiment (README, The other two papers).
based_on: rv2aj.yaml
joints:
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.1, rotor_inertia_kgm2: 8.0e-6,
     encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.2, rotor_inertia_kgm2: 8.0e-6,
     encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.1, rotor_inertia_kgm2: 5.0e-6,
     encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.025, rotor_inertia_kgm2: 1.0e-6,
     encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.0125, rotor_inertia_kgm2: 5.0e-7,
     encoder_counts_per_rev: 131072, brake: true}
