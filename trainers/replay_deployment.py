"""Deployment rules replayed on a finished APT-RL cell: `python trainers/replay_deployment.py
results/<experiment>/<task>/<algorithm>`.

Prints, per seed and as mean ± std over seeds, the mean evaluation return that the run's own
pick, a pick by the last whole training episode's return, the better actor (a bound) and
each actor alone would have handed the user (`aptrl_torchrl.analysis.deployment_replay`).
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig
from script_support.cli import exit_on_help, input_folder, positional_argument, script

from aptrl_torchrl.analysis.deployment_replay import replay_cell


@hydra.main(config_path="config", config_name="replay_deployment", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    folder = input_folder(cfg, "replay_deployment", "a results cell (results/<exp>/<task>/<algo>)")
    table = replay_cell(folder)
    print(table.round(0).to_string())
    spread = table.std(ddof=1) if len(table) > 1 else table.std(ddof=0)
    print("mean ± std: " + "  ".join(f"{k} {table[k].mean():.0f} ± {spread[k]:.0f}" for k in table))


if __name__ == "__main__":
    exit_on_help("replay_deployment", __doc__)
    positional_argument("folder")
    main()
