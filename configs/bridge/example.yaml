# hil-bridge on the DOB-DPF testbed (5 joints, Yaskawa SGMAV servo motors through 1/100
# planetary reducers, their SERVOPACK amplifiers in torque mode with a ±10 V analog
# torque reference, their encoder pulse outputs, an enable (servo-on) input and a brake
# relay each, one e-stop chain). The channels are those of one Comedi board with five
# analog outputs, five quadrature counters and two digital ports; `comedi_board_info`
# (comedilib's demo programs) lists what your board's subdevices are. The drive figures
# are the emulator's (configs/emulator/dobdpf.yaml): the controller sees the same
# handshake from the emulator and from the arm.
#
# Before the first power-up: README, "hil-bridge: the real arm", and `hil-bridge --check`.
robot_name: dobdpf_5dof
backend: comedi           # comedi | fake (fake.yaml: the same wiring on a simple plant)
comedi:
  device: /dev/comedi0
  calibration: true       # Comedi's calibration file when the board has one
timing: realtime
control_period_ms: 1.0    # the paper's 1 ms loop (it used a dSPACE board)
watchdog_periods: 20      # 20 ms without a valid command: outputs 0 V, enable off, brakes on

# The e-stop chain, read on a digital input: low (the chain open) = pressed, so that a
# broken wire reads as pressed.
estop: {subdevice: 2, channel: 15, active: low}

# Per joint, in the URDF's order. analog_out: the amplifier's torque reference (range_v:
# the board range to select, at least voltage_limit_v). encoder: the counter on the
# amplifier's A/B pulse output (counts_per_rev after X4 decoding of its pulse output,
# direction -1 if the count runs against the joint's positive sense, index: reload on
# the Z pulse, zero_counts: what the counter reads with the joint at its zero pose; the
# counters count from wherever the arm was at power-up, so put the arm at its zero pose,
# run `hil-bridge YOURS.yaml --check` and copy each joint's "counter reads N" here. Without
# zero_counts, as below until you have measured them, the pose the bridge starts in is the
# zero). enable: the servo-on input; brake_release: the relay that releases the
# holding brake when active (the brake holds when the line is off).
joints:
  - name: joint1
    gear_ratio: 100
    rated_torque_nm: 2.39           # SGMAV-08A: 2.39 N m at +10 V
    voltage_limit_v: 10.0
    analog_out: {subdevice: 1, channel: 0, range_v: 10.0}
    encoder: {subdevice: 11, channel: 0, counts_per_rev: 1048576, direction: 1, index: false}
    # encoder: {..., zero_counts: 1234567}   # after --check at the zero pose (README)
    enable: {subdevice: 2, channel: 0, active: high}
    brake_release: {subdevice: 2, channel: 8, active: high}
  - name: joint2
    gear_ratio: 100
    rated_torque_nm: 2.39           # SGMAV-08A
    voltage_limit_v: 10.0
    analog_out: {subdevice: 1, channel: 1, range_v: 10.0}
    encoder: {subdevice: 11, channel: 1, counts_per_rev: 1048576, direction: 1, index: false}
    enable: {subdevice: 2, channel: 1, active: high}
    brake_release: {subdevice: 2, channel: 9, active: high}
  - name: joint3
    gear_ratio: 100
    rated_torque_nm: 1.27           # SGMAV-04A
    voltage_limit_v: 10.0
    analog_out: {subdevice: 1, channel: 2, range_v: 10.0}
    encoder: {subdevice: 11, channel: 2, counts_per_rev: 1048576, direction: 1, index: false}
    enable: {subdevice: 2, channel: 2, active: high}
    brake_release: {subdevice: 2, channel: 10, active: high}
  - name: joint4
    gear_ratio: 100
    rated_torque_nm: 0.159          # the small wrist motors (DESIGN.md: the 0.159 N m figure)
    voltage_limit_v: 10.0
    analog_out: {subdevice: 1, channel: 3, range_v: 10.0}
    encoder: {subdevice: 11, channel: 3, counts_per_rev: 1048576, direction: 1, index: false}
    enable: {subdevice: 2, channel: 3, active: high}
    brake_release: {subdevice: 2, channel: 11, active: high}
  - name: joint5
    gear_ratio: 100
    rated_torque_nm: 0.159
    voltage_limit_v: 10.0
    analog_out: {subdevice: 1, channel: 4, range_v: 10.0}
    encoder: {subdevice: 11, channel: 4, counts_per_rev: 1048576, direction: 1, index: false}
    enable: {subdevice: 2, channel: 4, active: high}
    brake_release: {subdevice: 2, channel: 12, active: high}
