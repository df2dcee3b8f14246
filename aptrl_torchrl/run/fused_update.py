"""The fast path: K runs of `APTLoss` (or `SACLoss`) updated as one batched-matmul ensemble.

An execution strategy behind the trainers (`fast=true`, `seeds=[...]`), not a second
definition of the objective: `FusedUpdate` computes, for each run, exactly the loss terms of
the run's own `APTLoss` / `SACLoss` (the equality is tested to 1e-5 for every beta option),
but evaluates all networks of all runs with one `torch.baddbmm` per layer:

* actors: the target actors pi_phi and source actors mu_psi of the K runs as one ensemble of
  2K members (weights [2K, in, out]) for the actor-side losses, and the K target actors for
  the bootstrap action of the critic target;
* critics: the twin critics of the K runs as 2K members, once with gradients for SAC's
  critic loss (soft Bellman TD(0) targets, appendix `app:sac`), once with detached weights
  for Q(s, a_pi) and Q(s, a_mu) (so the actor-side losses reach the actions only, as
  `SACLoss` does), and once with the target weights;
* one backward over the sum of all runs' losses (runs share no parameter, so each run gets
  exactly its own gradient), one Adam step, one foreach Polyak update of the target critics.

The torchrl modules stay the reference: `FusedUpdate` reads its weights from the runs' losses
and `write_back()` copies them into those losses' parameters (which the collectors' actors,
the checkpoints, `load_source` and the hooks read).
Every formula comes from `aptrl_torchrl.objectives.functional`, the functions `APTLoss`
calls. Supported: `SACLoss` and `APTLoss` with every option (both source critics, every
advantage form, both J2 forms, beta's gradient, a delayed source update), min / max alpha,
any critic loss; TD(0) targets, `make_actor` / `make_critic` networks (ReLU MLPs,
TanhNormal actors). Anything else raises instead of being ignored.
"""

from __future__ import annotations

import operator
import os
import shutil
import sys
from collections.abc import Mapping, Sequence

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import NormalParamExtractor
from torch import Tensor, nn
from torchrl.modules import TanhNormal
from torchrl.objectives import SACLoss
from torchrl.objectives.value import TD0Estimator

from ..objectives import functional as F
from ..objectives.apt_loss import (
    LOSS_TERMS,
    APTLoss,
    clamped_temperature,
    source_diagnostics,
    stage_keys,
    update_stages,
)
from ..objectives.composition import Draws, SourceUpdate, transfer_terms


def _linear_leaves(params: TensorDictBase, single: bool) -> list[tuple[Tensor, Tensor]]:
    """(weight, bias) of each Linear layer of a torchrl MLP's parameters, in layer order.

    With `single`, each gets a leading member dim of 1 (a view, so writes reach `params`).
    """
    leaves = list(params.items(True, True))
    weights = [v.data for k, v in leaves if k[-1] == "weight"]
    biases = [v.data for k, v in leaves if k[-1] == "bias"]
    if single:
        weights, biases = [w[None] for w in weights], [b[None] for b in biases]
    return list(zip(weights, biases, strict=True))


def _split_draws(sample: Sequence[Tensor], k: int) -> tuple[Draws, Draws]:
    """The (1 + S)K-member draws (action, log_prob, loc, scale): the K target actors first,
    then the runs' S sources run by run, as the K target actors' [K, ...] and the sources'
    with the sources axis first [S, K, ...]."""
    pi = Draws(*(t[:k] for t in sample))
    mu = Draws(*(t[k:].unflatten(0, (k, -1)).transpose(0, 1) for t in sample))
    return pi, mu


def _sources_alike(loss: APTLoss) -> bool:
    """All of `loss`'s sources (and their own critics) have source 0's widths."""
    kinds = ("actor", "qvalue") if loss.own_source_critic else ("actor",)
    for kind in kinds:
        shapes = [
            [t.shape for t in loss.source_params(i, kind).values(True, True)]
            for i in range(loss.num_sources)
        ]
        if any(shape != shapes[0] for shape in shapes):
            return False
    return True


def _run_major(x: Tensor) -> Tensor:
    """[S, K, ...] (sources axis first) -> [K * S, ...], run by run (the sources' ensembles'
    member order)."""
    return x.transpose(0, 1).flatten(0, 1)


class EnsembleMLP(nn.Module):
    """E ReLU MLPs of equal widths as batched matmuls: weights [E, in, out], biases [E, 1, out].

    `members` holds, for each group of members, one (weight [m, out, in], bias [m, out]) pair
    per layer in torchrl's layout (a single network as m = 1, a twin critic as m = 2); the
    groups are concatenated along the member dim.
    """

    def __init__(self, members: Sequence[Sequence[tuple[Tensor, Tensor]]], buffers: bool = False):
        super().__init__()
        self.depth = len(members[0])
        for i in range(self.depth):
            w = torch.cat([m[i][0].detach().transpose(-1, -2) for m in members]).clone()
            b = torch.cat([m[i][1].detach().unsqueeze(-2) for m in members]).clone()
            if buffers:
                self.register_buffer(f"w{i}", w)
                self.register_buffer(f"b{i}", b)
            else:
                setattr(self, f"w{i}", nn.Parameter(w))
                setattr(self, f"b{i}", nn.Parameter(b))

    def weights(self) -> list[Tensor]:
        out = []
        for i in range(self.depth):
            out += [getattr(self, f"w{i}"), getattr(self, f"b{i}")]
        return out

    def forward(self, x: Tensor, weights: Sequence[Tensor] | None = None) -> Tensor:
        """x [E, N, in] -> [E, N, out]; `weights` overrides (e.g. detached) the own weights."""
        weights = self.weights() if weights is None else weights
        for i in range(self.depth):
            x = torch.baddbmm(weights[2 * i + 1], x, weights[2 * i])
            if i < self.depth - 1:
                x = torch.relu_(x)  # in place: baddbmm does not keep its output
        return x

    @torch.no_grad()
    def read_from(self, members: Sequence[Sequence[tuple[Tensor, Tensor]]]) -> None:
        """Copy torchrl-layout tensors into the ensemble's weights, in place (`write_to`'s
        inverse)."""
        start = 0
        for member in members:
            count = member[0][0].shape[0]
            for i, (w, b) in enumerate(member):
                getattr(self, f"w{i}")[start : start + count].copy_(w.transpose(-1, -2))
                getattr(self, f"b{i}")[start : start + count].copy_(b.unsqueeze(-2))
            start += count

    @torch.no_grad()
    def write_to(self, members: Sequence[Sequence[tuple[Tensor, Tensor]]]) -> None:
        """Copy the ensemble's weights back into the torchrl-layout tensors, in place."""
        start = 0
        for member in members:
            count = member[0][0].shape[0]
            for i, (w, b) in enumerate(member):
                w.copy_(getattr(self, f"w{i}")[start : start + count].transpose(-1, -2))
                b.copy_(getattr(self, f"b{i}")[start : start + count].squeeze(-2))
            start += count


def action_box(actor: nn.Module) -> tuple[Tensor, Tensor]:
    """(centre, half_range) of the action box of a TanhNormal `make_actor` policy; refuses
    other actors."""
    dist_module = next(m for m in actor.modules() if hasattr(m, "distribution_kwargs"))
    kwargs = dist_module.distribution_kwargs
    if dist_module.distribution_class is not TanhNormal or kwargs.get("tanh_loc"):
        raise NotImplementedError("The fast path implements TanhNormal actors (tanh_loc off).")
    low = torch.as_tensor(kwargs.get("low", -1.0), dtype=torch.float32)
    high = torch.as_tensor(kwargs.get("high", 1.0), dtype=torch.float32)
    return (high + low) / 2, (high - low) / 2


# APTLoss options that every run of one ensemble must share
APT_OPTIONS = (
    "num_sources",
    "transfer",
    "sync_source",
    "source_alpha",
    "own_source_critic",
    "update_order",
)
# the ensembles each loss term trains (`update_order="sequential"` steps them stage by stage)
TRAINED_BY = {
    "loss_source_qvalue": ("source_critic",),
    "loss_source_actor": ("source",),
    "loss_qvalue": ("critic",),
    "loss_actor": ("actor",),
    "loss_transfer": ("actor",),
}
# the target actor's and critics' ensembles and the loss parameters each mirrors (targets are
# buffers; the sources' are `SOURCE_KINDS`)
NETWORKS = {
    "actor": "actor_network_params",
    "critic": "qvalue_network_params",
    "target_critic": "target_qvalue_network_params",
}


# what `_critic_loss` reads of a batch
CRITIC_KEYS = (
    "observation",
    "action",
    ("next", "observation"),
    ("next", "reward"),
    ("next", "terminated"),
)
# the sources' ensembles: `APTLoss.source_params` kinds (S sources per run, run by run)
SOURCE_KINDS = {
    "source": "actor",
    "source_critic": "qvalue",
    "target_source_critic": "target_qvalue",
}


class FusedUpdate(nn.Module):
    """One gradient step of K independent `APTLoss` / `SACLoss` runs as one ensemble.

    Args:
        losses: the K runs' losses, all of one class and with equal options and widths.
        lr, alpha_lr, source_lr: Adam learning rates of actor and critic, of log alpha, and of
            the source actor and its own critic (Algorithm `alg:apt_rl`'s alpha_S).
        gamma: TD(0) discount; None (default) takes the losses' value estimator's, and a
            different one raises.
        target_update_rate: Polyak rate of the target critics (`SoftUpdate`'s tau).
        seeds: one seed per run for its own generator of the actors' sampling noise.
        grad_clip: clip each run's gradient to this total norm, as `clip_grad_norm_` over the
            run's own parameters would (None: no clipping).
    """

    def __init__(
        self,
        losses: Sequence[SACLoss],
        *,
        lr: float,
        alpha_lr: float,
        source_lr: float | None = None,
        gamma: float | None = None,
        target_update_rate: float = 0.005,
        seeds: Sequence[int] | None = None,
        grad_clip: float | None = None,
    ) -> None:
        super().__init__()
        first = losses[0]
        self._check(losses)
        estimator_gamma = float(first.value_estimator.gamma)
        if gamma is not None and abs(gamma - estimator_gamma) > 1e-7:
            raise ValueError(
                f"gamma={gamma} differs from the losses' value estimator ({estimator_gamma})."
            )
        gamma = estimator_gamma
        self.losses = list(losses)
        for loss in self.losses:  # FusedUpdate updates the targets, as torchrl's SoftUpdate would
            for name in loss._has_update_associated:
                loss._has_update_associated[name] = True
        self.k = len(losses)
        self.apt = isinstance(first, APTLoss)
        self.gamma, self.target_update_rate = gamma, target_update_rate
        self.grad_clip = grad_clip
        self.loss_function = first.loss_function
        self.min_log_alpha, self.max_log_alpha = first.min_log_alpha, first.max_log_alpha
        actor = first.actor_network
        self.head = next(m for m in actor.modules() if isinstance(m, NormalParamExtractor))
        centre, half_range = action_box(actor)
        self.register_buffer("centre", centre.cpu())
        self.register_buffer("half_range", half_range.cpu())
        self.register_buffer("target_entropy", first.target_entropy.detach().clone())

        self.networks: list[str] = []
        for name in ("actor", "critic", "target_critic"):
            self._mirror(name)
        self.log_alpha = nn.Parameter(torch.stack([loss.log_alpha.detach() for loss in losses]))
        self.log_alpha.requires_grad_(first.log_alpha.requires_grad)
        groups = [{"params": self.actor.weights() + self.critic.weights(), "lr": lr}]
        if self.log_alpha.requires_grad:
            groups.append({"params": [self.log_alpha], "lr": alpha_lr})
        self.own_source_critic = False
        self.s = first.num_sources if self.apt else 0
        if self.apt:
            for name in APT_OPTIONS:
                setattr(self, name, getattr(first, name))
            # each source's, [S, K] (one source too: the terms carry a sources axis, and a
            # [K] gap would broadcast against it as if it were one); a [K] copy fills it
            self.register_buffer("source_rate_gap", torch.full((self.s, self.k), float("inf")))
            self._mirror("source")
            self.source.requires_grad_(self.sync_source)
            self.same_widths = all(  # then all actors run as one ensemble of (1 + S)K members
                t.shape[1:] == s.shape[1:]
                for t, s in zip(self.actor.weights(), self.source.weights(), strict=True)
            )
            source_params = self.source.weights() if self.sync_source else []
            if self.own_source_critic:
                self._mirror("source_critic")
                self._mirror("target_source_critic")
                source_params = source_params + self.source_critic.weights()
            if source_params:
                groups.append({"params": source_params, "lr": source_lr or lr})
            if self.source_alpha == "own":  # [K, S]
                log_alphas = torch.stack([loss.source_log_alpha.detach() for loss in losses])
                self.source_log_alpha = nn.Parameter(log_alphas)
                self.source_log_alpha.requires_grad_(first.source_log_alpha.requires_grad)
                if self.source_log_alpha.requires_grad:
                    groups.append({"params": [self.source_log_alpha], "lr": alpha_lr})
        self.optimizer = torch.optim.Adam(groups, fused=True)
        seeds = range(self.k) if seeds is None else seeds
        self.generators = [torch.Generator().manual_seed(int(s)) for s in seeds]
        self._compiled = None  # `compile_terms`

    # -- construction ---------------------------------------------------------------------
    def _layers_of(self, name: str) -> list[list[tuple[Tensor, Tensor]]]:
        """Each run's (weight, bias) layers of the loss parameters that ensemble `name` mirrors,
        with a leading member dim: 1 for an actor (a view), 2 for a twin critic."""
        single = "critic" not in name
        if name in SOURCE_KINDS:  # each run's sources, run by run
            return [
                _linear_leaves(loss.source_params(i, SOURCE_KINDS[name]), single)
                for loss in self.losses
                for i in range(self.s)
            ]
        return [_linear_leaves(getattr(loss, NETWORKS[name]), single) for loss in self.losses]

    def _mirror(self, name: str) -> None:
        """Build ensemble `name` from the runs' loss parameters (targets as buffers)."""
        setattr(self, name, EnsembleMLP(self._layers_of(name), buffers=name.startswith("target")))
        self.networks.append(name)

    @staticmethod
    def _check(losses: Sequence[SACLoss]) -> None:
        """Refuse what the fast path cannot compute exactly (rather than ignore it)."""
        kinds = {type(loss) for loss in losses}
        if len(kinds) != 1 or kinds.pop() not in (SACLoss, APTLoss):
            raise TypeError(  # a subclass may change the objective, which would be ignored
                "FusedUpdate needs K losses of exactly one class, SACLoss or APTLoss (not a "
                "subclass); use fast=false for others."
            )
        first = losses[0]
        shared = ["loss_function", "min_log_alpha", "max_log_alpha", "value_estimator.gamma"]
        if isinstance(first, APTLoss):
            shared += APT_OPTIONS
        for name in shared:
            values = {repr(operator.attrgetter(name)(loss)) for loss in losses}
            if len(values) != 1:
                raise ValueError(f"All runs of one ensemble need the same {name}, got {values}.")
        for loss in losses:
            problems = []
            if isinstance(loss, APTLoss) and not _sources_alike(loss):
                problems.append("sources of equal widths (one ensemble holds them all)")
            if loss.num_qvalue_nets != 2:
                problems.append("a twin critic (num_qvalue_nets=2)")
            if loss.reduction != "mean":
                problems.append("reduction='mean'")
            if getattr(loss, "delay_actor", False):
                problems.append("delay_actor=False")
            if getattr(loss, "skip_done_states", False):
                problems.append("skip_done_states=False")
            if not isinstance(loss.value_estimator, TD0Estimator):
                problems.append("TD(0) targets (make_value_estimator(ValueEstimators.TD0))")
            if problems:
                raise NotImplementedError(
                    "The fast path implements " + ", ".join(problems) + "; use fast=false."
                )

    # -- weights back into the torchrl modules --------------------------------------------
    @torch.no_grad()
    def write_back(self) -> None:
        """Copy every run's weights into its loss (actor, critics, targets, alpha, source)."""
        losses = self.losses
        for name in self.networks:
            getattr(self, name).write_to(self._layers_of(name))
        for k, loss in enumerate(losses):
            loss.log_alpha.data.copy_(self.log_alpha[k])
            if self.apt and self.source_alpha == "own":
                loss.source_log_alpha.data.copy_(self.source_log_alpha[k])

    @torch.no_grad()
    def read_back(self) -> None:
        """Copy every run's weights from its loss into the ensembles (`write_back`'s inverse,
        e.g. after the losses were restored from a resume file)."""
        for name in self.networks:
            getattr(self, name).read_from(self._layers_of(name))
        for k, loss in enumerate(self.losses):
            self.log_alpha.data[k].copy_(loss.log_alpha.detach())
            if self.apt and self.source_alpha == "own":
                self.source_log_alpha.data[k].copy_(loss.source_log_alpha.detach())

    def source_outputs(self, observation: Tensor) -> Tensor:
        """Every run's sources' network outputs at `observation` [K, N, obs] -> [S, K, N, 2A]."""
        out = self.source(observation.repeat_interleave(self.s, 0))
        return out.unflatten(0, (self.k, self.s)).transpose(0, 1)

    @torch.no_grad()
    def deterministic_actions(self, observation: Tensor, source: int | None = None) -> Tensor:
        """Each run's deterministic action [K, N, A] at `observation` [K, N, obs], in one
        ensemble call: centre + half_range * tanh(loc), what its torchrl actor (with `source`:
        its source actor mu_psi of that index) acts under `ExplorationType.DETERMINISTIC`."""
        if source is not None and not self.apt:
            raise ValueError("Only APT-RL runs have a source actor.")
        if source is None:
            net_out = self.actor(observation)
        else:
            net_out = self.source_outputs(observation)[int(source)]
        loc, scale = self.head(net_out)
        no_noise = torch.zeros_like(loc)
        return F.tanh_normal_action(loc, scale, no_noise, self.centre, self.half_range)

    def state_dict_for_resume(self) -> dict:
        return {
            "optimizer": self.optimizer.state_dict(),
            "generators": [g.get_state() for g in self.generators],
        }

    def load_state_for_resume(self, state: dict) -> None:
        self.read_back()
        self.optimizer.load_state_dict(state["optimizer"])
        for generator, saved in zip(self.generators, state["generators"], strict=True):
            generator.set_state(saved)

    # -- the objective --------------------------------------------------------------------
    def _noise(self, shape: tuple[int, ...]) -> Tensor:
        draws = torch.stack([torch.randn(shape, generator=g) for g in self.generators])
        return draws.to(self.centre.device)  # the generators are CPU streams

    def _sample(self, net_out: Tensor, noise: Tensor) -> tuple[Tensor, Tensor, Tensor, Tensor]:
        """TanhNormal's reparametrised action, its log-prob, loc and scale."""
        loc, scale = self.head(net_out)
        action, log_prob = F.tanh_normal_rsample(loc, scale, noise, self.centre, self.half_range)
        return action, log_prob, loc, scale

    def _twin(self, x: Tensor, net: EnsembleMLP, weights=None) -> Tensor:
        """Both critics of each run on x [K, N, d] -> [K, 2, N]."""
        k, n, d = x.shape
        q = net(x.unsqueeze(1).expand(k, 2, n, d).reshape(2 * k, n, d), weights)
        return q.view(k, 2, n)

    def _critic_loss(self, batch, alpha, actor, critic, target_critic, noise) -> Tensor:
        """SAC's critic loss [K] (appendix `app:sac`): TD(0) soft Bellman targets with the
        target critic, bootstrapped with `actor`'s next action."""
        obs, next_obs = batch["observation"], batch["next", "observation"]
        with torch.no_grad():
            next_action, next_log_prob, _, _ = self._sample(actor(next_obs), noise)
            next_q = self._twin(torch.cat([next_obs, next_action], -1), target_critic)
            next_value = F.soft_state_value(next_q.min(1).values, next_log_prob, alpha)
            not_terminated = (~batch["next", "terminated"].squeeze(-1)).to(obs.dtype)
            reward = batch["next", "reward"].squeeze(-1)
            target = F.td0_target(reward, not_terminated, next_value, self.gamma)
        pred = self._twin(torch.cat([obs, batch["action"]], -1), critic)
        return F.twin_critic_loss(pred, target, self.loss_function)

    def forward(self, batch: TensorDictBase, noise: Sequence[Tensor] | None = None) -> TensorDict:
        """The K runs' loss terms (each of shape [K]) on a stacked batch [K, B].

        `noise` gives the standard-normal draws ([K, B, action] each, in `APTLoss`'s order:
        bootstrap of pi, a_pi, a_mu, bootstrap of mu, a_pi', a_mu') instead of the runs'
        generators, e.g. to compare with `APTLoss`.
        """
        shape = tuple(batch["action"].shape[1:])
        noise = list(noise) if noise is not None else None
        draw = (lambda: noise.pop(0)) if noise is not None else (lambda: self._noise(shape))
        return TensorDict(self._terms(batch, draw), batch_size=[self.k])

    def _terms(self, batch, draw) -> dict[str, Tensor]:
        """`forward`'s terms as a dict, the draws taken from `draw()`."""
        obs = batch["observation"]
        alpha = clamped_temperature(self.log_alpha, self.min_log_alpha, self.max_log_alpha)
        alpha = alpha.unsqueeze(-1)  # [K, 1]

        out = {
            "loss_qvalue": self._critic_loss(
                batch, alpha, self.actor, self.critic, self.target_critic, draw()
            )
        }
        if self.apt:
            net_out, eps = self._all_actors(obs), self._actor_noise(draw)
        else:
            net_out, eps = self.actor(obs), draw()
        sample = self._sample(net_out, eps)
        q = self._actor_side_q(obs, self._group_major(sample[0]), self.critic)  # [1 + S, K, B]
        q_pi, log_pi = q[0], sample[1][: self.k]
        out["loss_actor"] = F.sac_actor_loss(log_pi, q_pi, alpha).mean(-1)
        out["loss_alpha"] = F.temperature_loss(
            self.log_alpha.unsqueeze(-1), log_pi, self.target_entropy
        ).mean(-1)
        if self.apt:
            out.update(self._transfer(batch, alpha, q, sample, draw))
        out.update(alpha=alpha.squeeze(-1), entropy=-log_pi.detach().mean(-1))
        return out

    def _terms_of_noise(self, batch: dict, noise: list[Tensor]) -> dict:
        """`_terms` with every draw given: the function that `compile_terms` compiles."""
        noise = list(noise)
        return self._terms(batch, lambda: noise.pop(0))

    # -- the compiled step (`compile=true`) -----------------------------------------------
    def compile_terms(self) -> bool:
        """Compile the loss terms (their forward and, through AOTAutograd, their backward)
        with inductor; False, with one line on stderr, where no C++ compiler is found.

        The draws come from the runs' generators outside the graph, in the eager order: the
        first step runs eagerly and counts them, so the compiled steps draw exactly what the
        eager ones would. The graph is built for one batch shape (`dynamic=False`); Adam,
        clipping and the Polyak updates stay eager (fused and foreach kernels already). Each
        compiled instance is one more graph of the same function: torch allows 8 per process
        (`torch._dynamo.config.recompile_limit`); a script compiles one or two."""
        if not any(shutil.which(cc) for cc in (os.environ.get("CXX", "g++"), "g++", "c++")):
            print(
                "compile=true: no C++ compiler found; the eager fused update runs.", file=sys.stderr
            )
            return False
        self._compiled = torch.compile(self._terms_of_noise, dynamic=False, fullgraph=True)
        self._draw_count: int | None = None
        return True

    def _step_terms(self, batch, noise: Sequence[Tensor] | None) -> TensorDict:
        """One stage's terms: compiled where `compile_terms` ran and no noise is given."""
        if self._compiled is None or noise is not None:
            return self(batch, noise)
        shape = tuple(batch["action"].shape[1:])
        count = self._draw_count
        if count is None:  # the first step: eager, counting the draws
            counted: list[Tensor] = []

            def draw() -> Tensor:
                counted.append(self._noise(shape))
                return counted[-1]

            terms = self._terms(batch, draw)
            self._draw_count = len(counted)
        else:
            tensors = {key: batch[key] for key in CRITIC_KEYS}
            noise = [self._noise(shape) for _ in range(count)]
            terms = self._compiled(tensors, noise)
        return TensorDict(terms, batch_size=[self.k])

    def _all_actors(self, obs: Tensor) -> Tensor:
        """pi_phi's and the sources' outputs [(1 + S)K, B, 2A] (the sources run by run): one
        ensemble of (1 + S)K members when their widths agree, two calls when the source
        checkpoints have other widths."""
        source_obs = obs.repeat_interleave(self.s, 0)
        if self.same_widths:
            pairs = zip(self.actor.weights(), self.source.weights(), strict=True)
            return self.actor(torch.cat([obs, source_obs]), [torch.cat(pair) for pair in pairs])
        return torch.cat([self.actor(obs), self.source(source_obs)])

    def _actor_noise(self, draw) -> Tensor:
        """The standard-normal draws of a_pi, then of each source's a_mu (`APTLoss`'s order),
        laid out as `_all_actors`' members."""
        pi = draw()
        return torch.cat([pi, _run_major(torch.stack([draw() for _ in range(self.s)]))])

    def _group_major(self, actions: Tensor) -> Tensor:
        """`_all_actors`' member layout [(1 + S)K, ...] -> group by group (pi, then source 0,
        1, ...), each the K runs, as `_actor_side_q` takes them."""
        k = self.k
        sources = actions[k:].unflatten(0, (k, self.s)).transpose(0, 1).flatten(0, 1)
        return torch.cat([actions[:k], sources])

    def _actor_side_q(self, obs: Tensor, actions: Tensor, critic: EnsembleMLP) -> Tensor:
        """min of a twin critic with detached weights at [M*K, B] actions -> [M, K, B].

        Rows are regrouped per run so that each run's critic sees its own actors' actions.
        """
        k, (n, d) = self.k, obs.shape[1:]
        m = actions.shape[0] // k
        x = torch.cat([obs.expand(m, k, n, d).reshape(m * k, n, d), actions], -1)
        x = x.view(m, k, n, -1).transpose(0, 1).reshape(k, m * n, -1)
        detached = [w.detach() for w in critic.weights()]
        q = self._twin(x, critic, detached).min(1).values  # [K, M*B]
        return q.view(k, m, n).transpose(0, 1)

    def _source_alphas(self, alpha: Tensor) -> Tensor:
        """Each run's sources' temperatures [K, S], detached (`APTLoss.source_alpha`; `alpha`
        the target actors' [K, 1])."""
        if self.source_alpha == "shared":
            return alpha.expand(self.k, self.s)
        return clamped_temperature(self.source_log_alpha, self.min_log_alpha, self.max_log_alpha)

    def _source_critic_loss(self, batch, source_alphas, draw) -> Tensor:
        """The sources' own critics' SAC critic loss [K] (summed over each run's sources),
        bootstrapped with each source's next action at its temperature (`source_alphas`
        [K, S]); one draw per source, in source order."""
        s = self.s
        repeated = batch
        if s > 1:  # each run's batch once per source, run by run
            repeated = {key: batch[key].repeat_interleave(s, 0) for key in CRITIC_KEYS}
        noise = _run_major(torch.stack([draw() for _ in range(s)]))
        loss = self._critic_loss(
            repeated,
            source_alphas.reshape(self.k * s, 1),  # run by run, as the repeated batch
            self.source,
            self.source_critic,
            self.target_source_critic,
            noise,
        )
        return loss.view(self.k, s).sum(1)

    def _own_q(self, obs: Tensor, a_mu: Tensor) -> Tensor:
        """min Q_S of each source's own critic (weights detached) at its a_mu [S, K, B, A] ->
        [S, K, B]."""
        x = torch.cat([obs.repeat_interleave(self.s, 0), _run_major(a_mu)], -1)
        detached = [w.detach() for w in self.source_critic.weights()]
        q = self._twin(x, self.source_critic, detached).min(1).values  # [K*S, B]
        return q.unflatten(0, (self.k, self.s)).transpose(0, 1)

    def _transfer(self, batch, alpha, q, sample, draw) -> dict[str, Tensor]:
        """APT-RL's terms [K] (`composition.transfer_terms`, as `APTLoss`), the sources' own
        critic loss first, in `APTLoss`'s order of random draws."""
        k, obs = self.k, batch["observation"]
        pi, mu = _split_draws(sample, k)
        out = {}
        q_mu_own = None  # each source's own critic at its a_mu, [S, K, B]
        source_alphas = self._source_alphas(alpha)  # [K, S]
        if self.own_source_critic:
            out["loss_source_qvalue"] = self._source_critic_loss(batch, source_alphas, draw)
            q_mu_own = self._own_q(obs, mu.action)
        if self.source_alpha == "own":
            log_alphas = self.source_log_alpha.transpose(0, 1).unsqueeze(-1)  # [S, K, 1]
            out["loss_source_alpha"] = (
                F.temperature_loss(log_alphas, mu.log_prob, self.target_entropy).sum(0).mean(-1)
            )
            out["source_alpha"] = source_alphas.mean(-1)

        def q_at(a_pi: Tensor, a_mu: Tensor, critic: EnsembleMLP) -> tuple[Tensor, Tensor]:
            """min Q of `critic` (detached) at a_pi [K, ...] and a_mu [S, K, ...]."""
            values = self._actor_side_q(obs, torch.cat([a_pi, a_mu.flatten(0, 1)]), critic)
            return values[0], values[1:]

        def redraw() -> tuple[Draws, Draws, Tensor, Tensor]:
            """The advantages' own draws: pi's differentiable, the sources' detached."""
            eps = self._actor_noise(draw)
            adv_pi = F.tanh_normal_rsample(pi.loc, pi.scale, eps[:k], self.centre, self.half_range)
            mu_eps = eps[k:].unflatten(0, (k, self.s)).transpose(0, 1)
            locs, scales = mu.loc.detach(), mu.scale.detach()
            adv_mu = F.tanh_normal_rsample(locs, scales, mu_eps, self.centre, self.half_range)
            adv_q_pi, adv_q_mu = q_at(adv_pi[0], adv_mu[0], self.critic)
            return (
                Draws(*adv_pi, pi.loc, pi.scale),
                Draws(*adv_mu, locs, scales),
                adv_q_pi,
                adv_q_mu,
            )

        def target_values(a_pi: Tensor, a_mu: Tensor) -> tuple[Tensor, Tensor]:
            return q_at(a_pi, a_mu, self.target_critic)

        terms = transfer_terms(
            self.transfer,
            SourceUpdate(self.sync_source, self.own_source_critic),
            alpha,
            pi,
            q[0],
            mu,
            q[1:],
            q_mu_own,
            self.centre,
            self.half_range,
            value_scale=1.0 - self.gamma,
            source_alpha=source_alphas.transpose(0, 1).unsqueeze(-1),
            source_rate_gap=self.source_rate_gap,
            redraw=redraw,
            target_values=target_values,
        )
        out.update((key, terms[key].mean(-1)) for key in LOSS_TERMS if key in terms)
        out.update(source_diagnostics(terms, self.s, lambda t: t.mean(-1)))
        return out

    def _keep_grads_of(self, stage: Sequence[str]) -> None:
        """Drop the gradients of every parameter that `stage`'s terms do not train."""
        kept = {id(self.log_alpha)} if "loss_alpha" in stage else set()
        if "loss_source_alpha" in stage and self.apt and self.source_alpha == "own":
            kept.add(id(self.source_log_alpha))
        for key in stage:
            for name in TRAINED_BY.get(key, ()):
                kept |= {id(w) for w in getattr(self, name).weights()}
        for group in self.optimizer.param_groups:
            for p in group["params"]:
                if id(p) not in kept:
                    p.grad = None

    @torch.no_grad()
    def clip_per_run(self, max_norm: float) -> Tensor:
        """Scale each run's gradients to total norm <= `max_norm`; the runs' norms [K].

        Every trained tensor has the runs' members first, run by run (K actors, 2K critics, K
        log alphas, [K, S] source log alphas), so `grad.view(K, -1)` holds one run per row.
        """
        grads = [
            p.grad
            for group in self.optimizer.param_groups
            for p in group["params"]
            if p.grad is not None
        ]
        norms = torch.stack([g.reshape(self.k, -1).pow(2).sum(1) for g in grads]).sum(0).sqrt()
        scale = (max_norm / (norms + 1e-6)).clamp(max=1.0)
        for g in grads:
            g.view(self.k, -1).mul_(scale.unsqueeze(1))
        return norms

    # -- one update -----------------------------------------------------------------------
    def step(
        self, batch: TensorDictBase | Mapping, noise: Sequence[Tensor] | None = None
    ) -> TensorDict:
        """Losses, one backward, one Adam step and the Polyak updates; detached losses [K].

        With ``update_order="sequential"`` (APT-RL), one backward and Adam step per stage of
        `SEQUENTIAL_STAGES`, each stage's losses computed after the previous stages' steps, as
        `updaters.gradient_step` does for a torchrl loss; `noise` then holds one list of
        draws per stage."""
        stages = update_stages(self.update_order if self.apt else "parallel")
        noises = list(noise) if len(stages) > 1 and noise is not None else [noise] * len(stages)
        terms: dict[str, Tensor] = {}
        for stage, stage_noise in zip(stages, noises, strict=True):
            out = self._step_terms(batch, stage_noise)
            keys = stage_keys(out.keys(), stage)
            if not keys:
                continue
            self.optimizer.zero_grad(set_to_none=True)
            sum(out[k].sum() for k in keys).backward()
            if stage is not None:  # the 2K-member actor call gives the other actor zeros,
                self._keep_grads_of(stage)  # which Adam's momentum would turn into steps
            if self.grad_clip is not None:
                self.clip_per_run(self.grad_clip)
            self.optimizer.step()
            terms.update({k: out[k].detach() for k in keys})
        out = out.detach().update(terms)
        with torch.no_grad():
            torch._foreach_lerp_(
                self.target_critic.weights(), self.critic.weights(), self.target_update_rate
            )
            if self.own_source_critic:
                torch._foreach_lerp_(
                    self.target_source_critic.weights(),
                    self.source_critic.weights(),
                    self.target_update_rate,
                )
        return out.detach()
