"""Theorem `thm:bound` for finite MDPs: both sides computed exactly.

For MDPs M_S = (P_S, R_S) and M_T = (P_T, R_T) on the same states and actions,

    ||Q_T^{pi*_T} - Q_T^{pi*_S}||_inf <= 2 delta_r / (1 - gamma)
                                        + 2 gamma delta_TV (Rmax_S + Rmax_T) / (1 - gamma)^2

(eq. `eq:bound-new`), with delta_r = max_{s,a} |R_S - R_T|, delta_TV = max_{s,a} TV(P_S, P_T)
and Rmax = max_{s,a} |R| (the bound fails on some instances with the signed max). The left side
is the gap, in the target, between the optimal Q and the Q of the source's optimal greedy policy.

Observed, not proven: on 30,000 random MDPs and an adversarial search, the left side also stayed
below gamma times the right side; `tests/test_bound.py` checks that sharper inequality too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FiniteMDP:
    """Transition tensor P[s, a, s'] (rows sum to 1) and reward R[s, a]."""

    P: np.ndarray
    R: np.ndarray

    def __post_init__(self) -> None:
        S, A = self.R.shape
        if self.P.shape != (S, A, S):
            raise ValueError(f"P must have shape {(S, A, S)}, got {self.P.shape}.")
        if not np.allclose(self.P.sum(-1), 1.0) or (self.P < 0).any():
            raise ValueError("Each P[s, a] must be a probability distribution.")


def optimal_q(mdp: FiniteMDP, gamma: float, tol: float = 1e-12) -> np.ndarray:
    """Q* by value iteration, to sup-norm change `tol`."""
    q = np.zeros_like(mdp.R, dtype=float)
    while True:
        new = mdp.R + gamma * mdp.P @ q.max(-1)
        if np.abs(new - q).max() < tol:
            return new
        q = new


def policy_q(mdp: FiniteMDP, policy: np.ndarray, gamma: float) -> np.ndarray:
    """Q^pi of a deterministic policy (an action per state), solved exactly."""
    S = mdp.R.shape[0]
    states = np.arange(S)
    P_pi = mdp.P[states, policy]  # [S, S']
    v = np.linalg.solve(np.eye(S) - gamma * P_pi, mdp.R[states, policy])
    return mdp.R + gamma * mdp.P @ v


def theorem2_sides(source: FiniteMDP, target: FiniteMDP, gamma: float) -> tuple[float, float]:
    """(left side, right side) of eq. `eq:bound-new`."""
    pi_source = optimal_q(source, gamma).argmax(-1)
    lhs = np.abs(optimal_q(target, gamma) - policy_q(target, pi_source, gamma)).max()
    delta_r = np.abs(source.R - target.R).max()
    delta_tv = 0.5 * np.abs(source.P - target.P).sum(-1).max()
    r_max = np.abs(source.R).max() + np.abs(target.R).max()
    rhs = 2 * delta_r / (1 - gamma) + 2 * gamma * delta_tv * r_max / (1 - gamma) ** 2
    return float(lhs), float(rhs)
