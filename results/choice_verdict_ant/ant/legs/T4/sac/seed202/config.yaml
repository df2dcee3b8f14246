task: ant/legs/T4
seed: 202
seeds: null
fast: true
device: cpu
threads: 1
progress_bar: false
resume: /work/main/runs/sweeps/ant_legs_50k/ant/legs/T4/sac/seeds200_201_202_203_204
log_interval: 1000
model:
  hidden:
  - 200
  - 200
  - 200
  - 200
loss:
  gamma: 0.99
  target_update_rate: 0.005
  loss_function: l2
  alpha_init: 0.2
  fixed_alpha: false
optim:
  lr: 0.0003
  alpha_lr: 0.0003
  utd: 1.0
  grad_clip: null
collector:
  total_frames: 50000
  frames_per_batch: 50
  init_random_frames: 2000
  learning_starts: null
buffer:
  size: 100000
  batch_size: 64
eval:
  interval: 5000
  episodes: 5
  seed: 1000
  max_steps: 1000
logger: csv
wandb:
  mode: disabled
  project: aptrl-torchrl
