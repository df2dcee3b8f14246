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

from ..actor_choice import ActorChoice, make_actor_choice, source_index
from ..checkpoint import save_checkpoint
from ..device import resolve_device
from ..models import actor_network_widths
from ..tasks import make_env
from .evaluation import Evaluator, on_device
from .liveness import running_marker
from .metrics import LossMeans, MetricsTable, final_metrics, summarize
from .resume import env_state, set_env_state, truncate_table
from .settings import RunSettings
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
        collect, choice = settings.collect, settings.choice
        if choice.rule != "target" and source_actor is None:
            raise ValueError(
                f"choice.rule={choice.rule!r} chooses between APT-RL's source and target "
                f"actors: {settings.algorithm} has no source actor."
            )
        # who acts and who is deployed: the run's `ActorChoice`, which holds all of that state;
        # the loss's sources act in the warm-up (an APT-RL loss: `collect.source_frames`)
        sources = getattr(loss, "num_sources", 0)
        self.choice: ActorChoice = make_actor_choice(
            choice.rule,
            sources,
            collect.init_random_frames,
            source_frames=collect.source_frames if sources else 0,
            probe_frames=collect.source_probe_frames,
            random_probe=collect.random_probe,
            source_floor=choice.source_floor,
            max_age=choice.max_age,
            z=choice.z,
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

    # -- what the updater and the driver report -------------------------------------------
    def record_losses(self, losses: TensorDictBase, updates: int) -> None:
        """The mean loss outputs of `updates` updates; logged every `log.interval` frames."""
        self.updates += updates
        self.choice.updated(self.updates, losses)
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
        """The source that is deployed, or would be (`ActorChoice.deployed`); 0 when the
        target actor is."""
        return source_index(self.choice.deployed()) or 0

    @property
    def deploys_source(self) -> bool:
        """A source (`deployed_source_index`) is the deployed policy."""
        return self.choice.deployed() != "target"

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
        extra.update(self.choice.columns())  # who acted, and what the choice read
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
        failed) and `reason`, and the result; logs the headline numbers and `curves.png`
        (`FanOutLogger.log_final`) and closes the logger."""
        rows = self.rows()
        s = self.settings
        summary = {"algorithm": self.algorithm, "task": s.task, "seed": s.seed}
        if rows:
            summary = summarize(rows, wall, self.algorithm, s.task, s.seed, s.tracked)
        summary.update(extra or {})
        summary.update(status=status, reason=reason, run_id=self.folder.name)
        self.write_summary(summary)
        if self.logger is not None:
            if rows and hasattr(self.logger, "log_final"):
                curves = self.folder / "curves.png"
                image = curves if curves.is_file() else None
                self.logger.log_final(final_metrics(summary), int(rows[-1]["frames"]), image)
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
            "actor_choice": self.choice.state_dict(),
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
        evaluator._erosion_warned = set(evaluation["erosion_warned"])
        evaluator.start = time.perf_counter() - evaluation["elapsed"]
        if evaluator.last_row is not None:
            truncate_table(evaluator.table, evaluator.last_row["frames"])
        self.losses.load_state_dict(state["loss_means"]["eval"])
        self._logged.load_state_dict(state["loss_means"]["log"])
        self.choice.load_state_dict(state["actor_choice"])

    def __repr__(self) -> str:
        return f"Run({self.algorithm}, {self.settings.task}, seed={self.seed}, {self.folder})"
