# The fresh-seed verdict that follows `source_floor_critic=trained` becoming the default
# (docs/design.md section 19), on seeds 400-404, which chose nothing. Damping T4 first, where
# seeds 300-304 (`multi_source_fresh`, the floor's first form) found the defect: the floor put
# the untrained warm-up critic back and `apt_multi` trailed the forward source alone. Reward T1
# (the backward source helps) if the cores allow. multi_source's settings: 15k frames, 2k
# warm-up, 50 updates per 50 frames, 5 eval episodes every 1500 frames. The unchanged
# sources' cells (`zeroshot`, `zeroshot_backward`) are deterministic and the same on every
# seed: copied from multi_source_fresh.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: floor_trained_fresh
description: The default (trained floor critic) and multi-source APT-RL against each single source, the helpful source fine-tuned and unchanged, and SAC on fresh seeds 400-404, damping T4 and reward T1, 15k frames
frames: 15000
seeds: [400, 401, 402, 403, 404]
seeds_role: held-out       # they chose nothing: the verdicts
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before design 20's default (each source its own temperature,
  apt: [preset=design19_default]  # the whole warm-up acted by the source); a cell's own
                          # preset replaces it
algorithms:
  apt_backward_best:       # apt_backward with the floor's first critic choice, for the
    script: apt            # reward T1 cell that trailed fine-tuning with `trained`
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, source_floor_critic=best,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
grid:                       # launch order: damping T4's cells, then reward T1's
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_multi, apt, finetune, sac]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_multi, apt_backward, finetune_backward, sac, apt_backward_best]
