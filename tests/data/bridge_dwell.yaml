# hil-bridge's integration test: hold the start pose for half a second.
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.5, tag: hold}
