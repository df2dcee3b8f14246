"""Who acts and who is deployed in an APT-RL run: `ActorChoice` and its implementations."""

from .choices import ActorChoice, EvidenceChoice, TargetChoice, source_index, source_name
from .evidence import Episode, EpisodeEvidence

__all__ = [
    "ActorChoice",
    "Episode",
    "EpisodeEvidence",
    "EvidenceChoice",
    "TargetChoice",
    "source_index",
    "source_name",
]
