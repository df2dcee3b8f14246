"""The documentation's tutorials run, each on a few hundred frames: their code cannot rot."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIALS = ROOT / "docs" / "tutorials"


def python_blocks(path: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(), re.S)


def block(path: Path, marker: str) -> str:
    """The first python block of `path` that contains `marker`."""
    return next(b for b in python_blocks(path) if marker in b)


def short(code: str, frames: int) -> str:
    """`code` on `frames` frames, a 100-frame warm-up, 20-step episodes and a small buffer."""
    code = code.replace("total_frames=20_000", f"total_frames={frames}")
    code = code.replace("100_000", "1_000").replace("2_000", "100")
    code = code.replace("optim_steps_per_batch=50", "optim_steps_per_batch=5")
    env = 'env = make_env("halfcheetah/damping/T1", seed=0)'
    counter = "from torchrl.envs import StepCounter\nenv.append_transform(StepCounter(20))"
    return code.replace(env, f"{env}\n{counter}")


def run(code: str, name: str) -> dict:
    namespace: dict = {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warnings.filterwarnings("ignore", message=".*OptimizationStepper.*")
        exec(compile(code, name, "exec"), namespace)
    loud = [w for w in caught if issubclass(w.category, FutureWarning)]  # shown by default
    loud += [w for w in caught if "aptrl_torchrl" in str(w.filename)]
    assert not loud, [str(w.message)[:200] for w in loud]
    return namespace


def test_the_own_loop_tutorial_runs(monkeypatch, capsys):
    """The plain loop: the source plays the warm-up, the target actor plays after it, and
    the deployed policy is the choice's."""
    monkeypatch.chdir(ROOT)
    namespace = run(short(block(TUTORIALS / "own_loop.md", "Collector("), 300), "own_loop.md")
    printed = capsys.readouterr().out
    assert "beta=" in printed and "deployed=" in printed
    choice = namespace["choice"]
    assert choice.ledger.episodes.get("source", 0) >= 1
    assert "acting=target" in printed  # measured once the warm-up ended
    assert namespace["deployed"] is namespace["policy"].actor(choice.deployed())


def test_the_readme_shows_the_tutorials_loop():
    """The README's own-loop example is the tutorial's, so the test above covers it."""
    readme = python_blocks(ROOT / "README.md")
    assert block(TUTORIALS / "own_loop.md", "Collector(") in readme


def test_the_trainer_tutorial_runs(monkeypatch):
    """torchrl's Trainer with the choice's hook: every frame reaches the choice's ledger, and
    the update count reaches its evidence."""
    monkeypatch.chdir(ROOT)
    code = short(block(TUTORIALS / "own_loop.md", "Trainer("), 250)
    namespace = run(code, "own_loop.md")
    choice, trainer = namespace["choice"], namespace["trainer"]
    assert choice.ledger.frames == 250
    assert choice.evidence.updates == trainer._optim_count == 25  # 5 batches of 5 steps
    assert namespace["deployed"] is namespace["policy"].actor(choice.deployed())


def test_the_several_sources_snippet_runs(monkeypatch):
    """After the plain loop's set-up and a short collection: two betas that sum to beta."""
    path = TUTORIALS / "own_loop.md"
    code = short(block(path, "Collector("), 150) + block(path, "sources = [")
    monkeypatch.chdir(ROOT)
    namespace = run(code, "own_loop.md")
    out = namespace["out"]
    assert namespace["loss"].num_sources == 2
    assert {"beta0", "beta1", "cross_entropy1"} <= set(out.keys())
    assert float(out["beta"]) == pytest.approx(float(out["beta0"] + out["beta1"]), rel=1e-5)


def test_the_new_robot_tutorials_python_runs():
    """Its Python block, in a process of its own (it registers a task); its YAML block trains
    in `test_task_registry.py::test_a_yaml_family_from_a_user_folder_trains_with_apt`."""
    import subprocess
    import sys

    code = block(TUTORIALS / "new_robot.md", "register_task(") + "\nprint(env.observation_spec)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "observation" in done.stdout


def test_the_sweeps_tutorial_shows_the_smoke_experiment_and_its_commands_run():
    """Its YAML is `experiment=smoke` (which `test_sweep.py` runs locally and on Ray), and its
    dry run lists the jobs."""
    import subprocess
    import sys

    import yaml

    path = TUTORIALS / "sweeps.md"
    shown = re.search(r"```yaml\n(.*?)```", path.read_text(), re.S).group(1)
    smoke = ROOT / "trainers" / "config" / "experiment" / "smoke.yaml"
    assert yaml.safe_load(shown) == yaml.safe_load(smoke.read_text())
    command = next(line for line in path.read_text().splitlines() if "dry_run=true" in line)
    args = command.split("#")[0].split()[1:]
    done = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "halfcheetah/damping/T1 sac seeds=[0, 1]" in done.stdout


def test_the_report_tutorial_names_the_sections_a_report_has():
    """Every section the tutorial explains is one of a generated report's, in its order."""
    explained = re.findall(r"^## (.+)$", (TUTORIALS / "reading_a_report.md").read_text(), re.M)
    report = (ROOT / "results" / "ant_legs_50k" / "report.md").read_text()
    sections = re.findall(r"^## (.+)$", report, re.M)
    assert explained == [s for s in sections if s in explained] and set(explained) <= set(
        sections
    ), (explained, sections)
