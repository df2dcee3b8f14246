"""`EvaluationHook` records the source actor's return and warns once when it erodes."""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import pytest

from aptrl_torchrl.trainers import hooks


def scripted_hook(monkeypatch, tmp_path, returns):
    """An EvaluationHook whose evaluations return `returns` in turn (target, source, ...)."""
    draws = iter(returns)
    monkeypatch.setattr(hooks, "evaluate_policy", lambda *args, **kwargs: [float(next(draws))])
    table = hooks.MetricsTable(tmp_path / "metrics.csv")
    hook = hooks.EvaluationHook(None, None, table, 1, 1, 0, source_policy=object())
    return hook, SimpleNamespace(collected_frames=0, _optim_count=0, logger=None)


def test_source_return_is_recorded_and_erosion_warns_once(monkeypatch, tmp_path):
    hook, trainer = scripted_hook(monkeypatch, tmp_path, [5, 100, 9, 60, 20, 40, 30, 10])
    with warnings.catch_warnings():
        warnings.simplefilter("error", hooks.SourceErosionWarning)
        hook.evaluate(trainer)  # source 100
        hook.evaluate(trainer)  # 60: more than half is left
    with pytest.warns(hooks.SourceErosionWarning, match="from 100 to 40"):
        hook.evaluate(trainer)
    with warnings.catch_warnings():
        warnings.simplefilter("error", hooks.SourceErosionWarning)
        hook.evaluate(trainer)  # 10: already reported
    rows = hook.table.rows()
    assert [r["source_eval_return"] for r in rows] == [100, 60, 40, 10]
    assert [r["eval_return"] for r in rows] == [5, 9, 20, 30]
