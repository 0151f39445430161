# 1 % of drive commands lost in bursts (a Gilbert-Elliott channel) over the whole run:
# the bad state holds 1/(0.2) = 5 periods on average and is entered with probability
# 0.00202 per period, so the channel is bad p_gb / (p_gb + p_bg) = 1.0 % of the time,
# losing every command there (loss_bad 1). Used by configs/campaigns/burst-loss.yaml,
# which draws the seed.
seed: 1
faults:
  - {kind: channel.burst_loss, at_s: 0.0, duration_s: 60.0, p_good_to_bad: 0.00202, p_bad_to_good: 0.2, loss_good: 0.0, loss_bad: 1.0}
