# The fresh-seed verdict of the issue's multi-source goal under the default of
# docs/design.md sections 20-21 (the source's own temperature, a source-acted warm-up, each
# source measured against the best other before the target actor acts), on seeds 600-604,
# which chose nothing. The rules are in design section 21, written before these cells ran.
# The single-source, SAC and fine-tuning cells run first: no multi-source option touches them.
# The two-source cell (`apt_multi`, the default at the verdict) follows once section 21's
# selection has settled it. The unchanged sources' cells are deterministic and the same on
# every seed: copied from multi_source_fresh and multi_source_heldout. multi_source's settings: 15k frames, 2k warm-up,
# 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: multi_source_verdict
description: Both sources against the better single source, fine-tuning and SAC under the default, reward T1 and damping T4, fresh seeds 600-604, 15k frames
frames: 15000
seeds: [600, 601, 602, 603, 604]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before design 21's default (several sources: a probe each, then the best): the
# equal blocks pinned, and no random-action probe; a cell's own value replacing them.
script_overrides:
  apt: [collector.source_probe_frames=null, collector.random_probe=false]
algorithms:
  apt_multi:                # the default at the verdict (design 21): both sources, a probe each
    script: apt
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                collector.source_probe_frames=250, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:                       # launch order: the single-source APT-RL cells, SAC, both sources,
                            # the adversarial source, fine-tuning
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [sac]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi]
  - tasks: [halfcheetah/reward/T1]  # one adversarial source (design 21, rule 4)
    algorithms: [apt]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [finetune_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1]  # copied from multi_source_heldout
    algorithms: [zeroshot]
  - tasks: [halfcheetah/reward/T1]  # copied from multi_source_fresh
    algorithms: [zeroshot_backward]
  - tasks: [halfcheetah/damping/T4]  # copied from multi_source_fresh
    algorithms: [zeroshot]
