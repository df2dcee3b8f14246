# The held-out verdict of issue "Multi-source APT-RL": the multi-source form chosen on seeds
# 0-4 (experiment multi_source, docs/design.md section 16) against the better single source
# and scratch SAC, on seeds 100-104, which chose nothing. The targets and settings are
# multi_source's: reward T1 (the backward source helps, the forward one is adversarial) and
# damping T4 (the reverse); 15k frames, 2k warm-up, 50 updates per 50 frames, 5 eval episodes
# every 1500 frames. The `sac` and `apt` cells are experiment apt_heldout's (same commands,
# seeds and settings, made at an earlier commit), copied into results/multi_source_heldout/, and
# so are its `finetune` and `zeroshot` cells (the forward source, the shipped one). The
# backward source's own are run here: fine-tuning, and the source unchanged.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: multi_source_heldout
description: Multi-source APT-RL against each single source and SAC on held-out seeds 100-104, reward T1 and damping T4, 15k frames
frames: 15000
seeds: [100, 101, 102, 103, 104]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
grid:                       # launch order: the backward source alone, then both sources
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_backward, apt_multi]
  - tasks: [halfcheetah/reward/T1]       # the backward source helps here: its fine-tuning
    algorithms: [finetune_backward, zeroshot_backward]
