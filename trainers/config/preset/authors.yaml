# @package _global_
# The authors' public-code choices: lr 1e-3, fixed alpha 0.2, 10k random warm-up frames,
# 10 deterministic eval episodes every 1000 frames, one update per frame.
loss:
  alpha_init: 0.2
  fixed_alpha: true
optim:
  lr: 1.0e-3
  utd: 1.0
collector:
  init_random_frames: 10000
eval:
  interval: 1000
  episodes: 10
