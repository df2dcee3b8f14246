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
    - preset=former_default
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
  apt_paper:
    script: apt
    overrides:
    - preset=paper
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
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
  apt_worth:
    script: apt
    overrides:
    - loss.advantage=worth
    - collector.behaviour=worth
    - deploy=worth
    - loss.return_guard=false
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_worth_guarded:
    script: apt
    overrides:
    - loss.advantage=worth
    - collector.behaviour=worth
    - deploy=returns
    - loss.return_guard=true
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_worth_beta:
    script: apt
    overrides:
    - loss.advantage=worth
    - loss.return_guard=false
    - collector.behaviour=target
    - deploy=target
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_worth_init:
    script: apt
    overrides:
    - init_target=guarded
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_authors_sequential:
    script: apt
    overrides:
    - preset=authors
    - loss.update_order=sequential
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
    - eval.episodes=5
name: apt_worth_candidates
description: APT-RL with beta, behaviour and deployment from what each actor is worth
  (selection seeds 0-4), 15k frames
frames: 15000
seeds:
- 0
- 1
- 2
- 3
- 4
seeds_role: selection
overrides:
- eval.episodes=5
- wandb.mode=disabled
- logger=csv
- progress_bar=false
grid:
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  - halfcheetah/damping/T4
  - halfcheetah/reward/T1
  algorithms:
  - sac
  - apt
  - finetune
  - zeroshot
  - apt_worth
- tasks:
  - halfcheetah/reward/T1
  - halfcheetah/damping/T4
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  algorithms:
  - apt_worth_guarded
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  - halfcheetah/damping/T4
  - halfcheetah/reward/T1
  algorithms:
  - apt_worth_beta
- tasks:
  - halfcheetah/damping/T1
  algorithms:
  - apt_authors_sequential
- tasks:
  - halfcheetah/reward/T1
  - halfcheetah/damping/T1
  - halfcheetah/damping/T4
  - halfcheetah/damping/T2
  algorithms:
  - apt_worth_init
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T2
  - halfcheetah/damping/T4
  - halfcheetah/reward/T1
  algorithms:
  - apt_authors
