# The source floor (`source_floor=true`, docs/design.md section 18): APT-RL's source update
# left the backward source on reward T1 at about 1000 from about 14000 on one seed in five
# (multi_source_heldout's `apt_backward`, seed 102). These cells rerun that cell with the floor,
# and the default on damping T1, where the source update is what lifts the source from 5262 to
# about 7400 and the floor must not take that away. Seeds 100-104 saw the collapse: they choose
# the floor (no verdict). The unchecked cells to compare are multi_source_heldout's
# `apt_backward` (reward T1) and apt_heldout's `apt` (damping T1), copied in.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_floor
description: APT-RL with the source floor on the backward source's collapse (reward T1) and on damping T1, seeds 100-104, 15k frames
frames: 15000
seeds: [100, 101, 102, 103, 104]
seeds_role: selection      # they saw the collapse the floor is for: no verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before `trained` became the floor's critic default (design 19) and before design 20's
# default (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor_critic=best]
algorithms:
  apt_backward_floor:      # reduced_scale's apt_backward with the source floor
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, source_floor=true,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
  apt_floor:               # reduced_scale's apt (the default) with the source floor
    script: apt
    overrides: [source_floor=true, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_floor]
  - tasks: [halfcheetah/damping/T1]
    algorithms: [apt_floor]
