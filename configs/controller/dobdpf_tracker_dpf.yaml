# The DPF controller with an external sensor (the DOB-DPF paper's Fig. 1c and the
# simulation of section 4.1): the conventional loops, with eq. 2's low-passed gap between
# the encoder angles and the joint angles the tracker (T1) measures, tau = 0.05 s.
robot_urdf: ../robots/dobdpf_5dof.urdf

# The DH table the URDF was written from (classic DH: Rz(theta) Tz(d) Tx(a) Rx(alpha)).
kinematics:
  dh:
    - {d_m: 0.25, a_m: 0.0, alpha_deg: 90}
    - {d_m: -0.04, a_m: 0.30, alpha_deg: 0}
    - {d_m: 0.0, a_m: 0.03, alpha_deg: 90}
    - {d_m: 0.40, a_m: 0.0, alpha_deg: -90}
    - {d_m: 0.0, a_m: 0.15, alpha_deg: 0}
  tool: {xyz_m: [0, 0, 0], rpy_deg: [0, 90, 0]}   # flange z along the tool

law: tracker-dpf
dob:
  dpf_tau_s: 0.05     # the paper's time constant (section 4.1)
profiler_samples: 100        # eq. 10's m: 0.1 s acceleration / deceleration
velocity_filter_hz: 150      # on the differentiated encoder position
feedback_timeout_s: 1.0
feedforward:
  dynamics: true                  # J(q) qdd + C(q, qd) qd + G(q), nominal
  deflection_compensation: false  # the tracker sees the self-weight deflection itself
  velocity: true
# T1's mounting (the drawing of its clamp) and the HTMs `hilctl experiment calibrate`
# found; experiments pass their own fresh calibration (--set tracker.calibration=FILE).
tracker:
  calibration: ../calibration/tracker.yaml
  t1_in_flange_m: [0.0, 0.05, 0.0]

# Gains: velocity loop at about 15 Hz on the reflected rotor inertia plus a typical link
# inertia, integral corner a quarter of that, position loop at 25 /s. Stiffness and rotor
# inertia are the data-sheet / identification figures the controller knows (nominal).
joints:
  - {kp: 25, kv: 250, ki: 6000, integrator_limit_nm: 100, stiffness_nm_per_rad: 4900, rotor_inertia_kgm2: 2.0e-4}
  - {kp: 25, kv: 250, ki: 6000, integrator_limit_nm: 100, stiffness_nm_per_rad: 4900, rotor_inertia_kgm2: 2.0e-4}
  - {kp: 25, kv: 80, ki: 2000, integrator_limit_nm: 50, stiffness_nm_per_rad: 3050, rotor_inertia_kgm2: 6.0e-5}
  - {kp: 25, kv: 6, ki: 150, integrator_limit_nm: 8, stiffness_nm_per_rad: 800, rotor_inertia_kgm2: 5.0e-6}
  - {kp: 25, kv: 6, ki: 150, integrator_limit_nm: 8, stiffness_nm_per_rad: 800, rotor_inertia_kgm2: 5.0e-6}
