# A joint-space PD with gravity feedforward for the 2-link arm (any arm can run it): the
# first law of this arm, to run Cartesian programs through the numeric IK. The paper's
# own laws (the Cartesian PD and the acceleration-based DOB) come with its experiment.
robot_urdf: ../robots/planar_2link.urdf

# No closed form for this arm in the project: damped least squares on the URDF chain,
# on the hand's position (a planar 2-link arm cannot orient its tool).
kinematics:
  solver: numeric
  task: position

law: joint-pd
pd:
  # About 20 rad/s closed loop on the joint inertia the encoders see (armature
  # N^2 J_m = 0.1 kg m^2 plus 0.05-0.15 kg m^2 of link), damped about critically; 20 rad/s
  # is a fifth of the 10 ms sampling's Nyquist rate.
  kp_nm_per_rad: [80, 50]
  kd_nms_per_rad: [8, 5]
  feedforward: gravity          # the nominal model's G(q_ref)
  velocity_filter_hz: 20        # on the differentiated encoder angle, below Nyquist (50 Hz)
profiler_samples: 20            # eq. 10's m at 10 ms: 0.2 s ramps
feedback_timeout_s: 1.0
limits:
  max_joint_speed_rad_s: 5.0
  max_following_error_rad: 0.1
