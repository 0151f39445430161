# The ABDOB paper's Cartesian PD (eqs. 8-9 with no model, M* = I and H* = 0, Fig. 1):
# tau = J^T (Kp e + Kd e'), e = x_d - x from the encoders' forward kinematics, for the
# 2-link arm in its default vertical plane. The paper tuned its gains "by trial and
# error" and prints none; these are calibrated on its PD row of Table 1 (x 1.537 and
# y 2.912 mm RMS reading its unit as cm; y is the base z here), see
# configs/experiments/abdob.yaml. The ABDOB runs with the same gains (abdob.yaml).
robot_urdf: ../robots/planar_2link.urdf
gravity_mps2: [0.0, 0.0, -9.81]     # the controller's model: the vertical plane

kinematics:
  solver: numeric                   # only for the start pose and its reach check (our choice)
  task: position

law: cartesian-pd
# Calibrated on the PD row (2026-12-15, `hilctl experiment abdob`): Kp per axis until the
# encoder RMS errors matched it (x 1.544, y 2.920 mm); Kd = 2 zeta sqrt(Kp m) with
# zeta = 0.7 on the start pose's Cartesian mass (J^-T M J^-1: 3.3 kg in x, 4.2 kg in z).
# Gravity makes the vertical plane need about 6x the horizontal stiffness in z: the
# model-free PD holds the arm's weight (about 20 N at the hand) on its position error.
# The base y axis is out of the arm's plane (J has no y row): no gain.
cartesian_pd:
  kp_n_per_m: [3600, 0, 6000]
  kd_ns_per_m: [152, 0, 222]
  velocity_filter_hz: 0             # eq. 9 on the raw backward difference (our choice)
profiler_samples: 20
feedback_timeout_s: 1.0
limits:
  max_joint_speed_rad_s: 5.0
  max_following_error_rad: 0.2
