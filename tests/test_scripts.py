"""`trainers/sac.py` and `trainers/apt.py` end to end on a few hundred frames, for every robot."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from aptrl_torchrl import list_tasks, load_source, make_env
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import build_apt_loss

ROOT = Path(__file__).resolve().parents[1]
TINY = [
    "model.hidden=[32,32]",
    "collector.total_frames=300",
    "collector.init_random_frames=100",
    "eval.interval=150",
    "eval.episodes=1",
    "eval.max_steps=100",
    "progress_bar=false",
    "wandb.mode=disabled",
]
SOURCES = {
    "halfcheetah": "halfcheetah/damping/source",
    "ant": "ant/legs/source",
    "humanoid": "humanoid/body/source",
}


def run_script(name: str, run_dir: Path, *overrides: str, check: bool = True):
    cmd = [sys.executable, str(ROOT / "trainers" / name), *TINY, f"hydra.run.dir={run_dir}"]
    done = subprocess.run([*cmd, *overrides], cwd=ROOT, capture_output=True, text=True, timeout=300)
    if check:
        assert done.returncode == 0, done.stderr[-3000:]
    return done


def read_metrics(run_dir: Path) -> list[dict[str, str]]:
    with (run_dir / "metrics.csv").open() as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def sac_runs(tmp_path_factory):
    """A tiny SAC source per robot: its run folder and stdout."""
    runs = {}
    for robot, task in SOURCES.items():
        run_dir = tmp_path_factory.mktemp(robot)
        runs[robot] = run_dir, run_script("sac.py", run_dir, f"task={task}").stdout
    return runs


def test_sac_writes_a_run_folder(sac_runs):
    run_dir, stdout = sac_runs["halfcheetah"]
    assert (run_dir / "config.yaml").is_file()
    assert not (run_dir / "logs" / "videos").exists()  # no empty folder promising videos
    rows = read_metrics(run_dir)
    assert [int(r["frames"]) for r in rows] == [0, 150, 300]
    # 50 updates per 50-frame batch, from the batch that completes the 100 warm-up frames on
    assert int(rows[-1]["updates"]) == 250
    _, info = load_source(run_dir / "checkpoint.pt")
    assert info["task"] == "halfcheetah/damping/source"
    assert info["metadata"]["frames"] == 300
    assert "eval_return_end" in stdout


@pytest.mark.parametrize(
    "robot, target, options",
    [
        ("halfcheetah", "halfcheetah/damping/T1", []),  # tau live: scratch SAC in lockstep
        ("halfcheetah", "halfcheetah/damping/T4", ["fast=false", "loss.update_order=sequential"]),
        (
            "ant",
            "ant/legs/T1",
            [
                "loss.sync_source=false",
                "loss.advantage=soft",
                "loss.source_alpha=shared",
                "tau.mode=off",
            ],
        ),
        (
            "halfcheetah",
            "halfcheetah/reward/T1",
            ["loss.beta=0.5", "loss.advantage=q", "tau.mode=off"],
        ),
        (
            "halfcheetah",
            "halfcheetah/damping/T2",
            ["preset=paper", "tau.mode=off"],
        ),  # shared critic
        (
            "halfcheetah",
            "halfcheetah/damping/T3",
            ["preset=authors", "loss.beta_reduction=sample", "tau.mode=off"],
        ),
        ("ant", "ant/legs/T3", ["tau.mode=off"]),
        ("humanoid", "humanoid/body/T4", ["tau.mode=off"]),
    ],
)
def test_apt_runs_from_a_source_checkpoint(sac_runs, tmp_path, robot, target, options):
    source = sac_runs[robot][0] / "checkpoint.pt"
    overrides = [f"task={target}", f"source={source}", *options]
    if "preset=authors" in options:
        overrides.append("collector.init_random_frames=100")
    stdout = run_script("apt.py", tmp_path, *overrides).stdout
    rows = read_metrics(tmp_path)
    assert int(rows[-1]["frames"]) == 300
    assert float(rows[-1]["beta"]) > 0
    assert all("source_eval_return" in r for r in rows)  # the source actor's own return
    assert "source_eval_return_end" in stdout
    assert "mean_beta" in stdout
    assert ("tau_return" in stdout) == ("tau.mode=off" not in options)
    deployed = {float(r["deployed_source"]) for r in rows}
    if {"preset=paper", "preset=authors"} & set(options):
        assert deployed == {0.0}  # the paper's and the authors' target actor
    else:
        assert deployed <= {0.0, 1.0}  # the default: by the training frames' returns
    if "tau.mode=off" not in options:
        scratch = read_metrics(tmp_path / "scratch")
        assert [r["frames"] for r in scratch] == [r["frames"] for r in rows]
        assert scratch[-1]["updates"] == rows[-1]["updates"]


@pytest.mark.parametrize("options", [[], ["fast=false", "loss.source_choice=cup"]])
def test_apt_with_two_sources_logs_each_source(sac_runs, tmp_path, options):
    """source=[a,b]: each source's eval return and beta in metrics.csv, in both update paths."""
    source = sac_runs["halfcheetah"][0] / "checkpoint.pt"
    run_script("apt.py", tmp_path, f"source=[{source},{source}]", "tau.mode=off", *options)
    rows = read_metrics(tmp_path)
    assert int(rows[-1]["frames"]) == 300
    for row in rows:
        returns = [float(row[f"source{i}_eval_return"]) for i in (0, 1)]
        assert float(row["source_eval_return"]) in returns
        assert int(float(row["deployed_source_index"])) in (0, 1)
    assert rows[0]["source0_eval_return"] == rows[0]["source1_eval_return"]  # one checkpoint
    last = rows[-1]
    betas = [float(last[f"beta{i}"]) for i in (0, 1)]
    assert float(last["beta"]) == pytest.approx(sum(betas), rel=1e-4)


def test_only_apt_takes_several_sources(sac_runs, tmp_path):
    source = sac_runs["halfcheetah"][0] / "checkpoint.pt"
    done = run_script(
        "finetune.py",
        tmp_path,
        f"source=[{source},{source}]",
        "collector.learning_starts=100",
        check=False,
    )
    assert done.returncode != 0 and "starts from one source" in done.stderr


def test_apt_reference_mode_uses_a_finished_baseline(sac_runs, tmp_path):
    run_dir = sac_runs["halfcheetah"][0]
    source = run_dir / "checkpoint.pt"
    stdout = run_script("apt.py", tmp_path, f"source={source}", f"baseline={run_dir}").stdout
    assert "tau_return" in stdout
    assert not (tmp_path / "scratch").exists()
    assert len(read_metrics(tmp_path)) == len(read_metrics(run_dir))


def test_apt_refuses_a_source_of_another_robot(sac_runs, tmp_path):
    source = sac_runs["ant"][0] / "checkpoint.pt"
    done = run_script("apt.py", tmp_path, f"source={source}", check=False)
    assert done.returncode != 0
    assert "observation_shape is [27] in the checkpoint but [17] in the env" in done.stderr


@pytest.mark.parametrize("task", list_tasks())
def test_both_configs_accept_every_task(sac_runs, task):
    """Every task name goes through the configs into the typed settings and an APT-RL loss."""
    from script_support import typed_settings

    robot = task.split("/")[0]
    source = f"{sac_runs[robot][0]}/checkpoint.pt"
    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        sac_cfg = compose("sac", [f"task={task}", *TINY])
        apt_cfg = compose("apt", [f"task={task}", f"source={source}", *TINY])
    assert sac_cfg.task == apt_cfg.task == task
    assert typed_settings.run_settings(apt_cfg, 0, "apt").task == task
    env = make_env(apt_cfg.task)
    options = typed_settings.apt_options(apt_cfg)
    loss, actor = build_apt_loss(env, source, typed_settings.sac_settings(apt_cfg), **options)
    assert loss.source_actor_network is not None and actor is not None


def test_missing_shipped_source_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="trainers/sac.py task=humanoid"):
        resolve_source("humanoid/body/T1", shipped=tmp_path)
    assert (
        resolve_source("halfcheetah/damping/T1") == ROOT / "checkpoints" / "halfcheetah_source.pt"
    )


def test_sigterm_keeps_the_checkpoint_and_summary(tmp_path):
    """An interrupted run (SIGTERM, as schedulers send) still writes what it learned."""
    cmd = [
        sys.executable,
        str(ROOT / "trainers" / "sac.py"),
        *TINY,
        "collector.total_frames=1000000",
        f"hydra.run.dir={tmp_path}",
    ]
    process = subprocess.Popen(
        cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 120
    while len(read_metrics_or_empty(tmp_path)) < 2 and time.monotonic() < deadline:
        time.sleep(0.5)
    process.send_signal(signal.SIGTERM)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 128 + signal.SIGTERM, stderr[-3000:]  # 143, as shells expect
    assert "Interrupted" in stdout
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "interrupted" and "SIGTERM" in summary["reason"]
    _, info = load_source(tmp_path / "checkpoint.pt")
    assert info["metadata"]["frames"] >= 150


def read_metrics_or_empty(run_dir: Path) -> list[dict[str, str]]:
    return read_metrics(run_dir) if (run_dir / "metrics.csv").exists() else []


@pytest.mark.parametrize("name", ["apt", "sac", "repaint", "evaluate"])
def test_help_explains_every_option_and_lists_the_tasks(name):
    done = subprocess.run(
        [sys.executable, str(ROOT / "trainers" / f"{name}.py"), "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "halfcheetah/damping/T1" in done.stdout and "tasks=hopper_mass" in done.stdout
    if name == "apt":
        assert "loss.beta = advantage    # " in done.stdout
        assert "collector.frames_per_batch = 50    # the paper's 50" in done.stdout  # shared file
    if name == "evaluate":
        assert "episodes = 10    # deterministic episodes" in done.stdout


SCRIPTS = sorted(p for p in (ROOT / "trainers").glob("*.py") if p.name != "typed_settings.py")


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_every_script_is_a_hydra_app_whose_options_all_have_a_help_line(script):
    sys.path.insert(0, str(ROOT / "trainers"))
    from script_support.cli import CONFIG_DIR, _documented_keys

    text = script.read_text()
    assert "argparse" not in text and "@hydra.main" in text and "exit_on_help(" in text
    name = text.split('config_name="', 1)[1].split('"', 1)[0]
    config = CONFIG_DIR / f"{name}.yaml"
    options = _documented_keys(config)
    if "- off_policy" in config.read_text():
        options += _documented_keys(CONFIG_DIR / "off_policy.yaml")
    assert options and all("    # " in line for line in options), options


def test_a_results_folder_can_be_given_as_the_first_argument(tmp_path):
    done = subprocess.run(
        [sys.executable, str(ROOT / "trainers" / "plot_beta.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1 and f"No */metrics.csv under {tmp_path}" in done.stderr


@pytest.mark.parametrize(
    ("config", "overrides", "frames"),
    [
        ("apt", [], 2000),  # all of apt.py's 2000 warm-up frames
        ("apt", ["collector.init_random_frames=500"], 500),
        ("apt", ["collector.source_frames=null"], 1000),  # their first half
        ("apt", ["preset=design19_default", "collector.init_random_frames=500"], 250),
        ("apt", ["collector.source_frames=0"], 0),
        ("apt", ["preset=authors"], 0),  # their code warms up at random
        ("sac", [], 0),
    ],
)
def test_warm_up_frames_acting_with_the_source(config, overrides, frames):
    from script_support import typed_settings

    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        cfg = compose(config, overrides)
    assert typed_settings.run_settings(cfg, 0, config).collect.source_frames == frames


def test_a_run_that_can_make_no_update_is_refused_up_front():
    """`sac.py collector.total_frames=1500` (warm-up 5000) is refused before any env is built,
    naming the keys; a zero-shot run (utd 0) makes no update by design and is accepted."""
    from script_support import typed_settings

    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        short = compose("sac", ["task=halfcheetah/damping/T1", "collector.total_frames=1500"])
        zero_shot = compose("zeroshot", ["task=halfcheetah/damping/T1"])
    with pytest.raises(ValueError, match=r"total_frames \(1500\) is at or below .* 5000 frames"):
        typed_settings.run_settings(short, 0, "sac")
    assert typed_settings.run_settings(zero_shot, 0, "zero_shot").updates_per_batch == 0
