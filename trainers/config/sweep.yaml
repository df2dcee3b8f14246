# A sweep: every job of an experiment (trainers/config/experiment/<name>.yaml: algorithms x
# tasks x seeds), each job one script process whose seeds train as one fused ensemble.
# Finished runs are skipped, interrupted ones resumed: stop a sweep any time and run the same
# command again. Each finished run's config.yaml, metrics.csv and summary.json are copied to
# <results_root>/<experiment>/<task>/<algorithm>/seed<k>/.
defaults:
  - _self_
  - experiment: null      # required: experiment=<name>
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

launcher: local           # local (processes on this machine) | ray (Ray tasks)
workers: null             # local: jobs at once; null: CPU count // threads
threads: 1                # torch threads per job (the CPUs a Ray task reserves)
ray:
  address: null           # null: start a local Ray instance; auto | ray://host:port: a cluster
  num_cpus: null          # the local instance's CPUs (null: all of this machine's)
runs_root: runs/sweeps    # run folders (checkpoints, resume.pt): never committed
results_root: results     # the small files, committed
dry_run: false            # list the jobs and their state; run nothing
only: null                # a list of algorithm names: run only their cells
only_tasks: null          # a list of task names: run only their cells (with `only`: both)

hydra:
  run:
    dir: .
  output_subdir: null
