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
import warnings
from collections.abc import Callable, Sequence
from typing import Protocol

import torch
from tensordict import TensorDictBase
from torch import Tensor
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import SoftUpdate

from ..objectives import APTLoss
from ..objectives import functional as F
from ..objectives.apt_loss import source_name, stage_keys, update_stages
from .episodes import source_actor_name
from .fused_update import FusedUpdate
from .losses import make_optimizer
from .run import Run, drawing_from
from .settings import probed_candidates, probes_do_not_fit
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
    if len(stages) > 1:
        loss.count_update()
    return losses.detach().update(terms)


# (target network, source network) pairs of an APTLoss that `init_target` copies: the actor,
# and where the source has its own critic, the critic and its delayed copy
ACTOR_COPY = (("actor_network_params", "source_actor_network_params"),)
CRITIC_COPY = (
    ("qvalue_network_params", "source_qvalue_network_params"),
    ("target_qvalue_network_params", "target_source_qvalue_network_params"),
)


@torch.no_grad()
def copy_source_into_target(loss: APTLoss) -> None:
    """The source actor's weights into the target actor, in place; with the source's own
    critic (`source_critic="own"`), also that critic's and its delayed copy's into the target
    critic's (`RunSettings.init_target`)."""
    pairs = ACTOR_COPY + (CRITIC_COPY if loss.own_source_critic else ())
    for target, source in pairs:
        getattr(loss, target).data.update_(getattr(loss, source).data)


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
        apt = all(isinstance(run.loss, APTLoss) for run in runs)
        self.source_warmup = first.collect.source_frames if apt else 0  # others: all random
        self.warmup_sources = runs[0].loss.num_sources if apt else 0
        self.random_probe = apt and first.collect.random_probe  # random actions: candidate S
        probe = first.collect.source_probe_frames
        probing = (self.warmup_sources, self.source_warmup, probe, self.random_probe)
        probed = probed_candidates(*probing)
        if why := probes_do_not_fit(*probing):
            warnings.warn(why, stacklevel=2)
        self.source_probe = probe if probed else None
        self.warmup_candidates = probed or self.warmup_sources
        self.spec = runs[0].env.action_spec
        self._batch_frames = 0  # frames acted in the batch being collected

    def warming_up(self) -> bool:
        return self.runs[0].frames < self.warmup

    def _warmup_block(self, frame: int) -> int | None:
        """The source that acts at frame `frame` of the warm-up's `source_frames`: with S
        sources, S equal blocks, source 0 first; with probes (`source_probe_frames`), one probe
        per candidate (the sources, then random actions as candidate S where `random_probe`),
        then None: each run's best candidate by its probes (`_warmup_source`)."""
        if self.source_probe is None:
            return frame * self.warmup_sources // self.source_warmup
        block = frame // self.source_probe
        return block if block < self.warmup_candidates else None

    def _warmup_source(self, run: Run, frame: int) -> int:
        """`_warmup_block` for one run: after the probes, its best candidate
        (`_best_candidate`), chosen at the first frame after them and kept in
        `run.warmup_actor` (saved with the run)."""
        block = self._warmup_block(frame)
        if block is not None:
            return block
        if frame == self.warmup_candidates * self.source_probe:
            run.warmup_actor = self._best_candidate(run)
        return run.warmup_actor

    def _best_candidate(self, run: Run) -> int:
        """The source of the largest probe reward per step (`EpisodeLedger.best_source`), or
        S (random actions, `random_probe`) where those earned more per step."""
        best = run.ledger.best_source()
        if self.random_probe:
            rate = run.ledger.reward_rate(source_actor_name(best))
            if run.ledger.reward_rate("random") > rate:
                return self.warmup_sources
        return best

    def warmup_actions(self, tensordict: TensorDictBase) -> Tensor:
        """The warm-up's actions [K, A]: APT-RL's source actor mu_psi for the first
        `source_frames` frames (sampled, before any update), then uniform in the box. With
        several sources, each acts for one block of those frames, or a probe then the best
        (`_warmup_source`), each block or probe from a reset (`ends_episodes`)."""
        frames = self.runs[0].frames + self._batch_frames
        self._batch_frames += 1
        if frames >= self.source_warmup:
            for run in self.runs:
                run.ledger.acted("random")
            return random_actions(self.runs, self.spec)
        actions = []
        with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
            for run, td in zip(self.runs, tensordict.unbind(0), strict=True):
                i = self._warmup_source(run, frames)
                if i == self.warmup_sources:  # random actions' probe, or the rest they won
                    run.ledger.acted("random")
                    actions.append(random_actions([run], self.spec)[0])
                    continue
                run.ledger.acted(source_actor_name(i))
                with run.rng.active():
                    source = run.loss.source_actors[i]
                    actions.append(source(td.to(run.device))["action"].cpu())
        return torch.stack(actions)

    def choose_actors(self, tensordict: TensorDictBase) -> Tensor:
        """After the warm-up: which runs' source actor acts this frame [K] (bool). Each run
        chooses at its episodes' starts (`Run.choose_behaviour`, `collector.behaviour`); an
        env without `is_init` (no `InitTracker`) chooses at every frame."""
        is_init = tensordict.get("is_init", None)
        for k, run in enumerate(self.runs):
            if is_init is None or bool(is_init[k].any()):
                run.choose_behaviour()
            run.count_acting()
            run.ledger.acted(run.acting_name)
        return torch.tensor([run.acting_source for run in self.runs])

    def edit_losses(self, edit: Callable[[], bool]) -> None:
        """Run `edit` on the runs' torchrl losses, which hold the weights on this path; `edit`
        says whether it changed any (the fused path then reads them back)."""
        edit()

    def start_from_source(self) -> None:
        """Before the first update round: each run whose `init_target` asks for it
        (`Run.starts_from_source`) gets its source actor's weights in its target actor and,
        where the source has its own critic, that critic's (and its delayed copy's) in the
        target critic (`copy_source_into_target`)."""
        if self.runs[0].updates or all(r.settings.init_target == "scratch" for r in self.runs):
            return

        def copy() -> bool:
            copied = False
            for run in self.runs:
                if run.starts_from_source():
                    copy_source_into_target(run.loss)
                    copied = True
            return copied

        self.edit_losses(copy)

    def keep_sources(self) -> None:
        """Before an update round: each run's `SourceFloor` (`RunSettings.source_floor`)
        reviews the sources' whole training episodes since the last round, keeping a source's
        best weights and putting them back below its floor."""
        due = [run for run in self.runs if run.source_floor and run.source_floor.due(run.ledger)]
        if due:
            self.edit_losses(
                lambda: any(
                    [run.source_floor.review(run.ledger, run.loss, run.updates > 0) for run in due]
                )
            )

    def source_rate_gaps(self) -> Tensor:
        """Each run's `EpisodeLedger.source_rate_gap` [K] (several sources: [S, K]), for
        `APTLoss`'s return guard."""
        sources = getattr(self.runs[0].loss, "num_sources", 1)
        gaps = torch.tensor(
            [[run.ledger.source_rate_gap(i) for run in self.runs] for i in range(sources)]
        )
        return gaps[0] if sources == 1 else gaps

    def ends_episodes(self) -> bool:
        """With several warm-up candidates (sources, or a random probe): True where the next
        warm-up frame starts another block or probe, so that the driver truncates the runs'
        episodes there and every block or probe starts from a reset (with probes, the warm-up's
        end too). A source's warm-up reward rate (`EpisodeLedger`), which picks the deployed
        source, is then measured from the states that source meets alone, not from the gait
        the previous source left (which made a helpful source earn less than random actions on
        one seed). One source without probes: never (its block is the episode's start)."""
        frame = self.runs[0].frames + self._batch_frames  # the next frame, in the warm-up
        warmup_acted = self._batch_frames > 0  # this batch's last frame was the warm-up's
        if self.warmup_candidates < 2 or not warmup_acted or not 0 < frame <= self.source_warmup:
            return False
        if frame == self.source_warmup:  # with probes the best source's last episode ends with
            return self.source_probe is not None  # its frames: the next actor starts afresh
        return self._warmup_block(frame) != self._warmup_block(frame - 1)

    def observe(self, batch: TensorDictBase) -> None:
        self._batch_frames = 0
        for run, run_batch in zip(self.runs, batch.unbind(0), strict=True):
            run.episodes_ended(run.ledger.observe(run_batch))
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
                actor = run.loss.source_actors[run.acting_index] if source else run.actor
                with drawing_from(run.generator):  # the fused path's `random_normal`
                    actions.append(actor(td.to(run.device))["action"].cpu())
        tensordict["action"] = torch.stack(actions)
        return tensordict

    def update(self, safe_point: Callable[[], None] = lambda: None) -> list[TensorDictBase]:
        self.start_from_source()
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
        fused, sources = self.fused, self.choose_actors(tensordict)
        obs = tensordict["observation"].to(self.device).unsqueeze(1)  # [K, 1, obs]
        net_out = fused.actor(obs)
        if sources.any():  # `collector.behaviour="worth"`: these runs' sources act
            indices = torch.tensor([run.acting_index for run in self.runs])
            source_out = fused.source_outputs(obs)[indices, torch.arange(len(self.runs))]
            sources = sources.to(self.device).view(-1, 1, 1)
            net_out = torch.where(sources, source_out, net_out)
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
            self.start_from_source()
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
