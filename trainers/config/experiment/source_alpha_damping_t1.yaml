# The second `source_alpha` candidate (docs/design.md section 20: the source update at its own
# temperature, with a warm-up that acts with the source throughout) on damping T1, the most
# similar target, where section 10 measured what a source-only warm-up cost the former
# default. Seeds 100-104, which chose earlier defaults: selection. The cells it is compared
# with are copied: `apt` is floor_critic's `apt_floor_trained` (the default today, equal to
# source_floor's `apt_floor` on these seeds), `finetune` apt_heldout's; the same commands and
# seeds. multi_source's settings: 15k frames, 2k warm-up, 5 eval episodes every 1500 frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: source_alpha_damping_t1
description: The second source_alpha candidate on damping T1 against the default and fine-tuning, seeds 100-104 (selection), 15k frames
frames: 15000
seeds: [100, 101, 102, 103, 104]
seeds_role: selection
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
script_overrides:          # made before design 20's default (each source its own temperature,
  apt: [preset=design19_default]  # the whole warm-up acted by the source); a cell's own
                          # preset replaces it
algorithms:
  apt_own_alpha_source_warmup:
    script: apt
    overrides: [loss.source_alpha=own, collector.source_frames=2000, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:
  - tasks: [halfcheetah/damping/T1]
    algorithms: [apt_own_alpha_source_warmup]
