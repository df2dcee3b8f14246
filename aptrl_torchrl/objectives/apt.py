"""`APTLoss`: advantage-based policy transfer (APT-RL, Section `sec:aptrl`, Algorithm `alg:apt_rl`).

APT-RL is SAC on the target task plus two terms:

* the transfer term beta_t * J2(phi) (eq. `eq:update`), with the cross-entropy
  J2(phi) = E_{a~mu_psi}[-log pi_phi(a|s)] between the source actor mu_psi and the target
  actor pi_phi, weighted by beta_t = exp(A_S - A_T) (eq. `eq:adv_old` / `eq:adv`);
* the synchronous source update J1(psi) (Section "Synchronous update of the source policy"):
  SAC's actor loss (eq. `eq:sac_loss`) of the source actor on the same target batch.

Paper text and the authors' public code disagree in places; the defaults follow
`DESIGN.md` and the other reading is one option away:

============================  ==============================  ===============================
option                        default (paper / DESIGN.md)     alternative
============================  ==============================  ===============================
``advantage``                 ``"soft"``: Algorithm 1's       ``"q"``: eq. `eq:adv_old`,
                              eq. `eq:adv`                    V cancels
``beta_reduction``            ``"batch"``: one beta per step  ``"sample"``: a weight per
                              (the authors' code)             sample
``beta_max``                  100 (the authors' code)         any positive float
``source_critic``             ``"shared"``: J1(psi) uses the  ``"own"``: the authors' code,
                              target critic (paper's J1)      a separate source critic
J2                            the paper's cross-entropy       (the authors' code uses a
                                                              binary cross-entropy; not
                                                              implemented)
============================  ==============================  ===============================
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import ProbabilisticTensorDictSequential, TensorDictModule
from torch import Tensor
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import SACLoss
from torchrl.objectives.sac import compute_rsample_log_prob
from torchrl.objectives.utils import _vmap_func, distance_loss

BETA_MODES = ("advantage",)
ADVANTAGE_FORMS = ("soft", "q")
BETA_REDUCTIONS = ("batch", "sample")
SOURCE_CRITICS = ("shared", "own")


def tanh_normal_log_prob(dist, action: Tensor, eps: float = 1e-6) -> Tensor:
    """log pi(a|s) of a torchrl `TanhNormal` at a given action, finite at the box's edges.

    The action is mapped to [-1, 1], clipped to [-1 + eps, 1 - eps] and pulled back through
    tanh: log N(atanh(y); loc, scale) - log(1 - y^2) - log((high - low) / 2), summed over
    action dimensions. Inside the box it equals `dist.log_prob(action)`.
    """
    half_range = (dist.high - dist.low) / 2
    centre = (dist.high + dist.low) / 2
    y = ((action - centre) / half_range).clamp(-1 + eps, 1 - eps)
    normal_log_prob = dist.root_dist.log_prob(torch.atanh(y))
    log_det = torch.log1p(-y.pow(2)) + torch.log(half_range)
    return (normal_log_prob - log_det).sum(-1)


class APTLoss(SACLoss):
    """SAC's losses for the target actor pi_phi and twin critic, plus APT-RL's transfer terms.

    Args:
        actor_network: the target actor pi_phi (a `ProbabilisticActor` with a `TanhNormal`).
        qvalue_network: one Q(s, a) network; cloned into SAC's twin critic Q_theta.
        source_actor_network: the source actor mu_psi, same in/out keys as the actor.
        beta: ``"advantage"`` for beta_t = exp(A_S - A_T) (eq. `eq:adv`), or a float for a
            fixed beta (the paper's ablation, Fig. `fig:ablationstudy`). ``beta=0.0`` with
            ``sync_source=False`` gives exactly SAC's losses and gradients.
        advantage: ``"soft"`` (default): A_S - A_T = E_mu[Q - alpha log mu] - E_pi[Q - alpha
            log pi], the second advantage equation `eq:adv` that Algorithm 1 uses. ``"q"``:
            A_S - A_T = Q(s, a_mu) - Q(s, a_pi), eq. `eq:adv_old`, where V(s) cancels.
            Q is the min of the twin critic, alpha SAC's temperature; nothing is
            differentiated through beta.
        beta_reduction: ``"batch"``: one beta per gradient step, exp of the batch mean of
            A_S - A_T (the authors' code); ``"sample"``: a beta for each sample.
        beta_max: clamp of beta; the exponent is clamped at log(beta_max) before ``exp``.
        sync_source: train mu_psi with J1(psi) (`loss_source_actor`) on the target batch,
            with SAC's temperature alpha of the target actor.
        source_critic: ``"shared"``: J1(psi) uses the target critic Q_theta (the paper's J1);
            ``"own"``: the source keeps its own twin critic (`source_qvalue_network`, load its
            weights into `source_qvalue_network_params`), trained with SAC's critic loss on
            target data (`loss_source_qvalue`), as the authors' code does.
        source_qvalue_network: the source critic's Q(s, a) module, for ``source_critic="own"``.
        log_prob_eps: clip of actions inside the box for log pi(a_mu|s), see
            `tanh_normal_log_prob`.
        **sac_kwargs: any `SACLoss` option (``alpha_init``, ``fixed_alpha``, ...).

    The forward returns SAC's ``loss_actor``, ``loss_qvalue``, ``loss_alpha``, ``alpha``,
    ``entropy`` and ``loss_transfer`` (beta * J2), ``loss_source_actor`` (J1(psi), when
    ``sync_source``), ``loss_source_qvalue`` (with ``source_critic="own"``) and the detached
    diagnostics ``beta``, ``advantage_source``, ``advantage_target`` and ``cross_entropy`` (J2).
    The advantages are measured against SAC's soft value V(s) = Q(s, a_pi) - alpha log pi(a_pi|s)
    of the target actor (one sample), so under ``"soft"`` the target's advantage is 0 by
    construction and the source's is the exponent of beta.
    """

    @dataclass
    class _AcceptedKeys(SACLoss._AcceptedKeys):
        """SAC's keys; the source actor reads and writes the same keys as the target actor."""

    default_keys = _AcceptedKeys

    def __init__(
        self,
        actor_network: ProbabilisticTensorDictSequential,
        qvalue_network: TensorDictModule,
        source_actor_network: ProbabilisticTensorDictSequential,
        *,
        beta: str | float = "advantage",
        advantage: str = "soft",
        beta_reduction: str = "batch",
        beta_max: float = 100.0,
        sync_source: bool = True,
        source_critic: str = "shared",
        source_qvalue_network: TensorDictModule | None = None,
        log_prob_eps: float = 1e-6,
        **sac_kwargs,
    ) -> None:
        if isinstance(beta, str) and beta not in BETA_MODES:
            raise ValueError(f"beta must be 'advantage' or a float, got {beta!r}.")
        if not isinstance(beta, str) and not (math.isfinite(beta) and beta >= 0):
            raise ValueError(f"A fixed beta must be a finite float >= 0, got {beta!r}.")
        _check_choice("advantage", advantage, ADVANTAGE_FORMS)
        _check_choice("beta_reduction", beta_reduction, BETA_REDUCTIONS)
        _check_choice("source_critic", source_critic, SOURCE_CRITICS)
        if not beta_max > 0:
            raise ValueError(f"beta_max must be > 0, got {beta_max}.")
        if (source_critic == "own") != (source_qvalue_network is not None):
            raise ValueError(
                "source_qvalue_network is needed with, and only with, source_critic='own'."
            )
        super().__init__(actor_network, qvalue_network, **sac_kwargs)
        self.beta_mode = beta
        self.advantage = advantage
        self.beta_reduction = beta_reduction
        self.log_beta_max = math.log(beta_max)
        self.sync_source = sync_source
        self.source_critic = source_critic
        self.log_prob_eps = log_prob_eps
        self.convert_to_functional(source_actor_network, "source_actor_network")
        self._set_in_keys()
        if not sync_source:
            self.source_actor_network_params.requires_grad_(False)
        if source_critic == "own":
            self.convert_to_functional(
                source_qvalue_network,
                "source_qvalue_network",
                self.num_qvalue_nets,
                create_target_params=True,
            )
            self._vmap_source_qnetworkN0 = _vmap_func(
                self.source_qvalue_network, (None, 0), randomness=self.vmap_randomness
            )

    # -- keys -----------------------------------------------------------------------------
    def _set_in_keys(self):
        super()._set_in_keys()
        source = self.__dict__.get("_modules", {}).get("source_actor_network")
        if source is not None:  # None while SACLoss.__init__ sets its keys
            self._in_keys = sorted(set(self._in_keys) | set(source.in_keys), key=str)

    @property
    def out_keys(self):
        if self._out_keys is None:
            keys = ["loss_actor", "loss_qvalue", "loss_alpha", "loss_transfer"]
            if self.sync_source:
                keys.append("loss_source_actor")
            if self.source_critic == "own":
                keys.append("loss_source_qvalue")
            keys += ["alpha", "entropy", "beta", "advantage_source", "advantage_target"]
            self._out_keys = keys + ["cross_entropy"]
        return self._out_keys

    @out_keys.setter
    def out_keys(self, values):
        self._out_keys = values

    # -- pieces ---------------------------------------------------------------------------
    def _min_q(self, tensordict: TensorDictBase, action: Tensor, params, vmap_fn) -> Tensor:
        td_q = tensordict.select(*self.qvalue_network.in_keys, strict=False)
        td_q.set(self.tensor_keys.action, action)
        td_q = vmap_fn(td_q, params)
        return td_q.get(self.tensor_keys.state_action_value).min(0)[0].squeeze(-1)

    def _sample(self, actor, params, tensordict: TensorDictBase):
        """A reparametrised action of `actor` (with `params`), its log-prob and distribution."""
        with (
            set_exploration_type(ExplorationType.RANDOM),
            params.to_module(actor, preserve_module_state=False),
        ):
            dist = actor.get_dist(tensordict)
            action, log_prob = compute_rsample_log_prob(dist)
        return dist, action, log_prob

    def _actor_side(self, tensordict: TensorDictBase):
        """Samples of both actors and the critic values that the actor-side losses need.

        Returns pi's distribution, log pi(a_pi|s), Q(s, a_pi) (differentiable in a_pi),
        the detached a_mu, log mu(a_mu|s), Q(s, a_mu), and J1(psi) per sample (or None).
        With the shared critic and `sync_source`, Q(s, a_pi) and Q(s, a_mu) come from one
        critic call, and J1(psi)'s Q(s, a_mu) is the one beta uses.
        """
        critic = self._cached_detached_qvalue_params
        dist, a_pi, log_pi = self._sample(self.actor_network, self.actor_network_params, tensordict)
        with torch.set_grad_enabled(self.sync_source and torch.is_grad_enabled()):
            _, a_mu, log_mu = self._sample(
                self.source_actor_network, self.source_actor_network_params, tensordict
            )
        loss_source = None
        if self.sync_source and self.source_critic == "shared":
            q = self._min_q(
                tensordict.expand(2, *tensordict.shape),
                torch.stack([a_pi, a_mu]),
                critic,
                self._vmap_qnetworkN0,
            )
            q_pi, q_mu = q.unbind(0)
            loss_source = self._alpha * log_mu - q_mu
        else:
            q_pi = self._min_q(tensordict, a_pi, critic, self._vmap_qnetworkN0)
            with torch.no_grad():
                q_mu = self._min_q(tensordict, a_mu, critic, self._vmap_qnetworkN0)
            if self.sync_source:  # the source's own critic
                q_own = self._min_q(
                    tensordict,
                    a_mu,
                    self.source_qvalue_network_params.detach(),
                    self._vmap_source_qnetworkN0,
                )
                loss_source = self._alpha * log_mu - q_own
        return dist, log_pi, q_pi, a_mu.detach(), log_mu.detach(), q_mu.detach(), loss_source

    def _beta(self, advantage_gap: Tensor) -> Tensor:
        """beta_t = exp(A_S - A_T) (eq. `eq:adv`), exponent clamped at log(beta_max)."""
        if not isinstance(self.beta_mode, str):
            return torch.full_like(advantage_gap, float(self.beta_mode))
        if self.beta_reduction == "batch":
            advantage_gap = advantage_gap.mean().expand_as(advantage_gap)
        return advantage_gap.clamp(max=self.log_beta_max).exp()

    def _source_qvalue_loss(self, tensordict: TensorDictBase) -> Tensor:
        """SAC's critic loss for the source's own critic, bootstrapped with mu_psi."""
        with torch.no_grad():
            with (
                set_exploration_type(ExplorationType.RANDOM),
                self.source_actor_network_params.to_module(
                    self.source_actor_network, preserve_module_state=False
                ),
            ):
                next_td = tensordict.get("next").copy()
                next_action, next_log_prob = compute_rsample_log_prob(
                    self.source_actor_network.get_dist(next_td)
                )
            next_q = self._min_q(
                next_td,
                next_action,
                self.target_source_qvalue_network_params,
                self._vmap_source_qnetworkN0,
            )
            td = tensordict.clone(False)
            next_value = (next_q - self._alpha * next_log_prob).unsqueeze(-1)
            td.set(("next", self.value_estimator.tensor_keys.value), next_value)
            target = self.value_estimator.value_estimate(td).squeeze(-1)
        td_pred = self._vmap_source_qnetworkN0(
            tensordict.select(*self.qvalue_network.in_keys, strict=False),
            self.source_qvalue_network_params,
        )
        pred = td_pred.get(self.tensor_keys.state_action_value).squeeze(-1)
        loss = distance_loss(pred, target.expand_as(pred), loss_function=self.loss_function)
        return loss.sum(0)

    # -- forward --------------------------------------------------------------------------
    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        if self.reduction != "mean":
            raise NotImplementedError("APTLoss supports reduction='mean' only.")
        loss_qvalue, value_metadata = self.qvalue_v2_loss(tensordict)
        tensordict.set(self.tensor_keys.priority, value_metadata["td_error"])
        dist, log_pi, q_pi, a_mu, log_mu, q_mu, loss_source = self._actor_side(tensordict)
        loss_actor = self._alpha * log_pi - q_pi  # J1(phi), eq. `eq:sac_loss`

        with torch.no_grad():
            q_pi = q_pi.detach()
            soft_value = q_pi - self._alpha * log_pi.detach()  # V(s) of pi_phi, one sample
            if self.advantage == "soft":
                advantage_source = q_mu - self._alpha * log_mu - soft_value
                advantage_target = q_pi - self._alpha * log_pi.detach() - soft_value
            else:
                advantage_source = q_mu - soft_value
                advantage_target = q_pi - soft_value
            beta = self._beta(advantage_source - advantage_target)

        cross_entropy = -tanh_normal_log_prob(dist, a_mu, self.log_prob_eps)  # J2 per sample
        out = {
            "loss_actor": loss_actor.mean(),
            "loss_qvalue": loss_qvalue,
            "loss_alpha": self._alpha_loss(log_prob=log_pi.detach()).mean(),
            "loss_transfer": (beta * cross_entropy).mean(),
        }
        if loss_source is not None:
            out["loss_source_actor"] = loss_source.mean()
        if self.source_critic == "own":
            out["loss_source_qvalue"] = self._source_qvalue_loss(tensordict).mean()
        out.update(
            alpha=self._alpha,
            entropy=-log_pi.detach().mean(),
            beta=beta.mean(),
            advantage_source=advantage_source.mean(),
            advantage_target=advantage_target.mean(),
            cross_entropy=cross_entropy.detach().mean(),
        )
        return TensorDict(out, batch_size=[])


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}.")
