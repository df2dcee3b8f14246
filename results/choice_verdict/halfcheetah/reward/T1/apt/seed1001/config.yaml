task: halfcheetah/reward/T1
seed: 1001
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
  fixed_alpha: false
  beta: advantage
  advantage: worth
  j2: cross_entropy
  j2_scale: critic
  beta_reduction: batch
  beta_max: 100.0
  beta_grad: false
  sync_source: true
  source_alpha: own
  source_critic: own
  return_guard: true
  update_order: parallel
optim:
  lr: 0.0003
  alpha_lr: 0.0003
  utd: 1.0
  grad_clip: null
  source_lr: 0.0003
collector:
  total_frames: 15000
  frames_per_batch: 50
  init_random_frames: 2000
  learning_starts: null
  source_frames: 2000
  source_probe_frames: 250
  random_probe: true
buffer:
  size: 100000
  batch_size: 64
eval:
  interval: 1500
  episodes: 5
  seed: 1000
  max_steps: 1000
logger: csv
wandb:
  mode: disabled
  project: aptrl-torchrl
  group: choice_verdict/halfcheetah/reward/T1/apt
  tags:
  - experiment:choice_verdict
  - seed_role:held-out
source: null
tau:
  mode: 'off'
  scratch_seed: null
  threshold: null
  last_k: 5
  tolerance: 0.05
baseline: null
choice:
  rule: worth
  max_age: 5000
  z: 1.0
source_floor: true
commit: df826ce2b37f9dd2ee44d4df169dcdfc9b262e49
