description: >
  The arm holds where it stands for a (86400 s), at whatever pose (a dwell-only program
  plans no IK): for endurance runs and memory figures (bench/RESULTS.md). The check
  before the drives enable is one pose whatever the length.
program:
  segments:
    - {type: dwell, duration_s: 86400, tag: hold}
