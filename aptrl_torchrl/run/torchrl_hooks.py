"""`torchrl.trainers.Trainer` hooks, for users who train `APTLoss` in torchrl's own Trainer.

* `ReplayBufferHook`: extends the buffer with every collected batch, warm-up included (torchrl
  0.14.1's `SACTrainer` skips the random frames), and samples for each update.
* `EvaluationHook`: deterministic evaluation at frame 0 and every `interval` frames
  (an `Evaluator`, as a `Run` evaluates), rows in `metrics.csv`, scalars under `eval/`.
* `RelativeTransferHook`: tau_t against scratch SAC at every evaluation. On a Trainer
  (`live`), it steps a scratch-SAC `Run` in lockstep through the project's `Driver`, one batch
  after each of the Trainer's batches; inside the `Driver` (`sibling`, `reference`), it only
  reads the baseline's metrics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tensordict import TensorDictBase
from torchrl.record.loggers import Logger
from torchrl.trainers import ReplayBufferTrainer, Trainer, TrainerHookBase

from ..analysis.measures import MEASURES
from ..analysis.relative_transfer import DEFAULT_TAU, TauOptions, relative_transfer_row
from .driver import Driver
from .evaluation import Evaluator
from .metrics import MetricsTable
from .resume import truncate_table
from .run import Run
from .updaters import make_updater

Rows = list[dict[str, float]]


class ReplayBufferHook(ReplayBufferTrainer):
    """Extends the buffer with every collected batch, warm-up included; samples for each update.

    Sampling is uniform, so no priority update is registered.
    """

    def register(self, trainer: Trainer, name: str = "replay_buffer") -> None:
        trainer.register_op("batch_process", self.extend)
        trainer.register_op("process_optim_batch", self.sample)
        trainer.register_module(name, self)


class EvaluationHook(TrainerHookBase):
    """Evaluates with `evaluator` at frame 0 and every `interval` frames of the Trainer; counts
    the Trainer's optimisation steps itself (a ``post_optim`` op) for the rows' `updates`."""

    def __init__(self, evaluator: Evaluator, interval: int) -> None:
        self.evaluator, self.interval = evaluator, interval
        self.next_eval = 0
        self.updates = 0

    def count_update(self) -> None:
        self.updates += 1

    @property
    def table(self) -> MetricsTable:
        return self.evaluator.table

    def evaluate(self, trainer: Trainer) -> dict[str, float]:
        row = self.evaluator.evaluate(trainer.collected_frames, self.updates)
        self.next_eval = (trainer.collected_frames // self.interval + 1) * self.interval
        if trainer.logger is not None:
            for key, value in row.items():
                if key != "frames":
                    trainer.logger.log_scalar(f"eval/{key}", value, step=row["frames"])
        return row

    def __call__(self, batch: TensorDictBase | None = None) -> None:
        if self.trainer.collected_frames >= self.next_eval:
            self.evaluate(self.trainer)

    def state_dict(self) -> dict[str, Any]:
        return {"next_eval": self.next_eval, "updates": self.updates}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self.next_eval = state_dict["next_eval"]
        self.updates = state_dict.get("updates", 0)

    def register(self, trainer: Trainer, name: str = "evaluation") -> None:
        self.trainer = trainer
        trainer.register_op("setup", lambda: self.evaluate(trainer))
        trainer.register_op("post_optim", self.count_update)
        trainer.register_op("post_steps_log", self)
        trainer.register_module(name, self)


class RelativeTransferHook(TrainerHookBase):
    """tau_t of a run against a baseline at each of the run's evaluations, into `tau.csv`.

    Build with `sibling` or `reference` (inside the `Driver`) or `live` (a torchrl Trainer).
    Logs `tau/<measure>` and `baseline/eval_return`; `summary()` gives the last row.
    """

    def __init__(
        self,
        rows: Callable[[], Rows],
        baseline_rows: Callable[[], Rows],
        table: MetricsTable,
        options: TauOptions = DEFAULT_TAU,
        logger: Logger | None = None,
        run: Run | None = None,
        scratch: Driver | None = None,
    ) -> None:
        self.rows, self.baseline_rows = rows, baseline_rows
        self.table, self.options, self.logger = table, options, logger
        self.run, self.scratch = run, scratch
        self.last: dict[str, float] = {}
        self._done_frames = -1.0

    @classmethod
    def sibling(cls, run: Run, scratch: Run, options: TauOptions = DEFAULT_TAU):
        """`run` against `scratch`, a scratch-SAC run in the same `Driver`."""
        return cls(
            run.rows, scratch.rows, MetricsTable(run.folder / "tau.csv"), options, run.logger, run
        )

    @classmethod
    def reference(cls, run: Run, baseline_folder: str | Path, options: TauOptions = DEFAULT_TAU):
        """`run` against the finished run in `baseline_folder` (its `metrics.csv`)."""
        baseline = MetricsTable(Path(baseline_folder) / "metrics.csv").rows()
        if not baseline:
            raise FileNotFoundError(f"No eval rows in {Path(baseline_folder) / 'metrics.csv'}.")
        table = MetricsTable(run.folder / "tau.csv")
        return cls(run.rows, lambda: baseline, table, options, run.logger, run)

    @classmethod
    def live(
        cls,
        evaluation: EvaluationHook,
        scratch: Run,
        folder: str | Path,
        options: TauOptions = DEFAULT_TAU,
        fast: bool = True,
    ):
        """On a torchrl Trainer whose `evaluation` is registered first: `scratch` (a scratch-SAC
        `Run` with the Trainer's frames per batch and eval interval) collects and updates one
        batch after each Trainer batch, through a `Driver` of its own."""
        driver = Driver([make_updater([scratch], fast)], progress_bar=False)
        table = MetricsTable(Path(folder) / "tau.csv")
        return cls(evaluation.table.rows, scratch.rows, table, options, scratch=driver)

    def update(self) -> dict[str, float] | None:
        """tau at the run's last evaluation (once per evaluation)."""
        rows = self.rows()
        if not rows or rows[-1]["frames"] == self._done_frames:
            return None
        row = relative_transfer_row(rows, self.baseline_rows(), self.options)
        self.table.append(row)
        self.last, self._done_frames = row, rows[-1]["frames"]
        if self.logger is not None:
            step = int(row["frames"])
            self.logger.log_scalar("baseline/eval_return", row["baseline_return"], step=step)
            for measure in MEASURES:
                value = row[f"tau_{measure}"]
                if math.isfinite(value):
                    self.logger.log_scalar(f"tau/{measure}", value, step=step)
        return row

    def summary(self) -> dict[str, float]:
        return {k: v for k, v in self.last.items() if k != "frames"}

    # -- on a torchrl Trainer ------------------------------------------------------------------
    def __call__(self, batch: TensorDictBase | None = None) -> None:
        self.update()

    def _setup(self) -> None:
        if self.scratch is not None:
            self.scratch.start()
        self.update()

    def advance(self) -> None:
        """One scratch batch and its updates (and its evaluation when due)."""
        self.scratch.step()

    def state_dict(self) -> dict[str, Any]:
        return {"done_frames": self._done_frames, "last": dict(self.last)}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self._done_frames, self.last = state_dict["done_frames"], dict(state_dict["last"])
        truncate_table(self.table, self._done_frames)  # rows written after the saved state

    def register(self, trainer: Trainer, name: str = "relative_transfer") -> None:
        self.logger = self.logger or trainer.logger
        if self.scratch is not None:
            trainer.register_op("post_steps", self.advance)
        trainer.register_op("setup", self._setup)  # after the run's frame-0 evaluation
        trainer.register_op("post_steps_log", self)
        trainer.register_module(name, self)
