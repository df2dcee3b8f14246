"""SAC from scratch on a named task: `python trainers/sac.py task=ant/legs/source seed=1`."""

from __future__ import annotations

from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from aptrl_torchrl.trainers.off_policy import build_sac_loss, format_summary, run_training


@hydra.main(config_path="config", config_name="sac", version_base=None)
def main(cfg: DictConfig) -> None:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    result = run_training(cfg, run_dir, lambda env: build_sac_loss(cfg, env), "sac")
    print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.run_dir}")
    print(format_summary(result.summary))


if __name__ == "__main__":
    main()
