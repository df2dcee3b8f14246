"""One off-policy training run on a task, shared by `sac.py`, `apt.py` and `finetune.py`.

`run_training(RunSpec(...))` builds the env, collector, replay buffer, `torchrl.trainers.Trainer`
and its hooks around a given SAC-family loss, trains, and leaves a run folder holding `config.yaml`,
`metrics.csv` (frames, updates, eval returns), CSV/W&B logs and `checkpoint.pt`. An interrupted
run (Ctrl-C or SIGTERM) still writes its checkpoint and summary.
"""

from __future__ import annotations

import json
import math
import signal
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import hydra
import torch
from omegaconf import DictConfig, OmegaConf
from tensordict.nn import TensorDictModule
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.envs import EnvBase
from torchrl.modules import ProbabilisticActor
from torchrl.objectives import SACLoss, SoftUpdate
from torchrl.record.loggers import Logger
from torchrl.trainers import Trainer, TrainerHookBase

from ..checkpoint import (
    build_critic,
    load_qvalue_params,
    load_source,
    load_source_critic,
    resolve_source,
    save_checkpoint,
)
from ..models import actor_network_widths, make_actor, make_critic
from ..objectives import APTLoss
from ..tasks import make_env
from .fused import TanhNormalSampler
from .hooks import EvaluationHook, MetricsTable, ReplayBufferHook, ScalarTracker
from .loggers import make_logger


def sac_loss_kwargs(cfg: DictConfig, env: EnvBase) -> dict[str, Any]:
    """`SACLoss` constructor options from a `loss` config section."""
    return {
        "num_qvalue_nets": 2,
        "loss_function": cfg.loss_function,
        "alpha_init": cfg.alpha_init,
        "fixed_alpha": cfg.fixed_alpha,
        "action_spec": env.action_spec,
        "delay_qvalue": True,
    }


def make_actor_critic(env: EnvBase, hidden: list[int]):
    obs_size = env.observation_spec["observation"].shape[-1]
    actor = make_actor(obs_size, env.action_spec, hidden)
    critic = make_critic(obs_size, env.action_spec.shape[-1], hidden)
    return actor, critic


def make_optimizer(
    loss: SACLoss, lr: float, group_lrs: dict[str, float] | None = None
) -> torch.optim.Optimizer:
    """One Adam over all trainable loss parameters.

    `group_lrs` maps a parameter-name prefix (e.g. ``"log_alpha"``,
    ``"source_actor_network_params"``) to its own learning rate; the rest use `lr`.
    """
    group_lrs = group_lrs or {}
    groups: dict[str, list[torch.nn.Parameter]] = {prefix: [] for prefix in group_lrs}
    groups[""] = []
    for name, param in loss.named_parameters():
        if param.requires_grad:
            prefix = next((p for p in group_lrs if name.startswith(p)), "")
            groups[prefix].append(param)
    lrs = {"": lr, **group_lrs}
    return torch.optim.Adam(
        [{"params": params, "lr": lrs[prefix]} for prefix, params in groups.items() if params]
    )


def build_sac_loss(cfg: DictConfig, env: EnvBase) -> tuple[SACLoss, ProbabilisticActor]:
    """Scratch SAC: fresh actor and twin critic of `cfg.model.hidden` widths."""
    actor, critic = make_actor_critic(env, list(cfg.model.hidden))
    return SACLoss(actor, critic, **sac_loss_kwargs(cfg.loss, env)), actor


def source_from_config(cfg: DictConfig) -> Path:
    """`cfg.source` (relative to the launch directory), or the task's shipped source."""
    source = None if cfg.source is None else hydra.utils.to_absolute_path(cfg.source)
    return resolve_source(cfg.task, source)


def build_source_sac_loss(
    cfg: DictConfig, env: EnvBase, source: Path
) -> tuple[SACLoss, ProbabilisticActor]:
    """SAC whose actor and twin critic start exactly from a checkpoint (fine-tuning, zero-shot).

    The checkpoint's architecture is used (not `cfg.model.hidden`); its specs must match `env`.
    The target critic starts equal to the critic (`SoftUpdate` copies it).
    """
    actor, info = load_source(source, env)
    loss = SACLoss(actor, build_critic(info), **sac_loss_kwargs(cfg.loss, env))
    loss.qvalue_network_params.data.update_(load_qvalue_params(source))
    return loss, actor


APT_LOSS_OPTIONS = (
    "advantage",
    "j2",
    "beta_reduction",
    "beta_max",
    "beta_grad",
    "sync_source",
    "source_critic",
    "source_update_start",
)


def build_apt_loss(cfg: DictConfig, env: EnvBase) -> tuple[APTLoss, ProbabilisticActor]:
    """APT-RL: fresh target actor and twin critic, the source actor (and critic) of `cfg.source`
    (or the task's shipped source), the `loss` options of `trainers/config/apt.yaml`."""
    source_path = source_from_config(cfg)
    source_actor, info = load_source(source_path, env)
    actor, critic = make_actor_critic(env, list(cfg.model.hidden))
    options = {
        "beta": cfg.loss.beta if cfg.loss.beta == "advantage" else float(cfg.loss.beta),
        **{key: cfg.loss[key] for key in APT_LOSS_OPTIONS},
    }
    if cfg.loss.source_critic == "own" and cfg.loss.sync_source:
        source_critic, source_critic_params = load_source_critic(source_path)
        options.update(
            source_qvalue_network=source_critic, source_qvalue_params=source_critic_params
        )
    loss = APTLoss(actor, critic, source_actor, **options, **sac_loss_kwargs(cfg.loss, env))
    return loss, actor


def learning_starts(cfg: DictConfig) -> int:
    """Frames collected before the first update: `collector.learning_starts`, at least the
    random warm-up `collector.init_random_frames` (null: the warm-up itself)."""
    start = cfg.collector.get("learning_starts")
    warmup = cfg.collector.init_random_frames
    return warmup if start is None else max(int(start), warmup)


@dataclass
class Learner:
    """Everything one off-policy run owns: env, loss, buffer, trainer and its evaluation."""

    trainer: Trainer
    loss: SACLoss
    actor: ProbabilisticActor
    env: EnvBase
    buffer: TensorDictReplayBuffer
    optimizer: torch.optim.Optimizer
    evaluation: EvaluationHook
    tracker: ScalarTracker
    cfg: DictConfig
    run_dir: Path
    seed: int


def build_learner(
    cfg: DictConfig,
    run_dir: Path,
    build_loss: Callable[[EnvBase], tuple[SACLoss, ProbabilisticActor]],
    algorithm: str,
    tracked_scalars: tuple[str, ...] = (),
    logger: Logger | None = None,
    seed: int | None = None,
    fast_policy: bool = False,
) -> Learner:
    """A `torchrl.trainers.Trainer` with the replay, target-update and evaluation hooks.

    The training seed is `seed` (default `cfg.seed`); evaluation uses `cfg.eval.seed`.
    `fast_policy` collects with `TanhNormalSampler` (the fast path) instead of the actor.
    Each evaluation overwrites `run_dir/checkpoint.pt` and appends to `run_dir/metrics.csv`.
    """
    seed = cfg.seed if seed is None else seed
    run_dir.mkdir(parents=True, exist_ok=True)
    # torchrl 0.14 announces a future OptimizationStepper on every Trainer; nothing to act on.
    warnings.filterwarnings("ignore", message=".*OptimizationStepper.*", category=FutureWarning)
    torch.manual_seed(seed)
    env = make_env(cfg.task, seed=seed)
    eval_env = make_env(cfg.task, seed=cfg.eval.seed)
    loss, actor = build_loss(env)
    loss.make_value_estimator(gamma=cfg.loss.gamma)
    updater = SoftUpdate(loss, tau=cfg.loss.tau)
    group_lrs = {"log_alpha": cfg.optim.alpha_lr}
    if "source_lr" in cfg.optim:
        group_lrs["source_actor_network_params"] = cfg.optim.source_lr
        group_lrs["source_qvalue_network_params"] = cfg.optim.source_lr
    optimizer = make_optimizer(loss, cfg.optim.lr, group_lrs)

    policy = actor
    if fast_policy:
        policy = TensorDictModule(TanhNormalSampler(actor), ["observation"], ["action"])
    collector = Collector(
        env,
        policy,
        frames_per_batch=cfg.collector.frames_per_batch,
        total_frames=cfg.collector.total_frames,
        init_random_frames=cfg.collector.init_random_frames,
    )
    buffer = TensorDictReplayBuffer(
        storage=LazyTensorStorage(cfg.buffer.size),
        batch_size=cfg.buffer.batch_size,
        generator=torch.Generator().manual_seed(seed),  # the run's own sampling stream
    )
    trainer = Trainer(
        collector=collector,
        total_frames=cfg.collector.total_frames,
        frame_skip=1,
        optim_steps_per_batch=int(cfg.collector.frames_per_batch * cfg.optim.utd),
        loss_module=loss,
        optimizer=optimizer,
        logger=logger,
        clip_grad_norm=False,
        progress_bar=cfg.progress_bar and logger is not None,
        log_interval=cfg.log_interval,
    )
    ReplayBufferHook(buffer, flatten_tensordicts=True).register(trainer)
    start = learning_starts(cfg)
    if start > cfg.collector.init_random_frames:  # e.g. fine-tuning acts with the source first
        updates_per_batch = trainer.optim_steps_per_batch

        def gate(batch) -> None:
            ready = trainer.collected_frames >= start
            trainer.optim_steps_per_batch = updates_per_batch if ready else 0

        trainer.register_op("pre_steps_log", gate)
    trainer.register_op("post_optim", updater.step)
    tracker = ScalarTracker(list(tracked_scalars))
    tracker.register(trainer)

    config = OmegaConf.to_container(cfg, resolve=True)
    hidden = actor_network_widths(actor)[1:-1]  # the actor's own widths (a source's may differ)
    signature = {"task": cfg.task, "hidden": hidden, "config": config}

    def save(row: dict[str, float]) -> None:
        save_checkpoint(
            run_dir / "checkpoint.pt",
            actor=actor,
            qvalue_params=loss.qvalue_network_params,
            env=env,
            metadata={"algorithm": algorithm, "seed": seed, **row},
            **signature,
        )

    evaluation = EvaluationHook(
        eval_env,
        actor,
        MetricsTable(run_dir / "metrics.csv"),
        interval=cfg.eval.interval,
        episodes=cfg.eval.episodes,
        seed=cfg.eval.seed,
        max_steps=cfg.eval.max_steps,
        extra=tracker.pop,
        on_eval=save,
        source_policy=loss.source_actor_network if isinstance(loss, APTLoss) else None,
    )
    return Learner(
        trainer, loss, actor, env, buffer, optimizer, evaluation, tracker, cfg, run_dir, seed
    )


@dataclass
class RunResult:
    run_dir: Path
    rows: list[dict[str, float]]
    summary: dict[str, Any] = field(default_factory=dict)
    interrupted: bool = False


@dataclass
class RunSpec:
    """One training run: its config, run folder, loss builder and algorithm label.

    `tracked_scalars` are loss outputs averaged into each eval row (e.g. ``beta``);
    `extra_hooks(learner)` returns further hooks (e.g. `RelativeTransferHook`), registered after
    the evaluation hook; a hook with a `summary()` method adds to the run's summary.
    """

    cfg: DictConfig
    run_dir: Path
    build_loss: Callable[[EnvBase], tuple[SACLoss, ProbabilisticActor]]
    algorithm: str
    tracked_scalars: tuple[str, ...] = ()
    extra_hooks: Callable[[Learner], list[TrainerHookBase]] | None = None


def open_run(
    spec: RunSpec, fast_policy: bool = False
) -> tuple[Learner, Logger, list[TrainerHookBase]]:
    """The run folder with `config.yaml`, its logger, and its `Learner` with every hook
    registered (`fast_policy`: collect with the fast path's sampler)."""
    cfg, run_dir = spec.cfg, Path(spec.run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    config = OmegaConf.to_container(cfg, resolve=True)
    OmegaConf.save(cfg, run_dir / "config.yaml", resolve=True)
    logger = make_logger(
        run_dir,
        f"{spec.algorithm}-{cfg.task}-s{cfg.seed}",
        config,
        cfg.wandb.mode,
        cfg.wandb.project,
    )
    learner = build_learner(
        cfg,
        run_dir,
        spec.build_loss,
        spec.algorithm,
        spec.tracked_scalars,
        logger,
        fast_policy=fast_policy,
    )
    learner.evaluation.register(learner.trainer)
    hooks = spec.extra_hooks(learner) if spec.extra_hooks is not None else []
    for hook in hooks:
        hook.register(learner.trainer)
    return learner, logger, hooks


def run_training(spec: RunSpec) -> RunResult:
    """Train `spec.build_loss(env)`'s loss with torchrl's `Trainer.train`; the eval rows and
    a summary."""
    torch.set_num_threads(spec.cfg.threads)
    learner, logger, hooks = open_run(spec)
    result = train_and_summarize(
        learner.trainer,
        learner.evaluation,
        Path(spec.run_dir),
        spec.algorithm,
        spec.cfg,
        spec.tracked_scalars,
        hooks,
    )
    logger.close()
    return result


def train_and_summarize(
    trainer: Trainer,
    evaluation: EvaluationHook,
    run_dir: Path,
    algorithm: str,
    cfg: DictConfig,
    tracked_scalars: tuple[str, ...] = (),
    hooks: Sequence[TrainerHookBase] = (),
) -> RunResult:
    """`trainer.train()`, a final evaluation, and the summary (also in `summary.json`).

    Ctrl-C or SIGTERM stops training after the current batch and keeps what was learned: the
    final evaluation, the checkpoint it writes and the summary still happen. `hooks` are
    called once more after a final evaluation, and those with a `summary()` method add to the
    summary.
    """
    start = time.perf_counter()
    interrupted = train_interruptibly(
        trainer.train, lambda: trainer.request_stop("Ctrl-C or SIGTERM")
    )
    wall = time.perf_counter() - start
    return finish_run(
        trainer, evaluation, run_dir, algorithm, cfg, wall, tracked_scalars, hooks, interrupted
    )


def train_interruptibly(train: Callable[[], None], request_stop: Callable[[], None]) -> bool:
    """Run `train()`; Ctrl-C or SIGTERM asks it to stop after the current batch.

    The first signal calls `request_stop()` (e.g. torchrl's `Trainer.request_stop`), so
    training ends between two batches, never inside an update; a second signal interrupts at
    once. Returns whether a stop was requested.
    """
    requested = []

    def handler(signum: int, frame: Any) -> None:
        if requested:
            raise KeyboardInterrupt
        requested.append(signum)
        request_stop()

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        train()
    except KeyboardInterrupt:
        requested.append(signal.SIGINT)
    finally:
        for sig, old_handler in previous.items():
            signal.signal(sig, old_handler)
    return bool(requested)


def finish_run(
    trainer: Trainer,
    evaluation: EvaluationHook,
    run_dir: Path,
    algorithm: str,
    cfg: DictConfig,
    wall: float,
    tracked_scalars: tuple[str, ...] = (),
    hooks: Sequence[TrainerHookBase] = (),
    interrupted: bool = False,
) -> RunResult:
    """The final evaluation (unless the last batch had one), the summary and `summary.json`."""
    if evaluation.last_row is None or evaluation.last_row["frames"] < trainer.collected_frames:
        evaluation.evaluate(trainer)
        for hook in hooks:
            hook(None)
    rows = evaluation.table.rows()
    summary = summarize(rows, wall, algorithm, cfg.task, cfg.seed, tracked_scalars)
    for hook in hooks:
        summary.update(getattr(hook, "summary", dict)())
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    trainer.collector.shutdown()
    return RunResult(run_dir, rows, summary, interrupted)


def summarize(
    rows: list[dict[str, float]],
    wall: float,
    algorithm: str,
    task: str,
    seed: int,
    tracked: tuple[str, ...] = (),
) -> dict[str, Any]:
    first, last = rows[0], rows[-1]
    summary = {
        "algorithm": algorithm,
        "task": task,
        "seed": seed,
        "frames": int(last["frames"]),
        "updates": int(last["updates"]),
        "eval_return_start": first["eval_return"],
        "eval_return_end": last["eval_return"],
        "eval_return_best": max(r["eval_return"] for r in rows),
        "wall_time_s": wall,
    }
    if "source_eval_return" in last:  # erosion of APT-RL's source shows here
        summary["source_eval_return_start"] = first["source_eval_return"]
        summary["source_eval_return_end"] = last["source_eval_return"]
        summary["source_eval_return_min"] = min(r["source_eval_return"] for r in rows)
    for key in tracked:
        values = [r[key] for r in rows if key in r and math.isfinite(r[key])]
        if values:
            summary[f"mean_{key}"] = sum(values) / len(values)
    return summary


def format_summary(summary: dict[str, Any]) -> str:
    width = max(len(k) for k in summary)
    lines = []
    for key, value in summary.items():
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        lines.append(f"  {key:<{width}}  {text}")
    return "\n".join(lines)
