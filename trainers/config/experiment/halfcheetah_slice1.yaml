# The reduced-scale reproduction, first slice: HalfCheetah damping T1, T2, T4 and the
# adversarial reward T1 (forward weight -2), 15k frames, 5 seeds per cell.
# Every off-policy learner gets 2k warm-up frames (random actions; APT-RL acts with the source
# for the first 1000 of them, fine-tuning for all, and updates from 2k frames), then 50 updates
# per 50 frames; deterministic evaluation of 5 episodes every 1500 frames (APT-RL: of its
# source actor too). The `apt` cells were run in experiment apt_default_candidates (as
# `apt_source_warmup`, the same command) and copied in; `apt_random_warmup*` are the former
# default's runs (docs/design.md section 10).
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: halfcheetah_slice1
description: HalfCheetah damping T1, T2, T4 and reward T1 at 15k frames, 5 seeds
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # these seeds chose defaults (docs/design.md sections 10, 13)
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before the source floor became the default (design 18)
  apt: [preset=former_default, source_floor=false]
# its default-apt cells ran the default before design 13 (preset=former_default, a cell's own
# preset replacing it)
algorithms:                 # the former default's fixed-beta runs (random warm-up only)
  apt_random_warmup_beta0.5:
    script: apt
    overrides: [preset=former_default, loss.beta=0.5, collector.source_frames=0, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_random_warmup_beta1:
    script: apt
    overrides: [preset=former_default, loss.beta=1.0, collector.source_frames=0, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:                       # launch order: the core comparison, then REPAINT, fixed beta, authors
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [sac, apt, finetune, zeroshot]
  - tasks: [halfcheetah/damping/T2]
    algorithms: [repaint, ppo, apt_beta0.5, apt_beta1, apt_beta2]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [apt_random_warmup]
  - tasks: [halfcheetah/damping/T2]
    algorithms: [apt_random_warmup_beta0.5, apt_random_warmup_beta1]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [apt_authors]
similarity:                 # Algorithm alg:task_sim for the similarity bars and claims 3-4
  families: [halfcheetah-damping]
  seeds: [0, 1, 2, 3, 4]
