"""The sweep's command lines: how a job of `aptrl_torchrl.experiments` becomes a call of one of
the trainers' Hydra scripts. The only place that knows those scripts' keys (`task`, `seed`,
`seeds`, `collector.total_frames`, `wandb.group`, `resume`, `hydra.run.dir`, `csv`, `plot`);
the library's jobs hold plain data and call `JobCommands`' methods."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from aptrl_torchrl.experiments.grid import Job, SimilarityJob, merge_overrides


def script_arguments(job: Job) -> list[str]:
    """The script and its overrides for `job` (no run folder, no `resume`)."""
    seeds = (
        [f"seed={job.seeds[0]}"]
        if len(job.seeds) == 1
        else ["seeds=[" + ",".join(map(str, job.seeds)) + "]"]
    )
    frames = [f"collector.total_frames={job.frames}"]
    group = [f"wandb.group={job.experiment}/{job.task}/{job.algorithm.name}"]  # W&B: one per cell
    return [
        f"trainers/{job.algorithm.script}.py",
        f"task={job.task}",
        *seeds,
        *merge_overrides(frames + group, job.overrides, job.algorithm.overrides),
    ]


@dataclass(frozen=True)
class HydraCommands:
    """`aptrl_torchrl.experiments.JobCommands` for the scripts of `trainers/`, run by `python`
    from the repository root."""

    python: str

    def start(self, job: Job, folder: Path) -> list[str]:
        return [self.python, *script_arguments(job), f"hydra.run.dir={folder}"]

    def resume(self, job: Job, folder: Path) -> list[str]:
        return [
            self.python,
            f"trainers/{job.algorithm.script}.py",
            f"resume={folder}",
            f"collector.total_frames={job.frames}",
            f"hydra.run.dir={folder / '.launch'}",
        ]

    def similarity(self, job: SimilarityJob, table: Path) -> list[str]:
        return [
            self.python,
            "trainers/similarity.py",
            f"family={job.family}",
            f"seed={job.seed}",
            *job.overrides,
            f"csv={table}",
            f"plot={table.with_suffix('.png')}",
        ]

    def describe(self, job: Job | SimilarityJob) -> str:
        """The job's command line as `dry_run=true` lists it."""
        if isinstance(job, SimilarityJob):
            return " ".join(self.similarity(job, Path(job.result))[1:-2])
        return " ".join(script_arguments(job))
