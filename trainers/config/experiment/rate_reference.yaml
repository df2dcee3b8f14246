# The return guard's reference under the default of docs/design.md section 20: with the whole
# warm-up acted by the sources, no random frames measure what a source's reward per step is
# worth, and source_alpha_fresh's two-source cells (`rate_reference=none`) weighted the
# adversarial source at beta ~ 20 up to 5k frames (the half warm-up's random frames had held
# it near 1e-6). The default now measures each source against the best other source until
# the target actor acts (`rate_reference=sources`). Seeds 500-504 found the defect, so these
# cells show the fix's effect and give no verdict. The single-source, SAC and unchanged-source
# cells are source_alpha_fresh's (a single source has no other to be measured against: its
# runs are unchanged), copied. multi_source's settings: 15k frames, 2k warm-up, 5 eval
# episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: rate_reference
description: Two sources measured against each other before the target actor acts (rate_reference=sources), reward T1 and damping T4, seeds 500-504 (they found the defect), 15k frames
frames: 15000
seeds: [500, 501, 502, 503, 504]
seeds_role: selection      # they found the defect: the fix's effect, no verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before design 21's default (several sources: a probe each, then the best): the
# equal blocks pinned, and no random-action probe; a cell's own value replacing them.
script_overrides:
  apt: [collector.source_probe_frames=null, collector.random_probe=false]
grid:                       # launch order: reward T1 (where the defect showed), then damping T4
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_multi, apt_backward, finetune_backward, sac, zeroshot_backward]
  - tasks: [halfcheetah/damping/T4]
    algorithms: [apt_multi, apt, finetune, sac, zeroshot]
