# The 2-link arm of the acceleration-based DOB paper (seeds/002, sections 3-4): joints 1
# and 4 of a service manipulator's arm, flat motors behind harmonic drives (rigid: no
# reducer compliance), CAN-commanded torque drives, encoders on the motors and an
# accelerometer at the end effector, a 10 ms control period. Numbers the paper does not
# give are our own proposals, with their reasons below.
robot:
  urdf: ../robots/planar_2link.urdf

timing:
  mode: lockstep
  control_period_s: 0.01    # the paper's DSP samples at 10 ms (section 3.2)
  substeps: 20              # 0.5 ms: rigid joints, the end stops derived well inside their limit

# The arm moves in a vertical plane (the base's x-z plane, gravity along -z): on a 5-DOF
# humanoid arm joints 1 and 4 are parallel as shoulder and elbow pitch. For the
# horizontal alternative, gravity along the joint axes: [0, 9.81, 0].
gravity_mps2: [0.0, 0.0, -9.81]

watchdog_periods: 10        # 100 ms without a command at 10 ms: a CAN node-guarding timeout
watchdog_reaction: torque_off
history_samples: 16384      # 164 s of ground truth at 100 Hz

# At rest at the paper's start point (x0, y0) = (0.32, 0.196) m, elbow bent (q4 > 0).
home_rad: [-0.172404, 1.443928]

payload:
  com_in_flange_m: [0.0, 0.0, 0.02]
  radius_m: 0.03
  length_m: 0.04

# The paper's actuators take their torque over CAN from the DSP (section 3.2): a digital
# torque drive, the command in per mille of the rated torque as CiA 402's target torque
# (an integer: 1 per mille of 8 N m = 8 mN m at the joint is its resolution), limited at
# 250 % (the flat motor's peak, 20 N m at the joint; our proposal).
drive:
  interface: digital_torque
  max_torque_permille: 2500
  current_loop_time_constant_s: 0.0005   # a small BLDC's current loop, ~300 Hz

# Per joint: rigid drive trains (motor and link one body through the harmonic drive).
# rated_torque_nm is the motor's rated (continuous) torque, 1000 per mille: 0.08 N m x
# 100 = 8 N m at the joint (our proposal: about 8 N m continuous, 20 N m peak). Rotor 1.0e-5
# kg m^2 (a 50 W flat BLDC) gives an armature of N^2 J_m = 0.1 kg m^2, larger than the
# links themselves. Friction: a
# harmonic drive's no-load torque, 2-4 % of the rated output (our proposal; seed 002,
# section 3.1, names the harmonic drives only).
# Encoders: 2048 lines x 4 on the motor (8192 counts per motor turn, 819,200 per joint turn).
joints:
  - drive_train: rigid
    gear_ratio: 100
    rated_torque_nm: 0.08
    rotor_inertia_kgm2: 1.0e-5
    coulomb_friction_nm: 0.4
    viscous_friction_nms_per_rad: 0.3
    encoder_counts_per_rev: 8192
    brake: true
  - drive_train: rigid
    gear_ratio: 100
    rated_torque_nm: 0.08
    rotor_inertia_kgm2: 1.0e-5
    coulomb_friction_nm: 0.3
    viscous_friction_nms_per_rad: 0.2
    encoder_counts_per_rev: 8192
    brake: true

sensors:
  # A 2-axis MEMS accelerometer in the arm plane at the hand (our proposal, a typical MEMS part: +-2 g, 12 bit,
  # 0.02 m/s^2 RMS per 100 Hz sample, a bias of a few hundredths of a m/s^2), sampled
  # with the control period. Its x axis along the forearm, z across it, in the plane.
  - kind: accelerometer
    name: tip
    link: link2
    at_m: [0.25, 0.0, 0.0]
    axes: [x, z]
    rate_hz: 100
    noise_mps2: 0.02
    bias_mps2: [0.04, 0.0, -0.03]
    range_mps2: 19.62
    resolution_bits: 12
    seed: 7

# The unit as built: masses and inertias of machined parts, harmonic-drive friction.
as_built:
  seed: 2025
  mass_rel: 0.03
  com_m: 0.002
  inertia_rel: 0.05
  friction_rel: 0.15
  encoder_offset_rad: 0.001
  drive_gain_rel: 0.01
