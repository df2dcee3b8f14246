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
    """The Driver's evaluation (every episode of every policy in one vector env) gives each
    policy the episodes `evaluate_policy` gives it on its own env: for row-wise policies the
    same observations at every step, so the same returns up to the order of the float32 sum
    (Ant terminates early, at different steps for different policies and episodes)."""
    import torch
    from tensordict.nn import TensorDictModule

    from aptrl_torchrl import make_env

    task = "ant/legs/T1"
    env = make_env(task, num_envs=3 * 2)

    def policy(gain: float) -> TensorDictModule:  # row-wise: no batched matmul to round
        return TensorDictModule(
            lambda obs: torch.tanh(gain * obs[..., 5:13]), ["observation"], ["action"]
        )

    policies = [policy(1.0), policy(40.0), policy(-3.0)]
    together = evaluation.evaluate_policies(env, policies, 2, 7, max_steps=300)
    lengths = set()
    for m, each in enumerate(policies):
        single = make_env(task)
        alone = []
        for i in range(2):
            single.set_seed(7 + i)
            rollout = single.rollout(300, each, break_when_any_done=True)
            alone.append(rollout["next", "reward"].sum().item())
            lengths.add(rollout.shape[0])
        torch.testing.assert_close(together[m], torch.tensor(alone), rtol=1e-5, atol=1e-4)
    assert len(lengths) > 1  # some episodes ended early, at different steps
    with pytest.raises(
        ValueError, match="need a vector env of 9 sub-envs, got batch size \\(6,\\)"
    ):
        evaluation.evaluate_policies(env, policies, 3, 7, max_steps=300)


def test_a_torchrl_actor_acts_alike_on_one_env_or_many():
    """A torchrl actor called on a policy's episodes together rounds its matmul differently
    from one call per env: its actions agree to float32 rounding (docs/design.md section 9)."""
    import torch
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    from aptrl_torchrl import make_env
    from aptrl_torchrl.run.losses import make_actor_critic

    env = make_env("halfcheetah/damping/T1", num_envs=5)
    torch.manual_seed(0)
    actor = make_actor_critic(env, [64, 64])[0]
    state = env.reset()
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        together = actor(state.clone())["action"]
        alone = torch.cat([actor(state[i : i + 1].clone())["action"] for i in range(5)])
    torch.testing.assert_close(together, alone, rtol=0, atol=1e-6)


def test_several_sources_each_get_a_column_and_their_own_erosion_warning(monkeypatch, tmp_path):
    draws = iter([5, 100, 50, 6, 90, 20])  # target, source 0, source 1, per evaluation
    monkeypatch.setattr(evaluation, "evaluate_policy", lambda *args, **kwargs: [float(next(draws))])
    table = MetricsTable(tmp_path / "metrics.csv")
    sources = [object(), object()]
    evaluator = evaluation.Evaluator(None, None, table, EvalSettings(episodes=1), sources)
    evaluator.evaluate(0, 0, deploy_source=True, source_index=0)
    with pytest.warns(evaluation.SourceErosionWarning, match="source actor 1's eval return"):
        row = evaluator.evaluate(10, 5, deploy_source=True, source_index=1)
    assert (row["source0_eval_return"], row["source1_eval_return"]) == (90, 20)
    assert row["source_eval_return"] == row["eval_return"] == 20  # the deployed source's
    assert (row["deployed_source_index"], row["target_eval_return"]) == (1, 6)


def test_action_gaps_are_measured_on_the_states_of_the_first_policy_of_each_pair():
    """Pairs (m, n): n's action against m's, on m's own states, every alive step, and each
    episode's length; the same through an ensemble call (a group) or one call per policy, and
    no policy acts otherwise."""
    import torch
    from tensordict.nn import TensorDictModule

    from aptrl_torchrl import make_env

    task = "ant/legs/T1"

    def policy(gain: float) -> TensorDictModule:
        return TensorDictModule(
            lambda obs: torch.tanh(gain * obs[..., 5:13]), ["observation"], ["action"]
        )

    gains = (1.0, -3.0)
    policies = [policy(g) for g in gains]
    plain = evaluation.evaluate_policies(make_env(task, num_envs=4), policies, 2, 7, 60)
    gaps = evaluation.EvalMeasures([(0, 1), (1, 0)])
    measured = evaluation.evaluate_policies(
        make_env(task, num_envs=4), policies, 2, 7, 60, measures=gaps
    )
    torch.testing.assert_close(measured, plain, rtol=0, atol=0)  # nothing acted otherwise

    def ensemble(obs):  # [2, E, obs]: both policies in one call
        return torch.stack([torch.tanh(g * o[..., 5:13]) for g, o in zip(gains, obs, strict=True)])

    grouped = evaluation.EvalMeasures([(0, 1), (1, 0)])
    evaluation.evaluate_policies(
        make_env(task, num_envs=4), policies, 2, 7, 60, [([0, 1], ensemble)], grouped
    )
    torch.testing.assert_close(grouped.gaps(), gaps.gaps())
    for m, n in ((0, 1), (1, 0)):  # by hand: roll m out, compare n's actions on its states
        env, total, lengths = make_env(task), 0.0, []
        for i in range(2):
            env.set_seed(7 + i)
            rollout = env.rollout(60, policies[m], break_when_any_done=True)
            shadow = policies[n](rollout.select("observation").clone())["action"]
            total += (shadow - rollout["action"]).abs().mean(-1).sum().item()
            lengths.append(rollout.shape[0])
        gap = gaps.gaps()[gaps.pairs.index((m, n))].item()
        assert gap == pytest.approx(total / sum(lengths))
        assert gaps.lengths[m].tolist() == lengths  # steps until the first done, or the cap
    assert gaps.gaps()[0] != gaps.gaps()[1]  # on the other policy's states, another gap


def test_a_summary_gives_the_headline_numbers_its_wandb_run_shows():
    """Evaluations at 0, 10, 20 frames returning 0, 10, 4 (trapezoid AUC (50 + 70) / 20 = 6),
    the source acting in 100% then 50% of the frames after frame 0 (share 0.75); the W&B
    summary keeps the finite ones it has (no tau here)."""
    from aptrl_torchrl.run.metrics import final_metrics, summarize

    rows = [
        {"frames": f, "updates": f, "eval_return": r, "target_eval_return": r, "source_acted": a}
        for f, r, a in ((0, 0.0, 0.0), (10, 10.0, 1.0), (20, 4.0, 0.5))
    ]
    summary = summarize(rows, 1.0, "apt", "t", 0)
    assert summary["eval_auc"] == 6.0 and summary["source_acted_share"] == 0.75
    summary["tau_auc"] = float("nan")
    assert final_metrics(summary) == {
        "final/eval_return": 4.0,
        "final/eval_auc": 6.0,
        "final/source_acted_share": 0.75,
    }
