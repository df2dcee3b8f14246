# Candidate fixes for the default's single-source cell trailing fine-tuning on reward T1
# (docs/design.md section 20). First: the source update at the source's own temperature
# (`loss.source_alpha=own`), as fine-tuning runs SAC on it, instead of the target actor's
# alpha. Second, after the first failed on reward T1: that and a warm-up that acts with the
# source throughout (`collector.source_frames=2000`). Seeds 400-404 found the defect
# (floor_trained_fresh) and choose here: selection. Reward T1 with the backward source (the
# defect), then damping T4 with the forward source, where the default's gains come from the
# source update and must not be lost. The shared cells (`apt_backward`, `finetune_backward`,
# `apt`, `finetune`) are floor_trained_fresh's, copied: the same commands on the same seeds.
# multi_source's settings: 15k frames, 2k warm-up, 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_alpha
description: The source update at the source's own temperature, alone and with a source-only warm-up, against the shared one, reward T1 (backward source) and damping T4, seeds 400-404 (selection), 15k frames
frames: 15000
seeds: [400, 401, 402, 403, 404]
seeds_role: selection      # they found the defect and choose the fix
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before design 20's default (each source its own temperature,
  apt: [preset=design19_default]  # the whole warm-up acted by the source); a cell's own
                          # preset replaces it
algorithms:
  apt_backward_own_alpha:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, loss.source_alpha=own,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
  apt_backward_own_alpha_source_warmup:  # the second candidate, after the first failed rule 1:
    script: apt                          # also a warm-up that acts with the source throughout
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, loss.source_alpha=own,
                collector.source_frames=2000, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_own_alpha_source_warmup:           # the second candidate on damping T4
    script: apt
    overrides: [loss.source_alpha=own, collector.source_frames=2000, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_own_alpha:
    script: apt
    overrides: [loss.source_alpha=own, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
grid:                       # launch order: the defect's target first
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_own_alpha, apt_backward_own_alpha_source_warmup]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_own_alpha_source_warmup]   # apt_own_alpha: the first candidate, which
                                                # failed on reward T1; not run
