"""SAC from scratch on a named task: `python trainers/sac.py task=ant/legs/source seed=1`."""

from __future__ import annotations

from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig
from torchrl.objectives import SACLoss

from aptrl_torchrl.trainers.off_policy import (
    format_summary,
    make_actor_critic,
    run_training,
    sac_loss_kwargs,
)


@hydra.main(config_path="config", config_name="sac", version_base=None)
def main(cfg: DictConfig) -> None:
    def build_loss(env):
        actor, critic = make_actor_critic(env, list(cfg.model.hidden))
        return SACLoss(actor, critic, **sac_loss_kwargs(cfg.loss, env)), actor

    result = run_training(cfg, Path(HydraConfig.get().runtime.output_dir), build_loss, "sac")
    print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.run_dir}")
    print(format_summary(result.summary))


if __name__ == "__main__":
    main()
