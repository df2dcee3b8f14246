"""`trainers/sac.py` and `trainers/apt.py` end to end on a few hundred frames."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from aptrl_torchrl import load_source

ROOT = Path(__file__).resolve().parents[1]
TINY = [
    "model.hidden=[32,32]", "collector.total_frames=300", "collector.init_random_frames=100",
    "eval.interval=150", "eval.episodes=1", "progress_bar=false", "wandb.mode=disabled",
]


def run_script(name: str, run_dir: Path, *overrides: str) -> str:
    cmd = [sys.executable, str(ROOT / "trainers" / name), *TINY, f"hydra.run.dir={run_dir}",
           *overrides]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


def read_metrics(run_dir: Path) -> list[dict[str, str]]:
    with (run_dir / "metrics.csv").open() as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def sac_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("sac")
    stdout = run_script("sac.py", run_dir, "task=halfcheetah/damping/source")
    return run_dir, stdout


def test_sac_writes_a_run_folder(sac_run):
    run_dir, stdout = sac_run
    assert (run_dir / "config.yaml").is_file()
    rows = read_metrics(run_dir)
    assert [int(r["frames"]) for r in rows] == [0, 150, 300]
    # 50 updates per 50-frame batch, from the batch that completes the 100 warm-up frames on
    assert int(rows[-1]["updates"]) == 250
    actor, info = load_source(run_dir / "checkpoint.pt")
    assert info["task"] == "halfcheetah/damping/source"
    assert info["metadata"]["frames"] == 300
    assert "eval_return_end" in stdout


@pytest.mark.parametrize(
    "options",
    [[], ["loss.beta=0.5", "loss.advantage=q", "loss.beta_reduction=sample"],
     ["loss.source_critic=own", "loss.sync_source=true"], ["preset=authors"]],
    ids=["default", "fixed-beta", "own-critic", "authors"],
)
def test_apt_runs_from_a_source_checkpoint(sac_run, tmp_path, options):
    run_dir, _ = sac_run
    if "preset=authors" in options:
        options = [*options, "collector.init_random_frames=100"]
    stdout = run_script("apt.py", tmp_path, f"source={run_dir / 'checkpoint.pt'}", *options)
    rows = read_metrics(tmp_path)
    assert int(rows[-1]["frames"]) == 300
    assert float(rows[-1]["beta"]) > 0
    assert "mean_beta" in stdout


def test_apt_refuses_a_mismatched_source(tmp_path):
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    cmd = [sys.executable, str(ROOT / "trainers" / "apt.py"), *TINY, f"source={bad}",
           f"hydra.run.dir={tmp_path / 'run'}"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
