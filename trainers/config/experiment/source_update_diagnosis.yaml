# Why the default's single-source cell trails fine-tuning on reward T1 (floor_trained_fresh,
# seeds 400-404: apt_backward minus finetune_backward AUC -1072 [-1469, -671]; docs/design.md
# section 20). Both act with the backward source from the start and update it with SAC's
# actor loss on its own critic; they differ in three places, each cell changes one of them:
# the source floor's restores, the warm-up's 1000 random-action frames (fine-tuning's warm-up
# is all source frames) and the temperature (APT-RL's alpha follows the target actor's
# entropy, fine-tuning's the source's). The gap shows by 4.5k frames, so the cells stop at 6k;
# what they are compared with is floor_trained_fresh's `apt_backward` and `finetune_backward`
# up to 6k frames (the same commands and seeds: a run does not depend on its frame budget, as
# `apt_backward_nofloor` equals `apt_backward` up to its first restore).
# Seeds 400-404 found the defect and now choose the fix: they are selection seeds here.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_update_diagnosis
description: Which of the floor, the random warm-up frames and the shared temperature makes the default's source update trail fine-tuning on reward T1, seeds 400-404, 6k frames
frames: 6000
seeds: [400, 401, 402, 403, 404]
seeds_role: selection      # they found the defect and choose the fix
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before design 20's default (each source its own temperature,
  apt: [preset=design19_default]  # the whole warm-up acted by the source); a cell's own
                          # preset replaces it
algorithms:
  apt_backward_nofloor:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, source_floor=false,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
  apt_backward_source_warmup:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, collector.source_frames=2000,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
  apt_backward_fixed_alpha:
    script: apt
    overrides: [source=checkpoints/halfcheetah_backward_source.pt, loss.fixed_alpha=true,
                tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
grid:
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_backward_nofloor, apt_backward_source_warmup, apt_backward_fixed_alpha]
