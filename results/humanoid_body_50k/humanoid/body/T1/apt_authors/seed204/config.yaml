task: humanoid/body/T1
seed: 204
seeds: null
fast: true
compile: false
device: cpu
threads: 1
progress_bar: false
resume: null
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
  fixed_alpha: true
  beta: advantage
  advantage: authors
  j2: bce
  beta_reduction: batch
  beta_max: 100.0
  beta_grad: true
  sync_source: true
  source_alpha: shared
  source_critic: own
  return_guard: false
  update_order: parallel
optim:
  lr: 0.001
  alpha_lr: 0.0003
  utd: 1.0
  grad_clip: null
  source_lr: 0.001
collector:
  total_frames: 50000
  frames_per_batch: 50
  init_random_frames: 2000
  learning_starts: null
  source_frames: 0
  source_probe_frames: null
  random_probe: false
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
source: null
tau:
  mode: 'off'
  scratch_seed: null
  threshold: null
  last_k: 5
  tolerance: 0.05
baseline: null
choice:
  rule: target
  max_age: 5000
  z: 1.0
source_floor: false
commit: d3d21cb120a5f91dfdc8ecd6c4907c7a5cd6987d
