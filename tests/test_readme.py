"""The README's custom-loop example runs (on a few hundred frames)."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_readme_loop_runs(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "APTLoss(" in b)
    code = code.replace("total_frames=20_000", "total_frames=150")
    code = code.replace("init_random_frames=5_000", "init_random_frames=100")
    code = code.replace("total_frames=1_000", "total_frames=100")
    monkeypatch.chdir(ROOT)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        exec(compile(code, "README.md", "exec"), {})
    assert "beta=" in capsys.readouterr().out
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
    loop = loop.replace("total_frames=20_000", "total_frames=100")
    loop = loop.replace("init_random_frames=5_000", "init_random_frames=100")
    loop = loop.replace("total_frames=1_000", "total_frames=100")
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(loop + several, "README.md", "exec"), namespace)
    out = namespace["out"]
    assert namespace["loss"].num_sources == 2
    assert {"beta0", "beta1", "cross_entropy1"} <= set(out.keys())
    assert float(out["beta"]) == pytest.approx(float(out["beta0"] + out["beta1"]), rel=1e-5)
