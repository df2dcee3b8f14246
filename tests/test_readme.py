"""The README's custom-loop example runs (on a few hundred frames)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_loop_runs(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "APTLoss(" in b)
    code = code.replace("total_frames=20_000", "total_frames=150")
    code = code.replace("init_random_frames=5_000", "init_random_frames=100")
    monkeypatch.chdir(ROOT)
    exec(compile(code, "README.md", "exec"), {})
    assert "beta=" in capsys.readouterr().out
