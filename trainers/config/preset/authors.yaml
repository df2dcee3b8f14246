# @package _global_
# The authors' public code (Apt-RL/algos/apt.py, algo_utils.py): their APT-RL loss
# (preset/authors_loss.yaml) and their training choices: lr 1e-3 for every network (the
# source's too), fixed alpha 0.2, replay 1e5, batch 64, 10k random warm-up frames (no source
# actions in it), 50 updates every 50 frames, 10 deterministic eval episodes every 1000 frames.
defaults:
  - authors_loss
loss:
  alpha_init: 0.2
  fixed_alpha: true
optim:
  lr: 1.0e-3
  source_lr: 1.0e-3
  utd: 1.0
buffer:
  size: 100000
  batch_size: 64
collector:
  init_random_frames: 10000
  source_frames: 0        # their warm-up acts at random throughout
  source_probe_frames: null # several sources: one equal block each
  random_probe: false     # no random-action probe
choice:
  rule: target            # their target actor acts and is the policy they report
source_floor: false       # their source update runs unchecked
eval:
  interval: 1000
  episodes: 10
