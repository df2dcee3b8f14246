"""`EpisodeLedger`: who acted in a run's training episodes, and what each actor's episodes
returned (training data: their frames count in the budget; evaluation plays no part)."""

from __future__ import annotations

import math
from typing import Any

from tensordict import TensorDictBase

ACTORS = ("source", "target", "random")


class EpisodeLedger:
    """The actor of each collected frame (`acted`, one call per frame) and the return of the
    last finished training episode that one actor played throughout (`last_return`).

    Episodes that changed actor midway (e.g. across the end of the warm-up) count for none.
    """

    def __init__(self) -> None:
        self._pending: list[str] = []  # this batch's actors, frame by frame
        self._episode: str | None = None  # the actor of the running episode, or "mixed"
        self.returns: dict[str, float] = {}

    def acted(self, actor: str) -> None:
        if actor not in ACTORS:
            raise ValueError(f"actor must be one of {ACTORS}, got {actor!r}.")
        self._pending.append(actor)

    def observe(self, batch: TensorDictBase) -> None:
        """A run's collected frames [T] (with `is_init` and the `RewardSum` episode reward),
        in the order their actors were noted."""
        if not self._pending or "is_init" not in batch.keys():
            self._pending.clear()
            return
        starts = batch["is_init"].reshape(-1).tolist()
        dones = batch["next", "done"].reshape(-1).tolist()
        totals = batch["next", "episode_reward"].reshape(-1).tolist()
        for actor, start, done, total in zip(self._pending, starts, dones, totals, strict=True):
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

    def state_dict(self) -> dict[str, Any]:
        return {"episode": self._episode, "returns": dict(self.returns)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._episode, self.returns = state["episode"], dict(state["returns"])
        self._pending.clear()
