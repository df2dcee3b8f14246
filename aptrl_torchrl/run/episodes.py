"""`EpisodeLedger`: who acted in a run's training episodes, what each actor's episodes
returned, and the reward per step each actor earned lately (training data: their frames count
in the budget; evaluation plays no part)."""

from __future__ import annotations

import math
from collections import deque
from typing import Any

from tensordict import TensorDictBase

ACTORS = ("source", "target", "random")


class EpisodeLedger:
    """The actor of each collected frame (`acted`, one call per frame), the return of the
    last finished training episode that one actor played throughout (`last_return`), and each
    actor's mean reward per step over its last `window` frames (`reward_rate`).

    Episodes that changed actor midway (e.g. across the end of the warm-up) have no return;
    their frames still count for the reward rates.
    """

    def __init__(self, window: int = 1000) -> None:
        self._pending: list[str] = []  # this batch's actors, frame by frame
        self._episode: str | None = None  # the actor of the running episode, or "mixed"
        self.returns: dict[str, float] = {}
        self.window = window
        self.rewards: dict[str, deque] = {a: deque(maxlen=window) for a in ACTORS}

    def acted(self, actor: str) -> None:
        if actor not in ACTORS:
            raise ValueError(f"actor must be one of {ACTORS}, got {actor!r}.")
        self._pending.append(actor)

    def observe(self, batch: TensorDictBase) -> None:
        """A run's collected frames [T] (with `is_init` and the `RewardSum` episode reward),
        the last T frames whose actors were noted (earlier notes, of frames collected but never
        observed, are dropped)."""
        frames_seen = batch.numel()
        if len(self._pending) < frames_seen or "is_init" not in batch.keys():
            self._pending.clear()
            return
        self._pending = self._pending[-frames_seen:]
        starts = batch["is_init"].reshape(-1).tolist()
        dones = batch["next", "done"].reshape(-1).tolist()
        totals = batch["next", "episode_reward"].reshape(-1).tolist()
        rewards = batch["next", "reward"].reshape(-1).tolist()
        frames = zip(self._pending, starts, dones, totals, rewards, strict=True)
        for actor, start, done, total, reward in frames:
            self.rewards[actor].append(reward)
            if start:
                self._episode = actor
            elif actor != self._episode:
                self._episode = "mixed"
            if done:
                if self._episode in ACTORS:
                    self.returns[self._episode] = total
                self._episode = None
        self._pending.clear()

    def last_return(self, actor: str) -> float:
        """The return of `actor`'s last whole training episode (NaN before one)."""
        return self.returns.get(actor, math.nan)

    def reward_rate(self, actor: str) -> float:
        """`actor`'s mean reward per step over its last `window` frames (NaN before any)."""
        rewards = self.rewards[actor]
        return sum(rewards) / len(rewards) if rewards else math.nan

    def source_rate_gap(self) -> float:
        """The source's reward rate minus the target actor's (before the target actor acted:
        the random warm-up's); +inf without evidence on either side."""
        source = self.reward_rate("source")
        other = self.reward_rate("target" if self.rewards["target"] else "random")
        gap = source - other
        return math.inf if math.isnan(gap) else gap

    def source_earns_more(self) -> bool:
        """The source earned at least the other actor's reward per step (`source_rate_gap`)."""
        return self.source_rate_gap() >= 0

    def state_dict(self) -> dict[str, Any]:
        rewards = {a: list(r) for a, r in self.rewards.items()}
        return {"episode": self._episode, "returns": dict(self.returns), "rewards": rewards}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._episode, self.returns = state["episode"], dict(state["returns"])
        for actor, rewards in state.get("rewards", {}).items():
            self.rewards[actor] = deque(rewards, maxlen=self.window)
        self._pending.clear()
