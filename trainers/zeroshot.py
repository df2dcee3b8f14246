"""Zero-shot baseline: the source policy on the target, evaluated like every run, never trained.

python trainers/zeroshot.py task=halfcheetah/damping/T2 source=checkpoints/halfcheetah_source.pt
"""

from __future__ import annotations

import hydra
from finetune import train_from_source
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script


@hydra.main(config_path="config", config_name="zeroshot", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    if cfg.optim.utd != 0:
        raise ValueError("Zero-shot transfer never updates: keep optim.utd=0.")
    train_from_source(cfg, "zeroshot")


if __name__ == "__main__":
    exit_on_help("zeroshot", __doc__)
    main()
