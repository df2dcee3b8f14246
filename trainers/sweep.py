"""Run an experiment's grid: `python trainers/sweep.py experiment=halfcheetah_slice1`.

Jobs run as processes on this machine (`workers` at once) or as Ray tasks
(`launcher=ray`, `ray.address=auto` on a cluster). Completed runs are skipped and interrupted
ones resumed, so the same command continues a stopped sweep. `dry_run=true` lists the jobs.
Results: <results_root>/<experiment>/<task>/<algorithm>/seed<k>/ and a jobs.csv log.
"""

from __future__ import annotations

import csv
import functools
import os
import signal
import sys
import time
from pathlib import Path

import hydra
from omegaconf import DictConfig, OmegaConf
from script_support import sweep_commands
from script_support.cli import exit_on_help, script
from script_support.sweep_commands import HydraCommands
from script_support.typed_settings import ConfigError
from tqdm import tqdm

from aptrl_torchrl.experiments import (
    Experiment,
    JobOutcome,
    execute,
    pending_seeds,
    pending_similarity,
    run_local,
    run_ray,
    write_files,
)
from aptrl_torchrl.experiments.jobs import STOP, request_stop
from aptrl_torchrl.run.metrics import source_commit

REPO = Path(__file__).resolve().parent.parent
EXPERIMENTS = REPO / "trainers" / "config" / "experiment"


def load_experiment(cfg: DictConfig) -> Experiment:
    if cfg.get("experiment") is None:
        names = ", ".join(sorted(p.stem for p in EXPERIMENTS.glob("*.yaml")))
        raise ConfigError(f"experiment=<name> is required, one of: {names}.")
    experiment = Experiment.from_dict(OmegaConf.to_container(cfg.experiment, resolve=True))
    cells = experiment.cells
    for option, index, known, what in (
        ("only", 1, set(experiment.algorithms), "algorithms"),
        ("only_tasks", 0, {task for task, _ in experiment.cells}, "tasks of the grid"),
    ):
        chosen = cfg.get(option)
        if chosen:
            unknown = set(chosen) - known
            if unknown:
                raise ConfigError(f"{option} names unknown {what} {sorted(unknown)}.")
            cells = tuple(cell for cell in cells if cell[index] in chosen)
    return Experiment(**{**experiment.__dict__, "cells": cells})


JOB_COLUMNS = (
    "finished",
    "task",
    "algorithm",
    "seeds",
    "state",
    "returncode",
    "wall_s",
    "host",
    "cpus",
    "commit",
)


def record(outcome: JobOutcome, path: Path) -> None:
    """One line per finished job in `jobs.csv`: when, what, how, how long, where, and the
    commit it ran at (`run_commit`; a file from before the commit column gets it, empty for its
    rows)."""
    if path.exists():
        with path.open(newline="") as f:
            rows = list(csv.reader(f))
        if rows and tuple(rows[0]) != JOB_COLUMNS:
            with path.open("w", newline="") as f:
                csv.writer(f).writerows(
                    [list(JOB_COLUMNS)] + [r + [""] * (len(JOB_COLUMNS) - len(r)) for r in rows[1:]]
                )
    new = not path.exists()
    with path.open("a", newline="") as f:
        writer = csv.writer(f)
        if new:
            writer.writerow(JOB_COLUMNS)
        job = outcome.job
        writer.writerow(
            [
                time.strftime("%Y-%m-%dT%H:%M:%S"),
                job.task,
                job.cell,
                " ".join(map(str, job.seeds)),
                outcome.state,
                outcome.returncode,
                f"{outcome.wall_s:.1f}",
                outcome.host,
                outcome.cpus,
                run_commit(outcome) or source_commit() or "",
            ]
        )


def run_commit(outcome: JobOutcome) -> str | None:
    """The commit the job's runs recorded in their `config.yaml` at their start (the sweep's
    checkout may have moved on since), None where no run wrote one (a similarity table)."""
    commits = {
        line.split(":", 1)[1].strip()
        for name, data in outcome.files.items()
        if name.endswith("config.yaml")
        for line in data.decode().splitlines()
        if line.startswith("commit:")
    }
    return ",".join(sorted(commits)) if commits else None


@hydra.main(config_path="config", config_name="sweep", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    if cfg.launcher not in ("local", "ray"):
        raise ConfigError(f"launcher must be local or ray, got {cfg.launcher!r}.")
    if int(cfg.threads) < 1:
        raise ConfigError(f"threads must be >= 1, got {cfg.threads}.")
    experiment = load_experiment(cfg)
    results_root = Path(hydra.utils.to_absolute_path(cfg.results_root))
    runs_root = Path(hydra.utils.to_absolute_path(cfg.runs_root))
    threads = int(cfg.threads)
    role = experiment.extra.get("seeds_role")
    tags = [f"experiment:{experiment.name}", *([f"seed_role:{role}"] if role else [])]
    overrides = (*experiment.overrides, f"threads={threads}", f"wandb.tags=[{','.join(tags)}]")
    experiment = Experiment(**{**experiment.__dict__, "overrides": overrides})
    pending = pending_seeds(experiment, results_root)
    # the similarity tables first: a few minutes each, and claims 3 and 4 need them
    jobs = [*pending_similarity(experiment, results_root), *experiment.jobs(pending)]
    done = sum(
        len(experiment.seeds_of(name)) - len(pending[task, name]) for task, name in experiment.cells
    )
    print(
        f"{experiment.name}: {len(experiment.cells)} cells, {done} runs done, "
        f"{len(jobs)} jobs to run ({sum(len(j.seeds) for j in jobs)} runs and similarity tables)."
    )
    commands = HydraCommands(sys.executable)
    if cfg.dry_run:
        for job in jobs:
            print(f"  {job.name}: python {commands.describe(job)}")
        return
    folder = results_root / experiment.name
    folder.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(cfg.experiment, folder / "experiment.yaml")  # what the report calls planned
    if not jobs:
        return
    run_job = functools.partial(
        execute, runs_root=str(runs_root), repo=str(REPO), commands=commands
    )
    if cfg.launcher == "local":
        workers = cfg.workers or max(1, (os.cpu_count() or 1) // threads)
        outcomes = run_local(jobs, run_job, int(workers))
    else:
        from ray import cloudpickle  # Ray's workers get the command builder's code with the job

        cloudpickle.register_pickle_by_value(sweep_commands)
        outcomes = run_ray(jobs, run_job, cfg.ray.address, cfg.ray.num_cpus, threads)
    # Ctrl-C reaches the jobs through the terminal; a SIGTERM to this process is passed on
    signal.signal(signal.SIGINT, lambda *_: request_stop())
    signal.signal(signal.SIGTERM, lambda signum, _: request_stop(signum))
    failed = []
    with tqdm(total=len(jobs), desc=experiment.name, unit="job") as bar:
        for outcome in outcomes:
            if outcome.state == "skipped":
                bar.update()
                continue
            write_files(outcome.files, results_root)
            record(outcome, folder / "jobs.csv")
            status = "ok" if outcome.ok else f"FAILED (exit {outcome.returncode})"
            if not outcome.ok and STOP.is_set():
                status = f"stopped (exit {outcome.returncode}), resumable"
            bar.write(f"{outcome.job.name}: {outcome.state}, {status}, {outcome.wall_s:.0f} s")
            if not outcome.ok and not STOP.is_set():
                failed.append(outcome)
                bar.write(outcome.log)
            bar.update()
    if STOP.is_set():
        raise SystemExit(f"Stopped; run the same command to continue ({len(failed)} failed).")
    if failed:
        raise SystemExit(f"error: {len(failed)} of {len(jobs)} jobs failed (logs in {runs_root}).")


if __name__ == "__main__":
    exit_on_help("sweep", __doc__)
    main()
