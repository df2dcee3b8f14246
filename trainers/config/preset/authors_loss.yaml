# @package _global_
# The authors' public-code loss (Apt-RL/algos/algo_utils.py, apt.py), our training settings:
# their advantage Q - (Q_target - alpha log p), J2 = BCE(sigmoid(a_pi), a_mu), the gradient
# through beta, the source trained with its own pretrained twin critic on target data.
loss:
  advantage: authors
  j2: bce
  j2_scale: nats
  beta_reduction: batch
  beta_max: 100.0
  beta_grad: true
  sync_source: true
  source_critic: own
  source_alpha: shared    # one temperature (theirs is fixed at 0.2)
  return_guard: false     # their beta knows no training returns
