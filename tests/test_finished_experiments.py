"""The finished experiments stay reproducible: every job in a `results/<experiment>/jobs.csv`
names the commit it ran at, and that commit is in this repository's history, so checking it
out reproduces the cell (results/README.md); every finished cell has its jobs there."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FINISHED = sorted(p.parent.name for p in (ROOT / "results").glob("*/jobs.csv"))


def history() -> set[str]:
    """Every commit reachable from HEAD (skips where this is no git checkout)."""
    try:
        out = subprocess.run(
            ["git", "-C", str(ROOT), "rev-list", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            timeout=30,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        pytest.skip("not a git checkout: the commits cannot be looked up")
    return set(out.split())


def test_every_finished_job_names_a_commit_of_this_history():
    known = history()
    missing = []
    for name in FINISHED:
        with open(ROOT / "results" / name / "jobs.csv") as f:
            for row in csv.DictReader(f):
                commit = (row.get("commit") or "").removesuffix("+dirty")
                if commit not in known:
                    missing.append(f"{name}: {row['task']} {row['algorithm']} {commit!r}")
    assert FINISHED and not missing, "\n".join(missing)


def cells(results: Path) -> dict[tuple[str, str], bytes]:
    """Each cell of a results folder, (task, algorithm): its seeds' metrics.csv, joined."""
    folders = {p.parent.parent for p in results.glob("**/seed*/metrics.csv")}
    return {
        (str(folder.parent.relative_to(results)), folder.name): b"".join(
            p.read_bytes() for p in sorted(folder.glob("seed*/metrics.csv"))
        )
        for folder in folders
    }


def jobs(results: Path) -> set[tuple[str, str]]:
    with open(results / "jobs.csv") as f:
        return {(row["task"], row["algorithm"]) for row in csv.DictReader(f)}


def test_each_finished_cell_ran_as_a_job_here_or_is_a_copy_of_one():
    """A cell without a job of its own experiment (a baseline copied in) is byte for byte a
    cell that ran as a job of another."""
    ran: dict[bytes, str] = {}
    for name in FINISHED:
        results = ROOT / "results" / name
        own = jobs(results)
        for cell, data in cells(results).items():
            if cell in own:
                ran[data] = f"{name}/{cell[0]}/{cell[1]}"
    orphans = [
        f"{name}: {cell}"
        for name in FINISHED
        for cell, data in cells(ROOT / "results" / name).items()
        if cell not in jobs(ROOT / "results" / name) and data not in ran
    ]
    assert not orphans, "\n".join(orphans)
