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
import torch
from helpers import launch_in_process, untrained_checkpoint
from hydra import compose, initialize_config_dir
from tensordict import TensorDict

from aptrl_torchrl import list_tasks, load_source, make_env
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import build_apt_loss
from aptrl_torchrl.run.evaluation import evaluate_policy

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
def sac_run(tmp_path_factory):
    """A tiny SAC run on the HalfCheetah source, trained by the script: folder and stdout."""
    run_dir = tmp_path_factory.mktemp("halfcheetah")
    return run_dir, run_script("sac.py", run_dir, f"task={SOURCES['halfcheetah']}").stdout


@pytest.fixture(scope="module")
def sources(tmp_path_factory) -> dict[str, Path]:
    """An untrained source checkpoint per robot, and a second, other HalfCheetah one."""
    folder = tmp_path_factory.mktemp("sources")
    paths = {
        robot: untrained_checkpoint(folder / f"{robot}.pt", task)[0]
        for robot, task in SOURCES.items()
    }
    paths["halfcheetah_other"] = untrained_checkpoint(
        folder / "halfcheetah_other.pt", SOURCES["halfcheetah"], seed=8
    )[0]
    return paths


def test_sac_writes_a_run_folder(sac_run):
    run_dir, stdout = sac_run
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


def deployed_return(row: dict[str, str]) -> float:
    """The return of the actor that the row says is deployed."""
    deployed = float(row["deployed_source"])
    assert deployed in (0.0, 1.0), row
    return float(row["source_eval_return" if deployed else "target_eval_return"])


@pytest.mark.parametrize(
    "robot, target, options",
    [
        ("halfcheetah", "halfcheetah/damping/T1", []),  # tau live: scratch SAC in lockstep
        ("ant", "ant/legs/T1", ["loss.beta=0.5", "loss.advantage=q", "tau.mode=off"]),
        ("halfcheetah", "halfcheetah/damping/T3", ["preset=authors", "tau.mode=off"]),
        ("humanoid", "humanoid/body/T4", ["tau.mode=off"]),
    ],
)
def test_apt_runs_from_a_source_checkpoint(sources, tmp_path, capsys, robot, target, options):
    """One run per robot, in process as Hydra runs the script (the loss options themselves:
    `test_loss_options_reach_the_loss` here, their numbers `test_fused_update.py`; real
    launches: the SAC, reference-mode and refusal tests)."""
    overrides = [f"task={target}", f"source={sources[robot]}", *options]
    if "preset=authors" in options:
        overrides.append("collector.init_random_frames=100")
    assert launch_in_process("apt", tmp_path, [*TINY, *overrides]) is None
    stdout = capsys.readouterr().out
    rows = read_metrics(tmp_path)
    assert int(rows[-1]["frames"]) == 300
    trained = [float(r["beta"]) for r in rows[1:]]
    if "loss.beta=0.5" in options:
        assert trained == [0.5, 0.5]
    else:  # exp(A_S - A_T), clipped at beta_max, moving with the critics
        assert all(0 < b <= 100 for b in trained) and trained[0] != trained[1], trained
    assert "source_eval_return_end" in stdout
    assert "mean_beta" in stdout
    assert ("tau_return" in stdout) == ("tau.mode=off" not in options)
    for row in rows:  # eval_return is the deployed actor's own return
        assert float(row["eval_return"]) == deployed_return(row), row
    if "preset=authors" in options:
        assert {float(r["deployed_source"]) for r in rows} == {0.0}  # the target actor
    if "tau.mode=off" not in options:
        scratch = read_metrics(tmp_path / "scratch")
        assert [r["frames"] for r in scratch] == [r["frames"] for r in rows]
        assert scratch[-1]["updates"] == rows[-1]["updates"]


@pytest.mark.parametrize(
    "options, expected",
    [
        (["fast=false", "loss.update_order=sequential"], {"update_order": "sequential"}),
        (
            ["loss.sync_source=false", "loss.advantage=soft", "loss.source_alpha=shared"],
            {"sync_source": False, "advantage": "soft", "source_alpha": "shared"},
        ),
        (["loss.beta=0.5", "loss.advantage=q"], {"beta": 0.5, "advantage": "q"}),
        (["preset=paper"], {"source_critic": "shared"}),
        (["preset=authors", "loss.beta_reduction=sample"], {"beta_reduction": "sample"}),
    ],
)
def test_loss_options_reach_the_loss(sources, options, expected):
    """What the former per-option launches checked: the options go through the config into
    the loss the script builds."""
    from script_support import typed_settings

    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        cfg = compose("apt", [f"source={sources['halfcheetah']}", *TINY, *options])
    typed_settings.validate(cfg, "apt")
    built = typed_settings.apt_options(cfg)
    assert {key: built[key] for key in expected} == expected
    loss, _ = build_apt_loss(
        make_env(cfg.task), sources["halfcheetah"], typed_settings.sac_settings(cfg), **built
    )
    for key, value in expected.items():
        assert getattr(loss, key, getattr(loss.transfer, key, None)) == value, key


@pytest.mark.parametrize("options", [[], ["fast=false", "choice.rule=evidence"]])
def test_apt_with_two_sources_logs_each_source(sources, tmp_path, options):
    """source=[a,b] of two other checkpoints (in process): each source's eval return (at
    frame 0 the checkpoint's own, evaluated here) and beta in metrics.csv, in both update
    paths."""
    task = "halfcheetah/damping/T1"
    paths = [sources["halfcheetah"], sources["halfcheetah_other"]]
    overrides = [*TINY, f"task={task}", f"source=[{paths[0]},{paths[1]}]", "tau.mode=off"]
    assert launch_in_process("apt", tmp_path, [*overrides, *options]) is None
    rows = read_metrics(tmp_path)
    assert int(rows[-1]["frames"]) == 300
    for row in rows:
        returns = [float(row[f"source{i}_eval_return"]) for i in (0, 1)]
        assert float(row["source_eval_return"]) == returns[int(float(row["deployed_source_index"]))]
    for i, path in enumerate(paths):
        actor, _ = load_source(path, make_env(task))
        (expected,) = evaluate_policy(make_env(task), actor, 1, 1000, 100)
        assert float(rows[0][f"source{i}_eval_return"]) == pytest.approx(expected, abs=1e-3)
    assert rows[0]["source0_eval_return"] != rows[0]["source1_eval_return"]
    last = rows[-1]
    betas = [float(last[f"beta{i}"]) for i in (0, 1)]
    assert float(last["beta"]) == pytest.approx(sum(betas), rel=1e-4)


def test_only_apt_takes_several_sources(sources, tmp_path):
    source = sources["halfcheetah"]
    done = run_script(
        "finetune.py",
        tmp_path,
        f"source=[{source},{source}]",
        "collector.learning_starts=100",
        check=False,
    )
    assert done.returncode != 0 and "starts from one source" in done.stderr


def test_apt_reference_mode_uses_a_finished_baseline(sac_run, sources, tmp_path):
    run_dir = sac_run[0]
    stdout = run_script(
        "apt.py", tmp_path, f"source={sources['halfcheetah']}", f"baseline={run_dir}"
    ).stdout
    assert "tau_return" in stdout
    assert not (tmp_path / "scratch").exists()
    assert len(read_metrics(tmp_path)) == len(read_metrics(run_dir))


def test_apt_refuses_a_source_of_another_robot(sources, tmp_path):
    source = sources["ant"]
    done = run_script("apt.py", tmp_path, f"source={source}", check=False)
    assert done.returncode != 0
    assert "observation_shape is [27] in the checkpoint but [17] in the env" in done.stderr


@pytest.mark.parametrize("task", list_tasks())
def test_both_configs_accept_every_task(sources, task):
    """Every task name goes through the configs into the typed settings and an APT-RL loss
    whose source actor holds the checkpoint's weights."""
    from script_support import typed_settings

    robot = task.split("/")[0]
    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        sac_cfg = compose("sac", [f"task={task}", *TINY])
        apt_cfg = compose("apt", [f"task={task}", f"source={sources[robot]}", *TINY])
    assert sac_cfg.task == apt_cfg.task == task
    assert typed_settings.run_settings(apt_cfg, 0, "apt").task == task
    env = make_env(apt_cfg.task)
    options = typed_settings.apt_options(apt_cfg)
    loss, _ = build_apt_loss(env, sources[robot], typed_settings.sac_settings(apt_cfg), **options)
    checkpoint, _ = load_source(sources[robot], env)
    expected = TensorDict.from_module(checkpoint)
    loaded = loss.source_actor_network_params.data
    assert sorted(expected.keys(True, True)) == sorted(loaded.keys(True, True))
    for key in expected.keys(True, True):
        assert torch.equal(loaded[key], expected[key]), key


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


HELP_EXPECTS = {
    "apt": [
        "loss.beta = advantage    # ",
        "collector.frames_per_batch = 50    # the paper's 50",  # the shared file
    ],
    "sac": [],
    "repaint": [],
    "evaluate": ["episodes = 10    # deterministic episodes"],
}


def test_help_of_a_launched_script_explains_its_options():
    done = subprocess.run(
        [sys.executable, str(ROOT / "trainers" / "apt.py"), "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert all(line in done.stdout for line in HELP_EXPECTS["apt"])


@pytest.mark.parametrize("name", sorted(HELP_EXPECTS))
def test_help_explains_every_option_and_lists_the_tasks(name, monkeypatch, capsys):
    """`<script>.py --help`, in process (each script calls `exit_on_help` before Hydra)."""
    from script_support.cli import exit_on_help

    monkeypatch.setattr(sys, "argv", [f"{name}.py", "--help"])
    with pytest.raises(SystemExit) as exit_:
        exit_on_help(name, "description")
    assert exit_.value.code == 0
    stdout = capsys.readouterr().out
    assert "halfcheetah/damping/T1" in stdout and "tasks=hopper_mass" in stdout
    assert all(line in stdout for line in HELP_EXPECTS[name]), stdout[-2000:]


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
        ("apt", ["collector.source_frames=null", "collector.init_random_frames=500"], 250),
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
