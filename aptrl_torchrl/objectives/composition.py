"""APT-RL's objective composed once, over network outputs (Algorithm `alg:apt_rl`).

`transfer_terms` turns the actors' draws and the critics' values into APT-RL's terms: the
source update J1(psi) with its gate, the advantages (with the ``beta_grad`` redraw and the
``"authors"`` form's target-critic values, through callbacks), beta_t * J2 (eq. `eq:update`)
and the diagnostics. `APTLoss` (torchrl modules, one run) and `FusedUpdate` (K runs as one
ensemble) compute the network outputs their own way and both call it, so each formula and each
gate exists once.

Shapes: the target actor's tensors are [..., B] (B samples; `FusedUpdate` adds its runs K in
front); the sources' carry a sources axis first, [S, ..., B]. The loss terms come back per
sample, summed over the sources ([..., B]); the diagnostics per source ([S, ..., B]). The
caller reduces over the samples.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch
from torch import Tensor

from . import functional as F


@dataclass(frozen=True)
class Draws:
    """Reparametrised actions of an actor (or of a stack of sources): action and loc, scale
    [..., B, A]; log_prob [..., B]."""

    action: Tensor
    log_prob: Tensor
    loc: Tensor
    scale: Tensor


@dataclass(frozen=True)
class SourceUpdate:
    """How the sources are trained: `sync` (J1(psi) on target data), `own_critic` (J1 on each
    source's own critic, else on the target critic)."""

    sync: bool = True
    own_critic: bool = True


# (pi's draws, the sources' draws, Q(s, a_pi), Q(s, a_mu)): the advantages' own draws
Redraw = Callable[[], tuple[Draws, Draws, Tensor, Tensor]]
# (a_pi, a_mu) -> the target critic's (Q_target(s, a_pi), Q_target(s, a_mu))
TargetValues = Callable[[Tensor, Tensor], tuple[Tensor, Tensor]]


def transfer_terms(
    options: F.TransferOptions,
    source_update: SourceUpdate,
    alpha: Tensor | float,
    pi: Draws,
    q_pi: Tensor,
    mu: Draws,
    q_mu: Tensor,
    q_mu_own: Tensor | None,
    centre: Tensor,
    half_range: Tensor,
    *,
    value_scale: float,
    source_alpha: Tensor | float | None = None,
    source_rate_gap: Tensor | None = None,
    redraw: Redraw | None = None,
    target_values: TargetValues | None = None,
) -> dict[str, Tensor]:
    """APT-RL's terms per sample, from the actors' draws and the critics' values.

    Args:
        options: the transfer term's options (`functional.TransferOptions`).
        source_update: whether and how the sources are trained (`SourceUpdate`).
        alpha: SAC's temperature of the target actor (broadcast against [..., B]).
        pi: the target actor's draws.
        q_pi: min Q(s, a_pi) of the target critic, its weights detached (differentiable in
            a_pi).
        mu: the sources' draws [S, ...].
        q_mu: min Q(s, a_mu) of the target critic (differentiable in a_mu where J1 trains a
            source on the shared critic).
        q_mu_own: min Q_S(s, a_mu) of each source's own critic, weights detached (None without
            own critics).
        centre: the action box's centre.
        half_range: the action box's half width.
        value_scale: (1 - gamma), the ``"worth"`` form's reward-per-step scale.
        source_alpha: the temperature of J1(psi), broadcast against the sources' [S, ..., B]
            (`APTLoss`'s ``source_alpha``); None: `alpha`.
        source_rate_gap: the return guard's measured gap (`EpisodeLedger.source_rate_gap`).
        redraw: with ``options.beta_grad``, the advantages' own draws (pi's differentiable,
            the sources' detached), so that the gradient of beta * J2 is unbiased.
        target_values: the target critic's values at (a_pi, a_mu), for ``"authors"``.

    With several sources the transfer term sums every source's beta_i * J2_i.

    Returns ``loss_transfer`` (beta * J2 summed over sources, times
    `functional.transfer_scale` of ``options.j2_scale``), ``loss_source_actor`` (J1(psi)
    summed over sources; with ``source_update.sync``), and per
    source the detached ``beta``, ``advantage_source``, ``advantage_target``, ``q_gap``,
    ``log_prob_gap`` and ``cross_entropy`` (J2).
    """
    out: dict[str, Tensor] = {}
    if source_update.sync:
        q_source = q_mu_own if source_update.own_critic else q_mu
        temperature = alpha if source_alpha is None else source_alpha
        loss = F.sac_actor_loss(mu.log_prob, q_source, temperature)
        out["loss_source_actor"] = loss.sum(0)
    if options.advantage == "worth":  # each actor under the critic that evaluates it
        advantage_source, advantage_target = F.advantages(
            options.advantage,
            alpha,
            q_pi,
            pi.log_prob,
            q_mu_own,
            mu.log_prob,
            value_scale=value_scale,
        )
    else:
        adv = (pi, mu, q_pi, q_mu)
        if options.beta_grad:
            if redraw is None:
                raise ValueError("beta_grad needs the advantages' own draws (`redraw`).")
            adv = redraw()
        adv_pi, adv_mu, adv_q_pi, adv_q_mu = adv
        with torch.set_grad_enabled(options.beta_grad and torch.is_grad_enabled()):
            target_q = (None, None)
            if options.advantage == "authors":
                if target_values is None:
                    raise ValueError("advantage='authors' needs the target critic's values.")
                target_q = target_values(adv_pi.action, adv_mu.action)
            advantage_source, advantage_target = F.advantages(
                options.advantage,
                alpha,
                adv_q_pi,
                adv_pi.log_prob,
                adv_q_mu,
                adv_mu.log_prob,
                *target_q,
                differentiable=options.beta_grad,
            )
    beta, cross_entropy = F.transfer_term(
        options,
        advantage_source,
        advantage_target,
        pi.loc,
        pi.scale,
        pi.action,
        mu.action,
        centre,
        half_range,
        source_rate_gap,
    )
    scale = F.transfer_scale(options.j2_scale, q_pi)  # [..., 1]: one per batch
    out["loss_transfer"] = (beta * cross_entropy * scale).sum(0)
    q_gap, log_prob_gap = F.advantage_parts(q_pi, pi.log_prob, q_mu, mu.log_prob)
    sources = mu.log_prob.shape[:1]
    out.update(
        beta=beta.detach(),
        advantage_source=advantage_source.detach(),
        advantage_target=advantage_target.detach().expand(*sources, *q_pi.shape),
        q_gap=q_gap,
        log_prob_gap=log_prob_gap,
        cross_entropy=cross_entropy.detach(),
    )
    return out
