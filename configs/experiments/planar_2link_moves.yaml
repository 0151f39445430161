description: >
  A short program for the 2-link arm: from its home at the paper's start point
  (x0, y0) = (0.32, 0.196) m (the base's x-z plane), 60 mm down and back, tool direction
  ignored (the position task).
program:
  tool_direction: [1, 0, 0]
  segments:
    - {type: dwell, duration_s: 0.5}
    - {type: linear, to_mm: [320, 0, 136], feed_mm_s: 50, tag: down}
    - {type: dwell, duration_s: 0.5, tag: hold}
    - {type: linear, to_mm: [320, 0, 196], feed_mm_s: 50}
    - {type: dwell, duration_s: 0.5}
