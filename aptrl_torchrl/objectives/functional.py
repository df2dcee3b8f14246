"""APT-RL's and SAC's loss terms as pure tensor functions: the one copy of the math.

`APTLoss` (the torchrl module, eager) and `FusedUpdate` (the fast path, K runs as batched
ensembles) both compute their losses with these functions, so the two cannot drift apart.
Every function works on any leading batch shape: `APTLoss` passes [B] tensors, `FusedUpdate`
[K, B]. Nothing here owns parameters or draws random numbers.

Notation (paper Section `sec:aptrl`): pi_phi is the target actor, mu_psi the source actor,
Q the min of the twin critic, alpha SAC's temperature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from torch import Tensor
from torch.nn import functional as F
from torchrl.objectives.utils import distance_loss

HALF_LOG_2PI = 0.5 * math.log(2 * math.pi)
LOG_2 = math.log(2.0)
# SafeTanh's clamp of tanh inside (-1, 1) (torchrl's TanhNormal samples)
ACTION_EPS = torch.finfo(torch.float32).resolution

ADVANTAGE_FORMS = ("soft", "q", "authors", "worth")
J2_FORMS = ("cross_entropy", "bce")
BETA_REDUCTIONS = ("batch", "sample")
# the transfer term's units: "nats" (J2 as the paper writes it) or "critic" (J2 weighted by
# mean|Q(s, a_pi)| / TD3_BC_LAMBDA, TD3+BC's normalisation read in the critic's units)
J2_SCALES = ("nats", "critic")
TD3_BC_LAMBDA = 2.5  # Fujimoto and Gu (2021): lambda Q / mean|Q| against the behaviour term


# -- the TanhNormal policy ------------------------------------------------------------------
def normal_log_prob(u: Tensor, loc: Tensor, scale: Tensor) -> Tensor:
    """log N(u; loc, scale) per element, written as torch's `Normal.log_prob`."""
    return -((u - loc) ** 2) / (2 * scale**2) - scale.log() - HALF_LOG_2PI


def tanh_normal_action(
    loc: Tensor, scale: Tensor, noise: Tensor, centre: Tensor, half_range: Tensor
) -> Tensor:
    """TanhNormal's draw a = centre + half_range * tanh(loc + scale * noise), kept inside the
    open box as torchrl's `TanhNormal` keeps it."""
    y = torch.tanh(loc + noise * scale).clamp(-1 + ACTION_EPS, 1 - ACTION_EPS)
    return y * half_range + centre


def tanh_normal_rsample(
    loc: Tensor, scale: Tensor, noise: Tensor, centre: Tensor, half_range: Tensor
) -> tuple[Tensor, Tensor]:
    """TanhNormal's reparametrised action (`tanh_normal_action`) and log pi(a|s), scored at
    the pre-tanh value as torchrl's `compute_rsample_log_prob`."""
    u = loc + noise * scale
    log_det = 2 * (LOG_2 - u - F.softplus(-2 * u)) + half_range.log()
    log_prob = (normal_log_prob(u, loc, scale) - log_det).sum(-1)
    return tanh_normal_action(loc, scale, noise, centre, half_range), log_prob


def tanh_normal_log_prob_at(
    loc: Tensor,
    scale: Tensor,
    action: Tensor,
    centre: Tensor,
    half_range: Tensor,
    eps: float = 1e-6,
) -> Tensor:
    """log pi(a|s) of a TanhNormal at a given action, finite at the box's edges.

    The action is mapped to [-1, 1], clipped to [-1 + eps, 1 - eps] and pulled back through
    tanh: log N(atanh(y); loc, scale) - log(1 - y^2) - log(half_range), summed over action
    dimensions. Inside the box it equals torchrl's `TanhNormal.log_prob`.
    """
    y = ((action - centre) / half_range).clamp(-1 + eps, 1 - eps)
    log_det = torch.log1p(-y.pow(2)) + half_range.log()
    return (normal_log_prob(torch.atanh(y), loc, scale) - log_det).sum(-1)


# -- SAC (appendix `app:sac`) ---------------------------------------------------------------
def soft_state_value(q: Tensor, log_prob: Tensor, alpha: Tensor | float) -> Tensor:
    """V(s) = Q(s, a) - alpha log pi(a|s) at a sampled a ~ pi (one-sample soft value)."""
    return q - alpha * log_prob


def td0_target(reward: Tensor, not_terminated: Tensor, next_value: Tensor, gamma: float) -> Tensor:
    """The soft Bellman backup r + gamma (1 - terminated) V(s')."""
    return reward + gamma * not_terminated * next_value


def twin_critic_loss(prediction: Tensor, target: Tensor, loss_function: str = "l2") -> Tensor:
    """SAC's critic loss: prediction [..., 2, B] of both critics against target [..., B];
    the distance summed over the twins and averaged over the batch -> [...]."""
    target = target.unsqueeze(-2).expand_as(prediction)
    return distance_loss(prediction, target, loss_function=loss_function).sum(-2).mean(-1)


def sac_actor_loss(log_prob: Tensor, q: Tensor, alpha: Tensor | float) -> Tensor:
    """J1 per sample (eq. `eq:sac_loss`): alpha log pi(a|s) - Q(s, a), a ~ pi reparametrised.

    The same term trains the source actor mu_psi on target data (the synchronous update)."""
    return alpha * log_prob - q


def temperature_loss(log_alpha: Tensor, log_prob: Tensor, target_entropy: Tensor) -> Tensor:
    """SAC's temperature loss per sample, -log alpha (log pi(a|s) + target entropy)."""
    return -log_alpha * (log_prob.detach() + target_entropy)


# -- APT-RL's transfer term (eq. `eq:update`) -----------------------------------------------
def advantages(
    form: str,
    alpha: Tensor | float,
    q_pi: Tensor,
    log_pi: Tensor,
    q_mu: Tensor,
    log_mu: Tensor,
    target_q_pi: Tensor | None = None,
    target_q_mu: Tensor | None = None,
    differentiable: bool = False,
    value_scale: float = 1.0,
) -> tuple[Tensor, Tensor]:
    """(A_S, A_T): the advantages of the source's action a_mu ~ mu and the target's a_pi ~ pi.

    * ``"soft"`` (Algorithm 1, eq. `eq:adv`): A(a) = Q(s, a) - alpha log p(a|s) - V(s), with
      V(s) = Q(s, a_pi) - alpha log pi(a_pi|s); so A_T = 0 and A_S - A_T =
      [Q(s, a_mu) - alpha log mu(a_mu|s)] - [Q(s, a_pi) - alpha log pi(a_pi|s)].
    * ``"q"`` (eq. `eq:adv_old`): A(a) = Q(s, a) - V(s), so A_S - A_T = Q(s, a_mu) - Q(s, a_pi).
    * ``"authors"`` (the authors' public code, `compute_advantage`): A(a) = Q(s, a) -
      (Q_target(s, a) - alpha log p(a|s)) with the target critic's Q_target; the entropy
      term has the opposite sign to ``"soft"``, so a confident source raises beta.

    * ``"worth"`` (this library's, measured in docs/design.md section 13): what each policy is
      worth on the target, each under the critic that evaluates it, in reward per step:
      A_S = (1 - gamma) [Q_S(s, a_mu) - alpha log mu(a_mu|s)] with the source's own critic
      Q_S (trained on target data with mu's next actions), A_T = (1 - gamma) [Q(s, a_pi) -
      alpha log pi(a_pi|s)] with the target critic. A_S - A_T estimates V^mu(s) - V^pi(s),
      so beta > 1 exactly where following the source is worth more, and it does not fall
      merely because pi has caught up with its own critic. The caller passes Q_S(s, a_mu)
      as `q_mu` and (1 - gamma) as `value_scale`.

    log_mu is the source's log-prob of its own action. The source's side is detached; the
    target's too, unless `differentiable` (the authors' gradient through beta into phi).
    """
    keep = (lambda t: t) if differentiable else (lambda t: None if t is None else t.detach())
    q_pi, log_pi, target_q_pi = keep(q_pi), keep(log_pi), keep(target_q_pi)
    q_mu, log_mu = q_mu.detach(), log_mu.detach()
    target_q_mu = None if target_q_mu is None else target_q_mu.detach()
    if form == "authors":
        if target_q_pi is None or target_q_mu is None:
            raise ValueError("advantage='authors' needs the target critic's values.")
        return q_mu - (target_q_mu - alpha * log_mu), q_pi - (target_q_pi - alpha * log_pi)
    value = soft_state_value(q_pi, log_pi, alpha)
    if form == "worth":
        return value_scale * soft_state_value(q_mu, log_mu, alpha), value_scale * value
    if form == "soft":
        return soft_state_value(q_mu, log_mu, alpha) - value, soft_state_value(
            q_pi, log_pi, alpha
        ) - value
    if form == "q":
        return q_mu - value, q_pi - value
    raise ValueError(f"advantage must be one of {ADVANTAGE_FORMS}, got {form!r}.")


def advantage_parts(
    q_pi: Tensor, log_pi: Tensor, q_mu: Tensor, log_mu: Tensor
) -> tuple[Tensor, Tensor]:
    """The parts of the soft gap (eq. `eq:adv`), A_S - A_T = q_gap - alpha * log_prob_gap, per
    sample and detached: q_gap = Q(s, a_mu) - Q(s, a_pi), log_prob_gap = log mu(a_mu|s) -
    log pi(a_pi|s). A diagnostic: which of the critic and the entropy terms moves beta_t."""
    return (q_mu - q_pi).detach(), (log_mu - log_pi).detach()


def transfer_weight(gap: Tensor, reduction: str, log_beta_max: float) -> Tensor:
    """beta_t = exp(A_S - A_T) (eq. `eq:adv`) per sample, from the gap [..., B].

    ``"batch"``: one beta per step, exp of the batch mean of the gap (the authors' code);
    ``"sample"``: one per sample. The exponent is clamped at log(beta_max) before ``exp``,
    so a clamped beta carries no gradient (as the authors' `min(exp(.), 100)`).
    """
    if reduction == "batch":
        gap = gap.mean(-1, keepdim=True).expand_as(gap)
    elif reduction != "sample":
        raise ValueError(f"beta_reduction must be one of {BETA_REDUCTIONS}, got {reduction!r}.")
    return gap.clamp(max=log_beta_max).exp()


def policy_cross_entropy(
    loc_pi: Tensor,
    scale_pi: Tensor,
    action_mu: Tensor,
    centre: Tensor,
    half_range: Tensor,
    eps: float = 1e-6,
) -> Tensor:
    """J2 per sample as the paper defines it: -log pi_phi(a_mu|s), a_mu ~ mu_psi (detached)."""
    return -tanh_normal_log_prob_at(loc_pi, scale_pi, action_mu.detach(), centre, half_range, eps)


def binary_cross_entropy_j2(action_pi: Tensor, action_mu: Tensor) -> Tensor:
    """J2 per sample as the authors' code computes it: BCE(sigmoid(a_pi), a_mu), averaged
    over action dimensions, on reparametrised samples (a_pi carries phi's gradient, a_mu is
    detached). The actions are not in [0, 1]: the authors' torch applied BCE's formula
    -[t log sigmoid(x) + (1 - t) log(1 - sigmoid(x))] to them regardless (current torch's
    `BCELoss` refuses such targets; the logits form is the same formula, and its clamp of the
    logs at -100 only acts for |a| > 100)."""
    action_pi, action_mu = torch.broadcast_tensors(action_pi, action_mu.detach())  # sources
    return F.binary_cross_entropy_with_logits(action_pi, action_mu, reduction="none").mean(-1)


@dataclass(frozen=True)
class TransferOptions:
    """How APT-RL's transfer term beta_t * J2 is computed (the options of `APTLoss`)."""

    beta: str | float = "advantage"  # "advantage": exp(A_S - A_T); a float: fixed beta
    advantage: str = "soft"  # `advantages`' form
    j2: str = "cross_entropy"  # `j2_per_sample`'s form
    beta_reduction: str = "batch"  # `transfer_weight`'s reduction
    log_beta_max: float = math.log(100.0)
    beta_grad: bool = False  # differentiate beta * J2 through beta (through A_T) into phi
    log_prob_eps: float = 1e-6  # `tanh_normal_log_prob_at`'s clip inside the box
    return_guard: bool = False  # beta <= exp(the source's measured reward-rate gap)
    j2_scale: str = "nats"  # `transfer_scale`'s units of J2


def transfer_scale(j2_scale: str, q_pi: Tensor) -> Tensor | float:
    """The factor of beta * J2 (`J2_SCALES`): 1 in ``"nats"`` (eq. `eq:update` as written);
    in ``"critic"``, mean_B |Q(s, a_pi)| / `TD3_BC_LAMBDA` over the batch (the last dim of
    `q_pi`, kept), detached. TD3+BC maximises lambda Q / mean|Q| minus its behaviour term;
    multiplied by mean|Q| / lambda that is Q minus the behaviour term weighted in the
    critic's units, so the pull toward the source no longer shrinks as the returns (and Q)
    grow, and beta = 0 is still SAC exactly."""
    if j2_scale == "nats":
        return 1.0
    if j2_scale != "critic":
        raise ValueError(f"j2_scale must be one of {J2_SCALES}, got {j2_scale!r}.")
    return q_pi.detach().abs().mean(-1, keepdim=True) / TD3_BC_LAMBDA


def transfer_term(
    options: TransferOptions,
    advantage_source: Tensor,
    advantage_target: Tensor,
    loc_pi: Tensor,
    scale_pi: Tensor,
    action_pi: Tensor,
    action_mu: Tensor,
    centre: Tensor,
    half_range: Tensor,
    source_rate_gap: Tensor | None = None,
) -> tuple[Tensor, Tensor]:
    """(beta, J2) per sample, so that the transfer loss is mean(beta * J2) (eq. `eq:update`).

    beta: a fixed float, or beta_t = exp(A_S - A_T) (`transfer_weight`), detached unless
    `options.beta_grad`. With `options.return_guard`, beta is at most exp(`source_rate_gap`),
    the source's measured reward per step on its training frames minus the target actor's
    (broadcast over the batch's leading dims; +inf: no evidence): the source must be worth
    more by its critic and by what it earned, and an adversarial source whose critic still
    holds the source task's values gets beta near 0.
    J2: ``"cross_entropy"`` (`policy_cross_entropy`, the paper) or ``"bce"``
    (`binary_cross_entropy_j2`, the authors' code); a_mu enters it detached.
    """
    gap = advantage_source - advantage_target
    if isinstance(options.beta, str):
        beta = transfer_weight(gap, options.beta_reduction, options.log_beta_max)
        beta = beta if options.beta_grad else beta.detach()
        if options.return_guard and source_rate_gap is not None:
            shape = source_rate_gap.shape + (1,) * (beta.ndim - source_rate_gap.ndim)
            capped = torch.minimum(beta, source_rate_gap.reshape(shape).exp())
            if capped.shape != beta.shape:  # the gap must index beta's leading dims
                raise ValueError(
                    f"source_rate_gap of shape {tuple(source_rate_gap.shape)} does not lead "
                    f"beta's shape {tuple(beta.shape)}."
                )
            beta = capped
    else:
        beta = torch.full_like(gap, float(options.beta)).detach()
    if options.j2 == "bce":
        j2 = binary_cross_entropy_j2(action_pi, action_mu)
    elif options.j2 == "cross_entropy":
        j2 = policy_cross_entropy(
            loc_pi, scale_pi, action_mu, centre, half_range, options.log_prob_eps
        )
    else:
        raise ValueError(f"j2 must be one of {J2_FORMS}, got {options.j2!r}.")
    return beta, j2
