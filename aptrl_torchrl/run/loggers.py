"""Loggers for training runs: torchrl's `CSVLogger` always, and its `WandbLogger` or
`TensorboardLogger` on request."""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from torchrl.record.loggers import CSVLogger, Logger, TensorboardLogger, WandbLogger


class FanOutLogger(Logger):
    """Forwards every call to several torchrl loggers (e.g. CSV and W&B)."""

    def __init__(self, loggers: Sequence[Logger]) -> None:
        self.loggers = list(loggers)
        super().__init__(exp_name=self.loggers[0].exp_name, log_dir=self.loggers[0].log_dir)

    def _create_experiment(self) -> list[Any]:
        return [logger.experiment for logger in self.loggers]

    def log_scalar(self, name: str, value: float, step: int | None = None) -> None:
        for logger in self.loggers:
            logger.log_scalar(name, value, step=step)

    def log_video(self, name: str, video: Any, step: int | None = None, **kwargs) -> None:
        for logger in self.loggers:
            logger.log_video(name, video, step=step, **kwargs)

    def log_hparams(self, cfg: Any) -> None:
        for logger in self.loggers:
            logger.log_hparams(cfg)

    def log_histogram(self, name: str, data: Sequence, **kwargs) -> None:
        for logger in self.loggers:
            logger.log_histogram(name, data, **kwargs)

    def log_final(self, metrics: dict[str, float], step: int, image: Path | None = None) -> None:
        """A finished run's headline numbers (`metrics.final_metrics`) and its `curves.png`:
        W&B's run summary and an image; TensorBoard's scalars and an image; CSV's scalars."""
        for logger in self.loggers:
            if isinstance(logger, WandbLogger):
                import wandb

                logger.experiment.summary.update(metrics)
                if image is not None:
                    logger.experiment.log({"curves": wandb.Image(str(image))})
                continue
            for name, value in metrics.items():
                logger.log_scalar(name, value, step=step)
            if image is not None and isinstance(logger, TensorboardLogger):
                from matplotlib.image import imread

                logger.experiment.add_image("curves", imread(image), step, dataformats="HWC")

    def close(self, timeout: float | None = None) -> None:
        for logger in self.loggers:
            close = getattr(logger.experiment, "finish", None)
            if close is not None:
                close()

    def __repr__(self) -> str:
        return f"FanOutLogger({self.loggers})"


BACKENDS = ("wandb", "tensorboard", "csv")


def make_logger(
    run_dir: Path,
    exp_name: str,
    config: dict[str, Any],
    wandb_mode: str = "offline",
    wandb_project: str = "aptrl-torchrl",
    wandb_group: str | None = None,
    backend: str = "wandb",
    wandb_tags: Sequence[str] = (),
) -> FanOutLogger:
    """CSV logs under `run_dir/logs` always, plus the `backend`'s torchrl logger: ``wandb``
    (in `wandb_mode`: "offline", "online" or "disabled"), ``tensorboard`` (under
    `run_dir/tensorboard`) or ``csv`` (nothing more).

    Every call opens a W&B run of its own (several runs in one process never share one), named
    `exp_name`, in `wandb_group` when given (e.g. the seeds of one `seeds=[...]` launch, or a
    sweep's cell), with `wandb_tags`.
    """
    if backend not in BACKENDS:
        raise ValueError(f"logger must be one of {BACKENDS}, got {backend!r}.")
    if wandb_mode not in ("offline", "online", "disabled"):
        raise ValueError(f"wandb_mode must be offline, online or disabled, got {wandb_mode!r}.")
    csv_logger = CSVLogger(exp_name="logs", log_dir=str(run_dir))
    videos = Path(csv_logger.experiment.log_dir, "videos")
    if videos.is_dir() and not any(videos.iterdir()):
        videos.rmdir()  # torchrl makes it up front; training logs no video (evaluate.py does)
    loggers: list[Logger] = [csv_logger]
    if backend == "wandb" and wandb_mode != "disabled":
        loggers.append(
            WandbLogger(
                exp_name=exp_name,
                offline=wandb_mode == "offline",
                save_dir=str(run_dir),
                project=wandb_project,
                config=config,
                log_env_packages=False,
                group=wandb_group,
                tags=list(wandb_tags),
                reinit="create_new",
            )
        )
    if backend == "tensorboard":
        if importlib.util.find_spec("tensorboard") is None:
            raise ValueError(
                "logger=tensorboard needs the tensorboard package: pip install tensorboard"
            )
        loggers.append(TensorboardLogger(exp_name="tensorboard", log_dir=str(run_dir)))
    logger = FanOutLogger(loggers)
    logger.log_hparams(config)
    return logger
