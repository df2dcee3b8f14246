"""`EpisodeEvidence`: each actor's whole training episodes, kept only while they still measure
the actor's current weights.

An entry is one training episode that one actor played from its reset to its end: its return,
its length and the run's update count when it ended. The actor's weights change with every
update after that, so an entry is *fresh* only while at most `max_age` updates have passed
since it was taken; older entries are dropped, never read. An actor that is not trained
(`frozen`, e.g. a source without its source update) keeps its entries, which measure weights
that never change. Training data only: evaluation plays no part.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Episode:
    """One whole training episode of one actor."""

    episode_return: float
    steps: int
    updates: int  # the run's update count when it ended


class EpisodeEvidence:
    """The fresh whole training episodes of each of `actors` (module docstring).

    `lower_bound(actor)` is the mean fresh return minus `z` standard errors, the standard
    deviation pooled over every actor's fresh episodes (returns of one actor spread alike
    across actors on one task; the pooled estimate exists once any actor has two fresh
    episodes, and is 0 before).
    """

    def __init__(
        self, actors: Iterable[str], max_age: int, z: float, frozen: Iterable[str] = ()
    ) -> None:
        if max_age < 1:
            raise ValueError(f"max_age (updates) must be >= 1, got {max_age}.")
        if z < 0:
            raise ValueError(f"z (standard errors) must be >= 0, got {z}.")
        self.actors = tuple(actors)
        self.max_age, self.z = int(max_age), float(z)
        self.frozen = frozenset(frozen)
        self.episodes: dict[str, list[Episode]] = {a: [] for a in self.actors}
        self.updates = 0  # the run's update count at the last `advance`

    def advance(self, updates: int) -> None:
        """The run has made `updates` updates in all: entries older than `max_age` go."""
        self.updates = updates
        for actor, episodes in self.episodes.items():
            if actor not in self.frozen:
                self.episodes[actor] = [e for e in episodes if updates - e.updates <= self.max_age]

    def record(self, actor: str, episode_return: float, steps: int) -> None:
        """A whole training episode `actor` just played (at the current update count)."""
        if actor in self.episodes:
            self.episodes[actor].append(Episode(float(episode_return), int(steps), self.updates))

    def fresh(self, actor: str) -> list[Episode]:
        return self.episodes[actor]

    def mean(self, actor: str) -> float:
        """The mean return of `actor`'s fresh episodes (NaN without any)."""
        episodes = self.episodes[actor]
        return sum(e.episode_return for e in episodes) / len(episodes) if episodes else math.nan

    def spread(self) -> float:
        """The standard deviation of returns within actors, pooled over their fresh
        episodes; 0 until some actor has two."""
        squares, dof = 0.0, 0
        for actor, episodes in self.episodes.items():
            if len(episodes) > 1:
                mean = self.mean(actor)
                squares += sum((e.episode_return - mean) ** 2 for e in episodes)
                dof += len(episodes) - 1
        return math.sqrt(squares / dof) if dof else 0.0

    def lower_bound(self, actor: str) -> float:
        """`actor`'s mean fresh return minus `z` standard errors (NaN without a fresh one)."""
        n = len(self.episodes[actor])
        if not n:
            return math.nan
        return self.mean(actor) - self.z * self.spread() / math.sqrt(n)

    def state_dict(self) -> dict[str, Any]:
        return {
            "updates": self.updates,
            "episodes": {a: [vars(e).copy() for e in es] for a, es in self.episodes.items()},
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.updates = state["updates"]
        self.episodes = {
            a: [Episode(**e) for e in state["episodes"].get(a, [])] for a in self.actors
        }
