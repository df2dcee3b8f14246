# Humanoid body T1 (the most similar target) and T4 (the least, where the paper expects a tie
# with scratch SAC) at 50k frames from the shipped Humanoid source (256x256; the learners get
# the paper's 4x200), seeds 200-204 (no experiment used them on Humanoid; they choose
# nothing). The slice's warm-up (2k frames), then 50 updates per 50 frames; 5 deterministic
# eval episodes every 5k frames; the unchanged source (`zeroshot`) beside them. The cells
# that no APT-RL default affects come first; `apt` is apt.py's default since docs/design.md
# section 27 (loss.j2_scale=critic, choice.rule=worth). Resumable: a stopped sweep continues
# where it stopped.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: humanoid_body_50k
description: Humanoid body T1, T4 at 50k frames, seeds 200-204
frames: 50000
seeds: [200, 201, 202, 203, 204]
seeds_role: held-out       # they chose nothing
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:                # reduced_scale.yaml's commands with evaluations every 5k frames
  sac:
    script: sac
    overrides: [collector.init_random_frames=2000]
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
  apt:                     # apt.py's default (design section 27)
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
grid:
  - tasks: [humanoid/body/T1, humanoid/body/T4]
    algorithms: [zeroshot, sac, finetune]
  - tasks: [humanoid/body/T1]
    algorithms: [apt_authors]
  - tasks: [humanoid/body/T1, humanoid/body/T4]
    algorithms: [apt]
  - tasks: [humanoid/body/T1, humanoid/body/T4]
    algorithms: [apt_authors, apt_paper]
similarity:                 # Algorithm alg:task_sim for claim 4 on Humanoid (as HalfCheetah's)
  families: [humanoid]
  seeds: [0, 1, 2, 3, 4]
