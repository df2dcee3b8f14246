# SAC from scratch on one task: the shared settings of off_policy.yaml.
# `preset=authors` switches to the authors' public-code choices.
defaults:
  - off_policy
  - _self_
  - preset: null
  - tasks: null      # a task family file: tasks=hopper_mass (trainers/config/tasks/)
