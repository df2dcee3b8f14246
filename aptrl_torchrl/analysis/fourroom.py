"""The four-room toy problem of the paper's Fig. `fig:toy_problem`.

A deterministic tabular gridworld: 4 actions (up, down, left, right), reward +1 on entering
the goal, which ends the episode (absorbing, reward 0 after), and 0 otherwise. The source S
and two targets differ in the goal and doorways: both targets shift the doorway between the
two bottom rooms up by a cell (off the source's optimal route, which goes through the
top-left room); T1 moves the goal one cell, T2 four cells (two down, two left, in the same
room), so T1 is the more similar task.

Transfer is Q-learning in the target with Q initialised from the source's optimal Q*, against
Q-learning from zeros; rho_t is the greedy policy's return over a fixed horizon, measured every
`eval_every` learning steps, and tau_t = rho_t(transfer) - rho_t(scratch) (Fig. 1d).
`source_advantage_map` gives e^{A_T(s, pi_S(s))} with A_T = Q*_T - V*_T (Fig. 1e-f).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .similarity.bound import FiniteMDP, optimal_q

SOURCE = """
#############
#     #     #
#     #    G#
#           #
#     #     #
#     #     #
## ####     #
#     ### ###
#     #     #
#     #     #
#           #
#S    #     #
#############
"""
TARGET_1 = """
#############
#     #    G#
#     #     #
#           #
#     #     #
#     #     #
## ####     #
#     ### ###
#     #     #
#           #
#     #     #
#S    #     #
#############
"""
TARGET_2 = """
#############
#     #     #
#     #     #
#           #
#     #  G  #
#     #     #
## ####     #
#     ### ###
#     #     #
#           #
#     #     #
#S    #     #
#############
"""
LAYOUTS = {"S": SOURCE, "T1": TARGET_1, "T2": TARGET_2}
MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1))  # up, down, left, right


@dataclass(frozen=True)
class FourRoom:
    """A gridworld parsed from text: '#' wall, 'S' start, 'G' goal, ' ' free."""

    # A wall state self-loops with reward -1; it is never entered, so it changes no Q value
    # of a free cell.

    grid: tuple[str, ...]

    @classmethod
    def from_text(cls, text: str) -> FourRoom:
        rows = tuple(line for line in text.strip("\n").splitlines())
        if len({len(r) for r in rows}) != 1:
            raise ValueError("All rows of the layout must have the same width.")
        if sum(r.count("S") for r in rows) != 1 or sum(r.count("G") for r in rows) != 1:
            raise ValueError("The layout needs exactly one 'S' and one 'G'.")
        return cls(rows)

    @property
    def cells(self) -> list[tuple[int, int]]:
        """Every grid position is a state (walls are never entered), so the source and the
        targets share one state space even where their doorways differ."""
        return [(i, j) for i, r in enumerate(self.grid) for j in range(len(r))]

    def is_wall(self, i: int, j: int) -> bool:
        return self.grid[i][j] == "#"

    def _find(self, char: str) -> int:
        cells = self.cells
        return next(k for k, (i, j) in enumerate(cells) if self.grid[i][j] == char)

    @property
    def start(self) -> int:
        return self._find("S")

    @property
    def goal(self) -> int:
        return self._find("G")

    def next_states(self) -> np.ndarray:
        """next[s, a]: the state reached from s by action a (walls block; the goal absorbs)."""
        cells = self.cells
        index = {c: k for k, c in enumerate(cells)}
        nxt = np.zeros((len(cells), len(MOVES)), dtype=int)
        for k, (i, j) in enumerate(cells):
            for a, (di, dj) in enumerate(MOVES):
                target = (i + di, j + dj)
                blocked = k == self.goal or self.is_wall(i, j) or target not in index
                nxt[k, a] = k if blocked or self.is_wall(*target) else index[target]
        return nxt

    def mdp(self, step_cost: bool = False) -> FiniteMDP:
        """The task as a finite MDP: +1 on entering the goal, or -1 per step (`step_cost`)."""
        nxt = self.next_states()
        S, A = nxt.shape
        P = np.zeros((S, A, S))
        P[np.arange(S)[:, None], np.arange(A)[None], nxt] = 1.0
        R = -np.ones((S, A)) if step_cost else (nxt == self.goal).astype(float)
        R[self.goal] = 0.0
        return FiniteMDP(P, R)


def greedy_return(
    task: FourRoom, q: np.ndarray, horizon: int, nxt: list[list[int]], gamma: float
) -> float:
    """Discounted return of the greedy policy from the start within `horizon` steps:
    gamma^(k-1) if it reaches the goal at step k, else 0."""
    policy = q.argmax(-1).tolist()
    state, goal = task.start, task.goal
    for k in range(horizon):
        state = nxt[state][policy[state]]
        if state == goal:
            return gamma**k
    return 0.0


def q_learning(
    task: FourRoom,
    q_init: np.ndarray,
    steps: int,
    rng: np.random.Generator,
    eval_every: int = 10,
    horizon: int = 100,
    alpha: float = 0.5,
    epsilon: float = 0.1,
    gamma: float = 0.95,
    max_episode_steps: int = 200,
) -> np.ndarray:
    """Eval returns (the greedy policy's, every `eval_every` steps, step 0 included).

    Epsilon-greedy behaviour, greedy ties broken at random, the goal ends an episode.
    """
    nxt = task.next_states().tolist()
    goal = task.goal
    q = q_init.astype(float).copy()
    explore = rng.random(steps) < epsilon
    random_actions = rng.integers(len(MOVES), size=steps)
    tie_noise = rng.random((steps, len(MOVES))) * 1e-9
    returns = [greedy_return(task, q, horizon, nxt, gamma)]
    state, episode_steps = task.start, 0
    for step in range(steps):
        if explore[step]:
            action = int(random_actions[step])
        else:
            action = int(np.argmax(q[state] + tie_noise[step]))
        new = nxt[state][action]
        done = new == goal
        target = 1.0 if done else gamma * q[new].max()
        q[state, action] += alpha * (target - q[state, action])
        state, episode_steps = new, episode_steps + 1
        if done or episode_steps >= max_episode_steps:
            state, episode_steps = task.start, 0
        if (step + 1) % eval_every == 0:
            returns.append(greedy_return(task, q, horizon, nxt, gamma))
    return np.array(returns)


def relative_transfer(
    source: FourRoom,
    target: FourRoom,
    seeds: int = 20,
    steps: int = 2000,
    gamma: float = 0.95,
    **options,
) -> tuple[np.ndarray, np.ndarray]:
    """(tau_t per seed [seeds, evals], eval steps): Q from the source's Q* against zeros."""
    q_source = optimal_q(source.mdp(), gamma)
    zeros = np.zeros_like(q_source)
    taus = []
    for seed in range(seeds):
        transfer = q_learning(
            target, q_source, steps, np.random.default_rng(seed), gamma=gamma, **options
        )
        scratch = q_learning(
            target, zeros, steps, np.random.default_rng(seed), gamma=gamma, **options
        )
        taus.append(transfer - scratch)
    eval_every = options.get("eval_every", 10)
    return np.array(taus), np.arange(len(taus[0])) * eval_every


def source_advantage_map(source: FourRoom, target: FourRoom, gamma: float = 0.95) -> np.ndarray:
    """e^{A_T(s, pi_S(s))} on the grid (NaN on walls), A_T = Q*_T - V*_T, pi_S greedy in S.

    Advantages are taken in the step-cost version of the tasks (-1 per step), so A reads in
    (discounted) steps lost by following the source's action: e^A = 1 where the source's
    action is optimal in the target, e^-2 where it costs two steps.
    """
    pi_source = optimal_q(source.mdp(step_cost=True), gamma).argmax(-1)
    q_target = optimal_q(target.mdp(step_cost=True), gamma)
    states = np.arange(len(pi_source))
    advantage = q_target[states, pi_source] - q_target.max(-1)
    grid = np.full((len(target.grid), len(target.grid[0])), np.nan)
    for (i, j), value in zip(target.cells, np.exp(advantage), strict=True):
        if not target.is_wall(i, j):
            grid[i, j] = value
    return grid
