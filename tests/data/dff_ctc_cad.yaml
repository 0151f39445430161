# The DFF-vs-CTC experiment on the paper's own plant (the CAD reading), unloaded, for the
# integration test: CTC as calibrated there, DFF the prediction.
plants:
  cad:
    periods:
      1ms: ../../configs/emulator/rv2aj_cad.yaml
    controllers:
      ctc: ../../configs/controller/rv2aj_cad_ctc.yaml
      dff: ../../configs/controller/rv2aj_cad_dff.yaml
cases:
  - {plant: cad, controller: ctc, payload_kg: 0.0, period: 1ms}
  - {plant: cad, controller: dff, payload_kg: 0.0, period: 1ms}
paper:
  - {controller: ctc, payload_kg: 0.0, max_um: 78, tolerance_um: 8}
  - {plant: cad, controller: dff, payload_kg: 0.0, max_um: 45, tolerance_um: 11, remark: "off"}
evaluate: line
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5}
    - {type: quintic, to_mm: [250, 150, 200], duration_s: 2.0, tag: line}
    - {type: dwell, duration_s: 0.5, tag: settle}
