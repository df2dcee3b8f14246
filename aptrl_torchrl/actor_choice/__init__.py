"""Who acts and who is deployed in an APT-RL run: `ActorChoice`, its rules and their evidence.

`make_actor_choice` builds one; `Run` and the updaters only call it, and a plain loop or
torchrl's `Trainer` can use it too (`ChosenActor`, `ActorChoiceHook`).
"""

from .choices import (
    ActorChoice,
    EvidenceChoice,
    TargetChoice,
    WorthChoice,
    make_actor_choice,
)
from .evidence import Episode, EpisodeEvidence
from .ledger import EpisodeLedger
from .loops import ActorChoiceHook, ChosenActor
from .names import source_index, source_name
from .source_floor import SourceFloor
from .warmup import WarmupSchedule, probed_candidates, probes_do_not_fit

__all__ = [
    "ActorChoice",
    "ActorChoiceHook",
    "ChosenActor",
    "Episode",
    "EpisodeEvidence",
    "EpisodeLedger",
    "EvidenceChoice",
    "SourceFloor",
    "TargetChoice",
    "WarmupSchedule",
    "WorthChoice",
    "make_actor_choice",
    "probed_candidates",
    "probes_do_not_fit",
    "source_index",
    "source_name",
]
