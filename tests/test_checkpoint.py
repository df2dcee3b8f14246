"""Checkpoints round-trip, and `load_source` refuses an env whose specs differ."""

from __future__ import annotations

import pytest
import torch
from helpers import untrained_halfcheetah_checkpoint
from torchrl.envs import GymEnv
from torchrl.envs.utils import ExplorationType, set_exploration_type

from aptrl_torchrl import load_source, make_env
from aptrl_torchrl.checkpoint import load_qvalue_params


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    path = tmp_path_factory.mktemp("ckpt") / "checkpoint.pt"
    return untrained_halfcheetah_checkpoint(
        path, config={"seed": 3}, metadata={"eval_return": 12.5}
    )


def test_load_source_restores_the_actor(checkpoint):
    path, env, actor, _ = checkpoint
    source, info = load_source(path, make_env("halfcheetah/damping/T4"))
    assert info["task"] == "halfcheetah/damping/source"
    assert info["metadata"]["eval_return"] == 12.5
    assert info["config"] == {"seed": 3}
    td = env.reset()
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        torch.testing.assert_close(source(td.clone())["action"], actor(td.clone())["action"])


def test_twin_critic_weights_round_trip(checkpoint):
    path, _, _, loss = checkpoint
    params = load_qvalue_params(path)
    for key, value in loss.qvalue_network_params.items(True, True):
        torch.testing.assert_close(params[key], value.detach())


def test_mismatched_env_names_both_shapes(checkpoint):
    path, *_ = checkpoint
    with pytest.raises(ValueError, match=r"\[17\].*\[3\]"):
        load_source(path, GymEnv("Pendulum-v1"))


def test_not_a_checkpoint(tmp_path):
    bogus = tmp_path / "bogus.pt"
    torch.save({"weights": 1}, bogus)
    with pytest.raises(ValueError, match="not an aptrl-torchrl checkpoint"):
        load_source(bogus)
    with pytest.raises(FileNotFoundError):
        load_source(tmp_path / "missing.pt")


def test_own_source_critic_starts_from_the_checkpoint(checkpoint):
    """`APTLoss(source_critic="own")` loads the checkpoint's twin critic into the source critic
    and its target (the source keeps its own value estimates)."""
    from aptrl_torchrl import APTLoss, load_source_critic
    from aptrl_torchrl.run import make_actor_critic

    path, env, _, sac = checkpoint
    source, _ = load_source(path, env)
    source_critic, params = load_source_critic(path)
    actor, critic = make_actor_critic(env, [16])
    loss = APTLoss(
        actor, critic, source, source_qvalue_network=source_critic, source_qvalue_params=params
    )
    for name in ("source_qvalue_network_params", "target_source_qvalue_network_params"):
        got = getattr(loss, name).flatten_keys(".")
        for key, value in sac.qvalue_network_params.flatten_keys(".").items():
            assert torch.equal(got[key], value.detach()), (name, key)
