# The choice component's verdict on HalfCheetah (docs/design.md section 24, its rules written
# before any of its cells ran): apt.py's default as the selection on seeds 1100-1104 fixed
# it (sections 25 and 27: loss.j2_scale=critic, choice.rule=worth), on seeds 1000-1004, which no experiment has used, with apt_heldout's
# settings: 15k frames, a 2k warm-up, 50 updates per 50 frames, 5 eval episodes every 1500
# frames. The baselines (sac, finetune, zeroshot), which no APT-RL default affects, are copied
# into results/choice_verdict/ from apt_heldout with the same frames and evaluation settings.
# Ant legs T1-T4 at 50k frames: choice_verdict_ant.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: choice_verdict
description: The choice component's default on HalfCheetah damping T1, T4 and reward T1 at 15k frames, seeds 1000-1004 (verdict)
frames: 15000
seeds: [1000, 1001, 1002, 1003, 1004]
seeds_role: held-out       # they judge; they choose nothing
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
grid:
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [apt]
