# The two-source warm-up (docs/design.md section 21): a probe of 250 frames per source, then
# the source of the largest probe reward per step for the rest of the source-acted warm-up
# (`collector.source_probe_frames=250`), against the equal blocks (1000 frames each). Seeds
# 500-504 found the gap it addresses (rate_reference's damping T4 cell), so they choose: its
# rule is in design section 21, written before these cells ran. `apt_multi` (equal blocks) is
# rate_reference's, `apt` and `apt_backward` source_alpha_fresh's, copied. multi_source's
# settings: 15k frames, 2k warm-up, 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_probe
description: Two sources with a 250-frame probe each, then the best for the rest of the warm-up, against equal blocks and the better single source, damping T4 and reward T1, seeds 500-504 (selection), 15k frames
frames: 15000
seeds: [500, 501, 502, 503, 504]
seeds_role: selection      # they found the gap: they choose
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before design 21's default (several sources: a probe each, then the best): the
# equal blocks pinned, and no random-action probe; a cell's own value replacing them.
script_overrides:
  apt: [collector.source_probe_frames=null, collector.random_probe=false]
algorithms:
  apt_multi_probe:
    script: apt
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                collector.source_probe_frames=250, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:                       # launch order: damping T4 (where the gap showed), then reward T1
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_multi_probe, apt_multi, apt]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_multi_probe, apt_multi, apt_backward]
