task: ant/legs/source
seed: 1
seeds: null
fast: true
device: cpu
threads: 1
progress_bar: false
resume: null
log_interval: 1000
model:
  hidden:
  - 256
  - 256
loss:
  gamma: 0.99
  target_update_rate: 0.005
  loss_function: l2
  alpha_init: 0.2
  fixed_alpha: true
optim:
  lr: 0.001
  alpha_lr: 0.001
  utd: 1.0
  grad_clip: null
collector:
  total_frames: 300000
  frames_per_batch: 50
  init_random_frames: 10000
  learning_starts: null
buffer:
  size: 300000
  batch_size: 256
eval:
  interval: 10000
  episodes: 5
  seed: 1000
  max_steps: 1000
logger: csv
wandb:
  mode: disabled
  project: aptrl-torchrl
