"""Updaters: how a group of runs acts and learns. The `Driver` calls, for every collected batch,
`act` (each frame), `observe` (the batch), `update` (the batch's gradient updates) and, before
evaluations and at the end, `sync` (the torchrl modules get the latest weights).

* `EagerUpdater`: each run's own torchrl loss, Adam and `SoftUpdate`, one run after the other;
  the reference implementation (`fast=false`).
* `FusedUpdater`: the runs' losses as one `FusedUpdate` ensemble, and one batched actor call
  per frame for all runs (`fast=true`, the default).

Both draw warm-up actions, exploration noise and minibatches from each run's own streams, so a
run trained next to others is the run trained alone.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from typing import Protocol

import torch
from tensordict import TensorDictBase
from torch import Tensor
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import SoftUpdate

from ..actor_choice import source_index
from ..objectives import APTLoss
from ..objectives import functional as F
from ..objectives.apt_loss import source_name, stage_keys, update_stages
from .fused_update import FusedUpdate
from .losses import make_optimizer
from .run import Run, drawing_from
from .streams import stream_seed

BATCH_KEYS = (
    "observation",
    "action",
    ("next", "observation"),
    ("next", "reward"),
    ("next", "terminated"),
)


class Updater(Protocol):
    runs: list[Run]
    updates_per_batch: int  # updates of one round
    first_update: int  # frames before the first round

    def act(self, tensordict: TensorDictBase) -> TensorDictBase:
        """Write the runs' actions ([K, ...]) for one frame of their envs."""

    def ends_episodes(self) -> bool:
        """After a frame: whether the runs' episodes end here (truncated) before their next."""

    def observe(self, batch: TensorDictBase) -> None:
        """Take the runs' collected batch [K, T] (e.g. into their replay buffers)."""

    def update(self, safe_point: Callable[[], None] = lambda: None) -> list[TensorDictBase]:
        """One round of updates, `safe_point()` between two; each run's mean loss outputs."""

    def sync(self) -> None:
        """Write the latest weights into the runs' torchrl modules."""

    def state_dict(self) -> dict:
        """The updater's own state (optimisers, random streams), for an exact resume."""

    def load_state_dict(self, state: dict) -> None:
        """Continue from `state`, after the runs' own states were loaded."""


def gradient_step(
    loss: torch.nn.Module, batch: TensorDictBase, optimizer, grad_clip: float | None
) -> TensorDictBase:
    """One update of a torchrl loss: one Adam step on the sum of its ``loss_*`` terms, or,
    for an `APTLoss` with ``update_order="sequential"``, one step per stage of
    `SEQUENTIAL_STAGES` (each stage's terms computed after the previous stages' steps; a
    parameter without a gradient is left as it is). The detached outputs, each term as its
    own stage computed it."""
    stages = update_stages(loss.update_order if isinstance(loss, APTLoss) else "parallel")
    terms: dict[str, Tensor] = {}
    for stage in stages:
        losses = loss(batch)
        keys = stage_keys(losses.keys(), stage)
        if not keys:
            continue
        optimizer.zero_grad(set_to_none=True)
        sum(losses[k] for k in keys).backward()
        if grad_clip is not None:
            params = [p for g in optimizer.param_groups for p in g["params"]]
            torch.nn.utils.clip_grad_norm_(params, grad_clip)
        optimizer.step()
        terms.update({k: losses[k].detach() for k in keys})
    return losses.detach().update(terms)


def random_actions(runs: Sequence[Run], spec) -> Tensor:
    """Uniform actions in the action box [K, A], each run from its own generator."""
    low, high = spec.space.low, spec.space.high
    draws = [torch.rand(spec.shape, generator=run.generator) for run in runs]
    return low + (high - low) * torch.stack(draws)


def random_normal(runs: Sequence[Run], shape: torch.Size) -> Tensor:
    """Standard-normal exploration noise [K, *shape], each run from its own generator."""
    return torch.stack([torch.randn(shape, generator=run.generator) for run in runs])


class _OffPolicy:
    """What both off-policy updaters share: replay buffers, the warm-up, the update count."""

    def __init__(self, runs: Sequence[Run]) -> None:
        self.runs = list(runs)
        first = runs[0].settings
        for run in runs:
            if run.settings.collect != first.collect or run.settings.optim != first.optim:
                raise ValueError(
                    "All runs of one updater need the same collect and optim settings."
                )
        self.updates_per_batch = first.updates_per_batch
        self.grad_clip = first.optim.grad_clip
        self.first_update = first.collect.first_update
        self.warmup = first.collect.init_random_frames
        self.spec = runs[0].env.action_spec
        self._batch_frames = 0  # frames acted in the batch being collected

    def warming_up(self) -> bool:
        return self.runs[0].frames < self.warmup

    def warmup_actions(self, tensordict: TensorDictBase) -> Tensor:
        """The warm-up's actions [K, A]: each run's `ActorChoice` names the actor of the frame
        (`WarmupSchedule`): a source actor mu_psi (sampled, before any update) or uniform
        random actions in the box."""
        frame = self.runs[0].frames + self._batch_frames
        self._batch_frames += 1
        actions = []
        with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
            for run, td in zip(self.runs, tensordict.unbind(0), strict=True):
                i = source_index(run.choice.act(frame, False))
                if i is None:  # random actions
                    actions.append(random_actions([run], self.spec)[0])
                    continue
                with run.rng.active():
                    source = run.loss.source_actors[i]
                    actions.append(source(td.to(run.device))["action"].cpu())
        return torch.stack(actions)

    def choose_actors(self, tensordict: TensorDictBase) -> list[int | None]:
        """After the warm-up: the actor of each run in this frame, as a source index, or None
        for the target actor. Each run's `ActorChoice` chooses at its episodes' starts; an env
        without `is_init` (no `InitTracker`) chooses at every frame."""
        frame = self.runs[0].frames + self._batch_frames
        self._batch_frames += 1
        is_init = tensordict.get("is_init", None)
        return [
            source_index(run.choice.act(frame, is_init is None or bool(is_init[k].any())))
            for k, run in enumerate(self.runs)
        ]

    def edit_losses(self, edit: Callable[[], bool]) -> None:
        """Run `edit` on the runs' torchrl losses, which hold the weights on this path; `edit`
        says whether it changed any (the fused path then reads them back)."""
        edit()

    def keep_sources(self) -> None:
        """Before an update round: each run's `SourceFloor` (`ChoiceSettings.source_floor`)
        reviews the sources' whole training episodes since the last round, keeping a source's
        best weights and putting them back below its floor."""
        due = [run for run in self.runs if run.choice.floor_due()]
        if due:
            self.edit_losses(
                lambda: any([run.choice.keep_sources(run.loss, run.updates > 0) for run in due])
            )

    def source_rate_gaps(self) -> Tensor:
        """Each run's `ActorChoice.source_rate_gaps` [K] (several sources: [S, K]), for
        `APTLoss`'s return guard."""
        gaps = torch.tensor([run.choice.source_rate_gaps() for run in self.runs]).T
        return gaps[0] if len(gaps) == 1 else gaps

    def ends_episodes(self) -> bool:
        """True where the next warm-up frame starts another block or probe of the sources
        (`WarmupSchedule.ends_block`), so that the driver truncates the runs' episodes there."""
        frame = self.runs[0].frames + self._batch_frames  # the next frame
        warmup_acted = self._batch_frames > 0 and frame <= self.warmup  # this batch's last one
        return warmup_acted and self.runs[0].choice.ends_episodes(frame)

    def observe(self, batch: TensorDictBase) -> None:
        self._batch_frames = 0
        for run, run_batch in zip(self.runs, batch.unbind(0), strict=True):
            run.choice.observe(run_batch)
            run.buffer.extend(run_batch.to(run.device))


class EagerUpdater(_OffPolicy):
    """Each run's torchrl loss (`SACLoss`, `APTLoss`) with its own Adam and `SoftUpdate`.

    The reference of `FusedUpdater`: the same run, computed eagerly. It draws from the fused
    path's streams: exploration noise from the run's acting generator, minibatch indices
    from a `MinibatchSampler`, the losses' samples from the run's noise stream, in the same
    order, so the two give one run up to float rounding (`tests/test_driver.py`).
    """

    def __init__(self, runs: Sequence[Run]) -> None:
        super().__init__(runs)
        self.samplers = [MinibatchSampler(run) for run in self.runs]
        self.noise = [torch.Generator().manual_seed(stream_seed(r.seed, "noise")) for r in runs]
        self.optimizers, self.target_updates = [], []
        for run in self.runs:
            optim = run.settings.optim
            group_lrs = {"log_alpha": optim.alpha_lr}
            if isinstance(run.loss, APTLoss):
                source_lr = optim.source_lr or optim.lr
                for i in range(run.loss.num_sources):
                    for kind in ("actor", "qvalue"):
                        group_lrs[f"{source_name(i)}_{kind}_network_params"] = source_lr
            self.optimizers.append(make_optimizer(run.loss, optim.lr, group_lrs))
            self.target_updates.append(SoftUpdate(run.loss, tau=optim.target_update_rate))

    def act(self, tensordict: TensorDictBase) -> TensorDictBase:
        if self.warming_up():
            tensordict["action"] = self.warmup_actions(tensordict)
            return tensordict
        sources = self.choose_actors(tensordict)
        actions = []
        with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
            for run, td, source in zip(self.runs, tensordict.unbind(0), sources, strict=True):
                actor = run.actor if source is None else run.loss.source_actors[source]
                with drawing_from(run.generator):  # the fused path's `random_normal`
                    actions.append(actor(td.to(run.device))["action"].cpu())
        tensordict["action"] = torch.stack(actions)
        return tensordict

    def update(self, safe_point: Callable[[], None] = lambda: None) -> list[TensorDictBase]:
        self.keep_sources()
        out = []
        gaps = self.source_rate_gaps()
        gaps = gaps if gaps.ndim == 1 else gaps.T  # [K] or [K, S]
        for run, optimizer, target, gap, sampler, noise in zip(
            self.runs,
            self.optimizers,
            self.target_updates,
            gaps,
            self.samplers,
            self.noise,
            strict=True,
        ):
            if isinstance(run.loss, APTLoss):
                run.loss.source_rate_gap.copy_(gap)
            total = None
            with drawing_from(noise):
                for _ in range(self.updates_per_batch):
                    safe_point()
                    batch = sampler.sample_tensordict()
                    losses = gradient_step(run.loss, batch, optimizer, self.grad_clip)
                    target.step()
                    total = losses if total is None else total + losses
            out.append(total / max(self.updates_per_batch, 1))
        return out

    def sync(self) -> None:
        pass

    def state_dict(self) -> dict:
        return {
            "optimizers": [optimizer.state_dict() for optimizer in self.optimizers],
            "samplers": [sampler.generator.get_state() for sampler in self.samplers],
            "noise": [generator.get_state() for generator in self.noise],
        }

    def load_state_dict(self, state: dict) -> None:
        for optimizer, saved in zip(self.optimizers, state["optimizers"], strict=True):
            optimizer.load_state_dict(saved)
        for sampler, saved in zip(self.samplers, state["samplers"], strict=True):
            sampler.generator.set_state(saved)
        for generator, saved in zip(self.noise, state["noise"], strict=True):
            generator.set_state(saved)


class MinibatchSampler:
    """Uniform minibatches straight from a run's replay-buffer storage, with its own generator.

    What `TensorDictReplayBuffer.sample` draws (uniform indices over the filled storage), but
    only the keys `FusedUpdate` reads, gathered from the storage's tensors: about 5x cheaper at
    batch 64. Reads `storage._storage`, the preallocated TensorDict of torchrl 0.14's
    `LazyTensorStorage` (the version pinned in `pyproject.toml`).
    """

    def __init__(self, run: Run) -> None:
        self.buffer, self.batch_size = run.buffer, run.settings.optim.batch_size
        self.generator = torch.Generator().manual_seed(stream_seed(run.seed, "minibatch"))
        self._leaves: list[Tensor] | None = None

    def _index(self) -> Tensor:
        return torch.randint(len(self.buffer), (self.batch_size,), generator=self.generator)

    def sample(self) -> list[Tensor]:
        if self._leaves is None:  # the storage exists after the first extend
            data = self.buffer.storage._storage
            self._leaves = [data.get(key) for key in BATCH_KEYS]
        index = self._index().to(self._leaves[0].device)
        return [leaf[index] for leaf in self._leaves]

    def sample_tensordict(self) -> TensorDictBase:
        """The same draw as `sample`, every stored key, as the eager losses read it."""
        data = self.buffer.storage._storage
        return data[self._index().to(data.device)]


def stack_minibatches(samples: Sequence[Sequence[Tensor]]) -> dict:
    """The runs' minibatches stacked [K, B], keyed as `FusedUpdate` reads them."""
    return {
        key: torch.stack(tensors)
        for key, tensors in zip(BATCH_KEYS, zip(*samples, strict=True), strict=True)
    }


_SAID: set[str] = set()


def _say_once(line: str) -> None:
    """Print `line` on stderr, once per process."""
    if line not in _SAID:
        _SAID.add(line)
        print(line, file=sys.stderr)


class FusedUpdater(_OffPolicy):
    """The runs' losses as one `FusedUpdate`; the runs act with its actor ensemble in one call.

    The torchrl modules are written only at `sync` (before evaluations, checkpoints and the
    end): between two evaluations the ensemble holds the weights.
    """

    def __init__(self, runs: Sequence[Run], compile: bool = False) -> None:
        super().__init__(runs)
        optim = runs[0].settings.optim
        self.fused = FusedUpdate(
            [run.loss for run in self.runs],
            lr=optim.lr,
            alpha_lr=optim.alpha_lr,
            source_lr=optim.source_lr,
            target_update_rate=optim.target_update_rate,
            seeds=[stream_seed(run.seed, "noise") for run in self.runs],
            grad_clip=optim.grad_clip,
        ).to(runs[0].device)
        self.samplers = [MinibatchSampler(run) for run in self.runs]
        self.device = runs[0].device
        self.compiled = compile and self.fused.compile_terms()
        if not compile:
            _say_once("compile=false: the eager fused update runs.")

    @torch.no_grad()
    def act(self, tensordict: TensorDictBase) -> TensorDictBase:
        if self.warming_up():
            tensordict["action"] = self.warmup_actions(tensordict)
            return tensordict
        fused, chosen = self.fused, self.choose_actors(tensordict)
        obs = tensordict["observation"].to(self.device).unsqueeze(1)  # [K, 1, obs]
        net_out = fused.actor(obs)
        if any(i is not None for i in chosen):  # these runs' sources act
            indices = torch.tensor([i or 0 for i in chosen])
            source_out = fused.source_outputs(obs)[indices, torch.arange(len(self.runs))]
            sources = torch.tensor([i is not None for i in chosen], device=self.device)
            net_out = torch.where(sources.view(-1, 1, 1), source_out, net_out)
        loc, scale = fused.head(net_out)
        noise = random_normal(self.runs, loc.shape[-1:]).to(loc.device)
        action = F.tanh_normal_action(
            loc.squeeze(1), scale.squeeze(1), noise, fused.centre, fused.half_range
        )
        tensordict["action"] = action.cpu()
        return tensordict

    def deterministic_actions(self, observation: Tensor, source: int | None = None) -> Tensor:
        """The runs' evaluation actions [K, N, A] at their observations [K, N, obs] (N envs
        each) in one batched call (`FusedUpdate.deterministic_actions`; the weights are the
        ensemble's, which `sync` writes into the torchrl actors)."""
        return self.fused.deterministic_actions(observation.to(self.device), source).cpu()

    def update(self, safe_point: Callable[[], None] = lambda: None) -> list[TensorDictBase]:
        if self.fused.apt:
            self.keep_sources()
            self.fused.source_rate_gap.copy_(self.source_rate_gaps())
        total = None
        for _ in range(self.updates_per_batch):
            safe_point()
            minibatch = stack_minibatches([sampler.sample() for sampler in self.samplers])
            out = self.fused.step(minibatch)
            total = out if total is None else total + out
        mean = total / max(self.updates_per_batch, 1)
        return list(mean.unbind(0))

    def edit_losses(self, edit: Callable[[], bool]) -> None:
        """`_OffPolicy.edit_losses`: the ensembles hold the weights, so they are written into
        the losses first, and read back where `edit` changed them."""
        self.fused.write_back()
        if edit():
            self.fused.read_back()

    def sync(self) -> None:
        self.fused.write_back()

    def state_dict(self) -> dict:
        return {
            "fused": self.fused.state_dict_for_resume(),
            "samplers": [sampler.generator.get_state() for sampler in self.samplers],
        }

    def load_state_dict(self, state: dict) -> None:
        self.fused.load_state_for_resume(state["fused"])
        for sampler, saved in zip(self.samplers, state["samplers"], strict=True):
            sampler.generator.set_state(saved)
            sampler._leaves = None  # the restored storage holds new tensors


def make_updater(
    runs: Sequence[Run], fast: bool = True, compile: bool = False
) -> EagerUpdater | FusedUpdater:
    """The fused updater (`fast`; `compile`: its loss terms compiled, `FusedUpdate.compile_terms`)
    or the eager reference for a group of SAC / APT-RL runs."""
    if compile and not fast:
        raise ValueError("compile=true compiles the fused update: it needs fast=true.")
    return FusedUpdater(runs, compile) if fast else EagerUpdater(runs)
