"""SAC from scratch on a named task: `python trainers/sac.py task=ant/legs/source seed=1`."""

from __future__ import annotations

import hydra
import torch
from hydra_settings import (
    build_runs,
    output_folder,
    print_results,
    run_folders,
    sac_settings,
    seeds_of,
)
from omegaconf import DictConfig

from aptrl_torchrl.run import Driver, build_sac_loss, make_updater


@hydra.main(config_path="config", config_name="sac", version_base=None)
def main(cfg: DictConfig) -> None:
    torch.set_num_threads(cfg.threads)
    sac = sac_settings(cfg)
    folders = run_folders(cfg, output_folder())
    runs = build_runs(cfg, "sac", lambda env: build_sac_loss(env, sac), folders, seeds_of(cfg))
    print_results(Driver([make_updater(runs, cfg.fast)], progress_bar=cfg.progress_bar).train())


if __name__ == "__main__":
    main()
