description: >
  DFF-vs-CTC paper (seed 001, section Results and Discussion): a straight line timed by eq. 21's quintic from
  P0 (0.30, -0.10, 0.30) m to P1 (0.25, 0.15, 0.20) m in 2 s, the flange pointing down
  (our choice: the paper gives no endpoints, duration or orientation), under computed torque and dynamic feedforward, without and
  with the 2 kg load the controllers do not know, in two readings of the plant. "cad":
  the paper's own plant, its CAD model (rigid, the rotors' armature, no friction), at
  1 ms. "real": the arm with the reducer friction a real RV-2AJ has, at 1 ms and at a
  paper-like 0.2 ms. Each plant's CTC row without load (at 1 ms on cad, 0.2 ms on
  real) is the baseline its omega was calibrated on; the DFF rows and every loaded row
  are predictions. dff-m: the DFF variant with the PD scaled by M(q_d); ctc-late: CTC
  with one sample of compute time (both unloaded, with the same omega).
plants:
  cad:
    periods:
      1ms: ../emulator/rv2aj_cad.yaml
    controllers:
      ctc: ../controller/rv2aj_cad_ctc.yaml
      dff: ../controller/rv2aj_cad_dff.yaml
      dff-m: ../controller/rv2aj_cad_dff_mass_matrix.yaml
      ctc-late: ../controller/rv2aj_cad_ctc_compute_delay.yaml
  real:
    periods:
      1ms: ../emulator/rv2aj.yaml
      0.2ms: ../emulator/rv2aj_fast.yaml
    controllers:
      ctc: ../controller/rv2aj_ctc.yaml
      dff: ../controller/rv2aj_dff.yaml
      dff-m: ../controller/rv2aj_dff_mass_matrix.yaml
      ctc-late: ../controller/rv2aj_ctc_compute_delay.yaml
cases:
  - {plant: cad, controller: ctc, payload_kg: 0.0, period: 1ms}
  - {plant: cad, controller: dff, payload_kg: 0.0, period: 1ms}
  - {plant: cad, controller: dff-m, payload_kg: 0.0, period: 1ms}
  - {plant: cad, controller: ctc-late, payload_kg: 0.0, period: 1ms}
  - {plant: cad, controller: ctc, payload_kg: 2.0, period: 1ms}
  - {plant: cad, controller: dff, payload_kg: 2.0, period: 1ms}
  - {plant: real, controller: ctc, payload_kg: 0.0, period: 0.2ms}
  - {plant: real, controller: dff, payload_kg: 0.0, period: 0.2ms}
  - {plant: real, controller: dff-m, payload_kg: 0.0, period: 0.2ms}
  - {plant: real, controller: ctc-late, payload_kg: 0.0, period: 0.2ms}
  - {plant: real, controller: ctc, payload_kg: 2.0, period: 0.2ms}
  - {plant: real, controller: dff, payload_kg: 2.0, period: 0.2ms}
  - {plant: real, controller: ctc, payload_kg: 0.0, period: 1ms}
  - {plant: real, controller: dff, payload_kg: 0.0, period: 1ms}
  - {plant: real, controller: ctc, payload_kg: 2.0, period: 1ms}
  - {plant: real, controller: dff, payload_kg: 2.0, period: 1ms}
paper:   # Results: the maximum path error; no load stated (our reading: without)
  # tolerance_um: CTC's is the calibration's (omega was set on this row, per plant), DFF's
  # a prediction's (a quarter of the figure); a case beyond it is printed with its remark.
  - {controller: ctc, payload_kg: 0.0, max_um: 78, tolerance_um: 8}
  - {plant: cad, controller: dff, payload_kg: 0.0, max_um: 45, tolerance_um: 11,
     remark: "on the paper's own plant DFF should come near its figure; this one does not (README, The other two papers)"}
  - {plant: real, controller: dff, payload_kg: 0.0, max_um: 45, tolerance_um: 11,
     remark: "the emulated RV-2AJ has the reducer friction and rotor inertia a real one has and the paper's CAD model lacked; the DFF's torque table, from that model, misses them, where CTC's feedback corrects them; on the cad plant DFF comes near the paper (README, The other two papers)"}
evaluate: line        # the quintic; the errors also over the 0.5 s after it (settle)
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5}
    - {type: quintic, to_mm: [250, 150, 200], duration_s: 2.0, tag: line}
    - {type: dwell, duration_s: 0.5, tag: settle}
