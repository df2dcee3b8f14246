# The reproduction where the paper's long-run claims live (fine-tuning losing on T2-T4, beta's
# course): HalfCheetah damping T1, T4 and reward T1 (T2 last) at 100k frames, seeds 200-204
# (they choose nothing). Every learner's warm-up is the slice's: 2k frames (APT-RL: the
# first 1000 act with the source), then 50 updates per 50 frames; 5 deterministic eval
# episodes every 5k frames. Resumable: a stopped sweep continues where it stopped.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: halfcheetah_100k
description: HalfCheetah damping T1, T4, reward T1 (and T2) at 100k frames, seeds 200-204
frames: 100000
seeds: [200, 201, 202, 203, 204]
seeds_role: held-out       # they chose nothing
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
# The `apt` cells ran with design 19's default (their jobs.csv commits reproduce them: the
# presets that pinned it are retired, docs/design.md section 25); `apt_critic_scale` is apt.py's
# default since design section 27, on damping T2.
algorithms:                # reduced_scale.yaml's commands with evaluations every 5k frames
  sac:
    script: sac
    overrides: [collector.init_random_frames=2000]
  apt:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
  apt_critic_scale:        # apt.py's default since design section 27 (loss.j2_scale=critic)
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
  finetune:
    script: finetune
    overrides: [collector.init_random_frames=0, collector.learning_starts=2000]
  zeroshot:                # the source unchanged: deterministic, one seed evaluates for all
    script: zeroshot
    seeds: [0]
    overrides: [eval.interval=5000]
  apt_authors:
    script: apt
    overrides: [preset=authors, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=5000, eval.episodes=5]
  apt_paper:
    script: apt
    overrides: [preset=paper, tau.mode=off, collector.init_random_frames=2000]
# launch order: the cells that need no APT-RL default first, then the default's cells (the
# claims), then the presets'
grid:
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [sac, finetune]
  - tasks: [halfcheetah/damping/T1]
    algorithms: [apt, apt_authors]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [zeroshot]
  - tasks: [halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [apt]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [apt_authors, apt_paper]
  - tasks: [halfcheetah/damping/T2]
    algorithms: [sac, finetune, zeroshot, apt_critic_scale, apt_authors, apt_paper]
