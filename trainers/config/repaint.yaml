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

task: halfcheetah/damping/T2 # the target task (Tasks below)
source: null            # a checkpoint; null: the shipped checkpoints/<robot>_source.pt
seed: 0                   # the run's seed
device: cpu             # cpu | cuda | auto
threads: 1                # torch intra-op threads
progress_bar: true        # tqdm bar over frames
resume: null            # a run folder: continue it exactly (its resume.pt and config)
log_interval: 2048        # frames between loss logs
model:
  hidden: [200, 200, 200, 200] # hidden layer widths of actor and value network
ppo:
  clip_epsilon: 0.2       # PPO's ratio clip
  gamma: 0.99             # discount factor
  lmbda: 0.95             # GAE lambda
  lr: 3.0e-4              # Adam learning rate
  epochs: 10              # passes over each batch
  minibatch: 64           # transitions per PPO minibatch
  entropy_coeff: 0.0      # entropy bonus weight
  critic_coeff: 0.5       # value loss weight
  max_grad_norm: 0.5      # gradient norm clip
repaint:
  zeta: 0.0               # keep source samples with advantage >= zeta (experience selection)
  kickstart_coef: 1.0     # beta_0
  kickstart_decay: 0.9    # beta_{k+1} = decay * beta_k per iteration
  alpha_representation: 1.0 # alpha_1: weight of the on-policy (kickstarted) update
  alpha_instance: 1.0     # alpha_2: weight of the instance update; 0: no source samples collected
collector:
  total_frames: 20480     # frames of the run (target and source samples together)
  frames_per_batch: 2048  # one REPAINT iteration; the source collects as many
eval:
  interval: 4096          # frames between evaluations
  episodes: 5             # deterministic episodes per evaluation
  seed: 1000              # episode i of every evaluation uses seed + i
  max_steps: 1000         # episode length cap of evaluation rollouts
logger: wandb           # wandb | tensorboard | csv (CSV logs are always written)
wandb:
  mode: offline           # offline | online | disabled
  project: aptrl-torchrl  # W&B project
  group: null            # the W&B group; null: one per seeds=[...] launch (a sweep sets its cell)
  tags: []                # W&B tags beside task:<task> and algorithm:<algorithm> (a sweep adds
                          # experiment:<name> and seed_role:<role>)

hydra:
  run:
    dir: runs/repaint/${task}/seed${seed}-${now:%Y%m%d-%H%M%S}-${run_id:}
  job:
    chdir: false
