# Rule I2 for `loss.advantage=improvement` (docs/design.md section 22): fresh seeds 920-924,
# which chose nothing and judged nothing, on Ant legs T1 against fine-tuning, the unchanged
# source, SAC and the default as it stands; beta_improvement's (and ant_legs_50k's)
# settings, 35k frames. The HalfCheetah half of I2 is `beta_improvement_fresh_halfcheetah`.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: beta_improvement_fresh
description: advantage=improvement against fine-tuning, the unchanged source, SAC and the default, Ant legs T1, seeds 920-924 (fresh), 35k frames
frames: 35000
seeds: [920, 921, 922, 923, 924]
seeds_role: held-out       # fresh: they chose nothing; they judge
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:
  apt_improvement:
    script: apt
    overrides: [loss.advantage=improvement, tau.mode=off, collector.init_random_frames=2000]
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
grid:                       # launch order: the cells I2's rules need, cheapest comparison first
  - tasks: [ant/legs/T1]
    algorithms: [apt_improvement, finetune, zeroshot, sac, apt]
