# A second held-out verdict of issue "Multi-source APT-RL" on seeds 300-304, which chose
# nothing: after seeds 100-104 (multi_source_heldout) had judged the sum of beta_i * J2_i once
# and then saw the source collapse that chose the source floor (docs/design.md section 18).
# Reward T1 first, where 100-104 gave a tie against the backward source alone; damping T4 if
# the cores allow. multi_source's settings: 15k frames, 2k warm-up, 50 updates per 50 frames,
# 5 eval episodes every 1500 frames. The unchanged sources' cells (`zeroshot`,
# `zeroshot_backward`) are deterministic and the same on every seed: copied from
# multi_source_heldout.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: multi_source_fresh
description: Multi-source APT-RL against each single source, the helpful source fine-tuned and unchanged, and SAC on fresh seeds 300-304, reward T1 (damping T4 next), 15k frames
frames: 15000
seeds: [300, 301, 302, 303, 304]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before `trained` became the floor's critic default (design 19) and before design 20's
# default (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor_critic=best]
grid:                       # launch order: reward T1's cells, then damping T4's
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_multi, apt_backward, sac, finetune_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_multi, apt, sac, finetune]
