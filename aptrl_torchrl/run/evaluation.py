"""Deterministic evaluation of a policy, and of APT-RL's source actor, into `metrics.csv` rows."""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence

import torch
from tensordict import TensorDictBase
from torch import Tensor
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type

from .metrics import MetricsTable
from .settings import EvalSettings


class SourceErosionWarning(UserWarning):
    """APT-RL's source actor lost more than half of its eval return during training."""


def on_device(policy: Callable, device: torch.device) -> Callable:
    """`policy` acting on a CPU env from `device`: observations in, actions back to the CPU."""
    if device.type == "cpu":
        return policy

    def act(tensordict: TensorDictBase) -> TensorDictBase:
        return policy(tensordict.to(device)).to("cpu")

    return act


@torch.no_grad()
def evaluate_policy(
    env: EnvBase, policy: Callable, episodes: int, seed: int, max_steps: int = 1000
) -> list[float]:
    """Deterministic (mode) returns of `episodes` episodes, episode i seeded with `seed + i`."""
    returns = []
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(episodes):
            env.set_seed(seed + i)
            rollout = env.rollout(max_steps, policy, break_when_any_done=True)
            returns.append(rollout["next", "reward"].sum().item())
    return returns


BatchedActions = Callable[[Tensor], Tensor]
"""Observations [m, E, obs] of m policies in E envs each -> their deterministic actions
[m, E, A], in one call."""


def seed_episodes(env: EnvBase, seeds: Sequence[int]) -> None:
    """Seed sub-env j of the vector env `env` (`make_env(..., num_envs=N)`) with `seeds[j]`, as
    ``set_seed`` seeds a single env (a seeded reset; the episode starts at the next reset)."""
    env.reset(seed=[int(seed) for seed in seeds])


class EvalMeasures:
    """What an evaluation measures besides the returns: each episode's length [M, E] (steps
    until its first done, or the cap), and, for each pair (m, n) of policies, where the two
    part: the mean absolute difference per action dimension between n's deterministic action
    and m's, on the states that m's own episodes visit (every step it is alive). APT-RL's
    target actor can copy its source on the source's states and still fail on its own: the
    pair (target, source) measures the latter, (source, target) the former."""

    def __init__(self, pairs: Sequence[tuple[int, int]] = ()) -> None:
        self.pairs = [(int(m), int(n)) for m, n in pairs]
        self.lengths: Tensor | None = None
        self._sums = torch.zeros(len(self.pairs), dtype=torch.float64)
        self._counts = torch.zeros(len(self.pairs), dtype=torch.float64)

    def step(self, alive: Tensor) -> None:
        """One step of the episodes alive [M, E]."""
        self.lengths = alive.long() if self.lengths is None else self.lengths + alive.long()

    def add(self, actions: Tensor, shadows: Tensor, alive: Tensor) -> None:
        """One step's gaps: `actions` [M, E, A] as acted, `shadows` [P, E, A] (pair p: policy
        n's action on m's states), `alive` [M, E]."""
        for p, (m, _) in enumerate(self.pairs):
            gap = (shadows[p] - actions[m]).abs().mean(-1)
            self._sums[p] += float(gap[alive[m]].sum())
            self._counts[p] += float(alive[m].sum())

    def gaps(self) -> Tensor:
        """The pairs' mean gaps [P] (NaN for a pair with no alive step)."""
        return (self._sums / self._counts).float()


def _shadow_actions(
    measures: EvalMeasures,
    policies: Sequence[Callable],
    grouped: Sequence[tuple[list[int], BatchedActions]],
    observation: Tensor,
    state: TensorDictBase,
    episodes: int,
) -> Tensor:
    """Policy n's actions on policy m's observations [P, E, A], for each pair (m, n): one
    extra ensemble call per group that holds a pair's n (each n shadows one m at a time)."""
    out: list[Tensor | None] = [None] * len(measures.pairs)
    done: set[int] = set()
    for rows, act in grouped:
        member = {row: i for i, row in enumerate(rows)}
        pending = [(p, m, n) for p, (m, n) in enumerate(measures.pairs) if n in member]
        while pending:  # one call per batch in which each n shadows one m
            batch, rest, shadowing = [], [], set()
            for item in pending:
                (rest if item[2] in shadowing else batch).append(item)
                shadowing.add(item[2])
            swapped = observation[rows].clone()
            for _, m, n in batch:
                swapped[member[n]] = observation[m]
            acted = act(swapped)
            for p, _, n in batch:
                out[p] = acted[member[n]]
                done.add(p)
            pending = rest
    for p, (m, n) in enumerate(measures.pairs):
        if p not in done:
            episodes_of_m = slice(m * episodes, (m + 1) * episodes)
            out[p] = policies[n](state[episodes_of_m].clone())["action"]
    return torch.stack(out)


@torch.no_grad()
def evaluate_policies(
    env: EnvBase,
    policies: Sequence[Callable],
    episodes: int,
    seed: int,
    max_steps: int = 1000,
    batched_actions: Sequence[tuple[Sequence[int], BatchedActions]] = (),
    measures: EvalMeasures | None = None,
) -> torch.Tensor:
    """Deterministic returns [M, episodes] of M policies, all episodes stepped together: `env`
    is a vector env of ``M * episodes`` sub-envs (`make_env(task, num_envs=...)`), sub-env
    ``m * episodes + i`` runs episode i of policy m, seeded with `seed + i`. Each policy gets
    the episodes `evaluate_policy` gives it alone (up to the float rounding of a batched
    actor call, which the dynamics amplify over long episodes: docs/design.md section 9); an
    episode ends at its first done (or `max_steps`), as `break_when_any_done` does.

    `batched_actions` lists (rows, act): the policies at `rows` act through one call of `act`
    on their observations [len(rows), episodes, obs] (a fused ensemble's,
    `FusedUpdater.deterministic_actions`) instead of one torchrl call each; every other policy
    acts through one call on its `episodes` sub-envs. `measures` (`EvalMeasures`) also takes
    the episodes' lengths and where pairs of the policies part, changing nothing they do.
    """
    m_count = len(policies)
    if env.batch_size != torch.Size([m_count * episodes]):
        raise ValueError(
            f"{m_count} policies x {episodes} episodes need a vector env of "
            f"{m_count * episodes} sub-envs, got batch size {tuple(env.batch_size)}."
        )
    grouped = [(list(rows), act) for rows, act in batched_actions]
    covered = {row for rows, _ in grouped for row in rows}
    alone = [m for m in range(m_count) if m not in covered]
    seed_episodes(env, [seed + i for _ in range(m_count) for i in range(episodes)])
    state = env.reset()
    returns = torch.zeros(m_count * episodes)
    alive = torch.ones(m_count * episodes, dtype=torch.bool)
    shape = (m_count, episodes)
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(max_steps):
            actions = torch.empty(env.action_spec.shape, dtype=env.action_spec.dtype)
            per_policy = actions.view(*shape, -1)
            observation = state["observation"].view(*shape, -1)
            for rows, act in grouped:
                per_policy[rows] = act(observation[rows])
            for m in alone:
                episodes_of_m = slice(m * episodes, (m + 1) * episodes)
                actions[episodes_of_m] = policies[m](state[episodes_of_m])["action"]
            if measures is not None:
                measures.step(alive.view(shape))
                if measures.pairs:
                    shadows = _shadow_actions(
                        measures, policies, grouped, observation, state, episodes
                    )
                    measures.add(per_policy, shadows, alive.view(shape))
            state["action"] = actions
            transition, state = env.step_and_maybe_reset(state)
            returns += transition["next", "reward"].reshape(-1) * alive
            alive &= ~transition["next", "done"].reshape(-1)
            if not alive.any():
                break
    return returns.view(shape)


class Evaluator:
    """Evaluates a policy (and `source_policy`, APT-RL's mu_psi, or a list of sources) and
    appends a row to `table`.

    Each row holds frames, updates, wall time, the eval return's mean and std, and the `extra`
    scalars given (e.g. the mean beta since the last eval). With a source (APT-RL), also
    `target_eval_return` (the target actor), `source_eval_return` (mu_psi, on the same
    episodes) and `deployed_source` (1: the source is the deployed policy, whose return is
    `eval_return`). With several sources, `source_eval_return` is the leading source's (the
    one deployed, or that would be: `source_index`, also in `deployed_source_index`) and each
    source's return is in `source<i>_eval_return`. A source whose return falls below half its
    first value raises a `SourceErosionWarning` once per source.
    """

    def __init__(
        self,
        env: EnvBase,
        policy: Callable,
        table: MetricsTable,
        settings: EvalSettings,
        source_policy: Callable | Sequence[Callable] | None = None,
    ) -> None:
        self.env, self.policy, self.table = env, policy, table
        if source_policy is None:
            self.source_policies: list[Callable] = []
        elif isinstance(source_policy, (list, tuple)):
            self.source_policies = list(source_policy)
        else:
            self.source_policies = [source_policy]
        self.settings = settings
        self.start = time.perf_counter()
        self.first_row: dict[str, float] | None = None
        self.last_row: dict[str, float] | None = None
        self._erosion_warned: set[int] = set()

    def policy_of(self, source: int | None) -> Callable:
        """The evaluated policy (None) or source `source`'s."""
        return self.policy if source is None else self.source_policies[source]

    def returns(self, policy: Callable) -> torch.Tensor:
        s = self.settings
        return torch.tensor(evaluate_policy(self.env, policy, s.episodes, s.seed, s.max_steps))

    def evaluate(
        self,
        frames: int,
        updates: int,
        extra: dict[str, float] | None = None,
        returns: torch.Tensor | None = None,
        source_returns: torch.Tensor | Sequence[torch.Tensor] | None = None,
        deploy_source: bool = False,
        source_index: int = 0,
    ) -> dict[str, float]:
        """A row at `frames`; `returns` (and `source_returns`, one tensor per source) are the
        episodes' returns when they were computed elsewhere (the `Driver` evaluates all runs
        together); `deploy_source`: source `source_index` is the deployed policy."""
        returns = self.returns(self.policy) if returns is None else returns
        row = {"frames": frames, "updates": updates, "wall_time": time.perf_counter() - self.start}
        deployed = returns
        sources = self.source_policies
        if sources:
            if source_returns is None:
                source_returns = [self.returns(policy) for policy in sources]
            elif isinstance(source_returns, torch.Tensor) and len(sources) == 1:
                source_returns = [source_returns]
            deployed = source_returns[source_index] if deploy_source else returns
        row["eval_return"] = deployed.mean().item()
        row["eval_return_std"] = deployed.std().item() if len(deployed) > 1 else 0.0
        if sources:
            row["target_eval_return"] = returns.mean().item()
            row["source_eval_return"] = source_returns[source_index].mean().item()
            row["deployed_source"] = float(deploy_source)
            if len(sources) > 1:
                row["deployed_source_index"] = float(source_index)
                for i, source in enumerate(source_returns):
                    row[f"source{i}_eval_return"] = source.mean().item()
            self._check_erosion(row, len(sources))
        row.update(extra or {})
        self.table.append(row)
        self.first_row = self.first_row or row
        self.last_row = row
        return row

    def _check_erosion(self, row: dict[str, float], sources: int) -> None:
        keys = (
            ["source_eval_return"]
            if sources == 1
            else [f"source{i}_eval_return" for i in range(sources)]
        )
        for i, key in enumerate(keys):
            first, now = (self.first_row or row)[key], row[key]
            if i not in self._erosion_warned and first > 0 and now < first / 2:
                self._erosion_warned.add(i)
                name = "source actor" if sources == 1 else f"source actor {i}"
                warnings.warn(
                    f"The {name}'s eval return fell from {first:.0f} to {now:.0f} at "
                    f"{row['frames']} frames: the source update is eroding it (with "
                    "source_critic='shared' this is expected; see docs/design.md).",
                    SourceErosionWarning,
                    stacklevel=3,
                )
