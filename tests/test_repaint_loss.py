"""REPAINTLoss: the advantage filter, the ratio to the source policy, kickstarting's decay."""

from __future__ import annotations

import pytest
import torch
from helpers import OBS, random_batch, small_actor
from tensordict import TensorDict
from torchrl.modules import MLP, ValueOperator
from torchrl.objectives import ClipPPOLoss

from aptrl_torchrl.objectives import tanh_normal_log_prob
from aptrl_torchrl.objectives.repaint_loss import REPAINTLoss


def value_net():
    torch.manual_seed(3)
    return ValueOperator(
        MLP(in_features=OBS, out_features=1, num_cells=[16]), in_keys=["observation"]
    )


def ppo_batch(n: int = 32, seed: int = 0) -> TensorDict:
    batch = random_batch(n, seed)
    g = torch.Generator().manual_seed(seed + 1)
    batch.set("advantage", torch.linspace(-1.0, 1.0, n).unsqueeze(-1))
    batch.set("value_target", torch.randn(n, 1, generator=g))
    batch.set("action_log_prob", torch.full((n,), -3.0))  # PPO's default log-prob key
    return batch


def make_loss(**options) -> REPAINTLoss:
    return REPAINTLoss(small_actor(0), value_net(), small_actor(5), entropy_bonus=False, **options)


def test_filter_drops_exactly_the_transitions_below_zeta():
    loss = make_loss(zeta=0.25)
    batch = ppo_batch(33)
    kept = loss.filter_instances(batch)
    advantage = batch["advantage"].squeeze(-1)
    assert kept.batch_size.numel() == int((advantage >= 0.25).sum())
    torch.testing.assert_close(kept["advantage"].squeeze(-1), advantage[advantage >= 0.25])
    assert (kept["advantage"] >= 0.25).all()


def test_instance_loss_uses_the_ratio_to_the_source_policy():
    loss = make_loss(zeta=-10.0)  # keep everything
    batch = ppo_batch(16)
    out = loss.instance_loss(batch.clone())
    # by hand: clipped surrogate with log pi_theta - log pi_S, whatever the stored log-prob
    with loss.actor_network_params.to_module(loss.actor_network):
        log_pi = tanh_normal_log_prob(loss.actor_network.get_dist(batch), batch["action"])
    with loss.source_actor_network_params.to_module(loss.source_actor_network):
        log_mu = tanh_normal_log_prob(loss.source_actor_network.get_dist(batch), batch["action"])
    ratio = (log_pi - log_mu).exp()
    advantage = batch["advantage"].squeeze(-1)
    gain = torch.minimum(ratio * advantage, ratio.clamp(0.8, 1.2) * advantage)
    torch.testing.assert_close(out["loss_instance"], -gain.mean(), rtol=1e-4, atol=1e-5)
    # the old policy's stored log-prob (-3) would give another value
    old = ClipPPOLoss(loss.actor_network, value_net(), entropy_bonus=False)
    assert not torch.isclose(old(batch.clone())["loss_objective"], out["loss_instance"])


def test_instance_loss_with_nothing_kept_is_zero_with_a_graph():
    loss = make_loss(zeta=5.0)
    out = loss.instance_loss(ppo_batch(8))
    assert out["loss_instance"].item() == 0.0 and out["kept_fraction"].item() == 0.0
    out["loss_instance"].backward()


def test_kickstarting_term_decays_and_reaches_only_the_actor():
    loss = make_loss(kickstart_coef=2.0, kickstart_decay=0.5)
    out = loss(ppo_batch(32))
    assert out["kickstart_coef"].item() == 2.0
    out["loss_kickstart"].backward()
    assert any(
        p.grad is not None and p.grad.abs().sum() > 0
        for p in loss.actor_network_params.values(True, True)
    )
    assert all(p.grad is None for p in loss.source_actor_network_params.values(True, True))
    assert all(p.grad is None for p in loss.critic_network_params.values(True, True))
    assert loss.next_iteration() == 1.0 and loss.next_iteration() == 0.5
    with pytest.raises(ValueError):
        make_loss(kickstart_decay=1.5)


def test_source_actor_is_frozen():
    loss = make_loss()
    assert all(not p.requires_grad for p in loss.source_actor_network_params.values(True, True))
    assert loss.tensor_keys.sample_log_prob == "action_log_prob"
