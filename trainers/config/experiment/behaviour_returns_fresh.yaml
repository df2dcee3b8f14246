# Rule B2 for `collector.behaviour=returns` (docs/design.md section 22): fresh seeds 910-914,
# which chose nothing, on Ant legs T1 against fine-tuning, the unchanged source, SAC and the
# default as it stands; behaviour_returns' (and ant_legs_50k's) settings, 35k frames. The
# HalfCheetah half of B2 is `behaviour_returns_fresh_halfcheetah`.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: behaviour_returns_fresh
description: behaviour=returns against fine-tuning, the unchanged source, SAC and the default, Ant legs T1, seeds 910-914 (fresh), 35k frames
frames: 35000
seeds: [910, 911, 912, 913, 914]
seeds_role: held-out       # fresh: they chose nothing; they judge
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:
  apt_returns:
    script: apt
    overrides: [collector.behaviour=returns, tau.mode=off, collector.init_random_frames=2000]
  apt:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
  sac:
    script: sac
    overrides: [collector.init_random_frames=2000]
  finetune:
    script: finetune
    overrides: [collector.init_random_frames=0, collector.learning_starts=2000]
  zeroshot:
    script: zeroshot
    seeds: [0]
    overrides: [eval.interval=5000]
grid:
  - tasks: [ant/legs/T1]
    algorithms: [apt_returns, finetune, apt, sac, zeroshot]
