"""Hydra config keys in, the library's typed settings out (`RunSettings`, `SACSettings`,
APT-RL's loss options, tau's options), checked before anything is built. The library itself
never reads a config key."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig, OmegaConf

from aptrl_torchrl.analysis.relative_transfer import TauOptions
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import (
    CollectSettings,
    EvalSettings,
    LogSettings,
    OptimSettings,
    RunSettings,
    SACSettings,
)
from aptrl_torchrl.run.loggers import BACKENDS
from aptrl_torchrl.run.settings import ChoiceSettings
from aptrl_torchrl.tasks import get_task, register_tasks

# APTLoss options under `loss:` (trainers/config/apt.yaml)
APT_OPTIONS = (
    "advantage",
    "j2",
    "j2_scale",
    "beta_reduction",
    "beta_max",
    "beta_grad",
    "sync_source",
    "source_alpha",
    "source_critic",
    "return_guard",
    "update_order",
)


class ConfigError(ValueError):
    """A config value the scripts refuse before building anything."""


def validate(cfg: DictConfig, algorithm: str = "sac") -> None:
    """Check the config before anything is built: seeds, threads, task and every typed
    setting (frames, intervals, episodes, rates, device), and an APT-RL source's file."""
    seeds = cfg.get("seeds")
    if seeds is not None and (
        not isinstance(seeds, Sequence) or len(seeds) == 0 or len(set(seeds)) != len(seeds)
    ):
        raise ConfigError(f"seeds must be null or a non-empty list of distinct ints, got {seeds}.")
    if int(cfg.threads) < 1:
        raise ConfigError(f"threads must be >= 1, got {cfg.threads}.")
    if cfg.get("logger", "wandb") not in BACKENDS:
        raise ConfigError(f"logger must be one of {BACKENDS}, got {cfg.logger!r}.")
    register_config_tasks(cfg)
    get_task(cfg.task)
    eval_settings(cfg)
    if "optim" in cfg and "utd" in cfg.optim:  # the off-policy scripts
        run_settings(cfg, seeds_of(cfg)[0], algorithm, actor_choice=algorithm == "apt")
        sac_settings(cfg)
    if cfg.get("source") is not None or algorithm in ("apt", "finetune", "zeroshot", "repaint"):
        paths = source_paths(cfg)
        if len(paths) > 1 and algorithm != "apt":
            raise ConfigError(
                f"{algorithm} starts from one source; source= lists {len(paths)} (several "
                "sources are APT-RL's: trainers/apt.py)."
            )
        for path in paths:
            if not path.is_file():
                raise ConfigError(f"source={cfg.source}: no such checkpoint file ({path}).")


def register_config_tasks(cfg: DictConfig) -> None:
    """The tasks of the selected task file (`tasks=<name>`: `config/tasks/<name>.yaml`, or
    `<folder>/tasks/<name>.yaml` with `hydra.searchpath=[file://<folder>]`)."""
    if cfg.get("tasks"):
        register_tasks(OmegaConf.to_container(cfg.tasks, resolve=True))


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
    cfg: DictConfig,
    seed: int,
    algorithm: str,
    tracked: Sequence[str] = (),
    actor_choice: bool = False,
) -> RunSettings:
    """The off-policy scripts' `RunSettings` for one seed; `actor_choice`: an APT-RL run, which
    takes `choice` and `source_floor` and the warm-up's source frames and probes (its scratch
    sibling keeps the target actor, from scratch, and a random warm-up)."""
    optim = cfg.optim
    apt = cfg if actor_choice else None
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
            source_frames=source_frames(cfg.collector),
            source_probe_frames=apt.collector.source_probe_frames if apt else None,
            random_probe=bool(apt.collector.random_probe) if apt else False,
        ),
        optim=OptimSettings(
            lr=optim.lr,
            alpha_lr=optim.alpha_lr,
            source_lr=optim.get("source_lr"),
            utd=optim.utd,
            batch_size=cfg.buffer.batch_size,
            buffer_size=cfg.buffer.size,
            target_update_rate=cfg.loss.target_update_rate,
            grad_clip=optim.grad_clip,
        ),
        eval=eval_settings(cfg),
        log=LogSettings(cfg.log_interval, cfg.wandb.mode, cfg.wandb.project),
        tracked=tuple(tracked),
        choice=choice_settings(cfg) if apt else ChoiceSettings(),
    )


def choice_settings(cfg: DictConfig) -> ChoiceSettings:
    """APT-RL's `ChoiceSettings` from `choice` and `source_floor` (trainers/config/apt.yaml)."""
    choice = cfg.choice
    return ChoiceSettings(
        rule=choice.rule, source_floor=bool(cfg.source_floor), max_age=choice.max_age, z=choice.z
    )


def source_frames(collector: DictConfig) -> int:
    """APT-RL's warm-up frames that act with the source actor (the first ones):
    `collector.source_frames`, null for half of `init_random_frames`; 0 where the script has
    no such key (SAC, fine-tuning)."""
    frames = collector.get("source_frames", 0)
    return collector.init_random_frames // 2 if frames is None else int(frames)


def eval_settings(cfg: DictConfig) -> EvalSettings:
    e = cfg.eval
    return EvalSettings(
        interval=e.interval, episodes=e.episodes, seed=e.seed, max_steps=e.max_steps
    )


def source_paths(cfg: DictConfig) -> list[Path]:
    """`cfg.source`: one checkpoint or a list of them (relative to the launch directory), or
    the task's shipped source."""
    if cfg.source is None:
        return [resolve_source(cfg.task)]
    listed = cfg.source if OmegaConf.is_list(cfg.source) else [cfg.source]
    if not listed:
        raise ConfigError("source=[] lists no checkpoint.")
    return [resolve_source(cfg.task, hydra.utils.to_absolute_path(str(s))) for s in listed]


def source_path(cfg: DictConfig) -> Path:
    """The one source of `cfg` (`source_paths`)."""
    paths = source_paths(cfg)
    if len(paths) != 1:
        raise ConfigError(f"This script takes one source, source= lists {len(paths)}.")
    return paths[0]


def apt_options(cfg: DictConfig) -> dict[str, Any]:
    """`APTLoss` options from the `loss` section."""
    loss = cfg.loss
    beta = loss.beta
    return {"beta": beta if beta == "advantage" else float(beta)} | {
        key: loss[key] for key in APT_OPTIONS
    }


def tau_options(cfg: DictConfig) -> TauOptions:
    return TauOptions(cfg.tau.threshold, cfg.tau.last_k, cfg.tau.tolerance)
