algorithms:
  sac:
    script: sac
    overrides:
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt:
    script: apt
    overrides:
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_random_warmup:
    script: apt
    overrides:
    - collector.source_frames=0
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_authors:
    script: apt
    overrides:
    - preset=authors
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
    - eval.episodes=5
  finetune:
    script: finetune
    overrides:
    - collector.init_random_frames=0
    - collector.learning_starts=2000
    - eval.interval=1500
  zeroshot:
    script: zeroshot
    seeds:
    - 0
    overrides:
    - eval.interval=1500
  apt_beta0.5:
    script: apt
    overrides:
    - loss.beta=0.5
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_beta1:
    script: apt
    overrides:
    - loss.beta=1.0
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_beta2:
    script: apt
    overrides:
    - loss.beta=2.0
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  repaint:
    script: repaint
    fused: false
    overrides:
    - eval.interval=2048
  ppo:
    script: repaint
    fused: false
    overrides:
    - eval.interval=2048
    - repaint.kickstart_coef=0.0
    - repaint.alpha_instance=0.0
  apt_sample_beta:
    script: apt
    overrides:
    - loss.beta_reduction=sample
    - collector.source_frames=0
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_source_warmup:
    script: apt
    overrides:
    - collector.source_frames=1000
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_sample_beta_source_warmup:
    script: apt
    overrides:
    - loss.beta_reduction=sample
    - collector.source_frames=1000
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_authors_advantage:
    script: apt
    overrides:
    - loss.advantage=authors
    - collector.source_frames=1000
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_q_advantage:
    script: apt
    overrides:
    - loss.advantage=q
    - collector.source_frames=1000
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
name: apt_default_candidates
description: APT-RL variants on the adversarial reward T1 and damping T1, T2, T4,
  15k frames, 5 seeds
frames: 15000
seeds:
- 0
- 1
- 2
- 3
- 4
overrides:
- eval.episodes=5
- wandb.mode=disabled
- logger=csv
- progress_bar=false
grid:
- tasks:
  - halfcheetah/reward/T1
  algorithms:
  - sac
  - apt_random_warmup
  - apt_sample_beta
  - apt_source_warmup
  - apt_sample_beta_source_warmup
- tasks:
  - halfcheetah/damping/T2
  algorithms:
  - sac
  - apt_random_warmup
  - apt_sample_beta
  - apt_source_warmup
  - apt_sample_beta_source_warmup
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  - halfcheetah/reward/T1
  algorithms:
  - apt_authors_advantage
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  - halfcheetah/reward/T1
  algorithms:
  - apt_q_advantage
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T4
  algorithms:
  - sac
  - apt_random_warmup
  - apt_source_warmup
  - apt_sample_beta_source_warmup
seeds_role: selection
