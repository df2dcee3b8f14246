"""What a script's launch continues: a fresh launch, or `resume=<folder>` with the saved config
of that folder's runs (and the only overrides a resume may apply)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import hydra
import yaml
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, ListConfig, OmegaConf

from aptrl_torchrl.run import resume

from .run_folders import _remove_if_unused, output_folder
from .typed_settings import ConfigError

# what `resume=` may change in a run's saved config (the budget, the progress bar)
RESUME_APPLIES = ("collector.total_frames", "progress_bar")


def apply_resume_overrides(saved: DictConfig, overrides: Sequence[str], folder: Path) -> None:
    """Apply the command line's `RESUME_APPLIES` overrides to a resumed run's saved config;
    an override that repeats a saved value is accepted, any other is refused (a resumed run
    continues exactly as it was launched)."""
    for override in overrides:
        key, _, text = override.lstrip("+~").partition("=")
        if key == "resume" or key.startswith("hydra."):
            continue
        value = yaml.safe_load(text) if text else None
        if key in RESUME_APPLIES:
            OmegaConf.update(saved, key, value, merge=False)
            continue
        current = OmegaConf.select(saved, key, default=None)
        if isinstance(current, DictConfig | ListConfig):
            current = OmegaConf.to_container(current, resolve=True)
        if current != value:
            raise ConfigError(
                f"resume={folder} continues its runs exactly as they were launched: "
                f"{key}={text} differs from the saved {key}={current!r}. Only "
                f"{', '.join(RESUME_APPLIES)} may change on resume; launch a new run for "
                "other settings."
            )


class Launch:
    """Where a script's runs live and what they continue: a fresh launch in Hydra's output
    folder, or `resume=<folder>`, which continues the runs of that folder exactly (from its
    `resume.pt`, with its saved config; `collector.total_frames=` may extend the budget, other
    settings are refused: `apply_resume_overrides`)."""

    def __init__(self, cfg: DictConfig) -> None:
        self.payload = None
        if not cfg.get("resume"):
            self.cfg, self.folder = cfg, output_folder()
            return
        self.folder = Path(hydra.utils.to_absolute_path(cfg.resume))
        self.payload = resume.read(self.folder / "resume.pt")
        saved = OmegaConf.create(self.payload["extra"]["config"])
        apply_resume_overrides(saved, HydraConfig.get().overrides.task, self.folder)
        saved.resume = str(self.folder)
        _remove_if_unused(output_folder())  # this launch's own (unused) Hydra folder
        self.cfg = saved

    @property
    def resuming(self) -> bool:
        return self.payload is not None
