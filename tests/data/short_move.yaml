# A short program for tests that run in real time: 20 mm out and back, tool down.
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.1}
    - {type: linear, to_mm: [320, 0, 100], feed_mm_s: 50}
    - {type: linear, to_mm: [300, 0, 100], feed_mm_s: 50, tag: back}
    - {type: dwell, duration_s: 0.1}
