# The fresh-seed verdict of the default with the random-action probe (`collector.random_probe`,
# docs/design.md section 21) on seeds 800-804, which chose nothing: one adversarial source
# (the defect the probe addresses), each helpful single source against fine-tuning it and
# leaving it unchanged, both sources, and scratch SAC. The rules are in design section 21,
# written before these cells ran. The unchanged sources' cells are deterministic and the same
# on every seed: one seed each. multi_source's settings: 15k frames, 2k
# warm-up, 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: random_probe_verdict
description: The default with the random-action probe against scratch SAC, fine-tuning and the unchanged sources, one adversarial, one helpful or both sources, reward T1 and damping T4, fresh seeds 800-804, 15k frames
frames: 15000
seeds: [800, 801, 802, 803, 804]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
grid:                       # launch order: the adversarial source (the defect), SAC, the
                            # helpful single sources, both sources, fine-tuning
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [sac]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [finetune_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1]  # deterministic: one seed
    algorithms: [zeroshot, zeroshot_backward]
  - tasks: [halfcheetah/damping/T4]  # deterministic: one seed
    algorithms: [zeroshot]
