"""SAC from scratch on a named task: `python trainers/sac.py task=ant/legs/source seed=1`."""

from __future__ import annotations

import hydra
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script
from script_support.launch import Launch
from script_support.training import build_runs, train
from script_support.typed_settings import sac_settings, validate

from aptrl_torchrl.run import build_sac_loss, make_updater


@hydra.main(config_path="config", config_name="sac", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    launch = Launch(cfg)
    cfg = launch.cfg
    validate(cfg, "sac")
    torch.set_num_threads(cfg.threads)
    sac = sac_settings(cfg)
    runs = build_runs(cfg, "sac", lambda env: build_sac_loss(env, sac), launch=launch)
    train(cfg, [make_updater(runs, cfg.fast, cfg.compile)], launch=launch)


if __name__ == "__main__":
    exit_on_help("sac", __doc__)
    main()
