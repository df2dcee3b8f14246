"""Our APT-RL minus SAC over frame windows, beside the authors' logs, on hand-made runs."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from aptrl_torchrl.analysis.authors_logs import (
    AUTHORS_APT_MINUS_SAC,
    authors_log_section,
    window_gap,
    window_means,
)
from aptrl_torchrl.analysis.experiment_results import ExperimentResults

TASK = "halfcheetah/damping/T1"
FRAMES = list(range(0, 35_000, 5_000))  # 0, 5k, ..., 30k


def write_run(folder: Path, returns: list[float]) -> None:
    folder.mkdir(parents=True)
    with (folder / "metrics.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["frames", "eval_return"])
        writer.writerows(zip(FRAMES, returns, strict=True))
    (folder / "summary.json").write_text(json.dumps({"status": "completed"}))
    (folder / "config.yaml").write_text(f"task: {TASK}\n")


@pytest.fixture
def results(tmp_path) -> ExperimentResults:
    """SAC returns frames / 10 with every seed alike (so every bootstrap resample of the
    difference is its point); apt 100 more at every evaluation from 10k frames on and 1000
    less before (outside the window)."""
    for seed in range(5):
        sac = [f / 10 for f in FRAMES]
        apt = [r + (100 if f >= 10_000 else -1000) for f, r in zip(FRAMES, sac, strict=True)]
        write_run(tmp_path / TASK / "sac" / f"seed{seed}", sac)
        write_run(tmp_path / TASK / "apt" / f"seed{seed}", apt)
    return ExperimentResults.load(tmp_path)


def test_window_means_average_only_the_evaluations_inside_the_window(results):
    means = window_means(results, TASK, "sac", (10_000, 30_000))  # 10k..30k: mean 2000
    assert means.tolist() == pytest.approx([2000.0] * 5)
    assert window_means(results, TASK, "sac", (10_000, 100_000)) is None  # runs end at 30k
    assert window_means(results, TASK, "apt_authors", (10_000, 30_000)) is None
    gap = window_gap(results, TASK, "apt", (10_000, 30_000))
    assert (gap.point, gap.low, gap.high) == pytest.approx((100.0, 100.0, 100.0))


def test_the_report_table_sets_ours_beside_the_authors_value(results):
    lines = authors_log_section(results)
    theirs = AUTHORS_APT_MINUS_SAC[TASK][(10_000, 30_000)]
    assert f"| {TASK} | 10k-30k | 100 [100, 100] (opposite sign) | – | {theirs:+.0f} |" in lines
    assert not any("10k-100k" in line for line in lines)  # not reached: no row
    assert authors_log_section(results, windows=[(10_000, 100_000)]) == []
