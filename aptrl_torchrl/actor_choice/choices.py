"""Who acts in each training frame of an APT-RL run, and which actor is handed to the user.

An `ActorChoice` sees a run's training data only (evaluation only measures): the frames each
actor played (`act`, `observe`), the loss outputs of each update round (`updated`). It says
who plays each frame (`act`: the warm-up's schedule, then a choice at each training episode's
start) and who is deployed now (`deployed`: the policy evaluated as `eval_return` and saved).
It owns every piece of state this takes: the `EpisodeLedger` (who played which frames, each
actor's returns and reward rates, the return guard's evidence), the `WarmupSchedule`, the
`SourceFloor` where on, and its rule's own evidence. `Run` and the updaters hold none of it.

* `TargetChoice`: the target actor acts after the warm-up and is deployed (the paper,
  Algorithm `alg:apt_rl`, and the authors' code). Also a SAC run's choice (no sources).
* `WorthChoice`: the source acts from an episode's start while the last update round's
  A_S - A_T > 0 (eq. `eq:adv`, ``worth`` form), and is deployed while its recent training
  frames earned at least the target actor's reward per step (docs/design.md section 13).
* `EvidenceChoice`: by fresh training returns, with a lower confidence bound for deployment
  (docs/design.md section 25).

Actors are named by `names`: ``target``, ``source``, ``source<i>``, ``random``.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

from tensordict import TensorDictBase

from .evidence import EpisodeEvidence
from .ledger import EpisodeLedger
from .names import source_index, source_name
from .source_floor import SourceFloor
from .warmup import WarmupSchedule


class ActorChoice(Protocol):
    """Who acts and who is deployed (module docstring). Called, in a training loop, with
    `act` at every frame before the env steps, `observe` with every collected batch (it
    needs ``is_init`` and `RewardSum`'s ``episode_reward``), `updated` after every update
    round, and `deployed` wherever the policy to hand over is needed."""

    sources: int
    ledger: EpisodeLedger
    floor: SourceFloor | None

    def act(self, frame: int, episode_start: bool) -> str:
        """The actor of collected frame `frame` (0-based), at an episode's start or not."""

    def observe(self, batch: TensorDictBase) -> None:
        """The frames [T] last collected, whose actors `act` named."""

    def updated(self, updates: int, losses: TensorDictBase) -> None:
        """An update round ended, `updates` in all; `losses`: its mean loss outputs."""

    def deployed(self) -> str:
        """The actor handed to the user now."""

    def source_rate_gaps(self) -> list[float]:
        """Each source's recent reward per step minus the target actor's (the return
        guard's `APTLoss.source_rate_gap`, `EpisodeLedger.source_rate_gap`)."""

    def columns(self) -> dict[str, float]:
        """What the choice did and read since the last call, for an evaluation row."""

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...


class _Choice:
    """What every rule shares: the warm-up's schedule, the ledger, the floor, the counts of
    who acted since the last evaluation. A rule implements `_episode_start`, `_deployed` and
    optionally `_episode_ended`, `updated`, `_columns`, `_state`; one that chooses between the
    sources and the target actor (`chooses_between_actors`) needs a source."""

    chooses_between_actors = True

    def __init__(
        self,
        sources: int,
        warmup_frames: int,
        source_frames: int = 0,
        probe_frames: int | None = None,
        random_probe: bool = False,
        source_floor: bool = False,
    ) -> None:
        self.sources = sources
        self.warmup_frames = warmup_frames
        self.warmup = WarmupSchedule(sources, source_frames, probe_frames, random_probe)
        self.ledger = EpisodeLedger(sources=max(sources, 1))
        if source_floor and not sources:
            raise ValueError("source_floor keeps APT-RL's source actors: this run has none.")
        if self.chooses_between_actors and not sources:
            raise ValueError(
                f"{type(self).__name__} chooses between APT-RL's source and target actors: "
                "this run has no source actor (use rule='target')."
            )
        self.floor = SourceFloor(sources) if source_floor else None
        self.acting = "target"  # after the warm-up: the actor of the running episode
        self.acted = {"frames": 0, "source": 0}  # frames after the warm-up since the last eval

    # -- acting ---------------------------------------------------------------------------
    def act(self, frame: int, episode_start: bool) -> str:
        if frame < self.warmup_frames:
            actor = self.warmup.actor(frame, self.ledger)
        else:
            if episode_start:
                self.acting = self._episode_start()
            actor = self.acting
            self.acted["frames"] += 1
            self.acted["source"] += int(actor != "target")
        self.ledger.acted(actor)
        return actor

    def _episode_start(self) -> str:
        raise NotImplementedError

    def observe(self, batch: TensorDictBase) -> None:
        for actor, episode_return, steps in self.ledger.observe(batch):
            self._episode_ended(actor, episode_return, steps)

    def _episode_ended(self, actor: str, episode_return: float, steps: int) -> None:
        pass

    def updated(self, updates: int, losses: TensorDictBase) -> None:
        pass

    def deployed(self) -> str:
        """The rule's actor (`_deployed`) once a training frame was observed. Before any (the
        evaluation at frame 0), no rule has evidence: one source is deployed, the prior the
        user brought; of several, none is known to help, and a blind pick can be the one
        that hurts (reward T1: -14372 for the forward source, +13961 for the backward one),
        so the target actor is, whose untrained policy returns about 0 (docs/design.md
        section 25)."""
        if self.ledger.frames == 0 and self.sources:
            return "source" if self.sources == 1 else "target"
        return self._deployed()

    def _deployed(self) -> str:
        raise NotImplementedError

    def ends_episodes(self, frame: int) -> bool:
        """Whether warm-up frame `frame` starts another block or probe (`WarmupSchedule`)."""
        return self.warmup.ends_block(frame)

    # -- the source floor, the return guard -----------------------------------------------
    def floor_due(self) -> bool:
        return self.floor is not None and self.floor.due(self.ledger)

    def keep_sources(self, loss, updated: bool) -> bool:
        """The floor's review on `loss` (`SourceFloor.review`); True where it put weights
        back."""
        return self.floor is not None and self.floor.review(self.ledger, loss, updated)

    def source_rate_gaps(self) -> list[float]:
        return [self.ledger.source_rate_gap(i) for i in range(max(self.sources, 1))]

    # -- what an evaluation row shows -----------------------------------------------------
    def columns(self) -> dict[str, float]:
        if not self.sources:
            return {}
        columns = {"source_acted": self.acted["source"] / max(self.acted["frames"], 1)}
        self.acted = {"frames": 0, "source": 0}
        for actor in self.ledger.actors[:-1]:  # last training episode each actor played
            columns[f"train_return_{actor}"] = self.ledger.last_return(actor)
        if self.floor is not None:  # how often a source's kept weights came back
            columns["source_restores"] = self.floor.restores
        columns.update(self._columns())
        return columns

    def _columns(self) -> dict[str, float]:
        return {}

    # -- resume ---------------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        return {
            "acting": self.acting,
            "acted": dict(self.acted),
            "warmup": self.warmup.state_dict(),
            "ledger": self.ledger.state_dict(),
            "floor": self.floor and self.floor.state_dict(),
            "rule": self._state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.acting, self.acted = state["acting"], dict(state["acted"])
        self.warmup.load_state_dict(state["warmup"])
        self.ledger.load_state_dict(state["ledger"])
        if self.floor is not None:
            self.floor.load_state_dict(state["floor"])
        self._load_state(state["rule"])

    def _state(self) -> dict[str, Any]:
        return {}

    def _load_state(self, state: dict[str, Any]) -> None:
        pass


class TargetChoice(_Choice):
    """The target actor acts after the warm-up and is deployed (the paper, the authors)."""

    chooses_between_actors = False

    def _episode_start(self) -> str:
        return "target"

    def deployed(self) -> str:
        return "target"

    _deployed = deployed


class WorthChoice(_Choice):
    """By the critics' worth and the recent reward rates (docs/design.md sections 13, 21).

    Who acts, at each training episode's start: the candidate source (with several, the one
    of the largest beta_i of the last update round) if its A_S - A_T of that round was > 0,
    else the target actor. Who is deployed: the source of the largest recent reward per step
    (`EpisodeLedger.best_source`) while it earned at least the target actor's (before the
    target actor acted, the random warm-up's; before any frame, the source), else the target
    actor.
    """

    def __init__(self, sources: int, warmup_frames: int, **kwargs) -> None:
        super().__init__(sources, warmup_frames, **kwargs)
        self.worths: list[float] | None = None  # each source's A_S - A_T, last update round
        self.betas: list[float] | None = None  # several sources: each one's beta_i

    def updated(self, updates: int, losses: TensorDictBase) -> None:
        if "advantage_source" not in losses.keys():
            return
        target = float(losses["advantage_target"])
        if "advantage_source0" in losses.keys():  # several sources
            self.worths = [
                float(losses[f"advantage_source{i}"]) - target for i in range(self.sources)
            ]
            self.betas = [float(losses[f"beta{i}"]) for i in range(self.sources)]
        else:
            self.worths = [float(losses["advantage_source"]) - target]

    def _candidate(self) -> int:
        betas = self.betas
        return 0 if betas is None else max(range(len(betas)), key=betas.__getitem__)

    def _episode_start(self) -> str:
        i = self._candidate()
        acts = self.worths is not None and self.worths[i] > 0
        return source_name(i) if acts else "target"

    def _deployed(self) -> str:
        best = self.ledger.best_source()
        return source_name(best) if self.ledger.source_earns_more(best) else "target"

    def _state(self) -> dict[str, Any]:
        return {"worths": self.worths, "betas": self.betas}

    def _load_state(self, state: dict[str, Any]) -> None:
        self.worths, self.betas = state["worths"], state["betas"]


class EvidenceChoice(_Choice):
    """Act and deploy by fresh training returns (docs/design.md section 25).

    Args (besides `_Choice`'s):
        max_age: an episode measures its actor's weights for this many updates after it
            ended (`EpisodeEvidence`); an actor whose last measured episode is older plays
            the next one, so that no decision reads a measurement of weights that have
            changed more than that since.
        z: the deployed actor is the one of the largest mean fresh return minus `z`
            standard errors.
        frozen_sources: the sources are not trained (no source update): their episodes
            never go stale.

    Who acts at an episode's start: an actor without a fresh episode (the one measured
    longest ago first, the target actor before the sources when none was), else the actor
    of the largest mean fresh return (a source before the target actor on a tie). Who is
    deployed: the actor of the largest lower bound among those with fresh episodes; while the
    target actor has none, a source only if it earns at least the reward per step of the
    frames it is measured against (the random warm-up's before the target actor acted), else
    the target actor (before any frame: `_Choice.deployed`).
    """

    def __init__(
        self,
        sources: int,
        warmup_frames: int,
        max_age: int = 5000,
        z: float = 1.0,
        frozen_sources: bool = False,
        **kwargs,
    ) -> None:
        super().__init__(sources, warmup_frames, **kwargs)
        self.names = tuple(source_name(i) for i in range(sources))
        self.candidates = ("target", *self.names)
        self.evidence = EpisodeEvidence(
            self.candidates, max_age, z, self.names if frozen_sources else ()
        )
        # the update count of each one's last whole episode (kept after its evidence went stale)
        self.last_played = {a: -math.inf for a in self.candidates}

    def _episode_start(self) -> str:
        stale = [a for a in self.candidates if not self.evidence.fresh(a)]
        if stale:
            return min(stale, key=self.last_played.__getitem__)
        return max((*self.names, "target"), key=self.evidence.mean)

    def _episode_ended(self, actor: str, episode_return: float, steps: int) -> None:
        if actor in self.last_played:
            self.evidence.record(actor, episode_return, steps)
            self.last_played[actor] = self.evidence.updates

    def updated(self, updates: int, losses: TensorDictBase) -> None:
        self.evidence.advance(updates)

    def lower_bounds(self) -> dict[str, float]:
        return {a: self.evidence.lower_bound(a) for a in self.candidates}

    def _deployed(self) -> str:
        bounds = {a: b for a, b in self.lower_bounds().items() if not math.isnan(b)}
        if "target" in bounds:
            order = (*self.names, "target")
            return max((a for a in order if a in bounds), key=bounds.__getitem__)
        # the target actor has no fresh episode (the warm-up, or its episodes went stale): a
        # source only while it earns at least the reward per step of the frames it is
        # measured against (the target actor's, else the random warm-up's: the return guard's
        # reference, `EpisodeLedger.source_rate_gap`); of those, the largest bound first
        earning = [a for a in self.names if self.ledger.source_earns_more(source_index(a))]
        if not earning:
            return "target"
        return max(earning, key=lambda a: (bounds.get(a, -math.inf), -self.names.index(a)))

    def _columns(self) -> dict[str, float]:
        columns = {f"lower_bound_{a}": b for a, b in self.lower_bounds().items()}
        columns["evidence_spread"] = self.evidence.spread()
        return columns

    def _state(self) -> dict[str, Any]:
        return {"evidence": self.evidence.state_dict(), "last_played": dict(self.last_played)}

    def _load_state(self, state: dict[str, Any]) -> None:
        self.evidence.load_state_dict(state["evidence"])
        self.last_played = dict(state["last_played"])


RULES = {"target": TargetChoice, "worth": WorthChoice, "evidence": EvidenceChoice}


def make_actor_choice(
    rule: str,
    sources: int,
    warmup_frames: int,
    *,
    source_frames: int = 0,
    probe_frames: int | None = None,
    random_probe: bool = False,
    source_floor: bool = False,
    max_age: int = 5000,
    z: float = 1.0,
    frozen_sources: bool = False,
) -> ActorChoice:
    """The `ActorChoice` of `rule` (``target``, ``worth``, ``evidence``) for a run of
    `sources` sources (0: SAC) with `warmup_frames` warm-up frames, the first `source_frames`
    of them acted by the sources (`WarmupSchedule`)."""
    if rule not in RULES:
        raise ValueError(f"choice rule must be one of {tuple(RULES)}, got {rule!r}.")
    shared = dict(
        source_frames=source_frames,
        probe_frames=probe_frames,
        random_probe=random_probe,
        source_floor=source_floor,
    )
    if rule == "evidence":
        return EvidenceChoice(
            sources, warmup_frames, max_age, z, frozen_sources=frozen_sources, **shared
        )
    return RULES[rule](sources, warmup_frames, **shared)


__all__ = [
    "ActorChoice",
    "EvidenceChoice",
    "TargetChoice",
    "WorthChoice",
    "make_actor_choice",
    "source_index",
]
