# Issue "APT-RL worth choosing", candidates measured on the selection seeds 0-4 with the
# slice's settings (15k frames, 2k warm-up of which 1000 frames act with the source, 50
# updates per 50 frames, 5 eval episodes every 1500 frames) on its four targets. The `sac`,
# `finetune`, `zeroshot` and `apt` (the former default) cells are halfcheetah_slice1's own
# runs, copied in (their `apt` is the former default, `preset=former_default`). The
# chosen default is `apt_worth_guarded`. Decision and numbers: docs/design.md section 13.
# Candidates 4 and 5 (`apt_worth_init`, `apt_authors_sequential`) came after that choice.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: apt_worth_candidates
description: APT-RL with beta, behaviour and deployment from what each actor is worth (selection seeds 0-4), 15k frames
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # these seeds chose defaults (docs/design.md sections 10, 13)
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
algorithms:
  apt:                     # the default before design 13 (halfcheetah_slice1's apt)
    script: apt
    overrides: [preset=former_default, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_worth:               # beta, who acts and what is deployed, all from A_S - A_T = (1 - gamma)
    script: apt            # (V_S under the source's own critic - V_T under the target critic)
    overrides: [loss.advantage=worth, collector.behaviour=worth, deploy=worth,
                loss.return_guard=false, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_worth_guarded:       # apt_worth, its beta capped by the measured reward-rate gap and the
    script: apt            # deployed actor chosen by the training frames' reward per step
    overrides: [loss.advantage=worth, collector.behaviour=worth, deploy=returns,
                loss.return_guard=true, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_worth_beta:          # only beta from worth; the target actor acts and is deployed
    script: apt
    overrides: [loss.advantage=worth, loss.return_guard=false, collector.behaviour=target,
                deploy=target, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_worth_init:          # candidate 4: apt_worth_guarded whose target actor and critic start
    script: apt            # as the source's where its warm-up frames earned at least the
    overrides: [init_target=guarded, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]   # random ones' reward per step
  apt_authors_sequential:  # candidate 5: apt_authors with the authors' update order; the
    script: apt            # parallel reference is halfcheetah_slice1's apt_authors, copied in
    overrides: [preset=authors, loss.update_order=sequential, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500, eval.episodes=5]
grid:
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [sac, apt, finetune, zeroshot, apt_worth]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T4, halfcheetah/damping/T1,
            halfcheetah/damping/T2]
    algorithms: [apt_worth_guarded]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [apt_worth_beta]
  - tasks: [halfcheetah/damping/T1]   # 2.6x the update cost: reward T1 if the cores allow
    algorithms: [apt_authors_sequential]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T1, halfcheetah/damping/T4,
            halfcheetah/damping/T2]
    algorithms: [apt_worth_init]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/damping/T4,
            halfcheetah/reward/T1]
    algorithms: [apt_authors]     # halfcheetah_slice1's, copied in
