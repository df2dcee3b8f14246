"""`Evaluator` records the source actor's return and warns once when it erodes."""

from __future__ import annotations

import warnings

import pytest

from aptrl_torchrl.run import EvalSettings, evaluation
from aptrl_torchrl.run.metrics import MetricsTable


def scripted_evaluator(monkeypatch, tmp_path, returns):
    """An Evaluator whose evaluations return `returns` in turn (target, source, ...)."""
    draws = iter(returns)
    monkeypatch.setattr(evaluation, "evaluate_policy", lambda *args, **kwargs: [float(next(draws))])
    table = MetricsTable(tmp_path / "metrics.csv")
    return evaluation.Evaluator(None, None, table, EvalSettings(episodes=1), source_policy=object())


def test_source_return_is_recorded_and_erosion_warns_once(monkeypatch, tmp_path):
    evaluator = scripted_evaluator(monkeypatch, tmp_path, [5, 100, 9, 60, 20, 40, 30, 10])
    with warnings.catch_warnings():
        warnings.simplefilter("error", evaluation.SourceErosionWarning)
        evaluator.evaluate(0, 0)  # source 100
        evaluator.evaluate(10, 5)  # 60: more than half is left
    with pytest.warns(evaluation.SourceErosionWarning, match="from 100 to 40"):
        evaluator.evaluate(20, 10)
    with warnings.catch_warnings():
        warnings.simplefilter("error", evaluation.SourceErosionWarning)
        evaluator.evaluate(30, 15, {"beta": 0.5})  # 10: already reported
    rows = evaluator.table.rows()
    assert [r["source_eval_return"] for r in rows] == [100, 60, 40, 10]
    assert [r["eval_return"] for r in rows] == [5, 9, 20, 30]
    assert [r["frames"] for r in rows] == [0, 10, 20, 30]
