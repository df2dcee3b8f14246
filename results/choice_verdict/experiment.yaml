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
name: choice_verdict
description: The choice component's default on HalfCheetah damping T1, T4 and reward
  T1 at 15k frames, seeds 1000-1004 (verdict)
frames: 15000
seeds:
- 1000
- 1001
- 1002
- 1003
- 1004
seeds_role: held-out
overrides:
- eval.episodes=5
- wandb.mode=disabled
- logger=csv
- progress_bar=false
grid:
- tasks:
  - halfcheetah/damping/T1
  - halfcheetah/damping/T4
  - halfcheetah/reward/T1
  algorithms:
  - apt
