# Sensor faults for the tracker-fed laws: T1 occluded for 150 ms (the DPF falls back to
# the semi-closed loop 50 ms later and says so), then stale samples, then a bumped base
# station (every tracker 1 mm off). An encoder loses 10 % of its counts for a second.
seed: 1
faults:
  - {kind: tracker.occlusion, at_s: 2.0, duration_s: 0.15, tracker: 1}
  - {kind: tracker.stale, at_s: 4.0, duration_s: 0.1, tracker: 1}
  - {kind: tracker.offset, at_s: 6.0, duration_s: 1.0, x_m: 0.001}
  - {kind: encoder.missed_counts, at_s: 8.0, duration_s: 1.0, joint: 3, fraction: 0.1}
