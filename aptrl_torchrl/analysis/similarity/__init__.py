"""Task similarity (paper Section `sec:task_sim`) and Theorem `thm:bound` on finite MDPs."""

from .bound import FiniteMDP, theorem2_sides
from .measure import VARIANTS, TaskModels, collect_random_transitions, rank_sources, similarity
from .models import DynamicsModel, RewardModel, TrainConfig, Transitions

__all__ = [
    "VARIANTS",
    "DynamicsModel",
    "FiniteMDP",
    "RewardModel",
    "TaskModels",
    "TrainConfig",
    "Transitions",
    "collect_random_transitions",
    "rank_sources",
    "similarity",
    "theorem2_sides",
]
