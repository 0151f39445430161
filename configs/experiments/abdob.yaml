description: >
  ABDOB paper (seeds/002), section 4 and Table 1: the 2-link arm holds its start point
  (x0, y0) = (0.32, 0.196) m for 2 s, then follows eq. 14, y between 0.196 and -0.004 m
  with a 12 s period, twice back and forth, x held (E2, E4), under the Cartesian PD and
  under the ABDOB with the same gains, in the vertical plane and in the horizontal one.
  The paper's (x, y) are the base's x and z. The PD rows are the baseline the gains were
  calibrated on, per plane; the ABDOB rows are the prediction.
planes:
  vertical: ../emulator/planar_2link.yaml
  horizontal: ../emulator/planar_2link_horizontal.yaml
controllers:
  pd: {vertical: ../controller/planar_2link_cartesian_pd.yaml,
       horizontal: ../controller/planar_2link_cartesian_pd_horizontal.yaml}
  abdob: {vertical: ../controller/planar_2link_abdob.yaml,
          horizontal: ../controller/planar_2link_abdob_horizontal.yaml}
cases:
  - {controller: pd, plane: vertical}
  - {controller: abdob, plane: vertical}
  - {controller: pd, plane: horizontal}
  - {controller: abdob, plane: horizontal}
paper:   # Table 1, RMS, its unit read as cm (our reading: seed 002, section 4.3, prints none), in mm; the plane is not stated
  # tolerance_mm: the PD's is the calibration's (its gains were set on this row), the
  # ABDOB's a prediction's (a quarter of the figure); beyond it, the remark is printed.
  - {controller: pd, rms_x: 1.537, rms_y: 2.912, tolerance_mm: 0.15}
  - {controller: abdob, rms_x: 1.250, rms_y: 2.342, tolerance_mm: 0.4,
     remark: "the emulated 2-link arm is an ideal rigid arm (no drive compliance, backlash or CAN delay, an ideal accelerometer), so the observer removes nearly all of the disturbance the paper's real arm left (README, The other two papers)"}
evaluate: path        # the segment the errors are taken over (the 2 s hold is not)
program:
  tool_direction: [1, 0, 0]
  segments:
    - {type: dwell, duration_s: 2.0}
    - {type: cosine, stroke_mm: [0, 0, -200], period_s: 12, cycles: 2, tag: path}
    - {type: dwell, duration_s: 0.5}
