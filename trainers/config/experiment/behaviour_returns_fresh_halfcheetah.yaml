# Rule B2's HalfCheetah half for `collector.behaviour=returns` (docs/design.md section 22):
# fresh seeds 910-914 at random_probe_verdict's settings (15k frames, 2k warm-up, 5 eval
# episodes every 1500 frames), the forward source on the adversarial reward T1 and the
# helpful damping T4, against SAC, fine-tuning, the unchanged source and the default.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: behaviour_returns_fresh_halfcheetah
description: behaviour=returns against SAC, fine-tuning, the unchanged source and the default, HalfCheetah reward T1 and damping T4, seeds 910-914 (fresh), 15k frames
frames: 15000
seeds: [910, 911, 912, 913, 914]
seeds_role: held-out       # fresh: they chose nothing; they judge
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
algorithms:
  apt_returns:
    script: apt
    overrides: [collector.behaviour=returns, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:                       # launch order: the cells B2's rules need first, the default last
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_returns, sac]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]  # deterministic: one seed
    algorithms: [zeroshot]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt]
