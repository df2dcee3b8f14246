"""What a run records: `metrics.csv` (one row per evaluation), loss means, and its summary."""

from __future__ import annotations

import csv
import functools
import math
import subprocess
from collections.abc import Iterable
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
from tensordict import TensorDictBase

from ..analysis.measures import Curve, area_under_curve


class MetricsTable:
    """Append-only CSV table (`metrics.csv`, `tau.csv`); the header is fixed by the first row."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._fields: list[str] | None = None
        if self.path.exists():
            with self.path.open() as f:
                self._fields = next(csv.reader(f), None)

    def append(self, row: dict[str, Any]) -> None:
        new = self._fields is None
        if new:
            self._fields = list(row)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self._fields, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)

    def rows(self) -> list[dict[str, float]]:
        if not self.path.exists():
            return []
        with self.path.open() as f:
            return [{k: float(v) for k, v in r.items() if v != ""} for r in csv.DictReader(f)]


class LossMeans:
    """Running means of scalar loss outputs between two reads of `pop()`."""

    def __init__(self) -> None:
        self._sums: dict[str, float] = {}
        self._count = 0

    def add(self, losses: TensorDictBase) -> None:
        for key, value in losses.items():
            if value.numel() == 1 or value.dim() <= 1:
                self._sums[key] = self._sums.get(key, 0.0) + value.float().mean().item()
        self._count += 1

    def state_dict(self) -> dict[str, Any]:
        return {"sums": dict(self._sums), "count": self._count}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._sums, self._count = dict(state["sums"]), int(state["count"])

    def pop(self, keys: Iterable[str] | None = None) -> dict[str, float]:
        """The means since the last call (NaN for `keys` that no update produced)."""
        count = self._count or float("nan")
        keys = list(self._sums) if keys is None else list(keys)
        out = {k: self._sums.get(k, math.nan) / count for k in keys}
        self._sums, self._count = {}, 0
        return out


# the packages whose versions change a run's numbers (MuJoCo's physics changes Ant's falls)
VERSIONED = ("torch", "torchrl", "tensordict", "gymnasium", "mujoco")


def package_versions() -> dict[str, str | None]:
    """The installed versions of `VERSIONED` (None: not installed)."""
    versions: dict[str, str | None] = {}
    for name in VERSIONED:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


@functools.cache
def source_commit() -> str | None:
    """The git commit of the code that runs (`<hash>+dirty` with uncommitted changes to
    tracked files outside `results/`, where sweeps write), None outside a git checkout: what
    reproduces a run (check it out)."""
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no", "--"]
            + [".", ":!results"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("+dirty" if status else "")


def summarize(
    rows: list[dict[str, float]],
    wall: float,
    algorithm: str,
    task: str,
    seed: int,
    tracked: Iterable[str] = (),
) -> dict[str, Any]:
    """A run's summary from its eval rows: first, last and best return, the source's return
    (APT-RL), the tracked scalars' means."""
    first, last = rows[0], rows[-1]
    summary: dict[str, Any] = {
        "algorithm": algorithm,
        "task": task,
        "seed": seed,
        "frames": int(last["frames"]),
        "updates": int(last["updates"]),
        "eval_return_start": first["eval_return"],
        "eval_return_end": last["eval_return"],
        "eval_return_best": max(r["eval_return"] for r in rows),
        "eval_auc": area_under_curve(
            Curve(np.array([r["frames"] for r in rows]), np.array([r["eval_return"] for r in rows]))
        ),
        "wall_time_s": wall,
        "versions": package_versions(),
    }
    if "target_eval_return" in last:  # APT-RL: the target actor, and what was deployed
        summary["target_eval_return_end"] = last["target_eval_return"]
        deployed = "target"
        if last.get("deployed_source"):
            index = int(last.get("deployed_source_index", 0))
            deployed = "source" if index == 0 else f"source{index}"
        summary["deployed_end"] = deployed
        acted = [
            r["source_acted"] for r in rows[1:] if math.isfinite(r.get("source_acted", math.nan))
        ]
        if acted:  # the share of training frames the sources played, mean over evaluations
            summary["source_acted_share"] = sum(acted) / len(acted)
    sources = [key for key in last if key.startswith("source") and key.endswith("_eval_return")]
    for key in sources:  # erosion of APT-RL's sources shows here (several: the leading one's
        name = key.removesuffix("_eval_return")  # `source_eval_return`, and each source's)
        summary[f"{name}_eval_return_start"] = first[key]
        summary[f"{name}_eval_return_end"] = last[key]
        summary[f"{name}_eval_return_min"] = min(r[key] for r in rows)
    for key in tracked:
        values = [r[key] for r in rows if key in r and math.isfinite(r[key])]
        if values:
            summary[f"mean_{key}"] = sum(values) / len(values)
    return summary


# a finished run's headline numbers, as its W&B summary shows them (`FanOutLogger.log_final`)
FINAL_METRICS = {
    "final/eval_return": "eval_return_end",  # the deployed policy's last evaluation
    "final/eval_auc": "eval_auc",
    "final/tau_auc": "tau_auc",
    "final/source_acted_share": "source_acted_share",
}


def final_metrics(summary: dict[str, Any]) -> dict[str, float]:
    """`FINAL_METRICS` of a run's summary, those it has and that are finite."""
    values = {name: summary.get(key) for name, key in FINAL_METRICS.items()}
    return {
        name: float(v)
        for name, v in values.items()
        if isinstance(v, (int, float)) and math.isfinite(v)
    }


def format_summary(summary: dict[str, Any]) -> str:
    width = max(len(k) for k in summary)
    lines = []
    for key, value in summary.items():
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        lines.append(f"  {key:<{width}}  {text}")
    return "\n".join(lines)
