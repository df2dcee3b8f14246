# Multi-source APT-RL: two HalfCheetah sources, the shipped forward runner
# (checkpoints/halfcheetah_source.pt, trained on damping/source) and a backward runner
# (checkpoints/halfcheetah_backward_source.pt, trained on reward/T2, forward weight -1), on a
# target each helps and the other opposes:
#   reward T1 (forward weight -2): the backward source helps, the forward one is adversarial;
#   damping T4: the forward source helps, the backward one is adversarial.
# `apt` transfers from the forward source only, `apt_backward` from the backward one only,
# `apt_multi` from both (each source its own critic and beta_i, J2 summed with those weights),
# `apt_multi_cup` from both with CUP's per-state choice. The slice's settings: 15k frames, 2k
# warm-up (APT-RL acts with its sources for the first 1000 frames, 500 each with two), 50
# updates per 50 frames, 5 eval episodes every 1500 frames. The `sac` and `apt` cells are
# experiment apt_worth_candidates' `sac` and `apt_worth_guarded` (the default's command, same
# seeds and settings, made at an earlier commit), copied into results/multi_source/.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: multi_source
description: APT-RL from a forward and a backward HalfCheetah source, alone and together, on reward T1 and damping T4, 15k frames
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # they choose between source_choice=all (the default) and cup
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
grid:                       # launch order: both sources and the backward one, then CUP
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi, apt_backward]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi_cup]
  - tasks: [halfcheetah/damping/T4, halfcheetah/reward/T1]  # who acts: guarded against worth
    algorithms: [apt_backward_guarded]
