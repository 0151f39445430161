# The DFF paper's computed-torque control (seeds/001, eqs. 10-17) on the RV-2AJ:
# tau = M(q) (qdd_d + Kv E' + Kp E) + V(q, q') + G(q) at the measured state, by one
# Newton-Euler pass on the nominal URDF (the paper's CAD model: links only, no rotor
# inertia, no friction; seed 001, section Mathematical Model; that this decides the ranking
# is our own analysis, not the paper's).
robot_urdf: ../robots/rv2aj.urdf
gravity_mps2: [0.0, 0.0, -9.81]

kinematics:
  solver: numeric                 # position and tool direction: 5 constraints, 5 joints
  task: position_and_direction    # J6 (roll about the tool) keeps its angle

law: ctc
# Kp = omega^2, Kv = 2 omega (critically damped; our choice, the paper prints no gains). omega calibrated on the paper's CTC
# row (78 um maximum path error, no load) at the paper-like 0.2 ms period
# (`hilctl experiment dff-ctc`, 2026-12-15); DFF runs with the same omega (rv2aj_dff.yaml).
servo:
  omega_rad_s: 303
  damping: 1.0
  velocity_filter_hz: 0           # the raw backward difference of the encoder angles (our choice)

profiler_samples: 1               # no moving average: eq. 21's quintic is smooth already
feedback_timeout_s: 1.0
limits:
  max_joint_speed_rad_s: 4.0      # beyond the data sheet's fastest joint (J6, 3.7 rad/s)
  max_following_error_rad: 0.05
