"""K off-policy runs in one process, updated by one `FusedUpdate` (`fast=true`, `seeds=[...]`).

Each run is a full `Learner` (its own env, collector, replay buffer, eval env, logger, hooks
and run folder) built exactly as for a single run with its seed; only the gradient updates
are shared: after every collected batch of all runs, `EnsembleDriver` samples one minibatch
from each run's buffer, stacks them [K, B] and takes one `FusedUpdate.step` per update; the
weights are written back into each run's torchrl modules before the runs' hooks (evaluation,
checkpoints, the tau hook) see them. Minibatches come straight from each run's buffer storage
(`MinibatchSampler`), not through the trainer's `process_optim_batch` hook. Collection, buffer
sampling and the actors' noise use each run's own RNG stream, so the runs stay independent.

`EnsembleDriver.step` mirrors one iteration of `Trainer.train` of torchrl 0.14 (pinned in
`pyproject.toml`, as `relative_transfer._LockstepStepper`), with `Trainer.optim_steps`
replaced by the fused updates.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Any

import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from .fused import FusedUpdate
from .off_policy import (
    Learner,
    RunResult,
    RunSpec,
    finish_run,
    format_summary,
    learning_starts,
    open_run,
    run_training,
    train_interruptibly,
)

BATCH_KEYS = (
    "observation",
    "action",
    ("next", "observation"),
    ("next", "reward"),
    ("next", "terminated"),
)


class MinibatchSampler:
    """Uniform minibatches straight from a run's replay-buffer storage, with its own generator.

    What `ReplayBufferHook.sample` draws (uniform indices over the filled storage), but only the
    keys `FusedUpdate` reads, gathered from the storage's tensors: about 5x cheaper than
    `TensorDictReplayBuffer.sample` at batch 64. Reads `storage._storage`, the preallocated
    TensorDict of torchrl 0.14's `LazyTensorStorage` (the version pinned in `pyproject.toml`).
    """

    def __init__(self, buffer: Any, batch_size: int, seed: int) -> None:
        self.buffer, self.batch_size = buffer, batch_size
        self.generator = torch.Generator().manual_seed(seed)
        self._leaves: list[torch.Tensor] | None = None

    def sample(self) -> list[torch.Tensor]:
        if self._leaves is None:  # the storage exists after the first extend
            data = self.buffer.storage._storage
            self._leaves = [data.get(key) for key in BATCH_KEYS]
        index = torch.randint(len(self.buffer), (self.batch_size,), generator=self.generator)
        return [leaf[index] for leaf in self._leaves]


def stack_minibatches(samples: Sequence[Sequence[torch.Tensor]]) -> dict:
    """The runs' minibatches stacked [K, B], keyed as `FusedUpdate` reads them."""
    return {
        key: torch.stack(tensors)
        for key, tensors in zip(BATCH_KEYS, zip(*samples, strict=True), strict=True)
    }


class RunRNG:
    """A run's own stream of torch's global RNG (random warm-up actions, exploration noise)."""

    def __init__(self, seed: int) -> None:
        with torch.random.fork_rng():
            torch.manual_seed(seed)
            self.state = torch.get_rng_state()

    @contextmanager
    def active(self) -> Iterator[None]:
        outer = torch.get_rng_state()
        torch.set_rng_state(self.state)
        try:
            yield
        finally:
            self.state = torch.get_rng_state()
            torch.set_rng_state(outer)


class EnsembleDriver:
    """Steps K learners' `Trainer`s batch by batch with one fused update for all of them.

    `timings` accumulates seconds spent collecting (`env`), in the replay buffers (`buffer`),
    in the fused updates (`update`) and in the runs' hooks (`hooks`: evaluation, logging).
    """

    def __init__(self, learners: Sequence[Learner], fused: FusedUpdate) -> None:
        self.learners = list(learners)
        self.fused = fused
        self.rngs = [RunRNG(learner.seed) for learner in learners]
        self.batches = [iter(learner.trainer.collector) for learner in learners]
        self.samplers = [
            MinibatchSampler(learner.buffer, learner.cfg.buffer.batch_size, learner.seed)
            for learner in learners
        ]
        self.timings: dict[str, float] = defaultdict(float)
        self.total_frames = learners[0].trainer.total_frames
        self.stop_requested = False

    def request_stop(self) -> None:
        """Stop `train` after the current batch (Ctrl-C, SIGTERM)."""
        self.stop_requested = True

    @property
    def frames(self) -> int:
        return min(learner.trainer.collected_frames for learner in self.learners)

    def setup(self) -> None:
        for learner in self.learners:
            learner.trainer._setup_hook()  # frame-0 evaluation, tau setup

    def step(self) -> None:
        """One collected batch per run, its updates, then each run's post-step hooks."""
        batches = []
        for learner, rng, source in zip(self.learners, self.rngs, self.batches, strict=True):
            trainer = learner.trainer
            start = time.perf_counter()
            with rng.active():
                batch = next(source)
            self.timings["env"] += time.perf_counter() - start
            start = time.perf_counter()
            batch = trainer._process_batch_hook(batch)  # extends the run's replay buffer
            self.timings["buffer"] += time.perf_counter() - start
            trainer.collected_frames += batch.numel()
            trainer._pre_steps_log_hook(batch)
            batches.append(batch)
        first = self.learners[0].trainer
        if first.collected_frames >= learning_starts(self.learners[0].cfg):
            self._updates(first.optim_steps_per_batch)
        start = time.perf_counter()
        for learner, batch in zip(self.learners, batches, strict=True):
            learner.trainer._post_steps_hook()  # e.g. the tau hook's scratch learner
            learner.trainer._post_steps_log_hook(batch)  # evaluation and checkpoint
        self.timings["hooks"] += time.perf_counter() - start

    def _updates(self, count: int) -> None:
        if count <= 0:
            return
        total = None
        for _ in range(count):
            start = time.perf_counter()
            minibatch = stack_minibatches([sampler.sample() for sampler in self.samplers])
            middle = time.perf_counter()
            out = self.fused.step(minibatch)
            total = out if total is None else total + out
            self.timings["buffer"] += middle - start
            self.timings["update"] += time.perf_counter() - middle
        start = time.perf_counter()
        self.fused.write_back()  # the collectors act, and the hooks evaluate, with new weights
        self.timings["update"] += time.perf_counter() - start
        mean = total / count
        for k, learner in enumerate(self.learners):
            learner.trainer._optim_count += count
            learner.trainer._post_optim_complete_log_hook(learner.trainer._optim_count, mean[k])

    def train(self, progress_bar: bool = True) -> None:
        self.setup()
        desc = f"{len(self.learners)} run(s)"
        bar = tqdm(total=self.total_frames, disable=not progress_bar, desc=desc)
        try:
            while self.frames < self.total_frames and not self.stop_requested:
                before = self.frames
                self.step()
                bar.update(self.frames - before)
                bar.set_postfix_str(self._returns())
        finally:
            self.fused.write_back()
            bar.close()
        for learner in self.learners:
            learner.trainer._shutdown_hook()

    def _returns(self) -> str:
        """The runs' last eval returns for the progress bar (APT-RL: also the source's)."""
        rows = [r for r in (learner.evaluation.last_row for learner in self.learners) if r]
        text = "eval " + " ".join(f"{r['eval_return']:.0f}" for r in rows)
        if rows and "source_eval_return" in rows[0]:
            text += " | source " + " ".join(f"{r['source_eval_return']:.0f}" for r in rows)
        return text


def fused_driver(learners: Sequence[Learner]) -> EnsembleDriver:
    """An `EnsembleDriver` over `learners` with the `FusedUpdate` of their configs' `optim`
    and `loss` settings (the first learner's; all runs of an ensemble share one config)."""
    cfg = learners[0].cfg
    fused = FusedUpdate(
        [learner.loss for learner in learners],
        lr=cfg.optim.lr,
        alpha_lr=cfg.optim.alpha_lr,
        source_lr=cfg.optim.get("source_lr"),
        gamma=cfg.loss.gamma,
        tau=cfg.loss.tau,
        seeds=[learner.seed for learner in learners],
    )
    return EnsembleDriver(learners, fused)


def run_cfg(cfg: DictConfig, seed: int) -> DictConfig:
    """The config of one run of an ensemble: `seed` set, `seeds` cleared, `fast` on."""
    out = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    out.seed, out.seeds, out.fast = seed, None, True
    return out


def run_ensemble(spec: RunSpec) -> list[RunResult]:
    """Train one run per seed of `cfg.seeds` (or `cfg.seed`) with one `FusedUpdate`.

    With several seeds, run k writes `run_dir/seed<k>/`; with one, `run_dir` itself.
    """
    cfg = spec.cfg
    seeds = [int(s) for s in cfg.seeds] if cfg.get("seeds") else [int(cfg.seed)]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be distinct, got {seeds}.")
    torch.set_num_threads(cfg.threads)
    folder = Path(spec.run_dir)
    runs = [
        open_run(
            replace(
                spec,
                cfg=run_cfg(cfg, seed),
                run_dir=folder / f"seed{seed}" if len(seeds) > 1 else folder,
            ),
            fast_policy=True,
        )
        for seed in seeds
    ]
    driver = fused_driver([learner for learner, _, _ in runs])
    start = time.perf_counter()
    interrupted = train_interruptibly(lambda: driver.train(cfg.progress_bar), driver.request_stop)
    wall = time.perf_counter() - start
    results = []
    for learner, logger, hooks in runs:
        results.append(
            finish_run(
                learner.trainer,
                learner.evaluation,
                learner.run_dir,
                spec.algorithm,
                learner.cfg,
                wall,
                spec.tracked_scalars,
                hooks,
                interrupted,
            )
        )
        logger.close()
    return results


def train_runs(spec: RunSpec) -> list[RunResult]:
    """The scripts' entry: torchrl's `Trainer.train` for one eager run; the fused ensemble
    with `fast=true` or `seeds=[...]` (which implies it)."""
    if spec.cfg.get("fast") or spec.cfg.get("seeds"):
        return run_ensemble(spec)
    return [run_training(spec)]


def print_results(results: Sequence[RunResult]) -> None:
    """Each run's folder and summary table, as the scripts print them."""
    for result in results:
        print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.run_dir}")
        print(format_summary(result.summary))
