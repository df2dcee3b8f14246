"""Every target of the paper's appendix table (`table:exp`), typed here from the paper and read
back from the compiled MuJoCo models: independent of the package's own tables, so that a typo
or a swapped leg in them fails."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import torch

from aptrl_torchrl import make_env

LEVELS = ("source", "T1", "T2", "T3", "T4")

# HalfCheetah-v3: bthigh, bshin, bfoot, fthigh, fshin, ffoot damping
DAMPING = {
    "source": (6.0, 4.5, 3.0, 4.5, 3.0, 1.5),
    "T1": (9.0, 6.0, 3.0, 9.0, 6.0, 3.0),
    "T2": (12.0, 9.0, 6.0, 12.0, 9.0, 6.0),
    "T3": (15.0, 12.0, 9.0, 15.0, 12.0, 9.0),
    "T4": (18.0, 15.0, 12.0, 18.0, 15.0, 12.0),
}
FORWARD_REWARD = {"source": 1.0, "T1": -2.0, "T2": -1.0, "T3": 1.0, "T4": 2.0}
# Ant-v3: (upper, lower) length of the fright, fleft, bright, bleft legs
ANT = {
    "source": ((0.2, 0.4), (0.2, 0.4), (0.2, 0.4), (0.2, 0.4)),
    "T1": ((0.2, 0.5), (0.2, 0.5), (0.2, 0.5), (0.2, 0.5)),
    "T2": ((0.2, 0.2), (0.2, 0.2), (0.2, 0.2), (0.2, 0.2)),
    "T3": ((0.2, 0.3), (0.2, 0.3), (0.2, 0.5), (0.2, 0.5)),
    "T4": ((0.2, 0.3), (0.2, 0.3), (0.2, 0.3), (0.2, 0.5)),
}
# Humanoid-v3: right shin length, right and left upper arm (lengths); right and left shin,
# foot, lower arm and hand sizes
HUMANOID = {
    "source": (0.30, 0.277, 0.277, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
    "T1": (0.05, 0.277, 0.277, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
    "T2": (0.05, 0.139, 0.139, 0.049, 0.049, 0.075, 0.075, 0.031, 0.031, 0.04, 0.04),
    "T3": (0.30, 0.277, 0.277, 0.01, 0.01, 0.01, 0.01, 0.031, 0.031, 0.04, 0.04),
    "T4": (0.30, 0.277, 0.277, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01),
}


def compiled_model(task: str):
    env = make_env(task, seed=0)
    env.reset()
    return env.base_env._env.unwrapped.model


def geom_id(model, name: str) -> int:
    index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    assert index >= 0, name
    return index


def capsule_length(model, index: int) -> float:
    return 2 * float(model.geom_size[index, 1])


@pytest.mark.parametrize("level", LEVELS)
def test_halfcheetah_damping(level):
    model = compiled_model(f"halfcheetah/damping/{level}")
    joints = ("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot")
    damping = [
        model.dof_damping[model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]]
        for j in joints
    ]
    np.testing.assert_allclose(damping, DAMPING[level], rtol=0, atol=1e-9)


@pytest.mark.parametrize("level", LEVELS)
def test_halfcheetah_forward_reward(level):
    """The reward is the paper's weight times the forward velocity, plus the control cost,
    with the velocity recomputed here from the torso's x position (dt = 0.05 s)."""
    env = make_env(f"halfcheetah/reward/{level}", seed=0)
    gym_env = env.base_env._env.unwrapped
    td = env.reset()
    for action in torch.rand(30, 6, generator=torch.Generator().manual_seed(0)) * 2 - 1:
        x_before = float(gym_env.data.qpos[0])
        td = env.step(td.set("action", action))
        velocity = (float(gym_env.data.qpos[0]) - x_before) / gym_env.dt
        control = -0.1 * float((action**2).sum())
        expected = FORWARD_REWARD[level] * velocity + control
        assert float(td["next", "reward"]) == pytest.approx(expected, abs=1e-4)
        td = td["next"].clone()


def ant_legs(model) -> dict[str, tuple[float, float]]:
    """(upper, lower) per-axis length of each leg, the legs found by where they are: front is
    +x (the forward reward's direction), left is +y; of each leg's three capsules (hip, upper,
    lower) the upper and the lower are the two farthest from the torso."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    torso = data.xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")]
    legs: dict[str, list[tuple[float, float]]] = {}
    for g in range(model.ngeom):
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_CAPSULE:
            continue
        x, y = data.geom_xpos[g, :2] - torso[:2]
        leg = ("front" if x > 0 else "back") + ("left" if y > 0 else "right")
        legs.setdefault(leg, []).append((math.hypot(x, y), capsule_length(model, g)))
    per_axis = {}
    for leg, capsules in legs.items():
        assert len(capsules) == 3, (leg, capsules)
        _, upper, lower = (length / math.sqrt(2) for _, length in sorted(capsules))
        per_axis[leg] = (upper, lower)
    return per_axis


@pytest.mark.parametrize("level", LEVELS)
def test_ant_leg_lengths(level):
    legs = ant_legs(compiled_model(f"ant/legs/{level}"))
    order = ("frontright", "frontleft", "backright", "backleft")  # the table's rows
    measured = [legs[leg] for leg in order]
    np.testing.assert_allclose(measured, ANT[level], rtol=0, atol=1e-6)


def humanoid_row_values(model) -> list[float]:
    """The table's rows in its order: capsule lengths, then radii."""
    lengths = [
        capsule_length(model, geom_id(model, n))
        for n in ("right_shin1", "right_uarm1", "left_uarm1")
    ]
    sized = (
        "right_shin1",
        "left_shin1",
        "right_foot",
        "left_foot",
        "right_larm",
        "left_larm",
        "right_hand",
        "left_hand",
    )
    return lengths + [float(model.geom_size[geom_id(model, n), 0]) for n in sized]


@pytest.mark.parametrize("level", LEVELS)
def test_humanoid_limbs(level):
    """Within 1e-3: the table rounds the arms' 0.16 * sqrt(3) = 0.2771 to 0.277."""
    measured = humanoid_row_values(compiled_model(f"humanoid/body/{level}"))
    np.testing.assert_allclose(measured, HUMANOID[level], rtol=0, atol=1e-3)
