# A stale deployed source plays a training episode (`deploy_refresh_frames`, docs/design.md
# section 22). On Ant legs T1 (ant_legs_50k, seeds 200-204) the source stops acting once beta
# falls below 1 at 20-25k frames, while the source update goes on changing it; deploy=returns
# then compares the source's reward window of older weights with the target actor's. Seeds
# 900-902 choose (rules in design section 22, written before these cells ran); the verdict
# comes from fresh seeds. ant_legs_50k's settings, 35k frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: deploy_refresh
description: A stale deployed source refreshed by one training episode, Ant legs T1, seeds 900-902 (selection), 35k frames
frames: 35000
seeds: [900, 901, 902]
seeds_role: selection      # they choose the option's default
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:
  apt:                     # the default as it stands
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000]
  apt_refresh:
    script: apt
    overrides: [deploy_refresh_frames=5000, tau.mode=off, collector.init_random_frames=2000]
grid:
  - tasks: [ant/legs/T1]
    algorithms: [apt_refresh, apt]
