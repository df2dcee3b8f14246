"""Where a script's runs live: Hydra's output folder, one folder per seed, the scratch
siblings' seeds, and the clean-up of a folder that a failed start left without evaluations."""

from __future__ import annotations

import shutil
import uuid
from collections.abc import Sequence
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from aptrl_torchrl import run_layout as layout

from .typed_settings import seeds_of

# `${run_id:}` in the run folders' names: unique per launch (several in one second included)
OmegaConf.register_new_resolver("run_id", lambda: uuid.uuid4().hex[:8], use_cache=True)

_ARTIFACTS = {".hydra", "config.yaml", "summary.json", "logs", "wandb", "scratch"}


def _only_artifacts(folder: Path) -> bool:
    """Whether `folder` holds nothing but what a run writes before its first evaluation."""
    for entry in folder.iterdir():
        if entry.suffix == ".log" or entry.name in _ARTIFACTS:
            continue
        if entry.is_dir() and entry.name.startswith("seed") and _only_artifacts(entry):
            continue
        return False
    return not any(folder.rglob("metrics.csv"))


def _remove_if_unused(folder: Path) -> None:
    """Remove a run folder without evaluations, and the empty folders above it (up to `runs`
    under the launch directory)."""
    cwd, folder = Path.cwd().resolve(), folder.resolve()
    if not folder.is_dir() or folder == cwd or not _only_artifacts(folder):
        return
    shutil.rmtree(folder, ignore_errors=True)
    for parent in folder.parents:
        if parent == cwd or cwd not in parent.parents or any(parent.iterdir()):
            break
        parent.rmdir()


def output_folder() -> Path:
    return Path(HydraConfig.get().runtime.output_dir)


def run_folders(cfg: DictConfig, base: Path) -> list[Path]:
    """One folder per seed of `cfg` below `base` (`layout.run_folders`)."""
    return layout.run_folders(base, seeds_of(cfg))


def scratch_seeds(cfg: DictConfig, seeds: Sequence[int]) -> list[int]:
    """Scratch siblings' seeds: `tau.scratch_seed` (+ k for the k-th run), or seed + 1000."""
    if cfg.tau.scratch_seed is None:
        return [seed + 1000 for seed in seeds]
    return [int(cfg.tau.scratch_seed) + k for k in range(len(seeds))]
