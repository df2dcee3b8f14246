# Rule I2's HalfCheetah half for `loss.advantage=improvement` (docs/design.md section 22):
# fresh seeds 920-924 at random_probe_verdict's settings (15k frames, 2k warm-up, 5 eval
# episodes every 1500 frames), the forward source on the adversarial reward T1 and the
# helpful damping T4, against SAC, fine-tuning, the unchanged source and the default.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: beta_improvement_fresh_halfcheetah
description: advantage=improvement against SAC, fine-tuning, the unchanged source and the default, HalfCheetah reward T1 and damping T4, seeds 920-924 (fresh), 15k frames
frames: 15000
seeds: [920, 921, 922, 923, 924]
seeds_role: held-out       # fresh: they chose nothing; they judge
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
algorithms:
  apt_improvement:
    script: apt
    overrides: [loss.advantage=improvement, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:                       # launch order: the cells I2's rules need first, the default last
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_improvement, sac]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]  # deterministic: one seed
    algorithms: [zeroshot]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt]
