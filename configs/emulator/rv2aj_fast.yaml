# The RV-2AJ of rv2aj.yaml at a paper-like 0.2 ms control period, lockstep, no added
# delay (our choice: seed 001 gives no sampling period; by our own simulations the tens
# of micrometres the paper reports need a servo of 300-400 rad/s, which a 1 ms period
# cannot carry).
based_on: rv2aj.yaml
timing:
  control_period_s: 0.0002
  substeps: 2               # 0.1 ms, as at 1 ms
watchdog_periods: 100       # 20 ms, as at 1 ms
history_samples: 65536      # 13 s at 0.2 ms
