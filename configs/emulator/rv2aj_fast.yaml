# The RV-2AJ of rv2aj.yaml at a paper-like 0.2 ms control period, lockstep, no added
# delay (our choice: seed 001 gives no sampling period). The period is not what limits
# the figures: `hilctl experiment dff-ctc` runs both, and its 1 ms rows come within
# 0.5 % of these (CTC 78.5 against 78.3 um, DFF 96.0 against 96.5 um, 2026-12-25), so
# a 1 ms period carries the calibrated servo as well.
based_on: rv2aj.yaml
timing:
  control_period_s: 0.0002
  substeps: 2               # 0.1 ms, as at 1 ms
watchdog_periods: 100       # 20 ms, as at 1 ms
history_samples: 65536      # 13 s at 0.2 ms
