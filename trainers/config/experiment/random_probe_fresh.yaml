# The random-action probe's selection, second round (`collector.random_probe`, docs/design.md
# section 21), on seeds 700-704. The first round (`random_probe`, seeds 600-604) failed its
# rule 2: the helpful backward source with the probe trailed it without, a gap made of
# sporadic evaluation dips of the deployed source whose count there (1 in 5 seeds) was the
# lowest of every cell of that source. The same rules 1-3 on seeds that have not been looked
# at; they choose (rule 4, both sources, stays the first round's). Rules in design section 21,
# written before these cells ran. The unchanged sources' cells are deterministic: one seed,
# run again. multi_source's settings: 15k frames, 2k warm-up, 5 eval episodes every
# 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: random_probe_fresh
description: The random-action probe's selection, second round, one adversarial or helpful source with and without it against scratch SAC and fine-tuning, reward T1 and damping T4, seeds 700-704 (selection), 15k frames
frames: 15000
seeds: [700, 701, 702, 703, 704]
seeds_role: selection      # the second round chooses
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:
  apt: [collector.random_probe=false]   # the default when these cells were set: off
algorithms:
  apt_random_probe:
    script: apt
    overrides: [collector.random_probe=true, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_backward_random_probe:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, collector.random_probe=true,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
grid:                       # launch order: rule 2 (the failed one), rule 1, rule 3, the rest
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_random_probe, apt_backward]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_random_probe]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_random_probe, apt]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4]
    algorithms: [sac]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [finetune_backward, apt]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1]  # deterministic: one seed
    algorithms: [zeroshot, zeroshot_backward]
  - tasks: [halfcheetah/damping/T4]  # deterministic: one seed
    algorithms: [zeroshot]
