"""`APTLoss`: advantage-based policy transfer (APT-RL, Section `sec:aptrl`, Algorithm `alg:apt_rl`).

APT-RL is SAC on the target task plus two terms:

* the transfer term beta_t * J2(phi) (eq. `eq:update`), with the cross-entropy
  J2(phi) = E_{a~mu_psi}[-log pi_phi(a|s)] between the source actor mu_psi and the target
  actor pi_phi, weighted by beta_t = exp(A_S - A_T) (eq. `eq:adv_old` / `eq:adv`);
* the synchronous source update J1(psi) (Section "Synchronous update of the source policy"):
  SAC's actor loss (eq. `eq:sac_loss`) of the source actor on the same target batch.

Every formula is a pure function of `aptrl_torchrl.objectives.functional`, which the fast
path (`FusedUpdate`) calls too. The paper's text and the authors' public code
(`Apt-RL/algos/algo_utils.py`, `apt.py`) disagree in places; each reading is an option:

=====================  ==================================  ==================================
option                 default                             alternatives
=====================  ==================================  ==================================
``advantage``          ``"soft"``: Algorithm 1's eq.        ``"q"``: eq. `eq:adv_old`;
                       `eq:adv` (paper)                     ``"authors"``: the authors' code;
                                                            ``"worth"``: each policy's soft
                                                            value under its own critic
``j2``                 ``"cross_entropy"``: -log pi(a_mu)   ``"bce"``: the authors' code
                       (paper)
``j2_scale``           ``"nats"``: beta * J2 as written       ``"critic"``: J2 weighted by
                       (paper, authors' code)              mean|Q| / 2.5 (TD3+BC's scale)
``beta_reduction``     ``"batch"``: one beta per step       ``"sample"``: a weight per sample
                       (authors' code, paper's beta_t)
``beta_grad``          ``False``: beta is a weight          ``True``: the authors' code
``source_critic``      ``"own"``: the source's pretrained   ``"shared"``: J1(psi) on the
                       critic, trained on target data       target critic (the paper's text)
                       (authors' code; measured: keeps      wipes out the source, see below
                       the source alive)
``source_alpha``       ``"shared"``: J1(psi) and the        ``"own"``: each source its own
                       source critic at the target          temperature, tuned to its own
                       actor's alpha (eq. `eq:sac_loss`     entropy (SAC on the source, as
                       has one alpha)                       fine-tuning runs it)
=====================  ==================================  ==================================

Why the default source critic is the source's own: with ``source_critic="shared"``, J1(psi)
pulls mu_psi toward the argmax of a freshly initialised target critic. On
halfcheetah/damping/T2 (10k frames, 2k random warm-up, seeds 0-2) it took the shipped
source's deterministic return from 3735 to -28 ± 17 within its first 1,050 updates, and
APT-RL, regularised toward the broken source, ended at 386 ± 565 against 3704 ± 43 with the
source's own critic (whose source rose to 4361 ± 209) and 643 ± 642 for scratch SAC. A
delayed or a 10x slower source update on the shared critic collapsed too. The measurements
are in `docs/design.md`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import torch
from tensordict import TensorDict, TensorDictBase, TensorDictParams
from tensordict.nn import ProbabilisticTensorDictSequential, TensorDictModule
from torch import Tensor
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import SACLoss
from torchrl.objectives.sac import compute_rsample_log_prob
from torchrl.objectives.utils import _vmap_func

from . import functional as F
from .composition import Draws, SourceUpdate, transfer_terms

BETA_MODES = ("advantage",)
# `composition.transfer_terms`' loss terms and diagnostics, as the forward returns them
LOSS_TERMS = ("loss_source_actor", "loss_transfer")
DIAGNOSTICS = (
    "beta",
    "advantage_source",
    "advantage_target",
    "q_gap",
    "log_prob_gap",
    "cross_entropy",
)
# with several sources, each source's own columns too: beta0, advantage_source0, ...
SOURCE_DIAGNOSTICS = ("beta", "advantage_source", "q_gap", "cross_entropy")
SOURCE_CRITICS = ("shared", "own")
SOURCE_ALPHAS = ("shared", "own")
UPDATE_ORDERS = ("parallel", "sequential")
# `update_order="sequential"`, the authors' code: one optimiser step per stage, each stage's
# losses computed after the previous stages' steps (the source critic, the source actor, the
# target critic, then the target actor against the updated source and critic)
SEQUENTIAL_STAGES = (
    ("loss_source_qvalue",),
    ("loss_source_actor", "loss_source_alpha"),
    ("loss_qvalue",),
    ("loss_actor", "loss_transfer", "loss_alpha"),
)


def update_stages(update_order: str) -> list[tuple[str, ...] | None]:
    """The stages of one update: `SEQUENTIAL_STAGES`, or one stage of every term (None)."""
    return list(SEQUENTIAL_STAGES) if update_order == "sequential" else [None]


def stage_keys(keys, stage: tuple[str, ...] | None) -> list[str]:
    """The ``loss_*`` keys among `keys` that `stage` trains (None: all of them)."""
    return [k for k in keys if k.startswith("loss_") and (stage is None or k in stage)]


def tanh_normal_log_prob(dist, action: Tensor, eps: float = 1e-6) -> Tensor:
    """log pi(a|s) of a torchrl `TanhNormal` at a given action, finite at the box's edges
    (`functional.tanh_normal_log_prob_at`); inside the box it equals `dist.log_prob(action)`."""
    centre, half_range = _action_box(dist)
    root = dist.root_dist
    return F.tanh_normal_log_prob_at(root.loc, root.scale, action, centre, half_range, eps)


def clamped_temperature(log_alpha: Tensor, min_log_alpha, max_log_alpha) -> Tensor:
    """exp(log_alpha), detached, after clamping log_alpha in place to SAC's bounds (None: no
    bound), as `SACLoss._alpha` does for the target actor's."""
    if min_log_alpha is not None or max_log_alpha is not None:
        log_alpha.data.clamp_(min_log_alpha, max_log_alpha)
    return log_alpha.detach().exp()


def _action_box(dist) -> tuple[Tensor, Tensor]:
    return (dist.high + dist.low) / 2, (dist.high - dist.low) / 2


@dataclass
class _Draw:
    """One reparametrised action of an actor: the action, its log-prob, loc, scale and box."""

    action: Tensor
    log_prob: Tensor
    loc: Tensor
    scale: Tensor
    centre: Tensor
    half_range: Tensor

    def draws(self) -> Draws:
        """As `composition.Draws` (the sources' stack: `_stack_draws`)."""
        return Draws(self.action, self.log_prob, self.loc, self.scale)


class APTLoss(SACLoss):
    """SAC's losses for the target actor pi_phi and twin critic, plus APT-RL's transfer terms.

    Args:
        actor_network: the target actor pi_phi (a `ProbabilisticActor` with a `TanhNormal`).
        qvalue_network: one Q(s, a) network; cloned into SAC's twin critic Q_theta.
        source_actor_network: the source actor mu_psi, same in/out keys as the actor; or a
            list of S source actors (several sources, this library's extension; the paper
            names them future work). Each source i has its own parameters (source 0 the
            ``source_actor_network_params``, source i > 0 ``source<i>_actor_network_params``),
            its own critic, and its own beta_i; the transfer term is sum_i beta_i * J2_i.
        beta: ``"advantage"`` for beta_t = exp(A_S - A_T) (eq. `eq:adv`), or a float for a
            fixed beta (the paper's ablation, Fig. `fig:ablationstudy`). ``beta=0.0`` with
            ``sync_source=False`` gives exactly SAC's losses and gradients.
        advantage: how A_S - A_T is measured (`functional.advantages`): ``"soft"`` (default,
            eq. `eq:adv`), ``"q"`` (eq. `eq:adv_old`), ``"authors"`` (Q - (Q_target - alpha
            log p), the authors' code) or ``"worth"`` ((1 - gamma) times the source's soft value
            under its own critic minus the target actor's under the target critic: beta > 1
            where the source is worth more on the target; needs ``source_critic="own"``).
        j2: ``"cross_entropy"`` (default): J2 = E_mu[-log pi(a_mu|s)], the paper's;
            ``"bce"``: BCE(sigmoid(a_pi), a_mu) on reparametrised samples, the authors' code.
        j2_scale: ``"nats"`` (default): the transfer term is beta * J2, the paper's and the
            authors'; ``"critic"``: beta * J2 * mean|Q(s, a_pi)| / 2.5, J2 in the critic's
            units as TD3+BC (Fujimoto and Gu, 2021) normalises its Q term
            (`functional.transfer_scale`).
        beta_reduction: ``"batch"``: one beta per gradient step, exp of the batch mean of
            A_S - A_T (the authors' code); ``"sample"``: a beta for each sample.
        beta_max: clamp of beta; the exponent is clamped at log(beta_max) before ``exp``.
        beta_grad: ``False`` (default): beta is a weight, never differentiated. ``True``: the
            gradient of beta * J2 flows through beta (through A_T) into phi, as in the
            authors' code; the advantages then use their own draws of a_pi and a_mu,
            independent of J2's, as each policy call of the authors' code draws anew.
        sync_source: train mu_psi with J1(psi) (`loss_source_actor`) on the target batch.
        source_alpha: the temperature of J1(psi) and of the source's own critic loss.
            ``"shared"``: SAC's alpha of the target actor, tuned to the target actor's
            entropy (the paper's J1, eq. `eq:sac_loss`, has one alpha). ``"own"``: each
            source's own `source_log_alpha`, starting at ``alpha_init`` and tuned to that
            source's entropy (`loss_source_alpha`): J1(psi) is then SAC on the source, as
            fine-tuning runs it. Needs ``sync_source``. The advantages keep the target
            actor's alpha.
        source_critic: ``"own"`` (default): J1(psi) uses the source's own twin critic
            (`source_qvalue_network`, its weights loaded into `source_qvalue_network_params`
            and `target_source_qvalue_network_params`), trained with SAC's critic loss on
            target data (`loss_source_qvalue`), as the authors' code does. ``"shared"``:
            J1(psi) uses the target critic Q_theta, the paper's text; measured, it wipes out
            the source (3735 -> -28 within ~1k updates, module docstring). Needs no
            `source_qvalue_network`.
        source_qvalue_network: the source critic's Q(s, a) module (``source_critic="own"``
            with ``sync_source``); a list, one per source, with several sources.
        source_qvalue_params: the source's trained twin-critic weights, stacked as
            `qvalue_network_params` (`checkpoint.load_source_critic`); loaded into the source
            critic and its target. Without them both start from `source_qvalue_network`. A
            list, one per source (or None), with several sources.
        log_prob_eps: clip of actions inside the box for log pi(a_mu|s), see
            `tanh_normal_log_prob`.
        return_guard: beta at most exp(`source_rate_gap`), a buffer the run's updater sets
            from its training frames (the source's recent reward per step minus the target
            actor's, `EpisodeLedger.source_rate_gap`): a critic that still rates an
            adversarial source by the source task's values cannot pull pi_phi toward it.
        update_order: how an updater applies the terms. ``"parallel"`` (default, the paper's
            Algorithm 1): one gradient step on their sum. ``"sequential"`` (the authors'
            code): one step per stage of `SEQUENTIAL_STAGES`, each computed after the
            previous stages' steps.
        **sac_kwargs: any `SACLoss` option (``alpha_init``, ``fixed_alpha``, ...).

    The forward returns ``loss_actor``, ``loss_qvalue``, ``loss_alpha``, ``alpha``,
    ``entropy`` (SAC's), ``loss_transfer`` (beta * J2), ``loss_source_actor`` (J1(psi), when
    ``sync_source``), ``loss_source_qvalue`` (the source's own critic), with
    ``source_alpha="own"`` ``loss_source_alpha`` and ``source_alpha`` (the sources' mean
    temperature), and the detached
    diagnostics ``beta``, ``advantage_source``, ``advantage_target``, ``q_gap`` and
    ``log_prob_gap`` (`functional.advantage_parts`, on the actor loss's draws) and
    ``cross_entropy`` (J2). Random draws, in order: the bootstrap action of pi, a_pi, a_mu,
    the bootstrap action of mu (own critic), then a_pi' and a_mu' (``beta_grad``); with several
    sources, a_mu and the bootstrap of mu source by source. With several sources the
    diagnostics ``beta`` (summed over sources), ``advantage_source`` and ``q_gap`` (of the
    source worth most) are followed by each source's ``beta<i>``, ``advantage_source<i>``,
    ``q_gap<i>`` and ``cross_entropy<i>``; ``loss_source_actor`` and ``loss_source_qvalue``
    are summed over sources.
    """

    @dataclass
    class _AcceptedKeys(SACLoss._AcceptedKeys):
        """SAC's keys; the source actor reads and writes the same keys as the target actor."""

    default_keys = _AcceptedKeys
    source_actor_network: TensorDictModule
    source_actor_network_params: TensorDictParams
    target_source_actor_network_params: TensorDictParams
    source_qvalue_network: TensorDictModule
    source_qvalue_network_params: TensorDictParams
    target_source_qvalue_network_params: TensorDictParams

    def __init__(
        self,
        actor_network: ProbabilisticTensorDictSequential,
        qvalue_network: TensorDictModule,
        source_actor_network: ProbabilisticTensorDictSequential
        | list[ProbabilisticTensorDictSequential],
        *,
        beta: str | float = "advantage",
        advantage: str = "soft",
        j2: str = "cross_entropy",
        j2_scale: str = "nats",
        beta_reduction: str = "batch",
        beta_max: float = 100.0,
        beta_grad: bool = False,
        sync_source: bool = True,
        source_alpha: str = "shared",
        source_critic: str = "own",
        source_qvalue_network: TensorDictModule | list[TensorDictModule] | None = None,
        source_qvalue_params: TensorDictBase | list[TensorDictBase | None] | None = None,
        log_prob_eps: float = 1e-6,
        return_guard: bool = False,
        update_order: str = "parallel",
        **sac_kwargs: Any,
    ) -> None:
        sources = _as_list(source_actor_network)
        source_critics = _as_list(source_qvalue_network, len(sources), "source_qvalue_network")
        source_params = _as_list(source_qvalue_params, len(sources), "source_qvalue_params")
        if isinstance(beta, str) and beta not in BETA_MODES:
            raise ValueError(f"beta must be 'advantage' or a float, got {beta!r}.")
        if not isinstance(beta, str) and not (math.isfinite(beta) and beta >= 0):
            raise ValueError(f"A fixed beta must be a finite float >= 0, got {beta!r}.")
        _check_choice("advantage", advantage, F.ADVANTAGE_FORMS)
        _check_choice("j2", j2, F.J2_FORMS)
        _check_choice("j2_scale", j2_scale, F.J2_SCALES)
        _check_choice("beta_reduction", beta_reduction, F.BETA_REDUCTIONS)
        _check_choice("source_critic", source_critic, SOURCE_CRITICS)
        _check_choice("source_alpha", source_alpha, SOURCE_ALPHAS)
        if source_alpha == "own" and not sync_source:
            raise ValueError(
                "source_alpha='own' tunes the temperature of the source update: it needs "
                "sync_source=True; a frozen source (sync_source=False) takes "
                "source_alpha='shared'."
            )
        _check_choice("update_order", update_order, UPDATE_ORDERS)
        if not beta_max > 0:
            raise ValueError(f"beta_max must be > 0, got {beta_max}.")
        own = sync_source and source_critic == "own"
        if advantage == "worth" and (not own or beta_grad):
            raise ValueError(
                f"advantage={advantage!r} measures the source under its own critic: it needs "
                "sync_source=True, source_critic='own' and beta_grad=False; with other "
                "options choose another advantage (e.g. 'soft', the paper's eq. eq:adv)."
            )
        if own and any(critic is None for critic in source_critics):
            raise ValueError(
                "source_critic='own' trains the source with its own pretrained critic: pass "
                "source_qvalue_network and source_qvalue_params (`load_source_critic`), or choose "
                "source_critic='shared' or sync_source=False."
            )
        if not own and any(x is not None for x in source_critics + source_params):
            raise ValueError(
                "source_qvalue_network and source_qvalue_params are used only with "
                "source_critic='own' and sync_source."
            )
        super().__init__(actor_network, qvalue_network, **sac_kwargs)
        self.transfer = F.TransferOptions(
            beta,
            advantage,
            j2,
            beta_reduction,
            math.log(beta_max),
            beta_grad,
            log_prob_eps,
            return_guard,
            j2_scale,
        )
        self.sync_source = sync_source
        self.update_order = update_order
        self.source_critic = source_critic
        self.own_source_critic = own
        self.num_sources = len(sources)
        self.source_alpha = source_alpha
        if source_alpha == "own":  # one per source, from alpha_init, trained like log_alpha
            start = self.log_alpha.detach().expand(self.num_sources).clone()
            if self.log_alpha.requires_grad:
                self.source_log_alpha = torch.nn.Parameter(start)
            else:
                self.register_buffer("source_log_alpha", start)
        # `return_guard`: each source's measured reward-rate gap (its updater sets it); one
        # source: a scalar
        shape = () if self.num_sources == 1 else (self.num_sources,)
        self.register_buffer("source_rate_gap", torch.full(shape, math.inf))
        self._vmap_source_critics = []
        for i, (actor, critic, params) in enumerate(
            zip(sources, source_critics, source_params, strict=True)
        ):
            name = source_name(i)
            with warnings.catch_warnings():  # torchrl warns of names the class does not
                warnings.filterwarnings("ignore", "The name source", UserWarning)  # annotate
                warnings.filterwarnings("ignore", "The name target_source", UserWarning)
                self.convert_to_functional(actor, f"{name}_actor_network")
                if own:
                    self.convert_to_functional(
                        critic,
                        f"{name}_qvalue_network",
                        self.num_qvalue_nets,
                        create_target_params=True,
                    )
            if not sync_source:
                getattr(self, f"{name}_actor_network_params").requires_grad_(False)
            if own:
                self._vmap_source_critics.append(
                    _vmap_func(
                        getattr(self, f"{name}_qvalue_network"),
                        (None, 0),
                        randomness=self.vmap_randomness,
                    )
                )
                if params is not None:  # the target starts equal to the critic
                    target = self._modules[f"target_{name}_qvalue_network_params"]
                    for own_params in (getattr(self, f"{name}_qvalue_network_params"), target):
                        own_params.data.update_(params)
        self._set_in_keys()

    # -- keys -----------------------------------------------------------------------------
    def _set_in_keys(self):
        super()._set_in_keys()
        modules = self.__dict__.get("_modules", {})  # no source while SACLoss.__init__ runs
        for i in range(getattr(self, "num_sources", 0)):
            source = modules.get(f"{source_name(i)}_actor_network")
            if source is not None:
                self._in_keys = sorted(set(self._in_keys) | set(source.in_keys), key=str)

    @property
    def out_keys(self):
        if self._out_keys is None:
            keys = ["loss_actor", "loss_qvalue", "loss_alpha", "loss_transfer"]
            if self.sync_source:
                keys.append("loss_source_actor")
            if self.own_source_critic:
                keys.append("loss_source_qvalue")
            extra = []
            if self.source_alpha == "own":
                keys.append("loss_source_alpha")
                extra.append("source_alpha")
            self._out_keys = keys + ["alpha", "entropy", *extra, *self.diagnostics]
        return self._out_keys

    @property
    def diagnostics(self) -> list[str]:
        """The forward's detached diagnostics (`diagnostics_of` its sources)."""
        return diagnostics_of(self.num_sources)

    # -- the sources ----------------------------------------------------------------------
    @property
    def source_actors(self) -> list[TensorDictModule]:
        """The source actors mu_psi_i, source 0 first."""
        return [getattr(self, f"{source_name(i)}_actor_network") for i in range(self.num_sources)]

    def source_params(self, i: int, kind: str = "actor") -> TensorDictParams:
        """Source `i`'s parameters: its ``"actor"``, its own ``"qvalue"`` critic or that
        critic's ``"target_qvalue"`` delayed copy."""
        if kind == "target_qvalue":
            return getattr(self, f"target_{source_name(i)}_qvalue_network_params")
        return getattr(self, f"{source_name(i)}_{kind}_network_params")

    @out_keys.setter
    def out_keys(self, values):
        self._out_keys = values

    # -- pieces ---------------------------------------------------------------------------
    def _min_q(self, tensordict: TensorDictBase, action: Tensor, params, vmap_fn) -> Tensor:
        """min over the twin critic (`params`) of Q(s, action)."""
        return self._twin_q(tensordict, action, params, vmap_fn).min(0)[0]

    def _twin_q(self, tensordict: TensorDictBase, action: Tensor, params, vmap_fn) -> Tensor:
        """Both critics' Q(s, action) -> [2, *batch]."""
        td_q = tensordict.select(*self.qvalue_network.in_keys, strict=False)
        if action is not None:
            td_q.set(self.tensor_keys.action, action)
        td_q = vmap_fn(td_q, params)
        return td_q.get(self.tensor_keys.state_action_value).squeeze(-1)

    def _sample(self, actor, params, tensordict: TensorDictBase) -> _Draw:
        """A reparametrised action of `actor` (with `params`), with torchrl's TanhNormal."""
        with (
            set_exploration_type(ExplorationType.RANDOM),
            params.to_module(actor, preserve_module_state=False),
        ):
            dist = actor.get_dist(tensordict)
            action, log_prob = compute_rsample_log_prob(dist)
        return _Draw(action, log_prob, dist.root_dist.loc, dist.root_dist.scale, *_action_box(dist))

    def _critic_loss(
        self, tensordict, actor, actor_params, params, target_params, vmap_fn, alpha=None
    ):
        """SAC's critic loss (`functional.twin_critic_loss`) with the value estimator's
        target, bootstrapped with `actor`'s next action and the target critic, at temperature
        `alpha` (None: the target actor's); and |TD error|."""
        with torch.no_grad():
            next_td = tensordict.get("next").copy()
            draw = self._sample(actor, actor_params, next_td)
            next_q = self._min_q(next_td, draw.action, target_params, vmap_fn)
            td = tensordict.clone(False)
            alpha = self._alpha if alpha is None else alpha
            next_value = F.soft_state_value(next_q, draw.log_prob, alpha)
            td.set(("next", self.value_estimator.tensor_keys.value), next_value.unsqueeze(-1))
            target = self.value_estimator.value_estimate(td).squeeze(-1)
        pred = self._twin_q(tensordict, None, params, vmap_fn)
        loss = F.twin_critic_loss(pred, target, self.loss_function)
        return loss, (pred.detach() - target).abs().max(0)[0]

    def _actor_side_q(
        self,
        tensordict,
        a_pi: Tensor,
        a_mus: list[Tensor] | Tensor,
        differentiate_mu: bool = False,
        params=None,
        differentiate_pi: bool = True,
    ) -> tuple[Tensor, Tensor]:
        """min Q(s, a_pi) [B] and min Q(s, a_mu) [S, B] of the target critic with its weights
        detached (or of `params`, e.g. the target critic's), differentiable in the actions
        that ask for it (the sources' only with `differentiate_mu`), in one critic call."""
        if params is None:
            params = self._cached_detached_qvalue_params
        actions = [a_pi if differentiate_pi else a_pi.detach()]
        actions += [a_mu if differentiate_mu else a_mu.detach() for a_mu in a_mus]
        both = self._min_q(
            tensordict.expand(len(actions), *tensordict.shape),
            torch.stack(actions),
            params,
            self._vmap_qnetworkN0,
        )
        return both[0], both[1:]

    def _own_q(self, tensordict, action: Tensor, i: int) -> Tensor:
        """min Q_S(s, action) of source `i`'s own critic, its weights detached."""
        params = self.source_params(i, "qvalue").detach()
        return self._min_q(tensordict, action, params, self._vmap_source_critics[i])

    def _sample_sources(self, tensordict, grad: bool) -> list[_Draw]:
        """A reparametrised action of each source (differentiable in psi with `grad`)."""
        with torch.set_grad_enabled(grad and torch.is_grad_enabled()):
            return [
                self._sample(actor, self.source_params(i), tensordict)
                for i, actor in enumerate(self.source_actors)
            ]

    @property
    def _source_alphas(self) -> Tensor:
        """The temperature of each source's update [S], detached (`source_alpha`)."""
        if self.source_alpha == "shared":
            return self._alpha.expand(self.num_sources)
        return clamped_temperature(self.source_log_alpha, self.min_log_alpha, self.max_log_alpha)

    # -- forward --------------------------------------------------------------------------
    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        if self.reduction != "mean":
            raise NotImplementedError("APTLoss supports reduction='mean' only.")
        loss_qvalue, td_error = self._critic_loss(
            tensordict,
            self.actor_network,
            self.actor_network_params,
            self.qvalue_network_params,
            self.target_qvalue_network_params,
            self._vmap_qnetworkN0,
        )
        tensordict.set(self.tensor_keys.priority, td_error)
        pi = self._sample(self.actor_network, self.actor_network_params, tensordict)
        mus = self._sample_sources(tensordict, self.sync_source)
        # J1(psi) on the shared critic differentiates Q(s, a_mu) in a_mu
        shared = self.sync_source and not self.own_source_critic
        q_pi, q_mu = self._actor_side_q(tensordict, pi.action, [mu.action for mu in mus], shared)
        out = {
            "loss_actor": F.sac_actor_loss(pi.log_prob, q_pi, self._alpha).mean(),
            "loss_qvalue": loss_qvalue,
            "loss_alpha": F.temperature_loss(
                self.log_alpha, pi.log_prob, self.target_entropy
            ).mean(),
        }
        source_alphas = self._source_alphas  # [S]
        q_mu_own = None
        if self.own_source_critic:
            q_mu_own = torch.stack(
                [self._own_q(tensordict, mu.action, i) for i, mu in enumerate(mus)]
            )
            out["loss_source_qvalue"] = sum(
                self._critic_loss(
                    tensordict,
                    actor,
                    self.source_params(i),
                    self.source_params(i, "qvalue"),
                    self.source_params(i, "target_qvalue"),
                    self._vmap_source_critics[i],
                    source_alphas[i],
                )[0]
                for i, actor in enumerate(self.source_actors)
            )
        if self.source_alpha == "own":
            log_mu = torch.stack([mu.log_prob for mu in mus])  # [S, B]
            out["loss_source_alpha"] = (
                F.temperature_loss(self.source_log_alpha.unsqueeze(-1), log_mu, self.target_entropy)
                .sum(0)
                .mean()
            )
            out["source_alpha"] = source_alphas.mean()
        terms = transfer_terms(
            self.transfer,
            SourceUpdate(self.sync_source, self.own_source_critic),
            self._alpha,
            pi.draws(),
            q_pi,
            _stack_draws(mus),
            q_mu,
            q_mu_own,
            pi.centre,
            pi.half_range,
            value_scale=1.0 - float(self.value_estimator.gamma),
            source_alpha=source_alphas.unsqueeze(-1),
            source_rate_gap=self.source_rate_gap,
            redraw=lambda: self._redraw(tensordict),
            target_values=lambda a_pi, a_mu: self._target_values(tensordict, a_pi, a_mu),
        )
        out.update((key, terms[key].mean()) for key in LOSS_TERMS if key in terms)
        out.update(alpha=self._alpha, entropy=-pi.log_prob.detach().mean())
        out.update(source_diagnostics(terms, self.num_sources, lambda t: t.mean(-1)))
        return TensorDict(out, batch_size=[])

    def _redraw(self, tensordict) -> tuple[Draws, Draws, Tensor, Tensor]:
        """`beta_grad`'s own draws for the advantages: a_pi' (differentiable), a_mu'
        (detached) and the target critic's Q at both (`composition.Redraw`)."""
        pi = self._sample(self.actor_network, self.actor_network_params, tensordict)
        mus = self._sample_sources(tensordict, grad=False)
        q_pi, q_mu = self._actor_side_q(tensordict, pi.action, [mu.action for mu in mus])
        return pi.draws(), _stack_draws(mus), q_pi, q_mu

    def _target_values(self, tensordict, a_pi: Tensor, a_mu: Tensor) -> tuple[Tensor, Tensor]:
        """The target critic's min Q at a_pi and at the sources' a_mu [S, ...]
        (`composition.TargetValues`, the ``"authors"`` advantage)."""
        target = self.target_qvalue_network_params
        return self._actor_side_q(
            tensordict,
            a_pi,
            a_mu.unbind(0),
            params=target,
            differentiate_pi=self.transfer.beta_grad,
        )


def diagnostics_of(num_sources: int) -> list[str]:
    """`APTLoss`'s detached diagnostics: `DIAGNOSTICS`, then with several sources each
    source's `SOURCE_DIAGNOSTICS` (``beta0``, ``advantage_source0``, ..., ``beta1``, ...)."""
    per_source = [f"{key}{i}" for i in range(num_sources) for key in SOURCE_DIAGNOSTICS]
    return list(DIAGNOSTICS) + (per_source if num_sources > 1 else [])


def source_name(i: int) -> str:
    """The name of source `i`'s parameters: ``source`` (source 0), ``source<i>`` (i > 0)."""
    return "source" if i == 0 else f"source{i}"


def source_diagnostics(terms: dict[str, Tensor], num_sources: int, reduce) -> dict[str, Tensor]:
    """`transfer_terms`' per-source diagnostics [S, ...] as the loss reports them, each
    reduced over its samples by `reduce`: one source, `DIAGNOSTICS` of that source; several,
    ``beta`` summed over sources, the others of the source worth most (the largest mean
    A_S - A_T), then each source's `SOURCE_DIAGNOSTICS` (``beta0``, ``q_gap1``, ...)."""
    reduced = {key: reduce(terms[key]) for key in DIAGNOSTICS}  # [S, ...]
    if num_sources == 1:
        return {key: value[0] for key, value in reduced.items()}
    worth = reduced["advantage_source"] - reduced["advantage_target"]
    best = worth.argmax(0, keepdim=True)
    out = {key: value.gather(0, best)[0] for key, value in reduced.items()}
    out["beta"] = reduced["beta"].sum(0)
    for i in range(num_sources):
        out.update((f"{key}{i}", reduced[key][i]) for key in SOURCE_DIAGNOSTICS)
    return out


def _as_list(value, length: int | None = None, name: str = "") -> list:
    """`value` as a list (one item: a list of one); with `length`, None as that many Nones."""
    if value is None and length is not None:
        return [None] * length
    values = list(value) if isinstance(value, (list, tuple)) else [value]
    if length is not None and len(values) != length:
        raise ValueError(f"{name} needs one entry per source ({length}), got {len(values)}.")
    return values


def _stack_draws(draws: list[_Draw]) -> Draws:
    """The sources' draws with the sources axis first, [S, ...] (`composition.Draws`)."""
    fields = ("action", "log_prob", "loc", "scale")
    return Draws(*(torch.stack([getattr(d, f) for d in draws]) for f in fields))


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}.")
