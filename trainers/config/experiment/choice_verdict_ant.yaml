# The choice component's verdict on Ant (docs/design.md section 24, its rules written before
# any of its cells ran): apt.py's default, once the selection on seeds 1100-1104 has fixed it
# (section 25), on seeds 1000-1004, with ant_legs_50k's settings: 50k frames, a 2k warm-up, 50
# updates per 50 frames, 5 eval episodes every 5k frames. The baselines (sac, finetune,
# zeroshot) are copied into results/choice_verdict_ant/ from ant_legs_50k with the same frames
# and evaluation settings. HalfCheetah: choice_verdict.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: choice_verdict_ant
description: The choice component's default on Ant legs T1-T4 at 50k frames, seeds 1000-1004 (verdict)
frames: 50000
seeds: [1000, 1001, 1002, 1003, 1004]
seeds_role: held-out       # they judge; they choose nothing
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:                # ant_legs_50k's apt: evaluations every 5k frames
  apt:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
grid:
  - tasks: [ant/legs/T1, ant/legs/T2, ant/legs/T3, ant/legs/T4]
    algorithms: [apt]
