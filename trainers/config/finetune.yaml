# Fine-tuning baseline: SAC on the target, starting from the source checkpoint's actor and
# twin critic (their architecture overrides model.hidden). Everything else as sac.yaml.
defaults:
  - sac
  - _self_

task: halfcheetah/damping/T1
source: null   # a checkpoint; null: the shipped checkpoints/<robot>_source.pt of the task

hydra:
  run:
    dir: runs/finetune/${task}/seed${seed}-${now:%Y%m%d-%H%M%S}
