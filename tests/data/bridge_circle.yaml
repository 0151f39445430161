# hil-bridge's integration test: the circle experiment's path made short (r = 30 mm
# about a point 30 mm inside its start), tool down.
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.2}
    - {type: linear, to_mm: [500, 0, 200], feed_mm_s: 50}
    - {type: circle, center_mm: [470, 0, 200], radius_mm: 30, feed_mm_s: 50, turns: 1, tag: contour}
    - {type: dwell, duration_s: 0.2}
