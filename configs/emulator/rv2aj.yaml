# The Mitsubishi RV-2AJ of the DFF-vs-CTC paper (seeds/001) with torque drives. The paper
# evaluated its controllers against a SimMechanics model built from CAD (seed 001, section
# Mathematical Model), not on the real arm, whose CR1 controller takes only position
# targets over RS-232 (section Experimental Setup; that it is a simulation is our
# reading): the emulator takes that model's role and offers the torque interface the real
# RV-2AJ lacks. What CAD leaves out is here and unknown to the controllers: the motors'
# rotor inertia, the reducers' friction and the as-built deviations (our choice of model
# error). Numbers the paper does not give are our proposals, with their reasons below.
robot:
  urdf: ../robots/rv2aj.urdf

timing:
  mode: lockstep
  control_period_s: 0.001   # 1 ms, a Simulink fixed step (our choice); rv2aj_fast.yaml: 0.2 ms
  substeps: 10              # 0.1 ms: rigid joints, the end stops well inside their limit

gravity_mps2: [0.0, 0.0, -9.81]

watchdog_periods: 20
watchdog_reaction: torque_off
history_samples: 16384      # 16 s of ground truth at 1 ms (the truth is paged out as it runs)

# At rest at the start of the paper-like line (our choice: seed 001 gives no endpoints): P0 = (0.30, -0.10, 0.30) m with
# the flange pointing down (J2 + J3 + J5 = 180 deg), J6 at zero.
home_rad: [-0.3217505544, 0.8440402539, 1.3555889766, 0.9419634231, 0.0]

# The data sheet's maximum load (2 kg, defined with the flange facing down) lumped 30 mm
# beyond the flange (our choice for seed 001's "maximum gripping load"); `hilctl payload 2.0` or the experiment puts it on.
payload:
  com_in_flange_m: [0.0, 0.0, 0.03]
  radius_m: 0.025
  length_m: 0.04

# AC servo drives in torque mode, the command a digital torque in per mille of the
# rated torque (CiA 402's target torque), 200 % peak: our proposed joint torque limits
# (20, 40, 20, 5, 2.5 N m) with rated torques of half of them. 1 per mille of J2's
# 20 N m rated is 20 mN m, a 16-bit command over +-40 N m would be 1.2 mN m:
# against the 20000 N m/rad a 300 rad/s servo puts on J2 that is 1 urad, 0.4 um.
drive:
  interface: digital_torque
  max_torque_permille: 2000
  current_loop_time_constant_s: 0.0001   # a servo amplifier's current loop, ~1.6 kHz

# Per joint J1, J2, J3, J5, J6: rigid drive trains (harmonic reducers and belts, no
# compliance modelled: a 1e5 N m/rad reducer would sag about 45 um under 2 kg, the size of
# the whole effect: our choice). Gear 100 on every axis; rotor inertias of 50-100 W servo motors
# (1e-6 to 8e-6 kg m^2), reflected N^2 J_m = 0.08, 0.08, 0.05, 0.01, 0.005 kg m^2: this
# armature, about as large as the links' own inertia, is what the CAD model (and so the
# controllers' model) lacks, the model error DFF's advantage rests on (our analysis); on this
# slow line the friction outweighs it (the dff-ctc experiment's unloaded errors are 90 %
# friction). Friction: harmonic-drive-like, 4-5 % of the joint torque limits (our
# proposal). Encoders: absolute, 2^17 counts per motor turn (0.48 urad at the joint,
# 0.2 um at 0.45 m).
joints:
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.1, rotor_inertia_kgm2: 8.0e-6,
     coulomb_friction_nm: 0.8, viscous_friction_nms_per_rad: 0.4, encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.2, rotor_inertia_kgm2: 8.0e-6,
     coulomb_friction_nm: 1.0, viscous_friction_nms_per_rad: 0.5, encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.1, rotor_inertia_kgm2: 5.0e-6,
     coulomb_friction_nm: 0.8, viscous_friction_nms_per_rad: 0.4, encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.025, rotor_inertia_kgm2: 1.0e-6,
     coulomb_friction_nm: 0.2, viscous_friction_nms_per_rad: 0.05, encoder_counts_per_rev: 131072, brake: true}
  - {drive_train: rigid, gear_ratio: 100, rated_torque_nm: 0.0125, rotor_inertia_kgm2: 5.0e-7,
     coulomb_friction_nm: 0.1, viscous_friction_nms_per_rad: 0.05, encoder_counts_per_rev: 131072, brake: true}

# The unit as built against its CAD model: +-5 % link masses, COMs and inertias (our choice),
# friction +-15 %, drive gains +-1 %. No encoder offsets: the paper's plant is a
# simulation whose joint zeros are exact, and an offset would add a constant path error
# that neither law can see (0.1 mrad is 45 um at 0.45 m).
as_built:
  seed: 2001
  mass_rel: 0.05
  com_m: 0.002
  inertia_rel: 0.05
  friction_rel: 0.15
  encoder_offset_rad: 0.0
  drive_gain_rel: 0.01
