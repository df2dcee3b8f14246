"""The reproduction report of an experiment: `python trainers/report.py results/<experiment>`.

Writes `<folder>/report.md` with learning curves, tau_t, beta_t and the source actor's return
(95% CI bands), final-return and AUC tables with IQM and stratified bootstrap CIs (rliable),
performance profiles, the probability of improvement of APT-RL, the similarity bars, and a
verdict on each of the paper's claims.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig
from script_support.cli import exit_on_help, input_folder, positional_argument, script

from aptrl_torchrl.analysis.report import write_report


@hydra.main(config_path="config", config_name="report", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    folder = input_folder(cfg, "report", "the results folder (results/<experiment>)")
    family = None if cfg.family is None else list(cfg.family)
    print(f"report: {write_report(folder, family)}")


if __name__ == "__main__":
    exit_on_help("report", __doc__)
    positional_argument("folder")
    main()
