description: >
  A periodic soak program for the DOB-DPF arm from its home pose: one hour of 10 mm
  out-and-back cosine strokes in z (2 s each) with a 0.5 s rest, as a repeat: block of
  1440 repetitions (the check plans two of them).
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5}
    - repeat:
        times: 1440
        segments:
          - {type: cosine, stroke_mm: [0, 0, 10], period_s: 2.0, cycles: 1}
          - {type: dwell, duration_s: 0.5}
