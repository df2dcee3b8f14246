# beta from the source's own critic for both actions (`loss.advantage=improvement`,
# docs/design.md section 22): on Ant legs T1 the target critic's A_T climbs while the target
# actor falls, because pi_phi maximises the critic that rates it. The improvement form judges
# pi's action by the source's own critic, which pi_phi does not maximise. Seeds 900-902
# choose, beside `deploy_refresh`'s `apt` cell (the default, same seeds and settings); the
# verdict comes from fresh seeds. ant_legs_50k's settings, 35k frames.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: beta_improvement
description: beta from the source's own critic at both actions, Ant legs T1, seeds 900-902 (selection), 35k frames
frames: 35000
seeds: [900, 901, 902]
seeds_role: selection      # they choose the option's default
overrides: [eval.episodes=5, eval.interval=5000, wandb.mode=disabled, logger=csv,
            progress_bar=false]
algorithms:
  apt_improvement:
    script: apt
    overrides: [loss.advantage=improvement, tau.mode=off, collector.init_random_frames=2000]
grid:
  - tasks: [ant/legs/T1]
    algorithms: [apt_improvement]
