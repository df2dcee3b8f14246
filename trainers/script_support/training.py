"""The scripts' runs built from a config (one `Run` per seed, its folder, config, logger, env
and loss) and trained by one `Driver`, with the summaries printed."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import torch
from omegaconf import DictConfig, OmegaConf
from torchrl.envs import EnvBase

from aptrl_torchrl.run import Driver, Run, RunResult
from aptrl_torchrl.run.loggers import make_logger
from aptrl_torchrl.run.metrics import format_summary, source_commit
from aptrl_torchrl.run.streams import stream_seed
from aptrl_torchrl.run.updaters import Updater
from aptrl_torchrl.tasks import make_env

from .launch import Launch
from .run_folders import output_folder, run_folders, scratch_seeds
from .typed_settings import register_config_tasks, run_settings, seeds_of


def build_runs(
    cfg: DictConfig,
    algorithm: str,
    build_loss: Callable[[EnvBase], tuple[Any, Any]],
    tracked: Sequence[str] = (),
    source_eval: bool = False,
    siblings_of: Sequence[Run] | None = None,
    launch: Launch | None = None,
) -> list[Run]:
    """One `Run` per seed of `cfg` (its `config.yaml`, logger, env and `build_loss(env)`'s loss,
    initialised under the run's seed), in the launch folder (default: Hydra's output folder).

    `source_eval`: also evaluate the loss's source actor (APT-RL). `siblings_of`: one scratch
    sibling per run, in `<run>/scratch` with `scratch_seeds`, CSV logs only.
    """
    register_config_tasks(cfg)
    base = output_folder() if launch is None else launch.folder
    resuming = launch is not None and launch.resuming
    if siblings_of is None:
        seeds, folders = seeds_of(cfg), run_folders(cfg, base)
    else:
        seeds = scratch_seeds(cfg, [run.seed for run in siblings_of])
        folders = [run.folder / "scratch" for run in siblings_of]
    runs = []
    for seed, folder in zip(seeds, folders, strict=True):
        settings = run_settings(cfg, seed, algorithm, tracked, actor_choice=source_eval)
        folder.mkdir(parents=True, exist_ok=True)
        config = OmegaConf.to_container(cfg, resolve=True)
        config.update(seed=seed, seeds=None, commit=source_commit())  # what reproduces it
        OmegaConf.save(OmegaConf.create(config), folder / "config.yaml")
        mode = cfg.wandb.mode if siblings_of is None else "disabled"
        name = f"{algorithm}-{cfg.task}-s{seed}"
        logger = make_logger(
            folder,
            name,
            config,
            mode,
            cfg.wandb.project,
            wandb_group(cfg, algorithm, len(seeds)),
            cfg.logger,
            wandb_tags(cfg, algorithm),
        )
        env = make_env(cfg.task, seed=stream_seed(seed, "env"))
        torch.manual_seed(stream_seed(seed, "init"))
        loss, actor = build_loss(env)
        source = loss.source_actors if source_eval else None
        runs.append(
            Run(
                settings,
                folder,
                loss,
                actor,
                env=env,
                source_actor=source,
                logger=logger,
                resuming=resuming,
            )
        )
    return runs


def wandb_group(cfg: DictConfig, algorithm: str, seeds: int) -> str | None:
    """`wandb.group`, else one group per launch of several seeds, else none."""
    if cfg.wandb.get("group"):
        return str(cfg.wandb.group)
    return f"{algorithm}-{cfg.task}-{output_folder().name}" if seeds > 1 else None


def wandb_tags(cfg: DictConfig, algorithm: str) -> list[str]:
    """task:<task>, algorithm:<algorithm> and `wandb.tags`."""
    return [f"task:{cfg.task}", f"algorithm:{algorithm}", *cfg.wandb.get("tags", [])]


def train(
    cfg: DictConfig,
    updaters: Sequence[Updater],
    hooks: Sequence = (),
    shown: int | None = None,
    launch: Launch | None = None,
) -> list[RunResult]:
    """The `Driver` over `updaters`; prints the first `shown` runs' folders and summaries.

    With a `launch`, the driver writes `<launch folder>/resume.pt` at every evaluation and, when
    resuming, starts from it. An interrupted run exits with 128 + the signal's number (130 for
    SIGINT, 143 for SIGTERM).
    """
    kwargs: dict[str, Any] = {}
    if launch is not None:
        config = OmegaConf.to_container(cfg, resolve=True)
        kwargs = {"resume_file": launch.folder / "resume.pt", "resume_extra": {"config": config}}
    driver = Driver(updaters, hooks, progress_bar=cfg.progress_bar, **kwargs)
    if launch is not None and launch.resuming:
        driver.load(launch.payload)
    results = driver.train()
    print_results(results[:shown])
    if driver.stop_signal:
        raise SystemExit(128 + driver.stop_signal)
    return results


def print_results(results: Sequence[RunResult]) -> None:
    """Each run's folder and summary table."""
    for result in results:
        print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.folder}")
        print(format_summary(result.summary))
