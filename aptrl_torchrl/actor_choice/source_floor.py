"""`SourceFloor`: APT-RL's source update may not leave a source earning less than it did
unchanged.

The source actor mu_psi is trained with SAC's actor loss on target data (J1(psi), Algorithm
`alg:apt_rl`), against its own critic. That update is where the default's gains come from on
the damping targets (the source runs faster there), but on seeds where the own critic's
estimate runs away it wrecks a good source within a few thousand frames: the backward source
on reward T1 fell from about 14000 to about 1000 on one seed in five, twice (docs/design.md,
section 18). The floor bounds that damage with training data only:

- the **floor** of source i is the reward per step of its first whole training episode: with
  a source-acted warm-up (`collector.source_frames`, the scripts' default), played before any
  update, the unchanged source on the target task; without one, the source as it first plays
  a whole episode after updates began;
- after each later whole training episode of source i that earned more per step than any
  before, its weights (actor, and its own critic with that critic's delayed copy) are kept;
  the critic only once updates have begun: a critic kept from the warm-up is the untrained
  one, and putting it back would have the actor follow an untrained critic again (design
  section 19);
- after one that earned less per step than the floor, the kept weights are put back.

A source that never plays a whole training episode (the target actor acts throughout,
``choice.rule="target"``) is never reviewed. The weights kept are those at the end of
the best episode, the closest to the weights that played it that the run holds; the
optimiser's moments are not put back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import torch
from tensordict import TensorDict

from .ledger import EpisodeLedger
from .names import source_name

KINDS_WITH_OWN_CRITIC = ("actor", "qvalue", "target_qvalue")


@dataclass
class _Kept:
    """One source's floor, its best episode's reward per step and the weights kept then."""

    floor: float = math.nan
    best: float = -math.inf
    episodes: int = 0  # whole training episodes reviewed
    restores: int = 0
    weights: dict[str, dict] = field(default_factory=dict)  # kind -> TensorDict.to_dict()


class SourceFloor:
    """Keeps each source's best weights and puts them back when a source falls below its
    floor (module docstring). `due` says whether a review would act (the fused path then
    copies its weights into the losses first); `review` acts on the loss and says whether it
    put weights back."""

    def __init__(self, sources: int) -> None:
        self.kept = [_Kept() for _ in range(sources)]

    def _new_episode(self, ledger: EpisodeLedger, i: int) -> bool:
        return ledger.episodes.get(source_name(i), 0) > self.kept[i].episodes

    def due(self, ledger: EpisodeLedger) -> bool:
        """A source finished a whole training episode since the last review."""
        return any(self._new_episode(ledger, i) for i in range(len(self.kept)))

    def _kinds(self, loss, updated: bool) -> tuple[str, ...]:
        """What is kept now: the actor, and its own critic once it has been trained."""
        keeps_critic = loss.own_source_critic and updated
        return KINDS_WITH_OWN_CRITIC if keeps_critic else ("actor",)

    @torch.no_grad()
    def review(self, ledger: EpisodeLedger, loss, updated: bool = True) -> bool:
        """Each source's episodes since the last review against its floor and its best, on
        `loss` (an `APTLoss`) in place (`updated`: whether updates have begun); True where
        weights were put back."""
        restored = False
        for i, kept in enumerate(self.kept):
            if not self._new_episode(ledger, i):
                continue
            kept.episodes = ledger.episodes[source_name(i)]
            rate = ledger.last_episode_rate(source_name(i))
            if math.isnan(kept.floor):
                kept.floor = rate
            if rate < kept.floor and kept.weights:
                for kind, weights in kept.weights.items():
                    loss.source_params(i, kind).data.update_(TensorDict.from_dict(weights))
                kept.restores += 1
                restored = True
            elif rate > kept.best:
                kept.best = rate
                kept.weights = {
                    kind: loss.source_params(i, kind).data.clone().to_dict()
                    for kind in self._kinds(loss, updated)
                }
        return restored

    @property
    def restores(self) -> int:
        """How many times a source's kept weights were put back, over all sources."""
        return sum(kept.restores for kept in self.kept)

    def state_dict(self) -> dict[str, Any]:
        return {"kept": [vars(kept).copy() for kept in self.kept]}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.kept = [_Kept(**kept) for kept in state["kept"]]
