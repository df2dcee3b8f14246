"""`EpisodeLedger`: who acted in a run's training episodes, what each actor's episodes
returned, and the reward per step each actor earned lately (training data: their frames count
in the budget; evaluation plays no part)."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

from tensordict import TensorDictBase

from .names import source_name

ACTORS = ("source", "target", "random")


class EpisodeLedger:
    """The actor of each collected frame (`acted`, one call per frame), the return of the
    last finished training episode that one actor played throughout (`last_return`; its reward
    per step: `last_episode_rate`; their count: `episodes`), and each
    actor's mean reward per step over its last `window` frames (`reward_rate`).

    Episodes that changed actor midway (e.g. across the end of the warm-up) have no return;
    their frames still count for the reward rates. With `sources` > 1 the actors are
    ``source`` (source 0), ``source1``, ... (`names.source_name`), ``target`` and ``random``.
    """

    def __init__(self, window: int = 1000, sources: int = 1) -> None:
        self.actors = (*(source_name(i) for i in range(sources)), *ACTORS[1:])
        self.sources = sources
        self._pending: list[str] = []  # this batch's actors, frame by frame
        self._episode: str | None = None  # the actor of the running episode, or "mixed"
        self.returns: dict[str, float] = {}
        # each actor's whole training episodes: how many ended, the last one's reward per step
        self.episodes: dict[str, int] = {}
        self.episode_rates: dict[str, float] = {}
        self._steps = 0  # frames of the running episode
        self.frames = 0  # frames observed
        self.window = window
        self.rewards: dict[str, deque] = {a: deque(maxlen=window) for a in self.actors}

    def acted(self, actor: str) -> None:
        if actor not in self.actors:
            raise ValueError(f"actor must be one of {self.actors}, got {actor!r}.")
        self._pending.append(actor)

    def observe(self, batch: TensorDictBase) -> list[tuple[str, float, int]]:
        """A run's collected frames [T] (with `is_init` and the `RewardSum` episode reward),
        the last T frames whose actors were noted (earlier notes, of frames collected but never
        observed, are dropped). The whole episodes that ended in them: (actor, return, steps)
        each."""
        frames_seen = batch.numel()
        ended: list[tuple[str, float, int]] = []
        if len(self._pending) < frames_seen or "is_init" not in batch.keys():
            self._pending.clear()
            return ended
        self._pending = self._pending[-frames_seen:]
        starts = batch["is_init"].reshape(-1).tolist()
        dones = batch["next", "done"].reshape(-1).tolist()
        totals = batch["next", "episode_reward"].reshape(-1).tolist()
        rewards = batch["next", "reward"].reshape(-1).tolist()
        frames = zip(self._pending, starts, dones, totals, rewards, strict=True)
        for actor, start, done, total, reward in frames:
            self.frames += 1
            self.rewards[actor].append(reward)
            if start:
                self._episode, self._steps = actor, 0
            elif actor != self._episode:
                self._episode = "mixed"
            self._steps += 1
            if done:
                if self._episode in self.actors:
                    self.returns[self._episode] = total
                    self.episodes[self._episode] = self.episodes.get(self._episode, 0) + 1
                    self.episode_rates[self._episode] = total / self._steps
                    ended.append((self._episode, total, self._steps))
                self._episode = None
        self._pending.clear()
        return ended

    def last_return(self, actor: str) -> float:
        """The return of `actor`'s last whole training episode (NaN before one)."""
        return self.returns.get(actor, math.nan)

    def last_episode_rate(self, actor: str) -> float:
        """The reward per step of `actor`'s last whole training episode (NaN before one)."""
        return self.episode_rates.get(actor, math.nan)

    def reward_rate(self, actor: str) -> float:
        """`actor`'s mean reward per step over its last `window` frames (NaN before any)."""
        rewards = self.rewards[actor]
        return sum(rewards) / len(rewards) if rewards else math.nan

    def source_rate_gap(self, source: int = 0) -> float:
        """Source `source`'s reward rate minus the target actor's; before the target actor
        acted, the random warm-up's; before either (a warm-up the sources played throughout),
        the best other source's. +inf without evidence on either side."""
        rate = self.reward_rate(source_name(source))
        gap = rate - self._reference_rate(source)
        return math.inf if math.isnan(gap) else gap

    def _reference_rate(self, source: int) -> float:
        """What source `source` is measured against (`source_rate_gap`); NaN: nothing yet."""
        for actor in ("target", "random"):
            if self.rewards[actor]:
                return self.reward_rate(actor)
        others = [
            self.reward_rate(source_name(i))
            for i in range(self.sources)
            if i != source and self.rewards[source_name(i)]
        ]
        return max(others) if others else math.nan

    def best_source(self, measure: Callable[[str], float] | None = None) -> int:
        """The source with the largest `measure` (an actor's name to a number, NaN without
        evidence; default: `reward_rate`), source 0 without evidence."""
        measure = self.reward_rate if measure is None else measure
        values = [measure(source_name(i)) for i in range(self.sources)]
        known = [(value, -i) for i, value in enumerate(values) if not math.isnan(value)]
        return -max(known)[1] if known else 0

    def source_earns_more(self, source: int | None = None) -> bool:
        """Source `source` (None: `best_source`) earned at least the other actor's reward per
        step (`source_rate_gap`)."""
        return self.source_rate_gap(self.best_source() if source is None else source) >= 0

    def state_dict(self) -> dict[str, Any]:
        rewards = {a: list(r) for a, r in self.rewards.items()}
        return {
            "episode": self._episode,
            "returns": dict(self.returns),
            "rewards": rewards,
            "episodes": dict(self.episodes),
            "episode_rates": dict(self.episode_rates),
            "steps": self._steps,
            "frames": self.frames,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._episode, self.returns = state["episode"], dict(state["returns"])
        self.episodes = dict(state["episodes"])
        self.episode_rates = dict(state["episode_rates"])
        self._steps, self.frames = state["steps"], state["frames"]
        for actor, rewards in state["rewards"].items():
            self.rewards[actor] = deque(rewards, maxlen=self.window)
        self._pending.clear()
