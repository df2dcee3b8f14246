"""The architecture page's Driver example runs (the README's own-loop example is the
tutorial's: test_tutorials)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_driver_example_runs(tmp_path, monkeypatch):
    """docs/architecture.md's four-seed example, on 150 frames and small networks."""
    text = (ROOT / "docs" / "architecture.md").read_text()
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
    exec(compile(setup + code, "architecture.md", "exec"), namespace)
    assert [r.summary["frames"] for r in namespace["results"]] == [150] * 4
    assert (tmp_path / "runs" / "sac" / "s3" / "summary.json").is_file()
