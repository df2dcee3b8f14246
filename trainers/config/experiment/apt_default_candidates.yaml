# Candidates for APT-RL's default on the adversarial target (halfcheetah/reward/T1, forward
# weight -2), where the former default trailed scratch SAC in AUC (experiment
# halfcheetah_slice1), and on the damping targets: same settings as that slice, 15k frames, 5 seeds.
# The `sac` and `apt_random_warmup` cells are the slice's own runs of SAC and of the former
# default (same commands), copied in. Decision and numbers: docs/design.md section 10.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: apt_default_candidates
description: APT-RL variants on the adversarial reward T1 and damping T1, T2, T4, 15k frames, 5 seeds
frames: 15000
seeds: [0, 1, 2, 3, 4]
seeds_role: selection      # these seeds chose defaults (docs/design.md sections 10, 13)
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
# Made before the source floor became the default (design 18) and before design 20's default
# (each source its own temperature, the whole warm-up acted by the source):
# preset=design19_default, a cell's own preset replacing it.
script_overrides:
  apt: [preset=design19_default, source_floor=false]
algorithms:                # the candidates, beside reduced_scale.yaml's sac and apt_random_warmup
  apt_sample_beta:         # a beta for each sample instead of one per step
    script: apt
    overrides: [preset=former_default, loss.beta_reduction=sample, collector.source_frames=0, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_source_warmup:       # the first 1000 warm-up frames act with the source, 1000 at random
    script: apt
    overrides: [preset=former_default, collector.source_frames=1000, tau.mode=off, collector.init_random_frames=2000,
                eval.interval=1500]
  apt_sample_beta_source_warmup:   # both
    script: apt
    overrides: [preset=former_default, loss.beta_reduction=sample, collector.source_frames=1000, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_authors_advantage:   # the source warm-up with the authors' advantage form (their code's
    script: apt            # compute_advantage): does beta_t then stay near 1 on damping?
    overrides: [preset=former_default, loss.advantage=authors, collector.source_frames=1000, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
  apt_q_advantage:         # the source warm-up with eq. eq:adv_old: A_S - A_T = Q(a_mu) - Q(a_pi),
    script: apt            # no entropy terms
    overrides: [preset=former_default, loss.advantage=q, collector.source_frames=1000, tau.mode=off,
                collector.init_random_frames=2000, eval.interval=1500]
grid:
  - tasks: [halfcheetah/reward/T1]
    algorithms: [sac, apt_random_warmup, apt_sample_beta, apt_source_warmup, apt_sample_beta_source_warmup]
  - tasks: [halfcheetah/damping/T2]
    algorithms: [sac, apt_random_warmup, apt_sample_beta, apt_source_warmup, apt_sample_beta_source_warmup]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/reward/T1]
    algorithms: [apt_authors_advantage]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2, halfcheetah/reward/T1]
    algorithms: [apt_q_advantage]
  - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T4]
    algorithms: [sac, apt_random_warmup, apt_source_warmup, apt_sample_beta_source_warmup]
