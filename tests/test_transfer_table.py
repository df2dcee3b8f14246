"""`trainers/transfer_table.py` on hand-made results: known returns give known taus."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def write_run(folder: Path, returns: list[float], source: list[float] | None = None) -> None:
    folder.mkdir(parents=True)
    fields = ["frames", "updates", "eval_return"] + (["source_eval_return"] if source else [])
    with (folder / "metrics.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(fields)
        for i, value in enumerate(returns):
            updates = max(0, i * 1000 - 1950)
            writer.writerow([i * 1000, updates, value] + ([source[i]] if source else []))


def test_table_gives_differences_of_means_and_source_returns(tmp_path):
    task = tmp_path / "damping" / "T9"
    write_run(task / "sac" / "seed0", [0, 100, 200, 300])
    write_run(task / "sac" / "seed1", [0, 100, 200, 500])
    write_run(task / "apt" / "seed0", [0, 300, 600, 900], source=[50, 40, 30, 20])
    write_run(task / "apt" / "seed1", [0, 300, 600, 1100], source=[50, 60, 70, 80])
    done = subprocess.run(
        [sys.executable, str(ROOT / "trainers" / "transfer_table.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    line = next(row for row in done.stdout.splitlines() if row.startswith("| apt |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[3] == "1000 ± 141"  # final return
    assert cells[4].startswith("+600 [")  # tau_return: 1000 - 400
    # AUC per frame (trapezoids over 3000 frames): apt 450 and 483.3, sac 150 and 183.3
    assert cells[5].startswith("+300 [")
    assert cells[6] == "50 ± 42"  # the source at the first eval with >= 1000 updates (3000 frames)
    assert (tmp_path / "damping_T9.png").stat().st_size > 0
