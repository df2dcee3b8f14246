"""The README's custom-loop example runs (on a few hundred frames)."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def short_loop(code: str, frames: int) -> str:
    """The README's loop on `frames` frames, a 100-frame warm-up and 20-step episodes."""
    code = code.replace("total_frames=20_000", f"total_frames={frames}")
    code = code.replace("2_000", "100")
    env = 'env = make_env("halfcheetah/damping/T1", seed=0)'
    short = f"{env}\nfrom torchrl.envs import StepCounter\nenv.append_transform(StepCounter(20))"
    return code.replace(env, short)


def test_readme_loop_runs(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "APTLoss(" in b)
    code = short_loop(code, frames=300)
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        exec(compile(code, "README.md", "exec"), namespace)
    printed = capsys.readouterr().out
    assert "beta=" in printed and "deployed=" in printed
    choice = namespace["choice"]  # the source warmed up; the target actor played after it
    assert choice.ledger.episodes.get("source", 0) >= 1
    assert "acting=target" in printed  # measured once the warm-up ended
    assert namespace["deployed"] is namespace["policy"].actor(choice.deployed())
    loud = [w for w in caught if issubclass(w.category, FutureWarning)]  # shown by default
    loud += [w for w in caught if "aptrl_torchrl" in str(w.filename)]
    assert not loud, [str(w.message)[:200] for w in loud]


def test_readme_driver_example_runs(tmp_path, monkeypatch):
    """The architecture section's four-seed example, on 150 frames and small networks."""
    text = (ROOT / "README.md").read_text()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "Driver(" in b)
    small = (
        'RunSettings("halfcheetah/damping/T2", seed, collect=CollectSettings(150, 50, 100), '
        "eval=EvalSettings(interval=150, episodes=1, max_steps=20), "
        'log=LogSettings(wandb_mode="disabled"))'
    )
    code = code.replace('RunSettings("halfcheetah/damping/T2", seed)', small)
    code = code.replace("SACSettings()", "SACSettings(hidden=(16, 16))")
    code = code.replace(".train()", ".train(); print(len(results), 'runs')")
    setup = "from aptrl_torchrl.run import CollectSettings, EvalSettings, LogSettings\n"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(setup + code, "README.md", "exec"), namespace)
    assert [r.summary["frames"] for r in namespace["results"]] == [150] * 4
    assert (tmp_path / "runs" / "sac" / "s3" / "summary.json").is_file()


def test_readme_several_sources_snippet_runs(monkeypatch, capsys):
    """The "Several sources" example, after the custom loop's setup and a short collection."""
    text = (ROOT / "README.md").read_text()
    blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "APTLoss(" in b]
    loop, several = blocks[0], next(b for b in blocks if "sources = [" in b)
    loop = short_loop(loop, frames=150)
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(loop + several, "README.md", "exec"), namespace)
    out = namespace["out"]
    assert namespace["loss"].num_sources == 2
    assert {"beta0", "beta1", "cross_entropy1"} <= set(out.keys())
    assert float(out["beta"]) == pytest.approx(float(out["beta0"] + out["beta1"]), rel=1e-5)
