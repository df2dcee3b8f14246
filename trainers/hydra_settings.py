"""The scripts' one reader of Hydra configs: config keys in, the library's typed settings and
`Run`s out. The library itself never reads a config key."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import hydra
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from torchrl.envs import EnvBase

from aptrl_torchrl.analysis.relative_transfer import TauOptions
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import (
    CollectSettings,
    Driver,
    EvalSettings,
    LogSettings,
    OptimSettings,
    Run,
    RunResult,
    RunSettings,
    SACSettings,
)
from aptrl_torchrl.run.loggers import make_logger
from aptrl_torchrl.run.metrics import format_summary
from aptrl_torchrl.run.updaters import Updater
from aptrl_torchrl.tasks import make_env, register_tasks

# APTLoss options under `loss:` (trainers/config/apt.yaml)
APT_OPTIONS = (
    "advantage",
    "j2",
    "beta_reduction",
    "beta_max",
    "beta_grad",
    "sync_source",
    "source_critic",
    "source_update_start",
)


def register_config_tasks(cfg: DictConfig) -> None:
    """The tasks of the selected task file (`tasks=<name>`: `config/tasks/<name>.yaml`, or
    `<folder>/tasks/<name>.yaml` with `hydra.searchpath=[file://<folder>]`)."""
    if cfg.get("tasks"):
        register_tasks(OmegaConf.to_container(cfg.tasks, resolve=True))


def output_folder() -> Path:
    return Path(HydraConfig.get().runtime.output_dir)


def seeds_of(cfg: DictConfig) -> list[int]:
    """`seeds` (K runs in one process) or `[seed]`."""
    seeds = [int(s) for s in cfg.seeds] if cfg.get("seeds") else [int(cfg.seed)]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be distinct, got {seeds}.")
    return seeds


def sac_settings(cfg: DictConfig) -> SACSettings:
    loss = cfg.loss
    return SACSettings(
        hidden=tuple(cfg.model.hidden),
        gamma=loss.gamma,
        loss_function=loss.loss_function,
        alpha_init=loss.alpha_init,
        fixed_alpha=loss.fixed_alpha,
    )


def run_settings(
    cfg: DictConfig, seed: int, algorithm: str, tracked: Sequence[str] = ()
) -> RunSettings:
    """The off-policy scripts' `RunSettings` for one seed."""
    optim = cfg.optim
    return RunSettings(
        task=cfg.task,
        seed=seed,
        algorithm=algorithm,
        device=cfg.device,
        collect=CollectSettings(
            total_frames=cfg.collector.total_frames,
            frames_per_batch=cfg.collector.frames_per_batch,
            init_random_frames=cfg.collector.init_random_frames,
            learning_starts=cfg.collector.get("learning_starts"),
        ),
        optim=OptimSettings(
            lr=optim.lr,
            alpha_lr=optim.alpha_lr,
            source_lr=optim.get("source_lr"),
            utd=optim.utd,
            batch_size=cfg.buffer.batch_size,
            buffer_size=cfg.buffer.size,
            target_update_rate=cfg.loss.target_update_rate,
        ),
        eval=eval_settings(cfg),
        log=LogSettings(cfg.log_interval, cfg.wandb.mode, cfg.wandb.project),
        tracked=tuple(tracked),
    )


def eval_settings(cfg: DictConfig) -> EvalSettings:
    e = cfg.eval
    return EvalSettings(
        interval=e.interval, episodes=e.episodes, seed=e.seed, max_steps=e.max_steps
    )


def source_path(cfg: DictConfig) -> Path:
    """`cfg.source` (relative to the launch directory), or the task's shipped source."""
    source = None if cfg.source is None else hydra.utils.to_absolute_path(cfg.source)
    return resolve_source(cfg.task, source)


def apt_options(cfg: DictConfig) -> dict[str, Any]:
    """`APTLoss` options from the `loss` section."""
    beta = cfg.loss.beta
    return {
        "beta": beta if beta == "advantage" else float(beta),
        **{key: cfg.loss[key] for key in APT_OPTIONS},
    }


def tau_options(cfg: DictConfig) -> TauOptions:
    return TauOptions(cfg.tau.threshold, cfg.tau.last_k, cfg.tau.tolerance)


def run_folders(cfg: DictConfig, base: Path) -> list[Path]:
    """One folder per seed: `base` itself for one run, `base/seed<k>` for several."""
    seeds = seeds_of(cfg)
    return [base] if len(seeds) == 1 else [base / f"seed{seed}" for seed in seeds]


def scratch_seeds(cfg: DictConfig, seeds: Sequence[int]) -> list[int]:
    """Scratch siblings' seeds: `tau.scratch_seed` (+ k for the k-th run), or seed + 1000."""
    if cfg.tau.scratch_seed is None:
        return [seed + 1000 for seed in seeds]
    return [int(cfg.tau.scratch_seed) + k for k in range(len(seeds))]


def build_runs(
    cfg: DictConfig,
    algorithm: str,
    build_loss: Callable[[EnvBase], tuple[Any, Any]],
    tracked: Sequence[str] = (),
    source_eval: bool = False,
    siblings_of: Sequence[Run] | None = None,
) -> list[Run]:
    """One `Run` per seed of `cfg` (its `config.yaml`, logger, env and `build_loss(env)`'s loss,
    initialised under the run's seed), in the Hydra output folder.

    `source_eval`: also evaluate the loss's source actor (APT-RL). `siblings_of`: one scratch
    sibling per run, in `<run>/scratch` with `scratch_seeds`, CSV logs only.
    """
    register_config_tasks(cfg)
    if siblings_of is None:
        seeds, folders = seeds_of(cfg), run_folders(cfg, output_folder())
    else:
        seeds = scratch_seeds(cfg, [run.seed for run in siblings_of])
        folders = [run.folder / "scratch" for run in siblings_of]
    runs = []
    for seed, folder in zip(seeds, folders, strict=True):
        settings = run_settings(cfg, seed, algorithm, tracked)
        folder.mkdir(parents=True, exist_ok=True)
        config = OmegaConf.to_container(cfg, resolve=True)
        config.update(seed=seed, seeds=None)
        OmegaConf.save(OmegaConf.create(config), folder / "config.yaml")
        mode = cfg.wandb.mode if siblings_of is None else "disabled"
        logger = make_logger(
            folder, f"{algorithm}-{cfg.task}-s{seed}", config, mode, cfg.wandb.project
        )
        env = make_env(cfg.task, seed=seed)
        torch.manual_seed(seed)
        loss, actor = build_loss(env)
        source = loss.source_actor_network if source_eval else None
        runs.append(Run(settings, folder, loss, actor, env=env, source_actor=source, logger=logger))
    return runs


def train(
    cfg: DictConfig, updaters: Sequence[Updater], hooks: Sequence = (), shown: int | None = None
) -> list[RunResult]:
    """The `Driver` over `updaters`; prints the first `shown` runs' folders and summaries."""
    results = Driver(updaters, hooks, progress_bar=cfg.progress_bar).train()
    print_results(results[:shown])
    return results


def print_results(results: Sequence[RunResult]) -> None:
    """Each run's folder and summary table."""
    for result in results:
        print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.folder}")
        print(format_summary(result.summary))
