"""`Run`: one training run and everything it owns.

A run owns its env and eval env, its loss and acting actor, its replay buffer, its random
streams, its evaluation (`metrics.csv`), its logger (CSV, W&B), its checkpoint and its summary.
It never trains itself: an updater (`updaters.py`) changes its weights and the `Driver` steps
it, alone or next to other runs.

Run folder: `config.yaml` (written by the scripts), `metrics.csv`, `logs/` (loss scalars),
`checkpoint.pt` (after every evaluation), `summary.json`; `tau.csv` with a tau measure.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch
from tensordict import TensorDictBase
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.envs import EnvBase
from torchrl.objectives import LossModule
from torchrl.record.loggers import Logger

from ..actor_choice import EvidenceChoice, source_index
from ..checkpoint import save_checkpoint
from ..device import resolve_device
from ..models import actor_network_widths
from ..tasks import make_env
from .episodes import EpisodeLedger, source_actor_name
from .evaluation import Evaluator, on_device
from .liveness import running_marker
from .metrics import LossMeans, MetricsTable, summarize
from .resume import env_state, set_env_state, truncate_table
from .settings import RunSettings
from .source_floor import SourceFloor
from .streams import stream_seed


@contextmanager
def drawing_from(generator: torch.Generator) -> Iterator[None]:
    """Torch's global RNG (what torchrl's distributions sample with) drawing from `generator`'s
    stream, which then continues where the draws left it."""
    outer = torch.get_rng_state()
    torch.set_rng_state(generator.get_state())
    try:
        yield
    finally:
        generator.set_state(torch.get_rng_state())
        torch.set_rng_state(outer)


class RunRNG:
    """A run's own stream of torch's global RNG (what torchrl modules sample with)."""

    def __init__(self, seed: int) -> None:
        self.generator = torch.Generator().manual_seed(seed)

    @property
    def state(self) -> torch.Tensor:
        return self.generator.get_state()

    @state.setter
    def state(self, state: torch.Tensor) -> None:
        self.generator.set_state(state)

    def active(self):
        return drawing_from(self.generator)


def strict_json(value: Any) -> Any:
    """`value` with every non-finite float replaced by None (JSON has no NaN)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(v) for v in value]
    return value


@dataclass
class RunResult:
    folder: Path
    rows: list[dict[str, float]]
    summary: dict[str, Any] = field(default_factory=dict)
    interrupted: bool = False


class Run:
    """One run of `loss` on `settings.task` with `settings.seed`, writing to `folder`.

    Args:
        settings: task, seed, device, frames, optimiser, evaluation and logging settings.
        folder: the run folder.
        loss: the torchrl loss its updater trains (`SACLoss`, `APTLoss`, `REPAINTLoss`).
        actor: the policy that acts, is evaluated and is saved.
        env: the training env (default: `make_env(task, seed)`).
        source_actor: APT-RL's mu_psi, evaluated next to the actor (`source_eval_return`); or
            a list of them (several sources: `source<i>_eval_return`).
        critic_params: the critic weights saved in the checkpoint (default: the loss's
            `qvalue_network_params`).
        logger: a torchrl logger for loss and eval scalars, or None.
        metadata: extra checkpoint metadata (e.g. ``{"critic": "state_value"}``).
        buffer: the run's buffer (default: a uniform replay buffer of `optim.buffer_size`).
        resuming: the folder holds this run, to be continued (`load_state_dict`); otherwise a
            folder that already holds a run is refused.

    The training seed seeds the env, the replay buffer's sampling, the warm-up actions and the
    exploration noise (`generator`, `rng`), each through its own stream (`streams.stream_seed`);
    the eval env uses `settings.eval.seed`.
    """

    def __init__(
        self,
        settings: RunSettings,
        folder: str | Path,
        loss: LossModule,
        actor: torch.nn.Module,
        *,
        env: EnvBase | None = None,
        source_actor: torch.nn.Module | Sequence[torch.nn.Module] | None = None,
        critic_params: TensorDictBase | None = None,
        logger: Logger | None = None,
        metadata: dict[str, Any] | None = None,
        buffer: TensorDictReplayBuffer | None = None,
        resuming: bool = False,
    ) -> None:
        self.settings = settings
        self.folder = Path(folder)
        if (self.folder / "metrics.csv").exists() and not resuming:
            raise FileExistsError(
                f"{self.folder} already holds a run (metrics.csv): give each run its own folder."
            )
        self.folder.mkdir(parents=True, exist_ok=True)
        self.device = resolve_device(settings.device)
        self.algorithm = settings.algorithm
        self.seed = seed = settings.seed
        if env is None:
            env = make_env(settings.task, seed=stream_seed(seed, "env"))
        self.env = env
        self.eval_env = make_env(settings.task, seed=settings.eval.seed)  # the Evaluator's own
        self.loss = loss.to(self.device)
        self.actor = actor.to(self.device)
        if source_actor is None:
            sources = []
        else:
            sources = (
                list(source_actor) if isinstance(source_actor, (list, tuple)) else [source_actor]
            )
        self.source_actors = [source.to(self.device) for source in sources]
        self.source_actor = self.source_actors[0] if sources else None  # source 0
        choices = [settings.collect.behaviour != "target", settings.deploy != "target"]
        if any(choices) and source_actor is None:
            raise ValueError(
                "collector.behaviour and deploy other than 'target' choose between APT-RL's "
                f"source and target actors: {settings.algorithm} has no source actor."
            )
        if settings.init_target != "scratch":
            self._check_copyable(self.source_actor, actor)
        # the target actor was copied from the source at the first update (`init_target`):
        # None before that update, and for `init_target="scratch"`
        self.target_from_source: bool | None = None
        # each source's A_S - A_T of the last update round (None before any): whether the
        # candidate source (`_acting_candidate`) acts, or is deployed (`deploy="worth"`)
        self.source_worths: list[float] | None = None
        # several sources: each one's beta_i of the last update round (None before any), which
        # chooses the source that may act
        self.source_betas: list[float] | None = None
        self.acting_source = False
        self.acting_index = 0
        self.warmup_actor = 0  # with probes: the candidate that plays the rest of the warm-up
        self.acted = {"frames": 0, "source": 0}  # frames after the warm-up since the last eval
        self.refreshes = 0  # training episodes a refresh played (a stale actor's)
        # who acted in the training episodes, and their returns
        self.ledger = EpisodeLedger(
            sources=getattr(loss, "num_sources", 1),
            compare_sources=settings.rate_reference == "sources",
        )
        # APT-RL's source floor (`RunSettings.source_floor`): None where off
        self.source_floor: SourceFloor | None = None
        if settings.source_floor:
            if source_actor is None:
                raise ValueError(
                    f"source_floor keeps APT-RL's source actors: {settings.algorithm} has none."
                )
            self.source_floor = SourceFloor(len(self.source_actors), settings.source_floor_critic)
        # `collector.behaviour=evidence`: the component that chooses who acts and is deployed
        self.choice: EvidenceChoice | None = None
        if settings.collect.behaviour == "evidence":
            self.choice = EvidenceChoice(
                len(self.source_actors),
                settings.evidence_max_age,
                settings.evidence_z,
                frozen_sources=not getattr(loss, "sync_source", True),
            )
        self.critic_params = critic_params
        if critic_params is None:
            self.critic_params = getattr(loss, "qvalue_network_params", None)
        self.logger = logger
        self.metadata = metadata or {}
        self.buffer = (
            buffer
            if buffer is not None
            else TensorDictReplayBuffer(
                storage=LazyTensorStorage(settings.optim.buffer_size, device=self.device),
                batch_size=settings.optim.batch_size,
                generator=torch.Generator().manual_seed(stream_seed(seed, "buffer")),
            )
        )
        self.generator = torch.Generator().manual_seed(stream_seed(seed, "acting"))
        self.rng = RunRNG(stream_seed(seed, "torch"))
        self.frames = 0
        self.updates = 0
        self.losses = LossMeans()  # between two evaluations: the tracked scalars
        self._logged = LossMeans()  # between two loss logs
        self._next_log = settings.log.interval
        self.next_eval = 0
        self.evaluator = Evaluator(
            self.eval_env,
            on_device(actor, self.device),
            MetricsTable(self.folder / "metrics.csv"),
            settings.eval,
            [on_device(source, self.device) for source in self.source_actors] or None,
        )

    def _check_copyable(self, source_actor: torch.nn.Module | None, actor: torch.nn.Module):
        """`init_target` copies the source actor into the target actor: same widths only."""
        if source_actor is None:
            raise ValueError(
                f"init_target={self.settings.init_target!r} starts the target actor from "
                f"APT-RL's source actor: {self.settings.algorithm} has no source actor."
            )
        if len(self.source_actors) > 1:
            raise ValueError(
                f"init_target={self.settings.init_target!r} copies one source into the target "
                f"actor; with {len(self.source_actors)} sources use init_target=scratch."
            )
        widths = actor_network_widths(source_actor), actor_network_widths(actor)
        if widths[0] != widths[1]:
            raise ValueError(
                f"init_target={self.settings.init_target!r} copies the source actor (widths "
                f"{widths[0]}) into the target actor (widths {widths[1]}): give the target "
                f"the source's hidden widths, e.g. model.hidden={list(widths[0][1:-1])}."
            )

    def starts_from_source(self) -> bool:
        """At the first update (`init_target`): the target actor starts as the source (and
        records the choice in `target_from_source`)."""
        init = self.settings.init_target
        if init == "scratch":
            return False
        self.target_from_source = init == "source" or self.ledger.source_earns_more()
        return self.target_from_source

    # -- what the updater and the driver report -------------------------------------------
    def record_losses(self, losses: TensorDictBase, updates: int) -> None:
        """The mean loss outputs of `updates` updates; logged every `log.interval` frames."""
        self.updates += updates
        if "advantage_source" in losses.keys():
            target = float(losses["advantage_target"])
            if "advantage_source0" in losses.keys():  # several sources
                sources = range(self.loss.num_sources)
                self.source_worths = [
                    float(losses[f"advantage_source{i}"]) - target for i in sources
                ]
                self.source_betas = [float(losses[f"beta{i}"]) for i in sources]
            else:
                self.source_worths = [float(losses["advantage_source"]) - target]
        if self.choice is not None:
            self.choice.updated(self.updates)
        self.losses.add(losses)
        self._logged.add(losses)
        if self.logger is not None and self.frames >= self._next_log:
            for key, value in self._logged.pop().items():
                self.logger.log_scalar(key, value, step=self.frames)
            self._next_log = (self.frames // self.settings.log.interval + 1) * (
                self.settings.log.interval
            )

    @property
    def deployed_source_index(self) -> int:
        """The source that is, or would be, deployed: by measured returns (`deploy="returns"`:
        `EpisodeLedger.best_source`; `"episodes"`: the largest last training return), else the
        one that may act (`_acting_candidate`)."""
        if self.choice is not None:
            return source_index(self.choice.deployed()) or 0
        if self.settings.deploy == "returns":
            return self.ledger.best_source()
        if self.settings.deploy == "episodes":
            return self.ledger.best_source(self.ledger.last_return)
        return self._acting_candidate()

    @property
    def deploys_source(self) -> bool:
        """A source (`deployed_source_index`) is the deployed policy (`RunSettings.deploy`)."""
        deploy = self.settings.deploy
        if self.choice is not None:
            return self.choice.deployed() != "target"
        if deploy == "returns":
            return self.ledger.source_earns_more(self.deployed_source_index)
        if deploy == "episodes":
            return self.ledger.source_returned_more(self.deployed_source_index)
        if deploy == "worth":
            worths = self.source_worths
            return worths is None or worths[self.deployed_source_index] > 0
        return False

    @property
    def acting_name(self) -> str:
        """The ledger's name of the actor that acts now (`EpisodeLedger`)."""
        return source_actor_name(self.acting_index) if self.acting_source else "target"

    def _acting_candidate(self) -> int:
        """The source that may act: with several sources the one of the largest beta_i (its
        critic's worth capped by its measured reward rate, `return_guard`), so that a source
        whose own critic still rates it by its source task does not take the training frames
        from a helpful one; with one source, that source."""
        betas = self.source_betas
        if betas is None:  # before any update, or one source
            return 0
        return max(range(len(betas)), key=betas.__getitem__)

    def choose_behaviour(self) -> None:
        """At an episode's start (`collector.behaviour` "worth", "guarded" or "returns",
        `_choose_by_returns`): the candidate
        source (`_acting_candidate`) acts if it is worth more than the target actor, by the
        last update round's A_S - A_T, and ("guarded") earned at least the target actor's
        reward per step. Any behaviour: a stale deployed source plays the episode
        (`RunSettings.deploy_refresh_frames`)."""
        behaviour = self.settings.collect.behaviour
        if self.choice is not None:
            index = source_index(self.choice.episode_start())
            self.acting_source, self.acting_index = index is not None, index or 0
        elif behaviour == "returns":
            self._choose_by_returns()
        elif behaviour in ("worth", "guarded"):
            self.acting_index = self._acting_candidate()
            worths = self.source_worths
            acts = worths is not None and worths[self.acting_index] > 0
            if behaviour == "guarded":
                acts = acts and self.ledger.source_earns_more(self.acting_index)
            self.acting_source = acts
        self._refresh_deployed_source()

    def _choose_by_returns(self) -> None:
        """`collector.behaviour="returns"`: the actor of the larger last whole-episode return
        acts; the other plays the episode if it has not acted for `refresh_frames` frames."""
        i = self._acting_candidate()
        name = source_actor_name(i)  # a source without a whole episode yet acts, to be measured
        acts = math.isnan(self.ledger.last_return(name)) or self.ledger.source_returned_more(i)
        if self._refreshes("target" if acts else name, self.settings.collect.refresh_frames):
            acts = not acts
        self.acting_index, self.acting_source = i, acts

    def _refresh_deployed_source(self) -> None:
        """`deploy_refresh_frames`: the deployed source plays this episode if it has not acted
        for that many frames; its old reward window, of older weights, is dropped."""
        refresh = self.settings.deploy_refresh_frames
        if refresh is None or self.acting_source or not self.deploys_source:
            return
        i = self.deployed_source_index
        if self._refreshes(source_actor_name(i), refresh):
            self.acting_source, self.acting_index = True, i

    def _refreshes(self, actor: str, idle_frames: int) -> bool:
        """`actor` has not acted for `idle_frames` frames: it is to play this episode, its
        reward window (of older weights) is dropped, and the refresh is counted."""
        if self.ledger.frames_since(actor) < idle_frames:
            return False
        self.ledger.forget_rate(actor)
        self.refreshes += 1
        return True

    def episodes_ended(self, ended: list[tuple[str, float, int]]) -> None:
        """The whole training episodes (actor, return, steps) of the last observed batch."""
        if self.choice is not None:
            for actor, episode_return, steps in ended:
                self.choice.episode_ended(actor, episode_return, steps)

    def count_acting(self) -> None:
        """One frame after the warm-up, by the source or the target actor."""
        self.acted["frames"] += 1
        self.acted["source"] += int(self.acting_source)

    @property
    def eval_due(self) -> bool:
        return self.frames >= self.next_eval

    def evaluate(
        self,
        returns: torch.Tensor | None = None,
        source_returns: torch.Tensor | None = None,
        measured: dict[str | int | None, float] | None = None,
    ) -> dict[str, float]:
        """Evaluate now (the torchrl modules must hold the latest weights), log, checkpoint;
        `returns`, `source_returns`: the episodes' returns, when already computed; `measured`:
        what the `Driver`'s evaluation measured besides them (`EvalMeasures`): the mean episode
        length per policy (keyed None for the target actor, i for source i) and the actors'
        action gaps (keyed by column)."""
        extra = self.losses.pop(self.settings.tracked)
        extra.update(self._measured_columns(measured or {}))
        if self.source_actor is not None:  # the share of frames the source acted, and the
            extra["source_acted"] = self.acted["source"] / max(self.acted["frames"], 1)
            self.acted = {"frames": 0, "source": 0}
            for actor in self.ledger.actors[:-1]:  # last training episode each actor played
                extra[f"train_return_{actor}"] = self.ledger.last_return(actor)
            if self.choice is not None:  # what the choice read: each actor's lower bound
                extra.update(self.choice.columns())
            if self.source_floor is not None:  # how often a source's kept weights came back
                extra["source_restores"] = self.source_floor.restores
            if self.settings.deploy_refresh_frames is not None:  # episodes a refresh played
                extra["source_refreshes"] = self.refreshes
            elif self.settings.collect.behaviour == "returns":  # of either actor
                extra["refreshes"] = self.refreshes
        row = self.evaluator.evaluate(
            self.frames,
            self.updates,
            extra,
            returns,
            source_returns,
            self.deploys_source,
            self.deployed_source_index if self.source_actors else 0,
        )
        interval = self.settings.eval.interval
        self.next_eval = (self.frames // interval + 1) * interval
        if self.logger is not None:
            for key, value in row.items():
                if key != "frames":
                    self.logger.log_scalar(f"eval/{key}", value, step=row["frames"])
        self.save_checkpoint(row)
        self.start()  # the heartbeat
        return row

    def _measured_columns(self, measured: dict[str | int | None, float]) -> dict[str, float]:
        """`evaluate`'s `measured` as columns: `eval_length` (the deployed policy's mean
        episode length; a Humanoid that falls ends its episode early), and for APT-RL each
        actor's (`target_eval_length`, `source_eval_length` or `source<i>_eval_length`)."""
        columns = {k: v for k, v in measured.items() if isinstance(k, str)}
        if None not in measured:
            return columns
        deployed = self.deployed_source_index if self.deploys_source else None
        columns["eval_length"] = measured[deployed]
        if self.source_actors:
            columns["target_eval_length"] = measured[None]
            for i in range(len(self.source_actors)):
                name = "source" if len(self.source_actors) == 1 else f"source{i}"
                columns[f"{name}_eval_length"] = measured[i]
        return columns

    @property
    def last_row(self) -> dict[str, float] | None:
        return self.evaluator.last_row

    def rows(self) -> list[dict[str, float]]:
        return self.evaluator.table.rows()

    def save_checkpoint(self, row: dict[str, float]) -> None:
        """The deployed policy (`deploy`) at `row`'s evaluation, with its critic."""
        actor, critic, deployed, critic_of = self.actor, self.critic_params, "target", "target"
        if row.get("deployed_source"):
            i = int(row.get("deployed_source_index", 0))
            actor, deployed = self.source_actors[i], "source" if i == 0 else f"source{i}"
            if getattr(self.loss, "own_source_critic", False):  # else it keeps the target's
                critic, critic_of = self.loss.source_params(i, "qvalue"), deployed
        hidden = actor_network_widths(actor)[1:-1]  # the actor's own (a source's may differ)
        save_checkpoint(
            self.folder / "checkpoint.pt",
            actor=actor,
            qvalue_params=critic,
            env=self.env,
            task=self.settings.task,
            hidden=hidden,
            metadata={
                "algorithm": self.algorithm,
                "seed": self.seed,
                "deployed": deployed,
                "critic_of": critic_of,
                **self.metadata,
                **row,
            },
        )

    def write_summary(self, summary: dict[str, Any]) -> None:
        """`summary.json`, atomically and as strict JSON (NaN and inf become null)."""
        path = self.folder / "summary.json"
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(strict_json(summary), indent=2, allow_nan=False))
        tmp.replace(path)

    def start(self) -> None:
        """Mark the run as running in `summary.json`, with its process, host and a heartbeat
        (`liveness.running_marker`; refreshed at every evaluation)."""
        s = self.settings
        self.write_summary(
            {"algorithm": self.algorithm, "task": s.task, "seed": s.seed, **running_marker()}
        )

    def finish(
        self,
        wall: float,
        status: str = "completed",
        reason: str | None = None,
        extra: dict[str, Any] | None = None,
    ) -> RunResult:
        """The summary (also `summary.json`) with its `status` (completed, interrupted or
        failed) and `reason`, and the result; closes the logger."""
        rows = self.rows()
        s = self.settings
        summary = {"algorithm": self.algorithm, "task": s.task, "seed": s.seed}
        if rows:
            summary = summarize(rows, wall, self.algorithm, s.task, s.seed, s.tracked)
        summary.update(extra or {})
        if self.settings.init_target != "scratch":
            summary["target_from_source"] = self.target_from_source
        summary.update(status=status, reason=reason, run_id=self.folder.name)
        self.write_summary(summary)
        if self.logger is not None:
            self.logger.close()
        return RunResult(self.folder, rows, summary, status == "interrupted")

    # -- exact resume -------------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Everything to continue this run (the updater's own state aside)."""
        evaluator = self.evaluator
        return {
            "counters": {
                "frames": self.frames,
                "updates": self.updates,
                "next_eval": self.next_eval,
                "next_log": self._next_log,
            },
            "loss": self.loss.state_dict(),
            "buffer": self.buffer.state_dict(),
            "generators": {  # the buffer's own is in its state_dict
                "acting": self.generator.get_state(),
                "torch": self.rng.state,
            },
            "env": env_state(self.env),
            "evaluation": {
                "first_row": evaluator.first_row,
                "last_row": evaluator.last_row,
                "erosion_warned": sorted(evaluator._erosion_warned),
                "elapsed": time.perf_counter() - evaluator.start,
            },
            # the loss means since the last evaluation and log (a stop between evaluations)
            "loss_means": {"eval": self.losses.state_dict(), "log": self._logged.state_dict()},
            "actor_choice": {
                "source_worths": self.source_worths,
                "source_betas": self.source_betas,
                "acting_source": self.acting_source,
                "acting_index": self.acting_index,
                "warmup_actor": self.warmup_actor,
                "acted": dict(self.acted),
                "refreshes": self.refreshes,
                "ledger": self.ledger.state_dict(),
                "target_from_source": self.target_from_source,
                "source_floor": self.source_floor and self.source_floor.state_dict(),
                "component": self.choice and self.choice.state_dict(),
            },
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        counters = state["counters"]
        self.frames, self.updates = counters["frames"], counters["updates"]
        self.next_eval, self._next_log = counters["next_eval"], counters["next_log"]
        self.loss.load_state_dict(state["loss"])
        self.buffer.load_state_dict(state["buffer"])
        generators = state["generators"]
        self.generator.set_state(generators["acting"])
        self.rng.state = generators["torch"]
        set_env_state(self.env, state["env"])
        evaluation, evaluator = state["evaluation"], self.evaluator
        evaluator.first_row, evaluator.last_row = evaluation["first_row"], evaluation["last_row"]
        warned = evaluation["erosion_warned"]  # a bool in resume files of one source
        evaluator._erosion_warned = (
            set(warned) if isinstance(warned, list) else ({0} if warned else set())
        )
        evaluator.start = time.perf_counter() - evaluation["elapsed"]
        if evaluator.last_row is not None:
            truncate_table(evaluator.table, evaluator.last_row["frames"])
        if "loss_means" in state:  # resume files written before it held none
            self.losses.load_state_dict(state["loss_means"]["eval"])
            self._logged.load_state_dict(state["loss_means"]["log"])
        if "actor_choice" in state:
            choice = state["actor_choice"]
            worths = choice.get("source_worths")
            if worths is None and choice.get("source_worth") is not None:  # one source's file
                worths = [choice["source_worth"]]
            self.source_worths, self.acting_source = worths, choice["acting_source"]
            self.acting_index = choice.get("acting_index", 0)
            self.warmup_actor = choice.get("warmup_actor", 0)
            self.source_betas = choice.get("source_betas")
            self.acted = dict(choice["acted"])
            self.refreshes = choice.get("refreshes", 0)
            self.ledger.load_state_dict(choice["ledger"])
            self.target_from_source = choice.get("target_from_source")
            if self.source_floor is not None and choice.get("source_floor"):
                self.source_floor.load_state_dict(choice["source_floor"])
            if self.choice is not None:
                self.choice.load_state_dict(choice["component"])

    def __repr__(self) -> str:
        return f"Run({self.algorithm}, {self.settings.task}, seed={self.seed}, {self.folder})"
