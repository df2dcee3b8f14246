"""Who acts after the warm-up, and which actor is handed to the user (deployed).

An `ActorChoice` sees a run's training data only: the whole training episodes each actor
played (`episode_ended`) and the run's update count (`updated`). It answers at each training
episode's start who plays it (`episode_start`) and, at any time, who is deployed (`deployed`,
the policy evaluated as `eval_return` and saved). Actors are named ``target`` (pi_phi),
``source`` (source 0, mu_psi) and ``source<i>`` for further sources.

* `TargetChoice`: the target actor acts and is deployed (the paper, Algorithm `alg:apt_rl`,
  and the authors' code).
* `EvidenceChoice`: the actor with the largest fresh mean return acts, an actor without fresh
  evidence plays the next episode to be measured again, and the actor of the largest lower
  confidence bound on its fresh returns is deployed (docs/design.md section 25).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

from .evidence import EpisodeEvidence


def source_name(i: int) -> str:
    """The name of source `i`: ``source`` (source 0), ``source<i>`` (i > 0)."""
    return "source" if i == 0 else f"source{i}"


def source_index(actor: str) -> int | None:
    """The source index of a name of `source_name` (None for ``target``)."""
    if actor == "target":
        return None
    return 0 if actor == "source" else int(actor.removeprefix("source"))


class ActorChoice(Protocol):
    """Who acts and who is deployed, from training data only (module docstring)."""

    def episode_start(self) -> str:
        """The actor that plays the training episode starting now (after the warm-up)."""

    def episode_ended(self, actor: str, episode_return: float, steps: int) -> None:
        """`actor` played a whole training episode, from its reset to its end."""

    def updated(self, updates: int) -> None:
        """The run has made `updates` updates in all."""

    def deployed(self) -> str:
        """The actor handed to the user now."""

    def columns(self) -> dict[str, float]:
        """What the choice read, logged with each evaluation row."""

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...


class TargetChoice:
    """The target actor acts after the warm-up and is deployed (the paper, the authors)."""

    def episode_start(self) -> str:
        return "target"

    def episode_ended(self, actor: str, episode_return: float, steps: int) -> None:
        pass

    def updated(self, updates: int) -> None:
        pass

    def deployed(self) -> str:
        return "target"

    def columns(self) -> dict[str, float]:
        return {}

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        pass


class EvidenceChoice:
    """Act and deploy by fresh training returns (docs/design.md section 25).

    Args:
        sources: how many source actors there are besides the target actor.
        max_age: an episode measures its actor's weights for this many updates after it
            ended (`EpisodeEvidence`); an actor whose last measured episode is older plays
            the next one, so that no decision reads a measurement of weights that changed
            more than that since.
        z: the deployed actor is the one of the largest mean fresh return minus `z`
            standard errors.
        frozen_sources: the sources are not trained (no source update): their episodes
            never go stale.

    Who acts at an episode's start: an actor without a fresh episode (the one measured
    longest ago first, the target actor before the sources when none was), else the actor
    of the largest mean fresh return (a source before the target actor on a tie). Who is
    deployed: the actor of the largest lower bound among those with fresh episodes; with none
    yet (frame 0), source 0, the prior the user brought.
    """

    def __init__(
        self, sources: int = 1, max_age: int = 5000, z: float = 1.0, frozen_sources: bool = False
    ) -> None:
        if sources < 1:
            raise ValueError(f"EvidenceChoice chooses between sources and pi_phi: got {sources}.")
        self.sources = tuple(source_name(i) for i in range(sources))
        self.actors = ("target", *self.sources)
        frozen = self.sources if frozen_sources else ()
        self.evidence = EpisodeEvidence(self.actors, max_age, z, frozen)
        self.last_played = {a: -math.inf for a in self.actors}  # update count of each one's
        # last whole episode (kept after its evidence went stale)

    def episode_start(self) -> str:
        stale = [a for a in self.actors if not self.evidence.fresh(a)]
        if stale:
            return min(stale, key=self.last_played.__getitem__)
        return max((*self.sources, "target"), key=self.evidence.mean)

    def episode_ended(self, actor: str, episode_return: float, steps: int) -> None:
        if actor in self.last_played:
            self.evidence.record(actor, episode_return, steps)
            self.last_played[actor] = self.evidence.updates

    def updated(self, updates: int) -> None:
        self.evidence.advance(updates)

    def lower_bounds(self) -> dict[str, float]:
        return {a: self.evidence.lower_bound(a) for a in self.actors}

    def deployed(self) -> str:
        bounds = {a: b for a, b in self.lower_bounds().items() if not math.isnan(b)}
        if not bounds:
            return self.sources[0]
        return max((a for a in (*self.sources, "target") if a in bounds), key=bounds.get)

    def columns(self) -> dict[str, float]:
        columns = {f"lower_bound_{a}": b for a, b in self.lower_bounds().items()}
        columns["evidence_spread"] = self.evidence.spread()
        return columns

    def state_dict(self) -> dict[str, Any]:
        return {"evidence": self.evidence.state_dict(), "last_played": dict(self.last_played)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.evidence.load_state_dict(state["evidence"])
        self.last_played = dict(state["last_played"])
