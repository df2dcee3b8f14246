"""Running one job of a sweep: start, resume or only collect it, then return its runs' small
files (`config.yaml`, `metrics.csv`, `summary.json`) for the results folder.

A job's state comes from its run folder: every run completed at the experiment's frame budget
(collect only), a `resume.pt` (resume it, to the budget: a finished run with a smaller budget
is extended), or nothing usable (start afresh). The function runs anywhere the project is
installed (a thread here, a Ray worker elsewhere) and returns the files' bytes, so the results
need no shared file system.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import yaml

from aptrl_torchrl.experiments.grid import Experiment, Job, SimilarityJob

SMALL_FILES = ("config.yaml", "metrics.csv", "summary.json")


@dataclass
class JobOutcome:
    job: Job | SimilarityJob
    state: str  # collected | resumed | started | skipped
    returncode: int
    wall_s: float
    host: str
    files: dict[str, bytes] = field(default_factory=dict)  # results-relative path -> bytes
    log: str = ""
    cpus: int = field(default_factory=lambda: os.cpu_count() or 0)  # of the job's host

    @property
    def ok(self) -> bool:
        expected = (
            1 if isinstance(self.job, SimilarityJob) else len(self.job.seeds) * len(SMALL_FILES)
        )
        return self.returncode == 0 and len(self.files) == expected


def run_complete(folder: Path, frames: int) -> bool:
    """Whether the run in `folder` completed with `frames` as its budget."""
    summary, config = folder / "summary.json", folder / "config.yaml"
    if not (summary.is_file() and config.is_file() and (folder / "metrics.csv").is_file()):
        return False
    status = json.loads(summary.read_text()).get("status")
    budget = (yaml.safe_load(config.read_text()) or {}).get("collector", {}).get("total_frames")
    return status == "completed" and budget == frames


def pending_seeds(experiment: Experiment, results_root: Path) -> dict[tuple[str, str], list[int]]:
    """Each cell's seeds whose results are not complete at the experiment's budget."""
    pending = {}
    for task, name in experiment.cells:
        folder = Path(results_root, experiment.name, task, name)
        pending[(task, name)] = [
            seed
            for seed in experiment.seeds_of(name)
            if not run_complete(folder / f"seed{seed}", experiment.frames)
        ]
    return pending


class JobCommands(Protocol):
    """How a job becomes a command line (the scripts' own keys are the caller's, e.g.
    `trainers/script_support/sweep_commands.HydraCommands`)."""

    def start(self, job: Job, folder: Path) -> list[str]:
        """Train `job` from scratch into `folder`."""

    def resume(self, job: Job, folder: Path) -> list[str]:
        """Continue `job` from `folder`'s resume file, to `job.frames`."""

    def similarity(self, job: SimilarityJob, table: Path) -> list[str]:
        """Measure `job`'s similarity table into `table`."""


def job_command(job: Job, runs_root: Path, commands: JobCommands) -> tuple[str, list[str]]:
    """The job's state and command line, from its run folder under `runs_root`."""
    folder = runs_root / job.folder
    if all(run_complete(runs_root / job.run_folder(s), job.frames) for s in job.seeds):
        return "collected", []
    if (folder / "resume.pt").is_file():
        return "resumed", commands.resume(job, folder)
    if folder.exists():
        shutil.rmtree(folder)
    return "started", commands.start(job, folder)


def pending_similarity(experiment: Experiment, results_root: Path) -> list[SimilarityJob]:
    """The similarity jobs whose table is not in the results yet."""
    return [j for j in experiment.similarity_jobs() if not Path(results_root, j.result).is_file()]


STOP = threading.Event()  # set by a stop request: no job starts any more
RUNNING: set[subprocess.Popen] = set()  # the job processes of this process


def request_stop(signum: int | None = None) -> None:
    """Start no further job; pass `signum` on to the running jobs' processes (they stop after
    their current batch and keep a `resume.pt`), unless they got it already (None)."""
    STOP.set()
    if signum is not None:
        for process in list(RUNNING):
            process.send_signal(signum)


def _call(command: list[str], log_path: Path, repo: str) -> tuple[int, str]:
    """Run `command` in `repo`, appending its output to `log_path`; (exit code, log tail).
    An interrupt of this thread (a cancelled Ray task) reaches the process as SIGINT, and the
    call still waits for it to save and exit."""
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with log_path.open("a") as out:
        out.write(f"$ {' '.join(command)}\n")
        out.flush()
        process = subprocess.Popen(command, cwd=repo, stdout=out, stderr=subprocess.STDOUT)
        RUNNING.add(process)
        try:
            while True:
                try:
                    returncode = process.wait()
                    break
                except KeyboardInterrupt:
                    process.send_signal(signal.SIGINT)
        finally:
            RUNNING.discard(process)
    return returncode, "".join(log_path.read_text().splitlines(keepends=True)[-20:])


def execute_similarity(
    job: SimilarityJob, runs_root: str, repo: str, commands: JobCommands
) -> JobOutcome:
    table = Path(runs_root, job.result)
    start = time.monotonic()
    command = commands.similarity(job, table)
    returncode, log = _call(command, table.with_suffix(".log"), repo)
    files = {str(job.result): table.read_bytes()} if returncode == 0 and table.is_file() else {}
    wall = time.monotonic() - start
    return JobOutcome(job, "started", returncode, wall, socket.gethostname(), files, log)


def execute(
    job: Job | SimilarityJob, runs_root: str, repo: str, commands: JobCommands
) -> JobOutcome:
    """Bring `job` to completion (or as far as it gets) and return its outcome and files;
    after a stop request, return at once (state `skipped`)."""
    if STOP.is_set():
        return JobOutcome(job, "skipped", 0, 0.0, socket.gethostname())
    if isinstance(job, SimilarityJob):
        return execute_similarity(job, runs_root, repo, commands)
    folder = Path(runs_root, job.folder)
    state, command = job_command(job, Path(runs_root), commands)
    start, returncode, log = time.monotonic(), 0, ""
    if command:
        returncode, log = _call(command, folder.parent / f"{folder.name}.log", repo)
    files = {}
    for seed in job.seeds:
        run = Path(runs_root, job.run_folder(seed))
        if run_complete(run, job.frames):
            for name in SMALL_FILES:
                files[str(job.result_folder(seed) / name)] = (run / name).read_bytes()
    return JobOutcome(
        job, state, returncode, time.monotonic() - start, socket.gethostname(), files, log
    )


def write_files(files: dict[str, bytes], results_root: Path) -> None:
    for relative, data in files.items():
        path = Path(results_root, relative)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
