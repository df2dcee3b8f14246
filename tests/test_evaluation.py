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


def test_policies_evaluated_together_get_the_episodes_they_get_alone():
    """The Driver's batched evaluation equals `evaluate_policy` of each policy on its own env,
    episode for episode (Ant terminates early, at different steps for different policies)."""
    import torch

    from aptrl_torchrl import make_env
    from aptrl_torchrl.run.driver import batched
    from aptrl_torchrl.run.losses import make_actor_critic

    task = "ant/legs/T1"
    envs = [make_env(task) for _ in range(3)]
    torch.manual_seed(0)
    actors = [make_actor_critic(envs[0], [16])[0] for _ in range(2)]
    with torch.no_grad():  # large weights: some episodes fall over early
        for p in actors[1].parameters():
            p.mul_(30)
    policies = [*actors, actors[0]]
    together = evaluation.evaluate_policies(batched(envs), envs, policies, 2, 7, max_steps=200)
    for m, policy in enumerate(policies):
        alone = evaluation.evaluate_policy(make_env(task), policy, 2, 7, max_steps=200)
        torch.testing.assert_close(together[m], torch.tensor(alone), rtol=1e-5, atol=1e-4)
