description: >
  DOB-DPF paper, section 3.3: each joint holds its link horizontal, a capacitance probe
  (CPL190-like) sits above the end of the link, loads of 1 to 5 kg in 1 kg steps hang
  there; stiffness = increment of the stall torque over the increment of the deflection,
  five times per joint. Joint 1 (vertical axis) and joint 4 (roll) cannot be loaded by a
  hung weight: a cord over a pulley pulls sideways instead, with the probe along the cord.
  The tests run in an order in which every other joint a load reaches is identified
  before (its share of the probe's gap is taken off).
emulator_config: ../emulator/dobdpf.yaml
controller: ../controller/dobdpf_conventional.yaml   # holds the posture (semi-closed loop)
load_step_kg: 1.0
steps: 5
step_s: 1.5          # per load: the loop settles within about 0.5 s
settle_s: 1.0        # unloaded, before the first weight
average_s: 0.5       # the end of each step: stall torque and gap averaged over it
# Every joint's reference swings 1 mrad at 4 Hz (two periods per average): the motors
# keep moving, so the reducers' static friction (4 N m on joints 1-2, more than the
# 1 kg increments of about 3 N m) averages out of the stall torque instead of holding it.
dither: {amplitude_rad: 0.001, frequency_hz: 4}
repeats: 5
probe:
  range_m: 2.0e-3    # CPL190 with a 2 mm probe
  noise_m: 2.0e-8    # 20 nm RMS at 1 kHz
# Postures (rad): A arm stretched forward; B upper arm up, forearm forward; C upper arm
# and forearm up, tool forward. Points in the link's URDF frame, where 5 kg deflects the
# probed point by well under the probe's 2 mm: link 2's end (joint 3), the middle of the
# forearm (link 4, on its roll axis), 0.10 m out on the tool (link 5).
tests:
  - {joint: 1, posture_rad: [0, 0, 1.5708, 0, 0], link: 2, point_in_link_m: [0.30, 0, -0.04], direction: [0, 1, 0]}
  - {joint: 2, posture_rad: [0, 0, 1.5708, 0, 0], link: 2, point_in_link_m: [0.30, 0, -0.04], direction: [0, 0, -1]}
  - {joint: 3, posture_rad: [0, 1.5708, 0, 0, 0], link: 4, point_in_link_m: [0, 0, 0.20], direction: [0, 0, -1]}
  - {joint: 5, posture_rad: [0, 1.5708, 1.5708, 0, 0], link: 5, point_in_link_m: [0.10, 0, 0], direction: [0, 0, -1]}
  - {joint: 4, posture_rad: [0, 1.5708, 1.5708, 0, 0], link: 5, point_in_link_m: [0.10, 0, 0], direction: [0, 1, 0]}
