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


def test_truncated_and_garbage_files_name_the_path(checkpoint, tmp_path):
    path, *_ = checkpoint
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(path.read_bytes()[:2000])
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint at all" * 10)
    for bad in (truncated, garbage):
        with pytest.raises(ValueError, match=f"{bad}.*truncated, corrupt"):
            load_source(bad)


class Payload:
    """An object whose unpickling would run code: `weights_only` loading refuses it."""

    def __reduce__(self):
        return (print, ("this must never run",))


def test_pickled_code_is_refused(tmp_path, capsys):
    unsafe = tmp_path / "unsafe.pt"
    torch.save({"format": "aptrl-torchrl/checkpoint-v1", "actor": Payload()}, unsafe)
    with pytest.raises(ValueError, match="unsafe.pt"):
        load_source(unsafe)
    assert "this must never run" not in capsys.readouterr().out


def test_nan_weights_are_refused(checkpoint, tmp_path):
    path, *_ = checkpoint
    payload = torch.load(path, weights_only=True)
    key = next(iter(payload["actor"]))
    payload["actor"][key] = payload["actor"][key].clone().fill_(float("nan"))
    poisoned = tmp_path / "nan.pt"
    torch.save(payload, poisoned)
    with pytest.raises(ValueError, match="NaN or inf"):
        load_source(poisoned)


def test_loaded_actor_acts_on_a_plain_float64_gym_env(checkpoint):
    """A torchrl `GymEnv` without `DoubleToFloat` gives float64 observations."""
    path, *_ = checkpoint
    env = GymEnv("HalfCheetah-v5")
    actor, _ = load_source(path, env)
    rollout = env.rollout(5, actor)
    assert rollout["observation"].dtype == torch.float64
    assert rollout.shape == (5,)
