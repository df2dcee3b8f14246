"""`APTLoss` with the authors' options equals a transcription of their public code.

The transcription follows `Apt-RL/algos/algo_utils.py` (`compute_advantage`, `get_total_loss`,
`compute_loss_q`, `compute_loss_pi`) line by line, on a frozen batch, with hand-built networks
and the very noise `APTLoss` drew. Their code draws anew at every policy call; `APTLoss`
shares one draw of a_pi between SAC's actor loss and J2 (an expectation-preserving choice: the
two terms are summed), so the transcription's first two target-policy draws get the same noise.
"""

from __future__ import annotations

import math

import pytest
import torch
from helpers import random_batch, small_actor, small_critic
from tensordict import TensorDict
from test_fused_update import recorded_noise
from torch.distributions import Normal
from torch.nn import functional as F

from aptrl_torchrl.objectives import APTLoss

ALPHA, GAMMA = 0.2, 0.99


# -- the transcription (their names) --------------------------------------------------------
def squashed_gaussian(loss, params_name: str, actor_name: str, obs, noise):
    """`SquashedGaussianMLPActor.forward` at a given noise: tanh(u), Normal log-prob minus
    2 (log 2 - u - softplus(-2u)); loc and scale come from our network."""
    actor = getattr(loss, actor_name)
    with getattr(loss, params_name).to_module(actor):
        dist = actor.get_dist(TensorDict({"observation": obs}, obs.shape[:1]))
    mu, std = dist.root_dist.loc, dist.root_dist.scale
    pi_action = mu + std * noise
    logp_pi = Normal(mu, std).log_prob(pi_action).sum(axis=-1)
    logp_pi = logp_pi - (2 * (math.log(2) - pi_action - F.softplus(-2 * pi_action))).sum(axis=1)
    return torch.tanh(pi_action), logp_pi


def q_functions(loss, params_name: str, network_name: str):
    """q1, q2 of a twin critic, as `MLPQFunction`s: q(o, a) -> [B]."""
    network, params = getattr(loss, network_name), getattr(loss, params_name)

    def make(k):
        def q(o, a):
            with params[k].to_module(network):
                td = TensorDict({"observation": o, "action": a}, o.shape[:1])
                return network(td)["state_action_value"].squeeze(-1)

        return q

    return make(0), make(1)


def compute_advantage(o, a, logp_a, q, q_targ, alpha):
    action_func = torch.min(q[0](o, a), q[1](o, a))
    q_pi_targ = torch.min(q_targ[0](o, a), q_targ[1](o, a))
    value_func = q_pi_targ - alpha * logp_a
    return action_func - value_func


def bce(x, t):
    """`nn.BCELoss()` as their torch computed it (no check that targets lie in [0, 1])."""
    return -(t * x.log().clamp(min=-100) + (1 - t) * (1 - x).log().clamp(min=-100)).mean()


def compute_loss_q(data, pi, q, q_targ, alpha, gamma, noise):
    o, a, r, o2, d = data
    with torch.no_grad():
        a2, logp_a2 = pi(o2, noise)
        q_pi_targ = torch.min(q_targ[0](o2, a2), q_targ[1](o2, a2))
        backup = r + gamma * (1 - d) * (q_pi_targ - alpha * logp_a2)
    return ((q[0](o, a) - backup) ** 2).mean() + ((q[1](o, a) - backup) ** 2).mean()


def compute_loss_pi(o, pi, q, alpha, noise):
    action, logp = pi(o, noise)
    return (alpha * logp - torch.min(q[0](o, action), q[1](o, action))).mean()


def get_total_loss(o, loss_pi, pi, pi_source, q, q_targ, alpha, beta, noises):
    source_action, _ = pi_source(o, noises["B"])
    current_action, _ = pi(o, noises["C"])
    loss_reg = bce(torch.sigmoid(current_action), source_action)
    adv_source = compute_advantage(o, *pi_source(o, noises["D"]), q, q_targ, alpha)
    adv_actual = compute_advantage(o, *pi(o, noises["E"]), q, q_targ, alpha)
    val = torch.mean(adv_source) - torch.mean(adv_actual)
    adv_diff = torch.exp(val)
    adv_diff = torch.tensor(beta) if adv_diff > beta else adv_diff
    return loss_pi + adv_diff * loss_reg, adv_diff


# -- the comparison -------------------------------------------------------------------------
@pytest.mark.parametrize("beta_max", [100.0, 0.5])  # 0.5: their threshold is active
def test_authors_options_equal_their_code(beta_max):
    loss = APTLoss(
        small_actor(0),
        small_critic(1),
        small_actor(2),
        source_qvalue_network=small_critic(3),
        advantage="authors",
        j2="bce",
        beta_grad=True,
        beta_max=beta_max,
        source_critic="own",
        alpha_init=ALPHA,
        fixed_alpha=True,
        loss_function="l2",  # their MSE (torchrl's SACLoss defaults to smooth L1)
    )
    loss.make_value_estimator(gamma=GAMMA)
    with torch.no_grad():  # target critics unlike the critics
        for name in ("target_qvalue_network_params", "target_source_qvalue_network_params"):
            getattr(loss, name).apply_(lambda p: p.add_(0.1 * torch.randn_like(p)))
    batch = random_batch(64, seed=9)
    draws: list[torch.Tensor] = []
    with recorded_noise(draws):
        out = loss(batch.clone())
    boot_pi, a_pi, a_mu, boot_mu, a_pi_adv, a_mu_adv = draws

    def pi(o, noise):
        return squashed_gaussian(loss, "actor_network_params", "actor_network", o, noise)

    def pi_source(o, noise):
        return squashed_gaussian(
            loss, "source_actor_network_params", "source_actor_network", o, noise
        )

    q = q_functions(loss, "qvalue_network_params", "qvalue_network")
    q_targ = q_functions(loss, "target_qvalue_network_params", "qvalue_network")
    q_source = q_functions(loss, "source_qvalue_network_params", "source_qvalue_network")
    q_source_targ = q_functions(
        loss, "target_source_qvalue_network_params", "source_qvalue_network"
    )
    o = batch["observation"]
    data = (
        o,
        batch["action"],
        batch["next", "reward"].squeeze(-1),
        batch["next", "observation"],
        batch["next", "terminated"].squeeze(-1).float(),
    )

    # the source's own SAC update (their `update(..., ac_source, ac_source_targ, ...)`)
    loss_q_source = compute_loss_q(data, pi_source, q_source, q_source_targ, ALPHA, GAMMA, boot_mu)
    loss_pi_source = compute_loss_pi(o, pi_source, q_source, ALPHA, a_mu)
    # the target's update with the source's auxiliary loss
    loss_q = compute_loss_q(data, pi, q, q_targ, ALPHA, GAMMA, boot_pi)
    loss_pi = compute_loss_pi(o, pi, q, ALPHA, a_pi)
    noises = {"B": a_mu, "C": a_pi, "D": a_mu_adv, "E": a_pi_adv}
    total, adv_diff = get_total_loss(o, loss_pi, pi, pi_source, q, q_targ, ALPHA, beta_max, noises)

    tol = {"atol": 1e-5, "rtol": 1e-5}
    torch.testing.assert_close(out["beta"], adv_diff.detach(), **tol)
    torch.testing.assert_close(out["loss_qvalue"], loss_q, **tol)
    torch.testing.assert_close(out["loss_source_qvalue"], loss_q_source, **tol)
    torch.testing.assert_close(out["loss_source_actor"], loss_pi_source, **tol)
    torch.testing.assert_close(out["loss_actor"] + out["loss_transfer"], total, **tol)

    # the gradient reaching phi, through beta included
    phi = list(loss.actor_network_params.values(True, True))
    ours = torch.autograd.grad(out["loss_actor"] + out["loss_transfer"], phi, retain_graph=True)
    theirs = torch.autograd.grad(total, phi, retain_graph=True)
    for a, b in zip(ours, theirs, strict=True):
        torch.testing.assert_close(a, b, **tol)
    # and beta itself carries gradient into phi, unless the clamp is active
    moved = adv_diff.requires_grad and any(
        g is not None and g.abs().sum() > 0
        for g in torch.autograd.grad(adv_diff, phi, allow_unused=True)
    )
    assert moved == (adv_diff.item() < beta_max)
