# The held-out verdict of issue "APT-RL worth choosing": the default chosen on seeds 0-4
# (experiment apt_worth_candidates, docs/design.md section 13) against scratch SAC,
# fine-tuning, the authors' code and the paper's text, on seeds 100-104, which chose nothing.
# The slice's settings and targets: 15k frames, 2k warm-up (APT-RL's default acts with the
# source for its first 1000 frames), 50 updates per 50 frames, 5 eval episodes every 1500
# frames. The report's verdicts and the README's claims come from these seeds.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: apt_heldout
description: The chosen APT-RL default against SAC, fine-tuning, the authors' code and the paper's text on held-out seeds 100-104, 15k frames
frames: 15000
seeds: [100, 101, 102, 103, 104]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
grid:                       # launch order: the baselines and the default, then the readings
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [sac, apt, finetune, zeroshot]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [apt_authors, apt_paper]
