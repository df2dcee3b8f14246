"""Small networks and synthetic batches shared by the tests."""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Bounded

from aptrl_torchrl.models import make_actor, make_critic

OBS, ACT, HIDDEN = 3, 2, (16, 16)


def action_spec(low: float = -1.0, high: float = 1.0) -> Bounded:
    return Bounded(low, high, shape=(ACT,))


def small_actor(seed: int, low: float = -1.0, high: float = 1.0):
    torch.manual_seed(seed)
    return make_actor(OBS, action_spec(low, high), HIDDEN)


def small_critic(seed: int):
    torch.manual_seed(seed)
    return make_critic(OBS, ACT, HIDDEN)


def random_batch(batch: int = 32, seed: int = 0) -> TensorDict:
    g = torch.Generator().manual_seed(seed)
    return TensorDict(
        {
            "observation": torch.randn(batch, OBS, generator=g),
            "action": torch.rand(batch, ACT, generator=g) * 2 - 1,
            "next": {
                "observation": torch.randn(batch, OBS, generator=g),
                "reward": torch.randn(batch, 1, generator=g),
                "done": torch.zeros(batch, 1, dtype=torch.bool),
                "terminated": torch.zeros(batch, 1, dtype=torch.bool),
            },
        },
        [batch],
    )


def untrained_halfcheetah_checkpoint(path, hidden=(32, 32), seed: int = 7, **extra):
    """A checkpoint of a fresh SAC agent on the HalfCheetah source: (path, env, actor, loss)."""
    from torchrl.objectives import SACLoss

    from aptrl_torchrl import make_env, save_checkpoint
    from aptrl_torchrl.run import make_actor_critic

    env = make_env("halfcheetah/damping/source")
    torch.manual_seed(seed)
    actor, critic = make_actor_critic(env, list(hidden))
    loss = SACLoss(actor, critic, action_spec=env.action_spec)
    save_checkpoint(
        path,
        actor=actor,
        qvalue_params=loss.qvalue_network_params,
        env=env,
        task="halfcheetah/damping/source",
        hidden=list(hidden),
        **extra,
    )
    return path, env, actor, loss
