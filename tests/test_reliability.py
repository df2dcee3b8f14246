"""Runs that say what happened: status, strict JSON, exit codes, NaN caught, bad config refused
with nothing left behind, one folder and one W&B run per run."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
import torch
from test_driver import SAC, TASK, StopAt, sac_run, settings
from test_scripts import ROOT, TINY, read_metrics, run_script

from aptrl_torchrl import load_source, make_env
from aptrl_torchrl.run import Driver, Run, build_sac_loss, make_updater, resume
from aptrl_torchrl.run.liveness import run_status
from aptrl_torchrl.run.run import strict_json


def summary_of(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())  # strict: json.loads has no NaN


def test_summary_is_strict_json_with_a_status(tmp_path):
    assert strict_json({"a": math.nan, "b": [1.0, math.inf], "c": {"d": 2.0}}) == {
        "a": None,
        "b": [1.0, None],
        "c": {"d": 2.0},
    }
    run = sac_run(tmp_path, 0)
    Driver([make_updater([run])], progress_bar=False).train()
    summary = summary_of(tmp_path)
    assert summary["status"] == "completed" and summary["reason"] is None
    text = (tmp_path / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text


class SignalTwice(StopAt):
    """Two SIGTERMs in a row: the second one stops at the next safe point."""

    def update(self) -> None:
        if not self.fired and self.runs[0].frames >= self.frames:
            self.fired = True
            os.kill(os.getpid(), signal.SIGTERM)
            os.kill(os.getpid(), signal.SIGTERM)


def test_a_second_signal_stops_at_once_without_crashing(tmp_path):
    runs = [sac_run(tmp_path / f"seed{s}", s, total_frames=1000) for s in (0, 1)]
    driver = Driver([make_updater(runs)], [SignalTwice(runs, 200)], progress_bar=False)
    results = driver.train()
    assert driver.stop_signal == signal.SIGTERM
    for result in results:
        summary = summary_of(result.folder)
        assert summary["status"] == "interrupted" and "twice" in summary["reason"]
        assert result.interrupted
        assert summary["frames"] == 200  # the last evaluation; no final one after a second signal


class SignalBetweenEvaluations(Driver):
    """Sends itself SIGTERM after the batch that reaches 150 frames (evaluations: every 100)."""

    def step(self) -> None:
        super().step()
        if self.runs[0].frames == 150:
            os.kill(os.getpid(), signal.SIGTERM)


def tracked_sac_run(folder: Path, seed: int, resuming: bool = False) -> Run:
    env = make_env(TASK, seed=seed)
    torch.manual_seed(seed)
    loss, actor = build_sac_loss(env, SAC)
    run_settings = replace(settings(seed, total_frames=300), tracked=("entropy", "alpha"))
    return Run(run_settings, folder, loss, actor, env=env, resuming=resuming)


def test_sigterm_between_evaluations_stops_without_one_and_resumes_exactly(tmp_path):
    """No evaluation at the stop (it would delay it and add a row off the schedule); the
    resume file is written at the stop's batch, loss means included, so the resumed runs
    end with the uninterrupted runs' rows, bit for bit (eager updater)."""
    straight = [tracked_sac_run(tmp_path / "straight" / f"seed{s}", s) for s in (0, 1)]
    Driver([make_updater(straight, fast=False)], progress_bar=False).train()
    folders = [tmp_path / "stopped" / f"seed{s}" for s in (0, 1)]
    resume_file = tmp_path / "stopped" / "resume.pt"
    runs = [tracked_sac_run(folder, s) for s, folder in enumerate(folders)]
    stopped = SignalBetweenEvaluations(
        [make_updater(runs, fast=False)], progress_bar=False, resume_file=resume_file
    )
    for result in stopped.train():
        assert result.interrupted and [row["frames"] for row in result.rows] == [0, 100]
        assert "after a batch" in summary_of(result.folder)["reason"]
    runs = [tracked_sac_run(folder, s, resuming=True) for s, folder in enumerate(folders)]
    again = Driver([make_updater(runs, fast=False)], progress_bar=False, resume_file=resume_file)
    again.load(resume.read(resume_file))
    again.train()
    for seed in (0, 1):
        expected = read_metrics(tmp_path / "straight" / f"seed{seed}")
        got = read_metrics(folders[seed])
        assert (
            [r["frames"] for r in got]
            == [r["frames"] for r in expected]
            == ["0", "100", "200", "300"]
        )
        for row, reference in zip(got, expected, strict=True):
            for key in ("eval_return", "entropy", "alpha"):
                assert row[key] == reference[key], (seed, row["frames"], key)


def test_a_folder_holds_one_run(tmp_path):
    Driver([make_updater([sac_run(tmp_path, 0)])], progress_bar=False).train()
    with pytest.raises(FileExistsError, match="already holds a run"):
        sac_run(tmp_path, 1)


def test_launches_in_the_same_second_get_their_own_folders(tmp_path):
    """The default run folder names end with a unique id (two launches at once)."""
    cmd = [sys.executable, str(ROOT / "trainers" / "sac.py"), *TINY, "collector.total_frames=150"]
    procs = [
        subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    for proc in procs:
        proc.communicate(timeout=300)
        assert proc.returncode == 0
    folders = sorted((tmp_path / "runs" / "sac" / "halfcheetah" / "damping" / "source").iterdir())
    assert len(folders) == 2
    assert all(summary_of(f)["status"] == "completed" for f in folders)


def test_a_nan_loss_fails_the_run_and_keeps_the_last_good_checkpoint(tmp_path):
    done = run_script(
        "sac.py",
        tmp_path,
        "model.hidden=[200,200,200,200]",
        "optim.lr=1000",
        "collector.total_frames=600",
        check=False,
    )
    assert done.returncode != 0
    assert "error: loss_" in done.stderr and "nan" in done.stderr
    summary = summary_of(tmp_path)
    assert summary["status"] == "failed" and "NonFiniteLossError" in summary["reason"]
    actor, info = load_source(tmp_path / "checkpoint.pt")  # finite, or it would be refused
    assert info["metadata"]["frames"] < 600
    assert all(torch.isfinite(v).all() for v in actor.state_dict().values())


@pytest.mark.parametrize(
    "override, message",
    [
        ("collector.total_frames=-100", "total_frames must be > 0"),
        ("eval.episodes=0", "eval episodes must be > 0"),
        ("seeds=[]", "seeds must be null or a non-empty list"),
        ("eval.interval=0", "eval interval must be > 0"),
        ("threads=0", "threads must be >= 1"),
        ("task=halfcheetah/nothing/T1", "Unknown task"),
        ("source=/no/such/checkpoint.pt", "no such checkpoint file"),
        ("loss.advantage=bogus", "advantage must be one of"),
    ],
)
def test_bad_config_is_one_line_and_leaves_no_folder(tmp_path, override, message):
    """In process, as Hydra runs the script: one `error: ` line, the run folder removed."""
    from helpers import launch_in_process

    folder = tmp_path / "runs" / "bad"
    exit_ = launch_in_process("apt", folder, [*TINY, override])
    assert isinstance(exit_, SystemExit), exit_
    text = str(exit_.code)
    assert text.startswith("error: ") and message in text and "\n" not in text, text
    assert not folder.exists()


def test_a_bad_config_launched_exits_with_its_line_and_no_traceback(tmp_path):
    folder = tmp_path / "runs" / "bad"
    done = run_script("apt.py", folder, "loss.advantage=bogus", check=False)
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and "advantage must be one of" in last, done.stderr[-2000:]
    assert "Traceback" not in done.stderr
    assert not folder.exists()


def test_a_source_of_another_robot_leaves_no_folder(tmp_path):
    from helpers import untrained_halfcheetah_checkpoint

    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "cheetah.pt")
    folder = tmp_path / "runs" / "ant"
    done = run_script("apt.py", folder, "task=ant/legs/T1", f"source={source}", check=False)
    assert "error: " in done.stderr and "[27]" in done.stderr
    assert not folder.exists()


def test_each_seed_has_its_own_wandb_run(tmp_path):
    """Two seeds, W&B offline, as a sweep's cell launches them: each seed's own run, named
    <algorithm>-<task>-s<seed>, tagged and grouped, its summary holding the headline numbers
    (read back from the run file) and its curves.png logged as an image."""
    from helpers import wandb_run_facts

    done = run_script(
        "sac.py",
        tmp_path,
        "seeds=[0,1]",
        "wandb.mode=offline",
        "wandb.group=exp/cell",
        "wandb.tags=[experiment:exp,seed_role:selection]",
    )
    assert done.returncode == 0
    runs = [list((tmp_path / f"seed{s}" / "wandb").glob("offline-run-*")) for s in (0, 1)]
    assert [len(r) for r in runs] == [1, 1]
    assert runs[0][0].name != runs[1][0].name
    for seed, (run,) in zip((0, 1), runs, strict=True):
        summary = summary_of(tmp_path / f"seed{seed}")
        assert summary["status"] == "completed"
        facts = wandb_run_facts(next(run.glob("run-*.wandb")))
        assert facts["name"] == f"sac-{summary['task']}-s{seed}"
        assert facts["tags"] == [
            f"task:{summary['task']}",
            "algorithm:sac",
            "experiment:exp",
            "seed_role:selection",
        ]
        assert facts["group"] == "exp/cell"
        assert float(facts["summary"]["final/eval_return"]) == pytest.approx(
            summary["eval_return_end"]
        )
        assert float(facts["summary"]["final/eval_auc"]) == pytest.approx(summary["eval_auc"])
        assert list(run.glob("files/media/images/curves_*.png"))


def metrics_rows(folder: Path) -> list[dict[str, str]]:
    return read_metrics(folder) if (folder / "metrics.csv").exists() else []


def timeless(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    """The rows without wall-clock columns (the only ones a resume may change)."""
    return [
        {k: v for k, v in row.items() if not k.endswith("_s") and "time" not in k} for row in rows
    ]


def test_a_killed_apt_run_resumes_to_the_same_files(tmp_path):
    """APT-RL, two seeds, tau live (two scratch SAC siblings), SIGKILL between evaluations,
    then `resume=<folder>`: every metrics.csv and tau.csv equals the uninterrupted run's, every
    column (the source actor, its critic and temperature, the choice's evidence and the
    siblings all come back from resume.pt), with no row lost or repeated."""
    from helpers import launch_in_process, untrained_halfcheetah_checkpoint

    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "source.pt")
    options = [
        *TINY,
        "collector.total_frames=500",
        "eval.interval=100",
        "seeds=[0,1]",
        "task=halfcheetah/damping/T1",
        f"source={source}",
    ]
    script = [sys.executable, str(ROOT / "trainers" / "apt.py"), *options]
    straight, killed = tmp_path / "straight", tmp_path / "killed"
    process, uninterrupted = (  # side by side, one core each
        subprocess.Popen(
            [*script, f"hydra.run.dir={folder}"],
            cwd=ROOT,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for folder in (killed, straight)
    )
    deadline = time.monotonic() + 240
    while len(metrics_rows(killed / "seed1")) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    process.kill()  # SIGKILL: no handler, no final write
    process.communicate(timeout=60)
    assert uninterrupted.wait(timeout=300) == 0
    assert len(metrics_rows(killed / "seed1")) < 6  # it really stopped early (6 rows at the end)
    killed_summary = summary_of(killed / "seed1")
    assert killed_summary["status"] == "running"  # what it wrote last ...
    assert run_status(killed_summary) == "dead"  # ... and what its marker tells
    # a resumed run continues as launched: other settings refused
    refused = launch_in_process("apt", tmp_path / "refused", [f"resume={killed}", "optim.lr=0.5"])
    assert isinstance(refused, SystemExit) and "optim.lr=0.5 differs from the saved" in str(
        refused.code
    )
    done = subprocess.run(
        [*script[:2], f"resume={killed}"], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-3000:]
    files = [f"seed{s}/{name}" for s in (0, 1) for name in ("metrics.csv", "tau.csv")]
    files += [f"seed{s}/scratch/metrics.csv" for s in (0, 1)]  # the tau siblings
    for name in files:
        expected, got = read_csv(straight / name), read_csv(killed / name)
        assert [float(r["frames"]) for r in expected] == [0, 100, 200, 300, 400, 500], name
        assert timeless(got) == timeless(expected), name
    for seed in (0, 1):
        assert summary_of(killed / f"seed{seed}")["status"] == "completed"


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def test_logger_choice(tmp_path):
    done = run_script("sac.py", tmp_path / "csv", "logger=csv", "wandb.mode=offline")
    assert done.returncode == 0
    assert (tmp_path / "csv" / "logs" / "scalars").is_dir()
    assert not (tmp_path / "csv" / "wandb").exists()
    bad = run_script("sac.py", tmp_path / "bad", "logger=mlflow", check=False)
    assert "error: logger must be one of" in bad.stderr and not (tmp_path / "bad").exists()
