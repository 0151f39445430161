description: >
  DFF-vs-CTC paper (seed 001, section Results and Discussion): a straight line timed by eq. 21's quintic from
  P0 (0.30, -0.10, 0.30) m to P1 (0.25, 0.15, 0.20) m in 2 s, the flange pointing down
  (our choice: the paper gives no endpoints, duration or orientation), under computed torque and dynamic feedforward, without and
  with the 2 kg load the controllers do not know, at 1 ms and at a paper-like 0.2 ms.
  The CTC row without load at 0.2 ms is the baseline omega was calibrated on; the DFF
  rows and every loaded row are predictions.
periods:
  1ms: ../emulator/rv2aj.yaml
  0.2ms: ../emulator/rv2aj_fast.yaml
controllers:
  ctc: ../controller/rv2aj_ctc.yaml
  dff: ../controller/rv2aj_dff.yaml
cases:
  - {controller: ctc, payload_kg: 0.0, period: 0.2ms}
  - {controller: dff, payload_kg: 0.0, period: 0.2ms}
  - {controller: ctc, payload_kg: 2.0, period: 0.2ms}
  - {controller: dff, payload_kg: 2.0, period: 0.2ms}
  - {controller: ctc, payload_kg: 0.0, period: 1ms}
  - {controller: dff, payload_kg: 0.0, period: 1ms}
  - {controller: ctc, payload_kg: 2.0, period: 1ms}
  - {controller: dff, payload_kg: 2.0, period: 1ms}
paper:   # Results: the maximum path error; no load stated (our reading: without)
  # tolerance_um: CTC's is the calibration's (omega was set on this row), DFF's a
  # prediction's (a quarter of the figure); a case beyond it is printed with its remark.
  - {controller: ctc, payload_kg: 0.0, max_um: 78, tolerance_um: 8}
  - {controller: dff, payload_kg: 0.0, max_um: 45, tolerance_um: 11,
     remark: "the emulated RV-2AJ has the reducer friction and rotor inertia a real one has and the paper's CAD model lacked; the DFF's torque table, from that model, misses them, where CTC's feedback corrects them (README, The other two papers)"}
evaluate: line        # the quintic; the errors also over the 0.5 s after it (settle)
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5}
    - {type: quintic, to_mm: [250, 150, 200], duration_s: 2.0, tag: line}
    - {type: dwell, duration_s: 0.5, tag: settle}
