algorithms:
  sac:
    script: sac
    overrides:
    - collector.init_random_frames=2000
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
    - eval.interval=5000
    - eval.episodes=5
  apt_paper:
    script: apt
    overrides:
    - preset=paper
    - tau.mode=off
    - collector.init_random_frames=2000
  finetune:
    script: finetune
    overrides:
    - collector.init_random_frames=0
    - collector.learning_starts=2000
  zeroshot:
    script: zeroshot
    seeds:
    - 0
    overrides:
    - eval.interval=5000
  finetune_backward:
    script: finetune
    overrides:
    - source=checkpoints/halfcheetah_backward_source.pt
    - collector.init_random_frames=0
    - collector.learning_starts=2000
    - eval.interval=1500
  zeroshot_backward:
    script: zeroshot
    seeds:
    - 0
    overrides:
    - source=checkpoints/halfcheetah_backward_source.pt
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
  apt_backward:
    script: apt
    overrides:
    - source=checkpoints/halfcheetah_backward_source.pt
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_multi:
    script: apt
    overrides:
    - source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_multi_cup:
    script: apt
    overrides:
    - source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]
    - loss.source_choice=cup
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
  apt_backward_guarded:
    script: apt
    overrides:
    - source=checkpoints/halfcheetah_backward_source.pt
    - collector.behaviour=guarded
    - tau.mode=off
    - collector.init_random_frames=2000
    - eval.interval=1500
name: humanoid_body_50k
description: Humanoid body T1, T4 at 50k frames, seeds 200-204
frames: 50000
seeds:
- 200
- 201
- 202
- 203
- 204
seeds_role: held-out
overrides:
- eval.episodes=5
- eval.interval=5000
- wandb.mode=disabled
- logger=csv
- progress_bar=false
grid:
- tasks:
  - humanoid/body/T1
  - humanoid/body/T4
  algorithms:
  - zeroshot
  - sac
  - finetune
- tasks:
  - humanoid/body/T1
  - humanoid/body/T4
  algorithms:
  - apt_authors
  - apt_paper
similarity:
  families:
  - humanoid
  seeds:
  - 0
  - 1
  - 2
  - 3
  - 4
