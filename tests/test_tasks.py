"""Named tasks and the JointDamping transform."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torchrl.envs import Compose, DoubleToFloat, GymEnv, TransformedEnv
from torchrl.envs.utils import check_env_specs

from aptrl_torchrl import list_tasks, make_env
from aptrl_torchrl.tasks import HALFCHEETAH_DAMPING
from aptrl_torchrl.transforms import JointDamping


def model_of(env):
    return env.base_env._env.unwrapped.model


@pytest.mark.parametrize("level", list(HALFCHEETAH_DAMPING))
def test_damping_task_carries_the_table_values(level):
    env = make_env(f"halfcheetah/damping/{level}", seed=0)
    env.reset()
    np.testing.assert_allclose(model_of(env).dof_damping[3:], HALFCHEETAH_DAMPING[level])
    rollout = env.rollout(50, break_when_any_done=False)
    env.reset()  # the edit survives resets
    np.testing.assert_allclose(model_of(env).dof_damping[3:], HALFCHEETAH_DAMPING[level])
    assert torch.isfinite(rollout["next", "observation"]).all()


def test_damping_task_passes_check_env_specs():
    check_env_specs(make_env("halfcheetah/damping/T4", seed=0))


def test_damping_changes_the_dynamics():
    """From the same state and action, higher damping gives a different next state."""
    gaps = []
    for level in ("source", "T1", "T4"):
        env = make_env(f"halfcheetah/damping/{level}", seed=0)
        td = env.reset()
        gym_env = env.base_env._env.unwrapped
        gym_env.set_state(gym_env.init_qpos, gym_env.init_qvel + 1.0)
        td["action"] = torch.full((6,), 0.5)
        gaps.append(env.step(td)["next", "observation"])
    assert (gaps[0] - gaps[1]).norm() > 1e-3
    assert (gaps[0] - gaps[2]).norm() > (gaps[0] - gaps[1]).norm()


def test_unknown_task_lists_valid_ones():
    with pytest.raises(ValueError, match="halfcheetah/damping/T1"):
        make_env("halfcheetah/damping/T9")
    assert "halfcheetah/damping/source" in list_tasks()


def test_bad_joint_and_negative_damping():
    with pytest.raises(ValueError, match="must be >= 0"):
        JointDamping({"bthigh": -1.0})
    env = TransformedEnv(GymEnv("HalfCheetah-v5"), Compose(JointDamping({"knee": 1.0}),
                                                           DoubleToFloat()))
    with pytest.raises(ValueError, match="bthigh"):
        env.reset()
