"""Fine-tuning baseline: `python trainers/finetune.py task=halfcheetah/damping/T2 source=...`."""

from __future__ import annotations

import hydra
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script
from script_support.launch import Launch
from script_support.training import build_runs, train
from script_support.typed_settings import sac_settings, source_path, validate

from aptrl_torchrl.run import build_source_sac_loss, make_updater


def train_from_source(cfg: DictConfig, algorithm: str) -> None:
    """SAC on `cfg.task` from the source checkpoint; shared with `trainers/zeroshot.py`."""
    launch = Launch(cfg)
    cfg = launch.cfg
    validate(cfg, algorithm)
    torch.set_num_threads(cfg.threads)
    source, sac = source_path(cfg), sac_settings(cfg)

    def build(env):
        return build_source_sac_loss(env, source, sac)

    runs = build_runs(cfg, algorithm, build, launch=launch)
    train(cfg, [make_updater(runs, cfg.fast, cfg.compile)], launch=launch)


@hydra.main(config_path="config", config_name="finetune", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    train_from_source(cfg, "finetune")


if __name__ == "__main__":
    exit_on_help("finetune", __doc__)
    main()
