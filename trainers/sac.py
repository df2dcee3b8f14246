"""SAC from scratch on a named task: `python trainers/sac.py task=ant/legs/source seed=1`."""

from __future__ import annotations

import hydra
import torch
from hydra_settings import Launch, build_runs, exit_on_help, sac_settings, script, train, validate
from omegaconf import DictConfig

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
    train(cfg, [make_updater(runs, cfg.fast)], launch=launch)


if __name__ == "__main__":
    exit_on_help("sac", __doc__)
    main()
