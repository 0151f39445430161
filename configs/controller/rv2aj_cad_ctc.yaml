# Computed torque (rv2aj_ctc.yaml) on the DFF paper's own plant, the CAD model
# (emulator/rv2aj_cad.yaml: no friction, the rotors' armature): omega calibrated again on
# the paper's CTC row (78 um maximum path error, no load) on that plant at 1 ms
# (`hilctl experiment dff-ctc`, 2026-12-25: omega 90 / 98 / 106 rad/s gave 92.9 / 78.4 /
# 67.1 um). Without friction to fight, the servo that gives the paper's figure is three
# times softer than on the real-arm reading (303 rad/s).
based_on: rv2aj_ctc.yaml
servo:
  omega_rad_s: 98
  damping: 1.0
  velocity_filter_hz: 0
