# The reduced-scale reproduction, second slice (after halfcheetah_slice1): HalfCheetah damping
# T3 and reward T4, and Ant legs T1-T4 from the shipped Ant source; the first slice's
# settings (15k frames, 5 seeds, 2k warm-up frames, 5 eval episodes every 1500 frames).
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: slice2
description: HalfCheetah damping T3 and reward T4, Ant legs T1-T4 at 15k frames, 5 seeds
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # these seeds chose defaults (docs/design.md sections 10, 13)
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before the source floor became the default (design 18)
  apt: [source_floor=false]
grid:
  - tasks: [halfcheetah/damping/T3, halfcheetah/reward/T4, ant/legs/T1, ant/legs/T2,
            ant/legs/T3, ant/legs/T4]
    algorithms: [sac, apt, finetune, zeroshot]
similarity:
  families: [halfcheetah-reward, ant]
  seeds: [0, 1, 2, 3, 4]
