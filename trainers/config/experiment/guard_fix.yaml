# The default APT-RL (`apt`) after the fast path's return-guard fix (docs/design.md section
# 17): before it, with one source and K > 1 seeds in one process, each run's transfer term was
# the sum over all K runs' caps, min(beta, exp(gap_i)) * J2. The same command, seeds and
# settings as the `apt` cells of experiment multi_source (apt_worth_candidates'
# `apt_worth_guarded`, made before the fix), so the two set the fix's effect side by side.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: guard_fix
description: The default APT-RL after the return-guard fix, seeds 0-4, damping T4 and reward T1, 15k frames
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # the seeds the default was chosen on: the fix's effect, no verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
grid:
  - tasks: [halfcheetah/damping/T4, halfcheetah/reward/T1]
    algorithms: [apt]
