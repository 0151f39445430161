# The DOB-DPF arm as the paper's simulation model has it (section 2.3, Figs. 6-7: "the
# simulation model of the five-DOF robot arm was constructed based on the position
# control algorithm and kinematic model"): the unit of dobdpf.yaml with ideal reducers
# and motors (no lost motion, transmission error, output friction, cogging or ripple) and
# its nominal geometry. Masses, stiffness, motor-side friction, drives and sensors as in
# dobdpf.yaml. The tau sweep reproduces those simulated figures on it: on the real unit
# the square wave's load reversals knock the joints across their lost motion, and those
# impacts, not the DPF's time constant, set the peak acceleration.
based_on: dobdpf.yaml
drive_train_errors: false
as_built:
  joint_origin_m: 0.0
  joint_offset_rad: 0.0
  axis_tilt_rad: 0.0
