# Ant legs T1 and T3 (T2 and T4 if the cores allow) at 50k frames from the shipped Ant source,
# seeds 200-204 (they choose nothing); the slice's warm-up (2k frames; APT-RL's as apt.py's
# default has it when its cells run: since design section 21, a 250-frame probe of the source
# and one of random actions, the better per step for the rest), 50 updates per 50 frames, 5
# deterministic eval episodes every 5k frames; the unchanged source (`zeroshot`) beside them.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: ant_legs_50k
description: Ant legs T1, T3 (and T2, T4) at 50k frames, seeds 200-204
frames: 50000
seeds: [200, 201, 202, 203, 204]
seeds_role: held-out       # they chose nothing
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:                # reduced_scale.yaml's commands with evaluations every 5k frames
  sac:
    script: sac
    overrides: [collector.init_random_frames=2000]
  apt:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
  finetune:
    script: finetune
    overrides: [collector.init_random_frames=0, collector.learning_starts=2000]
  zeroshot:                # the Ant source unchanged: deterministic, one seed evaluates for all
    script: zeroshot
    seeds: [0]
    overrides: [eval.interval=5000]
  apt_authors:
    script: apt
    overrides: [preset=authors, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=5000, eval.episodes=5]
grid:
  - tasks: [ant/legs/T1, ant/legs/T3]
    algorithms: [sac, finetune, apt]
  - tasks: [ant/legs/T1, ant/legs/T3]
    algorithms: [zeroshot]
  - tasks: [ant/legs/T2, ant/legs/T4]
    algorithms: [sac, finetune, apt, zeroshot]
  - tasks: [ant/legs/T1, ant/legs/T3]
    algorithms: [apt_authors]
similarity:                 # Algorithm alg:task_sim for claim 4 on Ant (as HalfCheetah's)
  families: [ant]
  seeds: [0, 1, 2, 3, 4]
