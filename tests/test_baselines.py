"""Fine-tuning and zero-shot baselines start from, and keep, the source's weights."""

from __future__ import annotations

import csv
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from helpers import untrained_halfcheetah_checkpoint

from aptrl_torchrl import load_source, make_env
from aptrl_torchrl.checkpoint import read_checkpoint
from aptrl_torchrl.run import SACSettings, build_source_sac_loss

ROOT = Path(__file__).resolve().parents[1]
TASK = "halfcheetah/damping/T2"


@pytest.fixture(scope="module")
def source(tmp_path_factory) -> Path:
    return untrained_halfcheetah_checkpoint(tmp_path_factory.mktemp("source") / "checkpoint.pt")[0]


def test_finetuning_starts_from_exactly_the_source_weights(source):
    env = make_env(TASK)
    loss, actor = build_source_sac_loss(env, source, SACSettings())
    payload = read_checkpoint(source)
    for key, value in payload["actor"].items():
        torch.testing.assert_close(actor.state_dict()[key], value, rtol=0, atol=0)
    for key, value in loss.qvalue_network_params.items(True, True):
        stored = payload["qvalue"][".".join(key)]
        torch.testing.assert_close(value.data, stored, rtol=0, atol=0)
        target = loss._modules["target_qvalue_network_params"][key]  # before any updater
        torch.testing.assert_close(target, stored, rtol=0, atol=0)


def run(script: str, run_dir: Path, source: Path):
    cmd = [
        sys.executable,
        str(ROOT / "trainers" / script),
        f"task={TASK}",
        f"source={source}",
        "collector.total_frames=200",
        "eval.interval=100",
        "eval.episodes=2",
        "eval.max_steps=100",
        "progress_bar=false",
        "wandb.mode=disabled",
        f"hydra.run.dir={run_dir}",
    ]
    if script == "finetune.py":
        cmd.append("collector.learning_starts=100")  # acts with the source from frame 0
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    with (run_dir / "metrics.csv").open() as f:
        return list(csv.DictReader(f))


def test_zero_shot_never_learns(source, tmp_path):
    rows = run("zeroshot.py", tmp_path, source)
    assert [int(r["frames"]) for r in rows] == [0, 100, 200]
    assert all(int(r["updates"]) == 0 for r in rows)
    assert len({r["eval_return"] for r in rows}) == 1  # same weights, same eval seeds
    final, _ = load_source(tmp_path / "checkpoint.pt")
    for key, value in read_checkpoint(source)["actor"].items():
        torch.testing.assert_close(final.state_dict()[key], value, rtol=0, atol=0)


def test_finetuning_moves_the_weights(source, tmp_path):
    rows = run("finetune.py", tmp_path, source)
    assert int(rows[-1]["updates"]) > 0
    final, info = load_source(tmp_path / "checkpoint.pt")
    assert info["metadata"]["algorithm"] == "finetune"
    moved = [
        not torch.equal(final.state_dict()[k], v)
        for k, v in read_checkpoint(source)["actor"].items()
    ]
    assert any(moved)


def test_repaint_script_trains_with_both_transfer_terms(source, tmp_path):
    cmd = [
        sys.executable,
        str(ROOT / "trainers" / "repaint.py"),
        f"task={TASK}",
        f"source={source}",
        "model.hidden=[32,32]",
        "collector.total_frames=1024",
        "collector.frames_per_batch=256",
        "ppo.epochs=2",
        "eval.interval=256",
        "eval.episodes=1",
        "eval.max_steps=100",
        "log_interval=1",
        "progress_bar=false",
        "wandb.mode=disabled",
        "repaint.zeta=-1e9",
        f"hydra.run.dir={tmp_path}",
    ]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    with (tmp_path / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    # each iteration: 256 target-policy and 256 source-policy frames, both in the target task
    assert [int(r["frames"]) for r in rows] == [0, 512, 1024]
    assert int(rows[-1]["updates"]) == 2 * 2 * 256 // 64
    scalars = tmp_path / "logs" / "scalars"
    for name in ("loss_objective", "loss_kickstart", "loss_instance", "loss_critic"):
        lines = (scalars / f"{name}.csv").read_text().split()
        values = [float(line.split(",")[-1]) for line in lines]
        # logged every iteration, finite; the two transfer terms (kickstarting on the target
        # policy's frames, instance filtering on the source policy's, all kept at zeta=-1e9)
        # are not zero, so both reach the loss
        assert len(values) == len(rows) - 1, (name, len(values))
        assert all(math.isfinite(v) for v in values), name
        assert name in ("loss_objective", "loss_critic") or all(v != 0 for v in values), name
    kickstart = (scalars / "kickstart_coef.csv").read_text().split()
    assert float(kickstart[-1].split(",")[-1]) == pytest.approx(0.9)  # decayed once


def test_repaint_resumes_exactly(source, tmp_path):
    """A finished REPAINT run extended with `resume=` gives the curve of one run straight to
    the larger budget (its source collector, optimiser and kickstarting weight included)."""
    common = [
        f"task={TASK}",
        f"source={source}",
        "model.hidden=[32,32]",
        "collector.frames_per_batch=256",
        "ppo.epochs=1",
        "eval.interval=512",
        "eval.episodes=1",
        "eval.max_steps=100",
        "progress_bar=false",
        "wandb.mode=disabled",
    ]
    script = [sys.executable, str(ROOT / "trainers" / "repaint.py")]

    def run(*options):
        done = subprocess.run([*script, *options], cwd=ROOT, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr[-3000:]

    run(*common, "collector.total_frames=1536", f"hydra.run.dir={tmp_path / 'straight'}")
    run(*common, "collector.total_frames=1024", f"hydra.run.dir={tmp_path / 'resumed'}")
    run(f"resume={tmp_path / 'resumed'}", "collector.total_frames=1536")
    rows = {}
    for name in ("straight", "resumed"):
        with (tmp_path / name / "metrics.csv").open() as f:
            rows[name] = [(r["frames"], r["eval_return"]) for r in csv.DictReader(f)]
    assert rows["resumed"] == rows["straight"]
    assert [int(f) for f, _ in rows["straight"]] == [0, 512, 1024, 1536]


def test_evaluate_script_prints_the_runs_eval_returns(source, tmp_path):
    """`evaluate.py` gives the returns `evaluate_policy` gives, on any task, writing nothing."""
    from aptrl_torchrl.run.evaluation import evaluate_policy

    cmd = [
        sys.executable,
        str(ROOT / "trainers" / "evaluate.py"),
        f"checkpoint={source}",
        f"task={TASK}",
        "episodes=2",
        "max_steps=50",
    ]
    done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    actor, _ = load_source(source, make_env(TASK))
    expected = evaluate_policy(make_env(TASK), actor, 2, 1000, 50)
    assert "per episode: " + ", ".join(f"{r:.1f}" for r in expected) in done.stdout
    assert list(tmp_path.iterdir()) == []
    missing = subprocess.run(
        [*cmd[:2], "checkpoint=nope.pt"], cwd=tmp_path, capture_output=True, text=True
    )
    assert missing.returncode != 0 and "error: No checkpoint at" in missing.stderr


def missing_gl_library() -> str | None:
    """Why MuJoCo cannot render offscreen here: the GL library of the chosen backend is not
    installed (the message users get); None where it is. Only that skips the video test: any
    other failure of the video path is the code's, and fails it."""
    import ctypes.util

    from aptrl_torchrl.run.video import GL_HELP, use_default_gl

    use_default_gl()
    library = {"egl": "EGL", "osmesa": "OSMesa"}.get(os.environ["MUJOCO_GL"])
    if library and ctypes.util.find_library(library) is None:
        return f"{GL_HELP} (no lib{library} on this machine)"
    return None


def test_evaluate_records_episode_zero_as_an_mp4(source, tmp_path):
    """`video=true`: one MP4 frame per step of episode 0 (and the reset), in real time."""
    reason = missing_gl_library()
    if reason:
        pytest.skip(reason)
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    cmd = [
        sys.executable,
        str(ROOT / "trainers" / "evaluate.py"),
        f"checkpoint={source}",
        f"task={TASK}",
        "episodes=1",
        "max_steps=12",
        "video=true",
        f"video_dir={tmp_path}",
        "video_size=[64,48]",
    ]
    done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    video = tmp_path / f"{TASK.replace('/', '_')}.mp4"
    assert f"video of episode 0: {video}" in done.stdout
    frames = imageio_ffmpeg.read_frames(str(video))
    meta = next(frames)
    assert meta["size"] == (64, 48) and meta["fps"] == 20  # HalfCheetah: dt = 0.05 s
    assert sum(1 for _ in frames) == 13
