"""The paper's claims on each robot side by side: `python trainers/claims_table.py`.

Writes `<results_root>/claims.md`: rows the paper's claims, columns HalfCheetah damping,
HalfCheetah reward, Ant and Humanoid, each cell the verdict of that robot's experiment report
with the comparison that decides it and the experiment it comes from.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script

from aptrl_torchrl.analysis.robots_table import write_claims_page


@hydra.main(config_path="config", config_name="claims_table", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    root = hydra.utils.to_absolute_path(cfg.results_root)
    print(f"claims table: {write_claims_page(root)}")


if __name__ == "__main__":
    exit_on_help("claims_table", __doc__)
    main()
