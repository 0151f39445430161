# A drive network having a bad second (hil-emulator --faults FILE, hilctl faults FILE,
# or SessionClient.set_fault_schedule in Python). Times are emulated time since the
# last reset; the same seed and the same commands give the same faults, bit for bit.
# The catalogue with every parameter and its range: hilctl faults --list.
seed: 7
faults:
  # 1 s in: 5 % of commands lost at random for half a second.
  - {kind: channel.loss, at_s: 1.0, duration_s: 0.5, probability: 0.05}
  # Bursts: a Gilbert-Elliott channel, 1/6 of the time in a bad state of ~5 commands.
  - {kind: channel.burst_loss, at_s: 2.0, duration_s: 1.0, p_good_to_bad: 0.04, p_bad_to_good: 0.2}
  # Every 0.5 s, 20 ms of sensor latency (3 periods, plus up to 2 of jitter).
  - {kind: channel.feedback_delay, at_s: 0.5, duration_s: 0.02, period_s: 0.5, periods: 3, jitter_periods: 2}
