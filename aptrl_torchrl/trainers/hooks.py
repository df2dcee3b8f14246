"""`torchrl.trainers.Trainer` hooks shared by the SAC and APT-RL training scripts.

Two pitfalls of torchrl 0.14.1's `SACTrainer` are avoided here: `ReplayBufferHook` extends the
buffer at `batch_process`, so the random warm-up frames reach the buffer, and evaluation reads
the return of whole episodes from the rollout (`episode_reward` of `RewardSum`).
"""

from __future__ import annotations

import csv
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.trainers import ReplayBufferTrainer, Trainer, TrainerHookBase


class SourceErosionWarning(UserWarning):
    """APT-RL's source actor lost more than half of its eval return during training."""


class ReplayBufferHook(ReplayBufferTrainer):
    """Extends the buffer with every collected batch, warm-up included; samples for each update.

    Sampling is uniform, so no priority update is registered.
    """

    def register(self, trainer: Trainer, name: str = "replay_buffer") -> None:
        trainer.register_op("batch_process", self.extend)
        trainer.register_op("process_optim_batch", self.sample)
        trainer.register_module(name, self)


@torch.no_grad()
def evaluate_policy(
    env: EnvBase, policy: Callable, episodes: int, seed: int, max_steps: int = 1000
) -> list[float]:
    """Deterministic (mode) returns of `episodes` episodes, episode i seeded with `seed + i`."""
    returns = []
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(episodes):
            env.set_seed(seed + i)
            rollout = env.rollout(max_steps, policy, break_when_any_done=True)
            returns.append(rollout["next", "reward"].sum().item())
    return returns


class MetricsTable:
    """Append-only `metrics.csv` in the run folder; the header is fixed by the first row."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._fields: list[str] | None = None
        if self.path.exists():
            with self.path.open() as f:
                self._fields = next(csv.reader(f), None)

    def append(self, row: dict[str, Any]) -> None:
        new = self._fields is None
        if new:
            self._fields = list(row)
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self._fields, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)

    def rows(self) -> list[dict[str, float]]:
        if not self.path.exists():
            return []
        with self.path.open() as f:
            return [{k: float(v) for k, v in r.items() if v != ""} for r in csv.DictReader(f)]


class EvaluationHook(TrainerHookBase):
    """At frame 0 and then every `interval` frames, evaluates the policy and records a row.

    Each row holds frames, updates, wall time, the eval return's mean and std, with a
    `source_policy` (APT-RL's source actor mu_psi, trained on target data) its deterministic
    return `source_eval_return` on the same episodes, and the extra scalars returned by
    `extra()` (e.g. the mean beta since the last eval). Rows go to `metrics.csv` and to the
    trainer's logger under `eval/`. A source whose return falls below half its first value
    raises a `SourceErosionWarning` once.
    """

    def __init__(
        self,
        env: EnvBase,
        policy: Callable,
        table: MetricsTable,
        interval: int,
        episodes: int,
        seed: int,
        max_steps: int = 1000,
        extra: Callable[[], dict[str, float]] | None = None,
        on_eval: Callable[[dict[str, float]], None] | None = None,
        source_policy: Callable | None = None,
    ) -> None:
        self.env, self.policy, self.table = env, policy, table
        self.source_policy = source_policy
        self.interval, self.episodes, self.seed = interval, episodes, seed
        self.max_steps = max_steps
        self.extra = extra or dict
        self.on_eval = on_eval
        self.next_eval = 0
        self.start = time.perf_counter()
        self.last_row: dict[str, float] | None = None
        self.first_row: dict[str, float] | None = None
        self._erosion_warned = False

    def evaluate(self, trainer: Trainer) -> dict[str, float]:
        returns = torch.tensor(
            evaluate_policy(self.env, self.policy, self.episodes, self.seed, self.max_steps)
        )
        row = {
            "frames": trainer.collected_frames,
            "updates": trainer._optim_count,
            "wall_time": time.perf_counter() - self.start,
            "eval_return": returns.mean().item(),
            "eval_return_std": returns.std().item() if len(returns) > 1 else 0.0,
        }
        if self.source_policy is not None:
            source_returns = evaluate_policy(
                self.env, self.source_policy, self.episodes, self.seed, self.max_steps
            )
            row["source_eval_return"] = sum(source_returns) / len(source_returns)
            self._check_erosion(row)
        row.update(self.extra())
        self.table.append(row)
        self.next_eval = (trainer.collected_frames // self.interval + 1) * self.interval
        if trainer.logger is not None:
            for key, value in row.items():
                if key != "frames":
                    trainer.logger.log_scalar(f"eval/{key}", value, step=row["frames"])
        trainer._pbar_str = getattr(trainer, "_pbar_str", {})
        trainer._pbar_str["eval_return"] = row["eval_return"]
        self.first_row = self.first_row or row
        self.last_row = row
        if self.on_eval is not None:
            self.on_eval(row)
        return row

    def _check_erosion(self, row: dict[str, float]) -> None:
        first = (self.first_row or row)["source_eval_return"]
        now = row["source_eval_return"]
        if not self._erosion_warned and first > 0 and now < first / 2:
            self._erosion_warned = True
            warnings.warn(
                f"The source actor's eval return fell from {first:.0f} to {now:.0f} at "
                f"{row['frames']} frames: the source update is eroding it (with "
                "loss.source_critic=shared this is expected; see docs/design.md).",
                SourceErosionWarning,
                stacklevel=2,
            )

    def __call__(self, batch: TensorDictBase | None = None) -> None:
        trainer = self.trainer
        if trainer.collected_frames >= self.next_eval:
            self.evaluate(trainer)

    def state_dict(self) -> dict[str, Any]:
        return {"next_eval": self.next_eval}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self.next_eval = state_dict["next_eval"]

    def register(self, trainer: Trainer, name: str = "evaluation") -> None:
        self.trainer = trainer
        trainer.register_op("setup", lambda: self.evaluate(trainer))
        trainer.register_op("post_steps_log", self)
        trainer.register_module(name, self)


class ScalarTracker(TrainerHookBase):
    """Running mean of loss-output scalars (e.g. `beta`) between two reads of `pop()`."""

    def __init__(self, keys: list[str]) -> None:
        self.keys = keys
        self._sums = dict.fromkeys(keys, 0.0)
        self._count = 0

    def __call__(self, optim_steps: int, average_losses: TensorDictBase | None) -> None:
        if average_losses is None:
            return
        for key in self.keys:
            if key in average_losses.keys():
                self._sums[key] += average_losses[key].mean().item()
        self._count += 1

    def pop(self) -> dict[str, float]:
        """The means since the last call (NaN where no update ran in between)."""
        count = self._count or float("nan")
        out = {k: s / count for k, s in self._sums.items()}
        self._sums = dict.fromkeys(self.keys, 0.0)
        self._count = 0
        return out

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        pass

    def register(self, trainer: Trainer, name: str = "scalar_tracker") -> None:
        trainer.register_op("post_optim_complete_log", self)
