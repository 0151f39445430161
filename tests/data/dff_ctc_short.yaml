# The DFF-vs-CTC experiment's unloaded cases at 1 ms only, for the integration test.
periods:
  1ms: ../../configs/emulator/rv2aj.yaml
controllers:
  ctc: ../../configs/controller/rv2aj_ctc.yaml
  dff: ../../configs/controller/rv2aj_dff.yaml
cases:
  - {controller: ctc, payload_kg: 0.0, period: 1ms}
  - {controller: dff, payload_kg: 0.0, period: 1ms}
  - {controller: ctc, payload_kg: 2.0, period: 1ms}
evaluate: line
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5}
    - {type: quintic, to_mm: [250, 150, 200], duration_s: 2.0, tag: line}
    - {type: dwell, duration_s: 0.5, tag: settle}
