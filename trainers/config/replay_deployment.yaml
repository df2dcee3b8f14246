# Deployment rules replayed on a finished APT-RL cell's logged evaluations.
defaults:
  - _self_
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

folder: null       # required: results/<experiment>/<task>/<algorithm> (also the first argument)

hydra:
  run:
    dir: .
  output_subdir: null
