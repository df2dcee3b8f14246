"""Model-based task similarity (paper Algorithm `alg:task_sim`).

`TaskModels.fit(task)` collects m random-policy transitions of a task (a torchrl collector),
splits them (70% train, 10% held-out for early stopping, 20% test) and trains its dynamics and
reward models. `similarity(source, target)` then gives (Xi^P, Xi^R) on the target's test split,
in one of four readings:

* ``"text"`` (default, the paper's text): the source models' mean L2 prediction error on the
  target's data, mean_k ||f^S(s_k, a_k) - s'_k||.
* ``"pseudocode"``: Algorithm 2 as printed, the *target* models' error on the target's data;
  it measures model error only and reads as a typo (kept for comparison).
* ``"model_gap"`` (the authors' public code): mean_k ||f^S(s_k, a_k) - f^T(s_k, a_k)||.
* ``"calibrated"``: the text's error minus the target models' own error, so that model error
  alone does not read as dissimilarity (a task against itself gives about 0).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import torch
from torchrl.collectors import Collector, RandomPolicy

from ...tasks import make_env
from .models import (
    DynamicsModel,
    RewardModel,
    TrainConfig,
    Transitions,
    prediction_errors,
    train_model,
)

VARIANTS = ("text", "pseudocode", "model_gap", "calibrated")


def collect_random_transitions(task: str, m: int, seed: int = 0) -> Transitions:
    """m transitions of `task` under a uniformly random policy."""
    env = make_env(task, seed=seed)
    torch.manual_seed(seed)
    collector = Collector(env, RandomPolicy(env.action_spec), frames_per_batch=m, total_frames=m)
    batch = next(iter(collector)).reshape(-1)
    collector.shutdown()
    return Transitions(
        batch["observation"],
        batch["action"],
        batch["next", "reward"].reshape(-1),
        batch["next", "observation"],
    )


@dataclass
class TaskModels:
    """A task's data splits and its trained dynamics and reward models."""

    task: str
    train: Transitions
    valid: Transitions
    test: Transitions
    dynamics: DynamicsModel
    reward: RewardModel

    @classmethod
    def fit(
        cls, task: str, m: int = 10_000, seed: int = 0, config: TrainConfig | None = None
    ) -> TaskModels:
        config = config or TrainConfig(seed=seed)
        data = collect_random_transitions(task, m, seed)
        train, valid, test = data.split((0.7, 0.1, 0.2), seed)
        obs_size, action_size = data.observation.shape[-1], data.action.shape[-1]
        dynamics = train_model(DynamicsModel(obs_size, action_size), train, valid, config)
        reward = train_model(RewardModel(obs_size, action_size), train, valid, config)
        return cls(task, train, valid, test, dynamics, reward)


def similarity(
    source: TaskModels, target: TaskModels, variant: str = "text"
) -> tuple[float, float]:
    """(Xi^P, Xi^R) of source against target, on the target's test data; lower is closer."""
    if variant not in VARIANTS:
        raise ValueError(f"Unknown similarity variant {variant!r}; choose one of {VARIANTS}.")
    data = target.test
    out = []
    for source_model, target_model in (
        (source.dynamics, target.dynamics),
        (source.reward, target.reward),
    ):
        if variant == "model_gap":
            with torch.no_grad():
                gap = (source_model.predict(data) - target_model.predict(data)).norm(dim=-1)
            out.append(gap.mean().item())
            continue
        source_error = prediction_errors(source_model, data).mean().item()
        target_error = prediction_errors(target_model, data).mean().item()
        out.append(
            {
                "text": source_error,
                "pseudocode": target_error,
                "calibrated": source_error - target_error,
            }[variant]
        )
    return out[0], out[1]


def rank_sources(
    target: TaskModels,
    sources: Iterable[TaskModels],
    variant: str = "text",
    weight_reward: float = 1.0,
) -> list[tuple[str, float, float]]:
    """Sources from most to least similar to `target`: (task, Xi^P, Xi^R), by Xi^P + w Xi^R."""
    scored = [(s.task, *similarity(s, target, variant)) for s in sources]
    return sorted(scored, key=lambda row: row[1] + weight_reward * row[2])
