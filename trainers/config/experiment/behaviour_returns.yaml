# Who acts after the warm-up, by whole-episode returns (`collector.behaviour=returns`,
# docs/design.md section 22): on Ant legs T1 the critics' A_T climbs while the target actor
# falls, so `behaviour=worth` hands the training episodes to the target actor at 20-25k
# frames and the source is then trained on the target actor's data. Seeds 900-902 choose,
# as for `deploy_refresh`, whose `apt` cell (the default) these runs sit beside; the verdict
# comes from fresh seeds. ant_legs_50k's settings, 35k frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: behaviour_returns
description: The actor of the larger last training return acts, Ant legs T1, seeds 900-902 (selection), 35k frames
frames: 35000
seeds: [900, 901, 902]
seeds_role: selection      # they choose the option's default
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:
  apt_returns:
    script: apt
    overrides: [collector.behaviour=returns, tau.mode=off, collector.init_random_frames=2000]
grid:
  - tasks: [ant/legs/T1]
    algorithms: [apt_returns]
