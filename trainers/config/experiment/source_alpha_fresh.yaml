# The fresh-seed verdict on the candidate that `source_alpha` chooses becoming the default
# (docs/design.md section 20: the source update at its own temperature, with a warm-up that
# acts with the source throughout), on seeds 500-504, which chose nothing. Launch it only
# after the default has switched: its cells are the default's. The default single-source cell
# against fine-tuning the same source and the source unchanged, on reward T1 (backward source,
# where the shared temperature trailed fine-tuning) and damping T4 (forward source); then
# the issue's multi-source goal under the new default (both sources against the better single
# source and SAC). The unchanged sources' cells are deterministic and the same on every seed:
# copied from multi_source_fresh. multi_source's settings: 15k frames, 2k warm-up, 5 eval
# episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_alpha_fresh
description: The default with the source's own temperature against fine-tuning and the unchanged source, reward T1 (backward source) and damping T4, and both sources against the better one and SAC, fresh seeds 500-504, 15k frames
frames: 15000
seeds: [500, 501, 502, 503, 504]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before design 21's default (several sources: a probe each, then the best): the
# equal blocks pinned, and no random-action probe; a cell's own value replacing them.
script_overrides:
  apt: [collector.source_probe_frames=null, collector.random_probe=false]
algorithms:
  apt_multi:                # reduced_scale's, run before `rate_reference` existed: with no random
    script: apt             # warm-up frames its sources went unmeasured until the target acted
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                rate_reference=none, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:                       # launch order: reward T1's cells, then damping T4's
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward, finetune_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt, finetune]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi, sac]
  - tasks: [halfcheetah/reward/T1]   # copied from multi_source_fresh
    algorithms: [zeroshot_backward]
  - tasks: [halfcheetah/damping/T4]  # copied from multi_source_fresh
    algorithms: [zeroshot]
