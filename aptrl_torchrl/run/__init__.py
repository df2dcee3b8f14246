"""Training: a `Run` owns one run's parts, updaters change its weights, the `Driver` is the loop.

runs = [Run(settings, folder, *build_sac_loss(env, sac), env=env) for ...]
results = Driver([make_updater(runs, fast=True)]).train()
"""

from ..device import resolve_device
from . import evaluation
from .driver import Driver
from .losses import build_apt_loss, build_sac_loss, build_source_sac_loss, make_actor_critic
from .run import Run, RunResult
from .settings import (
    CollectSettings,
    EvalSettings,
    LogSettings,
    OptimSettings,
    RunSettings,
    SACSettings,
)
from .torchrl_hooks import EvaluationHook, RelativeTransferHook, ReplayBufferHook
from .updaters import EagerUpdater, FusedUpdater, make_updater

__all__ = [
    "evaluation",
    "CollectSettings",
    "Driver",
    "EagerUpdater",
    "EvalSettings",
    "EvaluationHook",
    "FusedUpdater",
    "LogSettings",
    "OptimSettings",
    "RelativeTransferHook",
    "ReplayBufferHook",
    "Run",
    "RunResult",
    "RunSettings",
    "SACSettings",
    "build_apt_loss",
    "build_sac_loss",
    "build_source_sac_loss",
    "make_actor_critic",
    "make_updater",
    "resolve_device",
]
