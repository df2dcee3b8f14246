"""The four-room toy problem: layouts, Q-learning transfer and the advantage map."""

from __future__ import annotations

import numpy as np
import pytest

from aptrl_torchrl.analysis.fourroom import (
    LAYOUTS,
    FourRoom,
    q_learning,
    relative_transfer,
    source_advantage_map,
)
from aptrl_torchrl.analysis.similarity.bound import optimal_q

TASKS = {name: FourRoom.from_text(text) for name, text in LAYOUTS.items()}


def test_tasks_share_one_state_space_and_differ_in_goal():
    shapes = {t.mdp().R.shape for t in TASKS.values()}
    assert len(shapes) == 1
    assert len({t.goal for t in TASKS.values()}) == 3
    assert len({t.start for t in TASKS.values()}) == 1


def test_optimal_value_counts_steps_to_the_goal():
    task, gamma = TASKS["S"], 0.95
    v = optimal_q(task.mdp(), gamma).max(-1)
    # 19 moves from start to goal (the route through the top-left room): V = gamma^18
    assert v[task.start] == pytest.approx(gamma**18)


def test_q_learning_from_the_targets_own_optimum_is_optimal_at_once():
    target = TASKS["T1"]
    q_star = optimal_q(target.mdp(), 0.95)
    returns = q_learning(target, q_star, 200, np.random.default_rng(0))
    assert np.all(returns == returns[0]) and returns[0] > 0


def test_similar_target_gains_more_from_transfer_early():
    tau_1, _ = relative_transfer(TASKS["S"], TASKS["T1"], seeds=20, steps=2000)
    tau_2, _ = relative_transfer(TASKS["S"], TASKS["T2"], seeds=20, steps=2000)
    early_1, early_2 = tau_1.mean(0)[:50].mean(), tau_2.mean(0)[:50].mean()
    assert early_1 > early_2 > 0


def test_advantage_map_is_lower_in_the_less_similar_target():
    map_1 = source_advantage_map(TASKS["S"], TASKS["T1"])
    map_2 = source_advantage_map(TASKS["S"], TASKS["T2"])
    free = ~np.isnan(map_1)
    assert np.all(map_1[free] <= 1 + 1e-12) and np.all(map_1[free] > 0)
    assert np.nanmean(map_2) < np.nanmean(map_1)
    same = source_advantage_map(TASKS["S"], TASKS["S"])
    np.testing.assert_allclose(same[~np.isnan(same)], 1.0)


def test_bad_layouts_are_refused():
    with pytest.raises(ValueError, match="'S'"):
        FourRoom.from_text("###\n#G#\n###")
    with pytest.raises(ValueError, match="width"):
        FourRoom.from_text("####\n#SG#\n###")
