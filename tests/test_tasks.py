"""The 20 named tasks and the transforms behind them (the table's values themselves:
`test_paper_table.py`)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import torch
from torchrl.envs import Compose, DoubleToFloat, EnvCreator, GymEnv, SerialEnv, TransformedEnv
from torchrl.envs.utils import check_env_specs

from aptrl_torchrl import list_tasks, make_env
from aptrl_torchrl.tasks import LEVELS
from aptrl_torchrl.transforms import BodyGeometry, GeomEdit, JointDamping, RewardWeights

FAMILIES = ("halfcheetah/damping", "halfcheetah/reward", "ant/legs", "humanoid/body")


def mujoco_env(env):
    return env.base_env._env.unwrapped


def built(task: str, **kwargs):
    env = make_env(task, seed=0, **kwargs)
    env.reset()
    return env, mujoco_env(env).model


def geom(model, name: str) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)


def capsule_length(model, name: str) -> float:
    return 2 * float(model.geom_size[geom(model, name), 1])


def test_exactly_the_twenty_names():
    assert list_tasks() == [f"{f}/{level}" for f in FAMILIES for level in LEVELS]


def test_reward_source_is_the_envs_own_reward():
    """Weights (1, 1) reproduce gymnasium's reward, step by step under the same actions."""
    ours, plain = make_env("halfcheetah/reward/source"), make_env("halfcheetah/damping/source")
    td_ours, td_plain = ours.reset(seed=3), plain.reset(seed=3)
    torch.testing.assert_close(td_ours["observation"], td_plain["observation"])
    for action in torch.rand(20, 6) * 2 - 1:
        td_ours = ours.step(td_ours.set("action", action))
        td_plain = plain.step(td_plain.set("action", action))
        torch.testing.assert_close(td_ours["next", "reward"], td_plain["next", "reward"])
        td_ours, td_plain = td_ours["next"].clone(), td_plain["next"].clone()


@pytest.mark.parametrize(
    "task", [t for t in list_tasks() if t.split("/")[0] in ("ant", "humanoid")]
)
def test_masses_follow_the_geometry(task):
    """The body of every geom whose size changed has a new mass; the others keep theirs."""
    _, source = built(task.rsplit("/", 1)[0] + "/source")
    _, target = built(task)
    resized = {
        int(source.geom_bodyid[g])
        for g in range(source.ngeom)
        if not np.allclose(source.geom_size[g], target.geom_size[g])
    }
    changed = {
        b for b in range(source.nbody) if not np.isclose(source.body_mass[b], target.body_mass[b])
    }
    assert changed == resized and (resized or task.endswith("source"))
    if task == "humanoid/body/T4":
        assert source.body_mass.sum() == pytest.approx(42.12, abs=0.01)
        assert target.body_mass.sum() == pytest.approx(31.01, abs=0.01)


def test_humanoid_shin_reading():
    _, carried = built("humanoid/body/T1")
    _, literal = built("humanoid/body/T1", geometry="literal")
    foot = mujoco.mj_name2id(carried, mujoco.mjtObj.mjOBJ_BODY, "right_foot")
    assert carried.body_pos[foot, 2] == pytest.approx(-0.45 + 0.25)
    assert literal.body_pos[foot, 2] == pytest.approx(-0.45)
    for model in (carried, literal):
        assert capsule_length(model, "right_shin1") == pytest.approx(0.05)


@pytest.mark.parametrize("task", list_tasks())
def test_thousand_random_steps_without_nan(task):
    env = make_env(task, seed=0)
    rollout = env.rollout(1000, break_when_any_done=False)
    assert torch.isfinite(rollout["next", "observation"]).all()
    assert torch.isfinite(rollout["next", "reward"]).all()


@pytest.mark.parametrize("family", FAMILIES)
def test_check_env_specs(family):
    check_env_specs(make_env(f"{family}/T4", seed=0))


def one_step_gaps(family: str) -> dict[str, float]:
    """|s'_target - s'_source| from the source's initial state, one fixed action."""
    nexts = {}
    for level in LEVELS:
        env = make_env(f"{family}/{level}", seed=0)
        td = env.reset()
        gym_env = mujoco_env(env)
        gym_env.set_state(gym_env.init_qpos, gym_env.init_qvel + 0.5)
        td["action"] = env.action_spec.space.high * 0.5
        nexts[level] = env.step(td)["next", "observation"]
    return {lvl: (nexts[lvl] - nexts["source"]).norm().item() for lvl in LEVELS[1:]}


@pytest.mark.parametrize("family", ["halfcheetah/damping", "ant/legs", "humanoid/body"])
def test_targets_change_the_dynamics(family):
    gaps = one_step_gaps(family)
    assert all(g > 1e-4 for g in gaps.values()), gaps
    if family == "halfcheetah/damping":
        assert gaps["T1"] < gaps["T2"] < gaps["T3"] < gaps["T4"], gaps


def test_edits_reach_the_workers_of_a_batched_env():
    env = SerialEnv(2, EnvCreator(lambda: make_env("ant/legs/T1")))
    env.reset()
    env.rollout(5)
    assert env.batch_size == (2,)
    damped = SerialEnv(2, EnvCreator(lambda: make_env("halfcheetah/damping/T4")))
    damped.reset()
    for worker in damped._envs:
        np.testing.assert_allclose(
            mujoco_env(worker).model.dof_damping[3:],
            (18, 15, 12, 18, 15, 12),  # table:exp
        )


def test_unknown_task_lists_valid_ones():
    with pytest.raises(ValueError, match="halfcheetah/damping/T1"):
        make_env("halfcheetah/damping/T9")
    with pytest.raises(ValueError, match="carry"):
        make_env("humanoid/body/T1", geometry="stretched")


def test_bad_transform_input():
    with pytest.raises(ValueError, match="must be >= 0"):
        JointDamping({"bthigh": -1.0})
    with pytest.raises(ValueError, match="> 0"):
        GeomEdit(radius=-0.1)
    with pytest.raises(ValueError, match="> 0"):
        GeomEdit(length_scale=float("nan"))
    with pytest.raises(ValueError, match="finite"):
        RewardWeights(forward=float("inf"))
    env = TransformedEnv(
        GymEnv("HalfCheetah-v5"), Compose(JointDamping({"knee": 1.0}), DoubleToFloat())
    )
    with pytest.raises(ValueError, match="bthigh"):
        env.reset()
    env = TransformedEnv(GymEnv("Ant-v5"), BodyGeometry({"femur": GeomEdit(radius=0.1)}))
    with pytest.raises(ValueError, match="left_ankle_geom"):
        env.reset()


def _transitions(env, actions):
    state, steps = env.reset(), []
    for action in actions:
        state["action"] = action.clone()
        transition, state = env.step_and_maybe_reset(state)
        steps.append(transition)
    return torch.stack(steps, dim=1)


@pytest.mark.parametrize("task", ["halfcheetah/reward/T1", "ant/legs/T3"])
def test_vectorized_envs_step_bit_for_bit_like_a_serial_env(task):
    """`vectorize` (one gymnasium vector env) gives the transitions of a torchrl `SerialEnv`
    of the same `make_env` envs, bit for bit: observations, re-weighted rewards, dones,
    truncation at 1000 steps (HalfCheetah) and early termination (Ant), episode returns."""
    from aptrl_torchrl.tasks import vectorize

    seeds = (0, 1, 2)
    serial = SerialEnv(3, [lambda env=env: env for env in [make_env(task, seed=s) for s in seeds]])
    vector = vectorize([make_env(task, seed=s) for s in seeds])
    low, high = serial.action_spec.space.low, serial.action_spec.space.high
    generator = torch.Generator().manual_seed(1)
    steps = 1050 if task.startswith("halfcheetah") else 300
    actions = [
        low + (high - low) * torch.rand(low.shape, generator=generator) for _ in range(steps)
    ]
    old, new = _transitions(serial, actions), _transitions(vector, actions)
    assert set(old.keys(True, True)) == set(new.keys(True, True))
    for key in old.keys(True, True):
        assert torch.equal(old[key], new[key]), key
    assert old["next", "done"].any()  # an episode ended inside the window
    serial.close()


def test_vectorize_refuses_envs_of_different_tasks_and_custom_envs():
    from aptrl_torchrl.tasks import vectorize

    one, other = make_env("halfcheetah/damping/T1"), make_env("halfcheetah/damping/T2")
    assert vectorize([one, other]) is None
    assert vectorize([one, GymEnv("HalfCheetah-v5")]) is None
    assert vectorize([one, make_env("halfcheetah/damping/T1")]).batch_size == torch.Size([2])


def test_a_vector_task_env_edits_every_sub_env():
    env = make_env("halfcheetah/damping/T4", num_envs=3, seed=5)
    expected = (18, 15, 12, 18, 15, 12)  # table:exp
    for sub_env in env.base_env._env.envs:
        model = sub_env.unwrapped.model
        joints = ("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot")
        damping = [model.dof_damping[model.jnt_dofadr[model.joint(j).id]] for j in joints]
        assert damping == list(expected)
    check_env_specs(env)
    with pytest.raises(ValueError, match="render= needs a single env"):
        make_env("halfcheetah/damping/T4", num_envs=2, render=(32, 32))
