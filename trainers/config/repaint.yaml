# REPAINT (paper appendix `app:repaint`): PPO on the target with kickstarting toward the source
# policy and advantage-filtered instance transfer from source-policy samples.
# No official REPAINT code is public. PPO's values are the MuJoCo settings of the PPO paper
# (Schulman et al. 2017: clip 0.2, GAE lambda 0.95, gamma 0.99, lr 3e-4, 10 epochs, minibatch 64,
# 2048-step batches). The REPAINT values (beta_0 = 1, decay 0.9 per iteration, zeta = 0: keep
# source samples with non-negative advantage, alpha_1 = alpha_2 = 1) are our choices, not yet
# checked against the REPAINT paper; all are configurable.
defaults:
  - _self_
  - tasks: null          # a task family file: tasks=hopper_mass (trainers/config/tasks/)

task: halfcheetah/damping/T2
source: null            # a checkpoint; null: the shipped checkpoints/<robot>_source.pt
seed: 0
device: cpu             # cpu | cuda | auto
threads: 1
progress_bar: true
resume: null            # a run folder: continue it exactly (its resume.pt and config)
log_interval: 2048
model:
  hidden: [200, 200, 200, 200]
ppo:
  clip_epsilon: 0.2
  gamma: 0.99
  lmbda: 0.95
  lr: 3.0e-4
  epochs: 10
  minibatch: 64
  entropy_coeff: 0.0
  critic_coeff: 0.5
  max_grad_norm: 0.5
repaint:
  zeta: 0.0
  kickstart_coef: 1.0     # beta_0
  kickstart_decay: 0.9    # beta_{k+1} = decay * beta_k per iteration
  alpha_representation: 1.0
  alpha_instance: 1.0
collector:
  total_frames: 20480
  frames_per_batch: 2048  # one REPAINT iteration; the source collects as many
eval:
  interval: 4096
  episodes: 5
  seed: 1000
  max_steps: 1000
logger: wandb           # wandb | tensorboard | csv (CSV logs are always written)
wandb:
  mode: offline
  project: aptrl-torchrl

hydra:
  run:
    dir: runs/repaint/${task}/seed${seed}-${now:%Y%m%d-%H%M%S}-${run_id:}
  job:
    chdir: false
