# APT-RL on a target task from a source checkpoint (paper Algorithm `alg:apt_rl`).
# Everything not set here comes from off_policy.yaml (the paper's hyperparameters);
# `preset=authors` switches to the authors' public-code choices.
defaults:
  - off_policy
  - _self_
  - preset: null
  - tasks: null      # a task family file: tasks=hopper_mass (trainers/config/tasks/)

task: halfcheetah/damping/T1 # the target task (Tasks below)
source: null   # a checkpoint, or a list [a.pt,b.pt] (several sources); null: the shipped
               # checkpoints/<robot>_source.pt of the task

loss:
  beta: advantage         # "advantage" (eq:adv) or a float (fixed beta, Fig. 6)
  advantage: worth        # worth (each actor's soft value under its own critic; design
                          # section 13) | soft (eq:adv, the paper) | q (eq:adv_old) | authors
  j2: cross_entropy       # cross_entropy (paper: -log pi(a_mu|s)) | bce (authors' code)
  j2_scale: critic        # critic (J2 times mean|Q(s, a_pi)| / 2.5, TD3+BC's normalisation:
                          # the target actor no longer collapses on the source's frames;
                          # design section 27) | nats (beta * J2 as written: paper, authors)
  beta_reduction: batch   # batch (one beta per step) | sample
  beta_max: 100.0         # upper clip of beta_t = exp(A_S - A_T)
  beta_grad: false        # true: differentiate beta * J2 through beta (authors' code)
  sync_source: true       # train the source actor with J1(psi) on target data
  source_alpha: own       # the temperature of the source update: own (tuned to the source's
                          # own entropy, as fine-tuning runs SAC on it; docs/design.md section
                          # 20) | shared (the target actor's alpha, eq:sac_loss, the paper)
  source_critic: own      # own: its pretrained critic, trained on target data (keeps the
                          # source alive; docs/design.md) | shared: the target critic (paper)
  return_guard: true      # beta <= exp(the source's measured reward per step minus the
                          # target actor's) (design section 13) | false
  update_order: parallel  # parallel: one step on all terms (Algorithm 1) | sequential: the
                          # authors' order, source critic, source actor, critic, actor
optim:
  source_lr: 3.0e-4       # alpha_S of Algorithm 1
tau:                      # relative transfer performance against scratch SAC
  mode: live              # live (scratch SAC in lockstep) | off; `baseline=` selects reference
  scratch_seed: null      # training seed of the scratch learner; null: seed + 1000
  threshold: null         # return threshold of n_threshold; null: not computed live
  last_k: 5               # n_asymptote: the asymptote is the mean of the last k evals
  tolerance: 0.05         # n_asymptote: relative band below the asymptote
baseline: null            # a finished scratch-SAC run folder: tau in reference mode

collector:
  total_frames: 12000     # `make run`: APT and scratch SAC in lockstep within 15 min on 2 cores
  init_random_frames: 2000 # warm-up frames before the first update
  source_frames: ${.init_random_frames} # the first this many of them act with the source
                          # actor: all of them (docs/design.md section 20) | null: the first half
                          # | 0: all random (sections 10)
  source_probe_frames: 250 # several sources: a probe of this many frames each, then the
                          # source of the largest probe reward per step for the rest
                          # (docs/design.md section 21) | null: one equal block each
  random_probe: true      # random actions probed too (one source as well), playing the
                          # rest if they earn more per step than every source (design 21)
                          # | false: the sources' probes only
choice:                   # who acts after the warm-up and who is deployed (aptrl_torchrl.actor_choice)
  rule: worth             # worth (the source acts from an episode's start while the critics'
                          # A_S - A_T > 0, and is deployed while its recent training frames
                          # earned at least the target actor's reward per step; design 13)
                          # | evidence (by fresh training returns; design 25) | target (pi_phi
                          # acts and is deployed: the paper, the authors)
  max_age: 5000           # evidence: updates a training episode's return stays evidence of
                          # its actor; an actor with none fresher plays the next episode
  z: 1.0                  # evidence: the deployed actor has the largest mean fresh return
                          # minus z standard errors
source_floor: true        # put a source's best weights back after a training episode that
                          # earned less per step than its unchanged first one, so the source
                          # update cannot leave it worse than it came (design section 18)
                          # | false (the paper: the source update unchecked)
eval:
  interval: 2000          # frames between evaluations

hydra:
  run:
    dir: runs/apt/${task}/seed${seed}-${now:%Y%m%d-%H%M%S}-${run_id:}
