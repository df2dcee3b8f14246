# The documentation's generated pages (trainers/docs_pages.py).
defaults:
  - _self_
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

check: false            # true: write nothing, exit 1 if a committed page differs from what
                        # the configs and results/ generate

hydra:
  run:
    dir: .
  output_subdir: null
