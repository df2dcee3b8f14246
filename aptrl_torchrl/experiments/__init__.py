"""Experiments at scale: an experiment's grid of jobs, running them here or through Ray, and
collecting their small result files."""

from aptrl_torchrl.experiments.grid import (
    Algorithm,
    Experiment,
    Job,
    SimilarityJob,
    merge_overrides,
)
from aptrl_torchrl.experiments.jobs import (
    JobCommands,
    JobOutcome,
    execute,
    pending_seeds,
    pending_similarity,
    run_complete,
    write_files,
)
from aptrl_torchrl.experiments.launchers import run_local, run_ray

__all__ = [
    "Algorithm",
    "Experiment",
    "Job",
    "JobCommands",
    "JobOutcome",
    "execute",
    "SimilarityJob",
    "merge_overrides",
    "pending_seeds",
    "pending_similarity",
    "run_complete",
    "run_local",
    "run_ray",
    "write_files",
]
