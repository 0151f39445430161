# For the tests: a lossy, jittery channel over most of the short test move.
seed: 99
faults:
  - {kind: channel.loss, at_s: 0.1, duration_s: 0.6, probability: 0.2}
  - {kind: channel.jitter, at_s: 0.3, duration_s: 0.4, max_periods: 2}
