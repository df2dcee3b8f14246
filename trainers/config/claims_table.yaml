# The paper's claims on each robot side by side (aptrl_torchrl/analysis/robots_table.py).
defaults:
  - _self_
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

results_root: results   # the folder of the experiments' results (results/<experiment>)

hydra:
  run:
    dir: .
  output_subdir: null
