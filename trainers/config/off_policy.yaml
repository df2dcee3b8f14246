# Settings shared by the off-policy scripts (sac.py, apt.py, finetune.py, zeroshot.py): the
# paper's hyperparameters (appendix `table:algo_params`): 4x200 networks, lr 3e-4, replay 1e5,
# batch 64, 1000-step episodes. Each script's config lists it first, then itself, then the
# `preset` group, so that `preset=authors` overrides the script's own defaults.

task: halfcheetah/damping/source # the task (Tasks below)
seed: 0                   # the run's seed (networks, buffer sampling, env resets)
seeds: null             # e.g. [0,1,2,3]: K runs in one process, one fused update
fast: true              # the fused ensemble update (same loss functions as the torchrl
                        # losses); false: each run's torchrl loss, eagerly (the reference:
                        # the same draws, the same run up to float rounding)
compile: false          # true: the fused update's loss terms compiled by torch.compile
                        # (inductor; benchmarks/README.md); needs fast=true and a C++ compiler
device: cpu             # cpu | cuda | auto (cuda when available): networks, losses, buffers
threads: 1              # torch intra-op threads
progress_bar: true        # tqdm bar over frames
resume: null            # a run folder: continue its runs exactly (its resume.pt and config);
                        # collector.total_frames= may raise the budget, any
                        # other override than progress_bar= is refused
log_interval: 1000      # frames between loss logs

model:
  hidden: [200, 200, 200, 200] # hidden layer widths of actor and critics
loss:
  gamma: 0.99             # discount factor
  target_update_rate: 0.005  # Polyak rate of the target critics (SoftUpdate's tau)
  loss_function: l2       # critic regression loss: l2 | smooth_l1
  alpha_init: 0.2       # the paper gives no temperature: SAC's usual 0.2, auto-tuned
  fixed_alpha: false      # true: keep alpha at alpha_init
optim:
  lr: 3.0e-4              # Adam learning rate of actor and critics
  alpha_lr: 3.0e-4        # Adam learning rate of the temperature
  utd: 1.0              # gradient updates per collected frame
  grad_clip: null       # clip each run's gradient to this total norm (null: off, as the paper)
collector:
  total_frames: 100000    # environment frames of the run
  frames_per_batch: 50  # the paper's 50 gradient updates per iteration
  init_random_frames: 5000  # random actions first; no update before them
  learning_starts: null     # first update after this many frames (null: init_random_frames)
buffer:
  size: 100000            # replay capacity (transitions)
  batch_size: 64          # transitions per gradient update
eval:
  interval: 5000        # frames between evaluations (deterministic policy)
  episodes: 5             # deterministic episodes per evaluation
  seed: 1000            # episode i of every evaluation uses seed + i
  max_steps: 1000       # episode length cap of evaluation rollouts
logger: wandb           # wandb | tensorboard | csv (CSV logs are always written)
wandb:
  mode: offline         # offline | online | disabled
  project: aptrl-torchrl  # W&B project
  group: null            # the W&B group; null: one per seeds=[...] launch (a sweep sets its cell)
  tags: []                # W&B tags beside task:<task> and algorithm:<algorithm> (a sweep adds
                          # experiment:<name> and seed_role:<role>)

hydra:
  run:
    dir: runs/sac/${task}/seed${seed}-${now:%Y%m%d-%H%M%S}-${run_id:}
  job:
    chdir: false
