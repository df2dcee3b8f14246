# One more warm-up candidate, random actions (`collector.random_probe=true`, docs/design.md
# section 21): a 250-frame probe after the sources', the better per step playing the rest of
# the warm-up, so that a source is measured against random actions before the target actor
# acts. Seeds 600-604 found the defect it addresses (multi_source_verdict's adversarial
# single-source cell), so they choose: its rules are in design section 21, written before
# these cells ran. The cells without it are multi_source_verdict's, copied.
# multi_source's settings: 15k frames, 2k warm-up, 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: random_probe
description: A random-action probe among the warm-up's candidates, one adversarial or helpful source and two sources, reward T1 and damping T4, seeds 600-604 (selection), 15k frames
frames: 15000
seeds: [600, 601, 602, 603, 604]
seeds_role: selection      # they found the defect: they choose
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before random_probe became the default: pinned off, a cell's own value replacing it.
script_overrides:
  apt: [collector.random_probe=false]
algorithms:
  apt:                      # reduced_scale's, run before design 21's default: the equal blocks
    script: apt             # (one source: no effect) pinned
    overrides: [collector.source_probe_frames=null, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_backward:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt,
                collector.source_probe_frames=null, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_random_probe:
    script: apt
    overrides: [collector.random_probe=true, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_backward_random_probe:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, collector.random_probe=true,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
  apt_multi_random_probe:
    script: apt
    overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
                collector.random_probe=true, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:                       # launch order: the adversarial source (where the defect showed),
  - tasks: [halfcheetah/reward/T1]   # then the helpful single sources, then both sources
    algorithms: [apt_random_probe]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_random_probe]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_random_probe]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [apt_multi_random_probe]
  - tasks: [halfcheetah/reward/T1]  # copied from multi_source_verdict
    algorithms: [apt, apt_backward, finetune_backward, apt_multi, sac]
  - tasks: [halfcheetah/damping/T4]  # copied from multi_source_verdict
    algorithms: [apt, finetune, apt_multi, sac]
