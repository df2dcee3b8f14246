"""Theorem 2 (eq:bound-new) on random finite MDPs, and its sharper empirical form."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aptrl_torchrl.analysis.similarity.bound import FiniteMDP, optimal_q, policy_q, theorem2_sides


def random_mdp(rng: np.random.Generator, S: int, A: int, sparsity: float, scale: float):
    P = rng.random((S, A, S)) * (rng.random((S, A, S)) > sparsity)
    P[..., 0] += 1e-3  # no empty row
    P /= P.sum(-1, keepdims=True)
    return FiniteMDP(P, scale * rng.standard_normal((S, A)))


def perturbed(rng, mdp: FiniteMDP, dynamics: float, reward: float) -> FiniteMDP:
    other = random_mdp(rng, *mdp.R.shape, sparsity=0.5, scale=1.0)
    P = (1 - dynamics) * mdp.P + dynamics * other.P
    return FiniteMDP(P, mdp.R + reward * rng.standard_normal(mdp.R.shape))


@settings(max_examples=150, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    S=st.integers(2, 8),
    A=st.integers(1, 4),
    gamma=st.floats(0.1, 0.95),
    dynamics=st.sampled_from([0.0, 0.01, 0.1, 0.5, 1.0]),
    reward=st.sampled_from([0.0, 0.01, 0.3, 2.0]),
    sparsity=st.floats(0.0, 0.9),
)
def test_bound_holds_on_random_mdps(seed, S, A, gamma, dynamics, reward, sparsity):
    rng = np.random.default_rng(seed)
    source = random_mdp(rng, S, A, sparsity, scale=rng.uniform(0.1, 5.0))
    target = perturbed(rng, source, dynamics, reward)
    lhs, rhs = theorem2_sides(source, target, gamma)
    assert lhs <= rhs + 1e-9
    assert lhs <= gamma * rhs + 1e-9  # observed, not proven (see the module docstring)


def test_identical_tasks_have_zero_gap():
    rng = np.random.default_rng(0)
    mdp = random_mdp(rng, 6, 3, 0.3, 1.0)
    assert theorem2_sides(mdp, mdp, 0.9) == pytest.approx((0.0, 0.0), abs=1e-9)


def test_exact_solutions_against_hand_computation():
    # one state, two actions: Q*(a) = R(a) + gamma * max Q*; R = (1, 0) -> Q* = (10, 9) at 0.9
    mdp = FiniteMDP(np.ones((1, 2, 1)), np.array([[1.0, 0.0]]))
    np.testing.assert_allclose(optimal_q(mdp, 0.9), [[10.0, 9.0]], atol=1e-9)
    np.testing.assert_allclose(policy_q(mdp, np.array([1]), 0.9), [[1.0, 0.0]], atol=1e-9)
    # the source prefers action 1 (R = (0, 1)); in the target it loses 10 - 1 = 9 at action 0
    source = FiniteMDP(np.ones((1, 2, 1)), np.array([[0.0, 1.0]]))
    lhs, rhs = theorem2_sides(source, mdp, 0.9)
    assert lhs == pytest.approx(9.0)
    assert rhs == pytest.approx(2 * 1.0 / 0.1)


def test_bad_mdp_is_refused():
    with pytest.raises(ValueError, match="probability"):
        FiniteMDP(np.full((2, 1, 2), 0.7), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="shape"):
        FiniteMDP(np.full((2, 1, 3), 1 / 3), np.zeros((2, 1)))
