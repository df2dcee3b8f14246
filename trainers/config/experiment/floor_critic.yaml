# Which critic the source floor puts back (`source_floor_critic`, docs/design.md section 19).
# With `best` (the floor's first form) a source that falls below its floor before any later
# episode beat its warm-up gets back its warm-up weights, critic included: the untrained
# critic, which the actor then follows again. On fresh seeds 300-304 (multi_source_fresh)
# `apt_multi` fell below the floor on four of five damping-T4 seeds, 2-4 times each, and
# trailed the forward source alone by 299 AUC. `trained` keeps a source's critic only from
# episodes after updates began. Seeds 100-104 choose (no verdict); the cells to compare are
# source_floor's `apt_backward_floor` (reward T1) and `apt_floor` (damping T1), copied in.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: floor_critic
description: The source floor's kept critic, best episode's against trained only, seeds 100-104, 15k frames
frames: 15000
seeds: [100, 101, 102, 103, 104]
seeds_role: selection      # they choose the floor's critic: no verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before design 20's default (each source its own temperature,
  apt: [preset=design19_default]  # the whole warm-up acted by the source); a cell's own
                          # preset replaces it
algorithms:
  apt_multi_floor:         # reduced_scale's apt_multi with the floor's first form
    script: apt
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                source_floor=true, source_floor_critic=best, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_multi_floor_trained: # the same, the critic kept only after updates began
    script: apt
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                source_floor=true, source_floor_critic=trained, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_backward_floor_trained:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, source_floor=true,
                source_floor_critic=trained, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_floor_trained:
    script: apt
    overrides: [source_floor=true, source_floor_critic=trained, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_multi_floor, apt_multi_floor_trained]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_floor_trained]
  - tasks: [halfcheetah/damping/T1]
    algorithms: [apt_floor_trained]
