"""Named source and target tasks (paper, Appendix `app:exp_details`, table `table:exp`).

`make_env("halfcheetah/damping/T1")` returns a TorchRL env: the gymnasium MuJoCo env wrapped in
`GymEnv`, the task's edits as transforms, float32 observations and the episode return
(`episode_reward`). Every table value and the XML element it sets:

* HalfCheetah-v5 damping: joints bthigh, bshin, bfoot, fthigh, fshin, ffoot ->
  `model.dof_damping` of that joint (`JointDamping`).
* HalfCheetah-v5 reward: forward-reward weight -> weight of `info["reward_forward"]`, the
  control cost keeps weight 1 (`RewardWeights`). The paper's targets are -2, -1, 1, 2 against
  the source's +1, so T3 (weight 1) equals the source: a control.
* Ant-v5 legs (`include_cfrc_ext_in_observation=False`, the paper's 27-dim observation): the
  table's "upper/lower length" are the per-axis components of the capsules' `fromto` ends,
  0.2 for the hip-to-knee geoms `*_leg_geom` and 0.4 for the end pieces `*_ankle_geom`; an
  upper-length change moves the knee body with it. The XML's leg names do not match the
  geometry (forward is +x, left is +y: `front_right_leg` sits at (-x, +y)), so the table's
  names map to the geometry: front-left = `left_leg_geom`/`left_ankle_geom` (+x, +y),
  front-right = `rightback_leg_geom`/`fourth_ankle_geom` (+x, -y), back-left =
  `right_leg_geom`/`right_ankle_geom` (-x, +y), back-right = `back_leg_geom`/
  `third_ankle_geom` (-x, -y). T1, T2 and T4 read the same under the XML's names; T3 does not.
* Humanoid-v5 (348-dim observation): "shin length" is the length of `right_shin1`'s `fromto`
  (0.3); by default the foot body moves with the shin's end so the leg really shortens
  (``geometry="carry"``); ``geometry="literal"`` edits the capsule alone. "Upper arm 0.277" is
  the length of `right_uarm1`/`left_uarm1`'s `fromto` (0.16 * sqrt(3) = 0.2771), scaled by
  value / 0.277 so the source is unchanged; the lower-arm body moves with it by default.
  Sizes are radii (`size[0]`): shins `*_shin1`, feet `*_foot` (spheres), lower arms `*_larm`,
  hands `*_hand` (spheres).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import torch
import yaml
from torchrl.envs import (
    Compose,
    DoubleToFloat,
    EnvBase,
    GymEnv,
    GymWrapper,
    InitTracker,
    RewardSum,
    Transform,
    TransformedEnv,
)

from .transforms import (
    BodyGeometry,
    GeomEdit,
    JointDamping,
    ModelParams,
    MujocoModelTransform,
    RewardWeights,
    read_reward_terms,
)

LEVELS = ("source", "T1", "T2", "T3", "T4")

# half_cheetah.xml's `settotalmass` is deprecated in MuJoCo 4 and warns at every load, which
# MuJoCo also appends to ./MUJOCO_LOG.TXT. Route MuJoCo warnings to `logging`, minus that one.
_KNOWN_WARNING = "compiler attribute 'settotalmass' is deprecated"


def _mujoco_warning(message: str) -> None:
    if _KNOWN_WARNING not in message:
        logging.getLogger("mujoco").warning(message)


if mujoco.get_mju_user_warning() is None:
    mujoco.set_mju_user_warning(_mujoco_warning)

HALFCHEETAH_JOINTS = ("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot")
HALFCHEETAH_DAMPING = dict(
    zip(
        LEVELS,
        [
            (6.0, 4.5, 3.0, 4.5, 3.0, 1.5),  # gymnasium's half_cheetah.xml
            (9.0, 6.0, 3.0, 9.0, 6.0, 3.0),
            (12.0, 9.0, 6.0, 12.0, 9.0, 6.0),
            (15.0, 12.0, 9.0, 15.0, 12.0, 9.0),
            (18.0, 15.0, 12.0, 18.0, 15.0, 12.0),
        ],
        strict=True,
    )
)
HALFCHEETAH_FORWARD_WEIGHT = dict(zip(LEVELS, [1.0, -2.0, -1.0, 1.0, 2.0], strict=True))

# Table rows: fright, fleft, bright, bleft legs, each (upper, lower) length per axis.
ANT_LEGS = {  # table leg -> (upper geom, lower geom) by geometry, see the module docstring
    "front_right": ("rightback_leg_geom", "fourth_ankle_geom"),
    "front_left": ("left_leg_geom", "left_ankle_geom"),
    "back_right": ("back_leg_geom", "third_ankle_geom"),
    "back_left": ("right_leg_geom", "right_ankle_geom"),
}
ANT_SOURCE_LENGTHS = (0.2, 0.4)
ANT_LENGTHS = dict(
    zip(
        LEVELS,
        [
            ((0.2, 0.4), (0.2, 0.4), (0.2, 0.4), (0.2, 0.4)),
            ((0.2, 0.5), (0.2, 0.5), (0.2, 0.5), (0.2, 0.5)),
            ((0.2, 0.2), (0.2, 0.2), (0.2, 0.2), (0.2, 0.2)),
            ((0.2, 0.3), (0.2, 0.3), (0.2, 0.5), (0.2, 0.5)),
            ((0.2, 0.3), (0.2, 0.3), (0.2, 0.3), (0.2, 0.5)),
        ],
        strict=True,
    )
)

HUMANOID_ROWS = (  # (table row, geom, what, source value)
    ("right shin length", "right_shin1", "length", 0.30),
    ("right upper arm", "right_uarm1", "length", 0.277),
    ("left upper arm", "left_uarm1", "length", 0.277),
    ("right shin size", "right_shin1", "radius", 0.049),
    ("left shin size", "left_shin1", "radius", 0.049),
    ("right foot size", "right_foot", "radius", 0.075),
    ("left foot size", "left_foot", "radius", 0.075),
    ("right lower arm size", "right_larm", "radius", 0.031),
    ("left lower arm size", "left_larm", "radius", 0.031),
    ("right hand size", "right_hand", "radius", 0.04),
    ("left hand size", "left_hand", "radius", 0.04),
)
HUMANOID_VALUES = dict(
    zip(
        LEVELS,
        [
            (0.30, 0.277, 0.277, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
            (0.05, 0.277, 0.277, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
            (0.05, 0.139, 0.139, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
            (0.30, 0.277, 0.277, 0.01, 0.01, 0.01, 0.01, 0.031, 0.031, 0.04, 0.04),
            (0.30, 0.277, 0.277, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01),
        ],
        strict=True,
    )
)

GEOMETRY_READINGS = ("carry", "literal")


@dataclass(frozen=True)
class TaskSpec:
    """A gymnasium env id, its kwargs, and the transforms (built per env) that make the task."""

    name: str
    gym_id: str
    gym_kwargs: dict[str, Any] = field(default_factory=dict)
    transforms: Callable[[str], list[Transform]] = lambda geometry: []
    reward_terms: tuple[str, ...] = ()
    values: dict[str, float] = field(default_factory=dict)


def _damping_task(level: str) -> TaskSpec:
    damping = dict(zip(HALFCHEETAH_JOINTS, HALFCHEETAH_DAMPING[level], strict=True))
    return TaskSpec(
        f"halfcheetah/damping/{level}",
        "HalfCheetah-v5",
        transforms=lambda geometry: [JointDamping(damping)],
        values={f"{joint} damping": v for joint, v in damping.items()},
    )


def _reward_task(level: str) -> TaskSpec:
    weight = HALFCHEETAH_FORWARD_WEIGHT[level]
    return TaskSpec(
        f"halfcheetah/reward/{level}",
        "HalfCheetah-v5",
        transforms=lambda geometry: [RewardWeights(forward=weight, ctrl=1.0)],
        reward_terms=("forward", "ctrl"),
        values={"forward reward weight": weight},
    )


def ant_edits(level: str) -> dict[str, GeomEdit]:
    edits = {}
    for (upper, lower), (upper_len, lower_len) in zip(
        ANT_LEGS.values(), ANT_LENGTHS[level], strict=True
    ):
        edits[upper] = GeomEdit(length_scale=upper_len / ANT_SOURCE_LENGTHS[0])
        edits[lower] = GeomEdit(length_scale=lower_len / ANT_SOURCE_LENGTHS[1])
    return edits


def humanoid_edits(level: str, carry_children: bool = True) -> dict[str, GeomEdit]:
    edits: dict[str, dict[str, Any]] = {}
    for (_, geom, what, source), value in zip(HUMANOID_ROWS, HUMANOID_VALUES[level], strict=True):
        entry = edits.setdefault(geom, {"carry_children": carry_children})
        if what == "length":
            entry["length_scale"] = value / source
        else:
            entry["radius"] = value
    return {geom: GeomEdit(**entry) for geom, entry in edits.items()}


def _ant_task(level: str) -> TaskSpec:
    values = {}
    for leg, lengths in zip(ANT_LEGS, ANT_LENGTHS[level], strict=True):
        values[f"{leg} upper length"], values[f"{leg} lower length"] = lengths
    return TaskSpec(
        f"ant/legs/{level}",
        "Ant-v5",
        {"include_cfrc_ext_in_observation": False},
        transforms=lambda geometry: [BodyGeometry(ant_edits(level))],
        values=values,
    )


def _humanoid_task(level: str) -> TaskSpec:
    return TaskSpec(
        f"humanoid/body/{level}",
        "Humanoid-v5",
        transforms=lambda geometry: [
            BodyGeometry(humanoid_edits(level, carry_children=geometry == "carry"))
        ],
        values={row[0]: v for row, v in zip(HUMANOID_ROWS, HUMANOID_VALUES[level], strict=True)},
    )


TASKS: dict[str, TaskSpec] = {
    spec.name: spec
    for make in (_damping_task, _reward_task, _ant_task, _humanoid_task)
    for spec in map(make, LEVELS)
}


PAPER_TASKS = tuple(TASKS)


def list_tasks() -> list[str]:
    """The task names: the paper's 20 (four families, each a source and targets T1-T4), then
    those added with `register_task`."""
    return list(TASKS)


def register_task(
    name: str,
    env_id: str,
    transforms: Sequence[Transform] | Callable[[], Sequence[Transform]] = (),
    env_kwargs: Mapping[str, Any] | None = None,
    overwrite: bool = False,
) -> TaskSpec:
    """Add a task: the gymnasium env `env_id` (with `env_kwargs`) and its `transforms`, e.g.
    ``register_task("hopper/mass/T1", "Hopper-v5", [ModelParams(scale={"body_mass/torso": 2})])``.

    `transforms` is a list (each env gets copies) or a function returning fresh ones. The task
    is then accepted by `make_env`, `list_tasks` and every script's `task=`.
    """
    if name in PAPER_TASKS or (name in TASKS and not overwrite):
        raise ValueError(f"Task {name!r} exists already; pick another name (or overwrite=True).")
    if env_id not in gym.registry:
        raise ValueError(f"Unknown gymnasium env id {env_id!r} for task {name!r}.")
    if callable(transforms):
        build = transforms
    else:
        templates = list(transforms)

        def build() -> list[Transform]:
            return [t.clone() for t in templates]

    spec = TaskSpec(name, env_id, dict(env_kwargs or {}), transforms=lambda geometry: build())
    TASKS[name] = spec
    return spec


def register_tasks(definitions: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """Tasks from plain data (a YAML task file): name -> ``{env_id, env_kwargs, model_params:
    {set: {...}, scale: {...}}}``; returns the names. Re-registering a name replaces it."""
    for name, entry in definitions.items():
        unknown = set(entry) - {"env_id", "env_kwargs", "model_params"}
        if unknown or "env_id" not in entry:
            raise ValueError(
                f"Task {name!r}: needs env_id, may have env_kwargs and model_params; "
                f"got {sorted(entry)}."
            )
        params = entry.get("model_params")
        transforms = [ModelParams(**params)] if params else []
        register_task(name, entry["env_id"], transforms, entry.get("env_kwargs"), overwrite=True)
    return list(definitions)


def load_task_file(path: str | Path) -> list[str]:
    """Register the tasks of a YAML file (the format of `register_tasks`)."""
    definitions = yaml.safe_load(Path(path).read_text()) or {}
    if not isinstance(definitions, dict):
        raise ValueError(f"{path}: a task file maps task names to their definitions.")
    return register_tasks(definitions)


def get_task(task: str) -> TaskSpec:
    """A named task, or a plain gymnasium env id (no edits)."""
    if task in TASKS:
        return TASKS[task]
    if task in gym.registry:
        return TaskSpec(task, task)
    raise ValueError(
        f"Unknown task {task!r}; valid tasks are: {', '.join(TASKS)}, any gymnasium env id, "
        "and tasks added with register_task or a task file."
    )


TASK_TAG = "_aptrl_task"
"""The attribute `make_env` sets on its envs: (task name, geometry), read by `vectorize`."""


def vector_base(gym_envs: Sequence[gym.Env], device: str | torch.device = "cpu") -> GymWrapper:
    """gymnasium envs as one torchrl `GymWrapper` of batch size [N] over a synchronous vector
    env with `AutoresetMode.DISABLED`: torchrl resets the done sub-envs (`_reset` mask), each
    with the env's own unseeded `reset()`, as a single `GymEnv` would."""
    vector = gym.vector.SyncVectorEnv(
        [lambda env=env: env for env in gym_envs],
        autoreset_mode=gym.vector.AutoresetMode.DISABLED,
    )
    return GymWrapper(vector, device=device)


def _task_env(base: GymWrapper, spec: TaskSpec, edits: Sequence[Transform]) -> TransformedEnv:
    """`base` with the task's `edits`, float32 observations, `episode_reward` and `is_init`."""
    if spec.reward_terms:
        read_reward_terms(base, list(spec.reward_terms))
    to_float = DoubleToFloat(in_keys=["observation", *(f"reward_{t}" for t in spec.reward_terms)])
    # InitTracker: torchrl's collectors expect `is_init` (and warn without it)
    return TransformedEnv(base, Compose(*edits, to_float, RewardSum(), InitTracker()))


def make_env(
    task: str,
    seed: int | None = None,
    device: str = "cpu",
    geometry: str = "carry",
    render: tuple[int, int] | None = None,
    num_envs: int | None = None,
) -> TransformedEnv:
    """The named task as a TorchRL env with float32 observations, `episode_reward` and
    `is_init`; with `render=(width, height)` also `pixels` from MuJoCo's offscreen renderer.

    `geometry` picks the reading of the Humanoid length rows: ``"carry"`` (child bodies move
    with a capsule's end) or ``"literal"`` (the capsule alone). The task's model edits are
    applied here, once: a step does no work for them.

    `num_envs=N` gives one env of batch size [N] over a gymnasium synchronous vector env
    (`vector_base`), each sub-env edited; `seed` then seeds sub-env i with ``seed + i``
    (gymnasium's rule), and ``env.reset(seed=[...])`` seeds each one.
    """
    spec = get_task(task)
    if geometry not in GEOMETRY_READINGS:
        raise ValueError(f"geometry must be one of {GEOMETRY_READINGS}, got {geometry!r}.")
    if num_envs is None:
        pixels = {}
        if render is not None:
            width, height = render
            pixels = {"from_pixels": True, "pixels_only": False, "width": width, "height": height}
        base = GymEnv(spec.gym_id, device=device, **spec.gym_kwargs, **pixels)
    else:
        if render is not None:
            raise ValueError("render= needs a single env: leave num_envs unset.")
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}.")
        gym_envs = [gym.make(spec.gym_id, **spec.gym_kwargs) for _ in range(num_envs)]
        base = vector_base(gym_envs, device)
    env = _task_env(base, spec, spec.transforms(geometry))
    for transform in env.transform:
        if isinstance(transform, MujocoModelTransform):
            transform.check(transform.mujoco_env)  # bad names fail here, not at the first reset
            transform.apply()
    if render is None and num_envs is None:
        setattr(env, TASK_TAG, (spec.name, geometry))
    if seed is not None:
        env.set_seed(seed)
    return env


def vectorize(envs: Sequence[EnvBase]) -> TransformedEnv | None:
    """Single envs of one task, built by `make_env`, as one env of batch size [N] that steps
    their own gymnasium envs (model edits, RNG and state included) in one synchronous vector
    env, with the task's other transforms once for the batch; None when the envs are not all
    `make_env` envs of the same task (then step them as a torchrl `SerialEnv`).

    The sub-envs see the gymnasium calls they would see alone, so the same seeds and actions
    give the same transitions bit for bit (`tests/test_tasks.py`).
    """
    tags = {getattr(env, TASK_TAG, None) for env in envs}
    if not envs or len(tags) != 1 or None in tags:
        return None
    name, geometry = tags.pop()
    spec = get_task(name)
    base = vector_base([env.base_env._env for env in envs], envs[0].device)
    edits = [t for t in spec.transforms(geometry) if not isinstance(t, MujocoModelTransform)]
    return _task_env(base, spec, edits)
