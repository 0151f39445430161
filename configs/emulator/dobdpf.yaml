# The emulated DOB-DPF testbed (seeds/000, section 3): a 5-DOF arm with elastic joints
# behind 1/100 planetary reducers, Yaskawa SGMAV motors with 20-bit encoders, torque-mode
# drives taking +-10 V, and an HTC Vive tracker on the flange.
robot:
  urdf: ../robots/dobdpf_5dof.urdf

timing:
  mode: lockstep            # or realtime; hil-emulator --timing overrides
  control_period_s: 0.001   # the paper's dSPACE sampling time (section 4.1)
  substeps: 10              # 0.1 ms: omega*h <= 0.06 for the stiffest joint (BULLET-NOTES)
  # Velocity Verlet (second order; `euler`: the first-order scheme before issue 13). At
  # 0.1 ms Table 1 moves by under 1 % against 0.025 ms (README, convergence).
  integrator: verlet

# libfranka stops after 20 lost packets in a row; an EtherCAT SM watchdog is similar.
watchdog_periods: 20
# What the drives do then: torque_off (STO, brakes on at once), quick_stop (the drives'
# own speed loop brakes the motors over quick_stop_s, then torque off), or hold_last (an
# EtherCAT "keep outputs" setting). Re-enabling needs a command with fault_reset.
watchdog_reaction: torque_off
quick_stop_s: 0.2
# The drive network's latency in control periods (command and sensor paths, each with a
# uniform jitter). The paper's dSPACE board has none; a fieldbus adds one or two periods.
latency: {command_periods: 0, command_jitter_periods: 0, feedback_periods: 0, feedback_jitter_periods: 0}
# Commands up to 12 V are accepted and clipped at the drives' +-10 V input; beyond that
# a command is a controller bug and is refused.
command_range_v: 12.0
history_samples: 65536      # 65 s of ground truth at 1 kHz, paged out by clients

# Rest pose after a reset: the paper's start point (300, 0, 100) mm, tool down
# (the paper's IK, eqs. 3-9, for this arm's DH table).
home_rad: [-0.133732, 1.47254, -0.816078, 0.0, -2.22726]

# The paper's 2.2 kg weight: a steel cylinder of 40 mm radius, 56 mm long, hung under
# the flange; its centre 30 mm below the flange along the tool axis.
payload:
  com_in_flange_m: [0.0, 0.0, 0.03]
  radius_m: 0.04
  length_m: 0.056

drive:
  voltage_limit_v: 10.0     # the drives' analog torque input (section 4.1)
  dac_bits: 16              # a 16-bit analog output, as on dSPACE MicroLabBox
  current_loop_time_constant_s: 0.0002  # servo-amplifier current loop, ~800 Hz bandwidth

# Per joint, in URDF order. Torques and frictions are joint-side (after the reducer).
# Rotor inertias: SGMAV data-sheet rotor plus the reducer's input inertia.
# Stiffness: the paper identifies but does not print it (section 3.3). Its links are
# aluminium profiles, its reducers small planetary gears; the values below are
# calibrated against the paper's *baseline* rows only (conventional controller, Table 1,
# measured with the tracker as the paper did: 2.30 mm RMS with 2.2 kg), with joints 1-3
# in the ratio of their reducer sizes (PGX90 : PGX62) and the wrist reducers (PGX44)
# softer still. The controllers use what `hilctl experiment stiffness` identifies on
# this unit (configs/calibration/stiffness.yaml), not these figures.
# Spring damping: about 3 % of critical for the link on its spring (structural damping).
# Friction: reducer no-load torque of the order of 1-2 % of the rated output torque.
#
# The error sources a real unit of this kind has (issue 13), each off when its key is
# absent; their sizes are data-sheet classes, the overall size of the geometry (as_built
# below) was calibrated on the conventional controller's unloaded row (0.59 mm RMS), the
# link-side friction of joints 2-3 on that row's peak (1.80 mm):
#  - backlash_arcmin: the lost motion of ATG's two-stage 1/100 PGX planetaries; data
#    sheets of precision planetaries of this class give <= 3-5 arcmin (PGX90, PGX62) and
#    more for the smallest frame (PGX44: 8). Where gravity loads a joint (2, 3) it sits
#    on one flank and shows as a constant offset of half the band; joint 1 (vertical
#    axis) crosses it at every reversal, which the output friction makes a real lost
#    motion rather than a free-floating link.
#  - output_friction_nm: Coulomb friction on the link side of the reducer's compliance:
#    the output bearing and seal (crossed-roller bearing, lip seal), 0.5 N m on the big
#    joints and 0.05 on the wrist; on joints 2 and 3 also the cable harness. The motor
#    and encoder cables of the joints beyond run outside the links of a lab-built arm
#    and bend over joints 2 and 3 as they turn (over joint 1 they twist about its axis,
#    on a short lever): the sheath's internal friction is a hysteretic, friction-like
#    torque of a few N m on the link. 5 N m in all there (2 % and 4 % of the PGX90's
#    and PGX62's rated output torque), calibrated on the unloaded conventional row: its
#    peak is the quadrant glitch where joints 2-3 reverse (x = 300 mm), which the
#    semi-closed loop cannot see (the link lags its motor by 2 F / k at a reversal) and
#    the DOB can (the spring carries it). 5 N m gives 1.60 / 0.60 mm peak / RMS through
#    the tracker (Table 1: 1.80 / 0.59); 6 N m the paper's peak (1.82) but 0.63 RMS, and
#    a DOB-DPF peak that moved 1.04 % between substeps; 3 N m 1.46 / 0.58.
#  - output_friction_band_rad_s: that friction is linear within +-this speed of the link
#    (a regularised Coulomb law; real bearings creep elastically before they slide).
#    Set, the law is the same at every substep; absent, it is the narrowest band the
#    substep allows, which moves the law with the substep (Table 1 then moved by up to
#    6 % between 10 and 40 substeps with 4 N m). 0.01 rad/s: stable down to the default
#    0.1 ms substep on every joint (joint 3 needs >= 0.0073 at 5 N m), a tenth of the
#    circle's joint speeds.
#  - transmission_error_arcmin: [once per output revolution, once per input revolution]:
#    carrier/ring eccentricity and the sun shaft's run-out, 1 and 0.3 arcmin (1.5 and
#    0.5 on PGX44): a precision planetary's few arc-minutes of lost motion come with
#    about an arc-minute of transmission error.
#  - cogging_nm / torque_ripple_rel: the SGMAV motors' detent torque, about 0.5 % of
#    rated (36 cycles per motor revolution), and 1 % ripple of the torque (24 cycles per
#    revolution: 4 pole pairs, 6 per electrical period). 1 % cogging on the wrist
#    (0.16 N m at the joint against 1 N m load steps) spoilt the stiffness
#    identification of joint 5 by 11 %; 0.5 % leaves it within 2 %.
#  - static_friction_nm / stribeck_speed_rad_s: stiction of the motor side (motor
#    bearings, the planetary's input stage and seal). Geared servo joints break away at
#    1.2-1.5 times their Coulomb level and fall to it within a few per cent of their
#    working speed (Armstrong-Helouvry's survey); here 1.4 times Coulomb and
#    0.01 rad/s at the joint (1 rad/s at the motor, a tenth of the circle's joint speeds).
#    Typical values, not calibrated: the velocity loops' integrators ride through it.
#    (Three times the motor-side Coulomb and breakaway levels of joints 1-3 also reach
#    Table 1's unloaded peak, but then the stall torques of section 3.3 carry up to
#    17 N m of friction against 3 N m load steps and the stiffness comes out 9-72 %
#    wrong: the paper's measurement worked, so its motor sides are not that stiff.)
#  - presliding_rad (absent: off): the motor side's friction as a bristle (LuGre) model
#    with this pre-sliding displacement at the joint, in place of the stick/slip impulse.
#    Bearings and gear meshes creep elastically by some 1-10 um before they slide
#    (Armstrong-Helouvry, Al-Bender): over a ~1 cm bearing radius about 1 mrad at the
#    motor, 1e-5 rad at the joint through the 1/100 reducer. It converges at second order
#    through reversals on a single joint (tests/unit) where the impulse is first order:
#    with it Table 1 agrees within 0.9 % between 10, 20, 40 and 80 substeps, with the
#    impulse the loaded DOB-DPF row's STD moved 1.7 % (README, Convergence). It costs
#    about 6 % more plant time.
#  - The encoders' own errors (interpolation, eccentricity) divide by the gear ratio at
#    the joint (the encoder_* keys below, per joint): negligible on this arm.
joints:
  - gear_ratio: 100
    rated_torque_nm: 2.39             # SGMAV-08A
    rotor_inertia_kgm2: 2.0e-4        # 1.5e-4 motor + 0.5e-4 PGX90 input
    stiffness_nm_per_rad: 3900
    spring_damping_nms_per_rad: 6.0
    coulomb_friction_nm: 4.0
    viscous_friction_nms_per_rad: 2.0
    encoder_counts_per_rev: 1048576   # 20 bit
    backlash_arcmin: 5.0
    output_friction_nm: 0.5
    output_friction_band_rad_s: 0.01
    static_friction_nm: 5.6
    stribeck_speed_rad_s: 0.01
    presliding_rad: 1.0e-5
    transmission_error_arcmin: [1.0, 0.3]
    cogging_nm: 0.012
    cogging_cycles_per_rev: 36
    torque_ripple_rel: 0.01
    torque_ripple_cycles_per_rev: 24
    # The disc's errors at the motor (absent or 0: an ideal disc). The 20-bit serial
    # encoder interpolates a 2048-line disc 512 times; its sin/cos signals' offset and
    # gain/phase mismatch leave an interpolation error in the line period, 1st harmonic
    # 4" and 2nd 2" (1.9e-5, 9.7e-6 rad; one count is 1.24"). The disc sits 20" (9.7e-5
    # rad) eccentric on its hub: once per motor revolution. Phases are as built. Through
    # the 1/100 reducer they are 0.04", 0.02" and 0.2" at the joint: about 0.1, 0.05 and
    # 0.5 um at 0.5 m reach, far below the joints' elastic deflection. They are here so
    # that a direct-drive or low-ratio joint can have them.
    encoder_lines_per_rev: 2048
    encoder_interpolation_rad: [1.9e-5, 9.7e-6]
    encoder_eccentricity_rad: 9.7e-5
    brake: true
  - gear_ratio: 100
    rated_torque_nm: 2.39             # SGMAV-08A
    rotor_inertia_kgm2: 2.0e-4
    stiffness_nm_per_rad: 3900
    spring_damping_nms_per_rad: 4.0
    coulomb_friction_nm: 4.0
    viscous_friction_nms_per_rad: 2.0
    encoder_counts_per_rev: 1048576
    backlash_arcmin: 5.0
    output_friction_nm: 5.0
    output_friction_band_rad_s: 0.01
    static_friction_nm: 5.6
    stribeck_speed_rad_s: 0.01
    presliding_rad: 1.0e-5
    transmission_error_arcmin: [1.0, 0.3]
    cogging_nm: 0.012
    cogging_cycles_per_rev: 36
    torque_ripple_rel: 0.01
    torque_ripple_cycles_per_rev: 24
    encoder_lines_per_rev: 2048
    encoder_interpolation_rad: [1.9e-5, 9.7e-6]
    encoder_eccentricity_rad: 9.7e-5
    brake: true
  - gear_ratio: 100
    rated_torque_nm: 1.27             # SGMAV-04A
    rotor_inertia_kgm2: 6.0e-5        # 4.5e-5 motor + 1.5e-5 PGX62 input
    stiffness_nm_per_rad: 2450
    spring_damping_nms_per_rad: 1.5
    coulomb_friction_nm: 2.0
    viscous_friction_nms_per_rad: 1.0
    encoder_counts_per_rev: 1048576
    backlash_arcmin: 5.0
    output_friction_nm: 5.0
    output_friction_band_rad_s: 0.01
    static_friction_nm: 2.8
    stribeck_speed_rad_s: 0.01
    presliding_rad: 1.0e-5
    transmission_error_arcmin: [1.0, 0.3]
    cogging_nm: 0.0064
    cogging_cycles_per_rev: 36
    torque_ripple_rel: 0.01
    torque_ripple_cycles_per_rev: 24
    encoder_lines_per_rev: 2048
    encoder_interpolation_rad: [1.9e-5, 9.7e-6]
    encoder_eccentricity_rad: 9.7e-5
    brake: true
  - gear_ratio: 100
    rated_torque_nm: 0.159            # SGMAV-A5A class (DESIGN.md: the 0.159 N m figure)
    rotor_inertia_kgm2: 5.0e-6        # 2.2e-6 motor + 2.8e-6 PGX44 input
    stiffness_nm_per_rad: 640
    spring_damping_nms_per_rad: 0.1
    coulomb_friction_nm: 0.3
    viscous_friction_nms_per_rad: 0.1
    encoder_counts_per_rev: 1048576
    backlash_arcmin: 8.0
    output_friction_nm: 0.05
    output_friction_band_rad_s: 0.01
    static_friction_nm: 0.42
    stribeck_speed_rad_s: 0.01
    presliding_rad: 1.0e-5
    transmission_error_arcmin: [1.5, 0.5]
    cogging_nm: 0.0008
    cogging_cycles_per_rev: 36
    torque_ripple_rel: 0.01
    torque_ripple_cycles_per_rev: 24
    encoder_lines_per_rev: 2048
    encoder_interpolation_rad: [1.9e-5, 9.7e-6]
    encoder_eccentricity_rad: 9.7e-5
    brake: true
  - gear_ratio: 100
    rated_torque_nm: 0.159
    rotor_inertia_kgm2: 5.0e-6
    stiffness_nm_per_rad: 640
    spring_damping_nms_per_rad: 0.1
    coulomb_friction_nm: 0.3
    viscous_friction_nms_per_rad: 0.1
    encoder_counts_per_rev: 1048576
    backlash_arcmin: 8.0
    output_friction_nm: 0.05
    output_friction_band_rad_s: 0.01
    static_friction_nm: 0.42
    stribeck_speed_rad_s: 0.01
    presliding_rad: 1.0e-5
    transmission_error_arcmin: [1.5, 0.5]
    cogging_nm: 0.0008
    cogging_cycles_per_rev: 36
    torque_ripple_rel: 0.01
    torque_ripple_cycles_per_rev: 24
    encoder_lines_per_rev: 2048
    encoder_interpolation_rad: [1.9e-5, 9.7e-6]
    encoder_eccentricity_rad: 9.7e-5
    brake: true

# Sensors besides the motor encoders, in the order the handshake lists them and every
# feedback frame carries their samples.
sensors:
  # HTC Vive trackers (section 4.2, Fig. 8): T1 on the flange, T2-T4 on the worktable, all
  # seen from one base station and sampled together; 0.1 mm accuracy in the paper's set-up.
  - kind: tracker
    rate_hz: 250
    latency_s: 0.004
    # Per-axis noise, growing as the square of the distance from the station:
    # sigma = noise_m (d / noise_reference_distance_m)^2 (the sweeps measure angles: their
    # noise is a position error growing as d, and the light received falls with d). The
    # paper's 0.1 mm at T1's distance in the rest pose (1.94 m), where the calibration
    # rests and the tau sweep holds; T1 is 1.76-1.94 m off over the table1 moves
    # (0.082-0.1 mm), T2-T4 1.80-2.18 m (0.086-0.126 mm).
    noise_m: 1.0e-4
    noise_reference_distance_m: 1.94
    # Each sample set is taken 0.2 ms (1 sigma, Gaussian) off its stamp: the sweeps'
    # timing. On the 50 mm/s circle that is 0.01 mm along the path.
    jitter_s: 0.0002
    # The field's systematic warp, the same for all trackers: a seeded quadratic in the
    # station frame, at most 0.2 mm over a 0.5 m ball round the worktable and the arm's
    # workspace (seed 7: 0.04-0.08 mm at T2-T4; along the table1 circle 0.028 mm on
    # average, departing from that by at most 0.02 mm): within the paper's 0.1 mm accuracy.
    distortion: {peak_m: 2.0e-4, radius_m: 0.5, centre_m: [0.4, 0.0, 0.1], seed: 7}
    base_station:                       # on a tripod 1.5 m off, looking at the worktable
      xyz_m: [1.2, -0.9, 1.6]
      rpy_deg: [0.0, 30.0, 143.0]
    seed: 11
    trackers:
      - {name: t1, on: flange, at_m: [0.0, 0.05, 0.0]}   # clamped beside the tool
      # The worktable in front of the robot, not quite square to it (set up by hand): T2
      # is its origin, T3 on its x axis, T4 in its plane. Robot base frame.
      - {name: t2, on: world, at_m: [0.25, -0.25, 0.02]}
      - {name: t3, on: world, at_m: [0.65, -0.243, 0.021]}
      - {name: t4, on: world, at_m: [0.243, 0.25, 0.019]}
  # The capacitance probe of the stiffness measurement (section 3.3), on a stand; the
  # session mounts it against a link (hilctl/SetProbe), its samples invalid until then.
  - {kind: probe, name: probe}

# The unit as built: deviations from the nominal URDF and data sheets, seeded. The
# geometry (joint_origin_m, joint_offset_rad, axis_tilt_rad, 1 sigma each) is what an
# arm of cut aluminium profiles bolted to machined joint housings has before any
# kinematic calibration: 0.7 mm on each joint origin's coordinates (profile length and
# plate position), 1.2 mrad (0.07 deg) of joint zero (homed against a level) and of axis
# tilt (bearing seats on bolted plates). Its size was calibrated on the conventional
# controller's unloaded row (0.59 mm RMS through the tracker, which absorbs its rigid
# part); it leaves the arm about 3 mm from where the nominal kinematics put it, the
# absolute accuracy of an uncalibrated arm of this build.
as_built:
  seed: 2024
  mass_rel: 0.03            # machined parts, cables: a few per cent
  com_m: 0.002
  inertia_rel: 0.05
  stiffness_rel: 0.05
  friction_rel: 0.10
  encoder_offset_rad: 0.002  # at the motor: 20 urad at the joint after homing
  drive_gain_rel: 0.01
  drive_offset_v: 0.002
  joint_origin_m: 0.0007
  joint_offset_rad: 0.0012
  axis_tilt_rad: 0.0012
