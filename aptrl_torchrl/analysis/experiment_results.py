"""An experiment's results folder as tables: `<root>/<task>/<algorithm>/seed<k>/` holding each
run's `metrics.csv` (one row per evaluation) and `summary.json`, as `trainers/sweep.py`
writes them."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from aptrl_torchrl.analysis.measures import Curve, area_under_curve
from aptrl_torchrl.run.liveness import run_status
from aptrl_torchrl.run_layout import seed_of_folder


@dataclass
class ExperimentResults:
    root: Path
    curves: pd.DataFrame  # task, algorithm, seed, frames, eval_return, [source_eval_return,
    # beta, q_gap, entropy_gap = alpha * log_prob_gap, ...: the tracked diagnostics]
    runs: pd.DataFrame  # task, algorithm, seed, frames, final, auc, auc_after_frame0,
    # wall_time_s, status,
    # config_task (the registered task name the run trained on)

    @classmethod
    def load(cls, root: str | Path) -> ExperimentResults:
        root = Path(root)
        curves, runs = [], []
        for metrics in sorted(root.rglob("seed*/metrics.csv")):
            run = metrics.parent
            algorithm, task = run.parent.name, run.parent.parent.relative_to(root).as_posix()
            seed = seed_of_folder(run.name)
            if seed is None:  # e.g. a sweep's `seeds<a>_<b>` job folder
                continue
            table = pd.read_csv(metrics)
            if table.empty:
                continue
            if {"alpha", "log_prob_gap"} <= set(table.columns):  # A_S - A_T's entropy part
                table["entropy_gap"] = table["alpha"] * table["log_prob_gap"]
            table.insert(0, "seed", seed)
            table.insert(0, "algorithm", algorithm)
            table.insert(0, "task", task)
            curves.append(table)
            summary = json.loads((run / "summary.json").read_text())
            config = run / "config.yaml"
            config_task = (
                yaml.safe_load(config.read_text()).get("task") if config.exists() else None
            )
            curve = Curve(table["frames"].to_numpy(), table["eval_return"].to_numpy())
            runs.append(
                {
                    "task": task,
                    "algorithm": algorithm,
                    "seed": seed,
                    "frames": int(table["frames"].iloc[-1]),
                    "final": float(curve.returns[-1]),
                    "auc": area_under_curve(curve),
                    # without the frame-0 evaluation (its policy is chosen before any frame)
                    "auc_after_frame0": area_under_curve(curve.after(0))
                    if (curve.frames > 0).any()
                    else float("nan"),
                    "wall_time_s": summary.get("wall_time_s"),
                    "status": run_status(summary),  # "dead": killed while running
                    "config_task": config_task or task,
                }
            )
        if not runs:
            raise FileNotFoundError(f"no <task>/<algorithm>/seed<k>/metrics.csv under {root}.")
        return cls(root, pd.concat(curves, ignore_index=True), pd.DataFrame(runs))

    @property
    def tasks(self) -> list[str]:
        return sorted(self.runs["task"].unique())

    def algorithms(self, task: str | None = None) -> list[str]:
        runs = self.runs if task is None else self.runs[self.runs["task"] == task]
        return list(dict.fromkeys(runs["algorithm"]))

    def seeds(self, task: str, algorithm: str) -> list[int]:
        cell = self.runs[(self.runs["task"] == task) & (self.runs["algorithm"] == algorithm)]
        return sorted(cell["seed"])

    def scores(self, measure: str, algorithm: str, tasks: list[str]) -> np.ndarray:
        """(runs, tasks) of `measure` (final or auc), seeds in order; a deterministic cell with
        one run (zero-shot) is repeated to the others' run count."""
        columns = []
        for task in tasks:
            cell = self.runs[(self.runs["task"] == task) & (self.runs["algorithm"] == algorithm)]
            columns.append(cell.sort_values("seed")[measure].to_numpy(dtype=float))
        runs = max(len(c) for c in columns)
        return np.stack([np.resize(c, runs) if len(c) == 1 else c for c in columns], axis=1)

    def curve_matrix(
        self, task: str, algorithm: str, column: str = "eval_return"
    ) -> tuple[np.ndarray, np.ndarray]:
        """(frames, (runs, points)) of `column` on the frames every run of the cell has."""
        if column not in self.curves:
            return np.empty(0), np.empty((0, 0))
        cell = self.curves[(self.curves["task"] == task) & (self.curves["algorithm"] == algorithm)]
        pivot = cell.pivot_table(index="seed", columns="frames", values=column).dropna(axis=1)
        return pivot.columns.to_numpy(dtype=float), pivot.to_numpy(dtype=float)
