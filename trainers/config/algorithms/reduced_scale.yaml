# The algorithms of the reduced-scale experiments (halfcheetah_slice1, slice2, multi_source, ...):
# each a script and its overrides. Every off-policy learner gets 2k warm-up frames (SAC: random
# actions; fine-tuning: the source; APT-RL: apt.py's default, since docs/design.md section 20
# all the source's, before that the first 1000, which the finished experiments pin) and
# updates from 2k frames, then 50 updates per 50 frames; deterministic evaluation every 1500
# frames (APT-RL: of its source actor too).
# Entries of finished experiments that name a retired option or preset (apt_random_warmup,
# apt_multi_cup, apt_backward_guarded; docs/design.md section 25) run only at the commit their
# cells' jobs.csv rows record (results/README.md).
sac:
  script: sac
  overrides: [collector.init_random_frames=2000, eval.interval=1500]
apt:                      # apt.py's default
  script: apt
  overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
apt_random_warmup:        # the former default: a warm-up of random actions only
  script: apt
  overrides: [preset=former_default, collector.source_frames=0, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500]
apt_authors:
  script: apt
  overrides: [preset=authors, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500, eval.episodes=5]
apt_paper:                # the paper's text (preset=paper): shared critic, soft advantage,
  script: apt             # cross-entropy J2, random warm-up, the target actor deployed
  overrides: [preset=paper, tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
finetune:
  script: finetune
  overrides: [collector.init_random_frames=0, collector.learning_starts=2000,
              eval.interval=1500]
zeroshot:                 # deterministic: every seed evaluates the same episodes alike
  script: zeroshot
  seeds: [0]
  overrides: [eval.interval=1500]
finetune_backward:        # fine-tuning the backward HalfCheetah source (trained on reward/T2)
  script: finetune
  overrides: [source=checkpoints/halfcheetah_backward_source.pt, collector.init_random_frames=0,
              collector.learning_starts=2000, eval.interval=1500]
zeroshot_backward:        # the backward source unchanged
  script: zeroshot
  seeds: [0]
  overrides: [source=checkpoints/halfcheetah_backward_source.pt, eval.interval=1500]
apt_beta0.5:
  script: apt
  overrides: [loss.beta=0.5, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500]
apt_beta1:
  script: apt
  overrides: [loss.beta=1.0, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500]
apt_beta2:
  script: apt
  overrides: [loss.beta=2.0, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500]
repaint:
  script: repaint
  fused: false
  overrides: [eval.interval=2048]
ppo:                      # REPAINT's own baseline: PPO from scratch (no source terms)
  script: repaint
  fused: false
  overrides: [eval.interval=2048, repaint.kickstart_coef=0.0, repaint.alpha_instance=0.0]
apt_backward:             # from the backward HalfCheetah source alone (trained on reward/T2)
  script: apt
  overrides: [source=checkpoints/halfcheetah_backward_source.pt, tau.mode=off,
              collector.init_random_frames=2000, eval.interval=1500]
apt_multi:                # both sources, own critics and beta_i; warm-up: a probe each, then the best
  script: apt
  overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
              tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
apt_multi_cup:            # from both sources, with CUP's per-state choice of one source
  script: apt
  overrides: ["source=[checkpoints/halfcheetah_source.pt,checkpoints/halfcheetah_backward_source.pt]",
              loss.source_choice=cup, tau.mode=off, collector.init_random_frames=2000,
              eval.interval=1500]
apt_backward_guarded:     # apt_backward with collector.behaviour=guarded (the source acts only
  script: apt             # while it earns at least the target actor's reward per step)
  overrides: [source=checkpoints/halfcheetah_backward_source.pt, collector.behaviour=guarded,
              tau.mode=off, collector.init_random_frames=2000, eval.interval=1500]
