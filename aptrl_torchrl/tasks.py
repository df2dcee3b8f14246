"""Named source and target tasks (paper, Appendix `app:exp_details`, table `table:exp`).

`make_env("halfcheetah/damping/T1")` returns a TorchRL env: the gymnasium MuJoCo env wrapped in
`GymEnv`, the task's model edits as transforms, float32 observations and an episode-return
counter (`episode_reward`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from torchrl.envs import Compose, DoubleToFloat, GymEnv, RewardSum, Transform, TransformedEnv

from .transforms import JointDamping

HALFCHEETAH_JOINTS = ("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot")
# Table `table:exp`: HalfCheetah joint damping, source (gymnasium's XML values) and T1-T4.
HALFCHEETAH_DAMPING = {
    "source": (6.0, 4.5, 3.0, 4.5, 3.0, 1.5),
    "T1": (9.0, 6.0, 3.0, 9.0, 6.0, 3.0),
    "T2": (12.0, 9.0, 6.0, 12.0, 9.0, 6.0),
    "T3": (15.0, 12.0, 9.0, 15.0, 12.0, 9.0),
    "T4": (18.0, 15.0, 12.0, 18.0, 15.0, 12.0),
}


@dataclass(frozen=True)
class TaskSpec:
    """A gymnasium env id, its constructor kwargs and the transforms that make the task."""

    name: str
    gym_id: str
    gym_kwargs: dict[str, Any] = field(default_factory=dict)
    transforms: Callable[[], list[Transform]] = list
    description: str = ""


def _damping_task(level: str) -> TaskSpec:
    damping = dict(zip(HALFCHEETAH_JOINTS, HALFCHEETAH_DAMPING[level], strict=True))
    return TaskSpec(
        name=f"halfcheetah/damping/{level}",
        gym_id="HalfCheetah-v5",
        transforms=lambda: [JointDamping(damping)],
        description="dof_damping of " + ", ".join(f"{k}={v}" for k, v in damping.items()),
    )


TASKS: dict[str, TaskSpec] = {
    spec.name: spec for spec in (_damping_task(level) for level in HALFCHEETAH_DAMPING)
}


def list_tasks() -> list[str]:
    """All task names, sources and targets."""
    return list(TASKS)


def get_task(task: str) -> TaskSpec:
    if task not in TASKS:
        raise ValueError(f"Unknown task {task!r}; valid tasks are: {', '.join(TASKS)}.")
    return TASKS[task]


def make_env(task: str, seed: int | None = None, device: str = "cpu") -> TransformedEnv:
    """Build the named task as a TorchRL env with float32 observations and `episode_reward`."""
    spec = get_task(task)
    base = GymEnv(spec.gym_id, device=device, **spec.gym_kwargs)
    env = TransformedEnv(base, Compose(*spec.transforms(), DoubleToFloat(), RewardSum()))
    if seed is not None:
        env.set_seed(seed)
    return env
