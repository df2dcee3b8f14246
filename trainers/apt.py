"""APT-RL on a target task: `python trainers/apt.py task=halfcheetah/damping/T2 loss.beta=1.0`.

Several sources: `source=[a.pt,b.pt]`, each with its own critic and beta_i (`APTLoss`).

With `tau.mode=live` (default) every APT-RL run has a scratch-SAC sibling run (`<run>/scratch`)
in the same driver, and tau is computed from the two runs' metrics at each evaluation; with
`baseline=<run folder>`, against that finished run.

The warm-up (`collector.init_random_frames`) acts with the source actor throughout
(`collector.source_frames`; `null`: the first half, `0`: at random): with random actions only,
the critic has never seen what the source's actions do, and on a target where the source is
adversarial the target actor was pulled toward it unopposed (docs/design.md section 10); with
a whole source-acted warm-up and the source updated at its own temperature
(`loss.source_alpha=own`), the source update runs as fine-tuning would (section 20).
"""

from __future__ import annotations

from pathlib import Path

import hydra
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script
from script_support.launch import Launch
from script_support.training import build_runs, train
from script_support.typed_settings import (
    apt_options,
    sac_settings,
    source_paths,
    tau_options,
    validate,
)

from aptrl_torchrl.objectives.apt_loss import diagnostics_of
from aptrl_torchrl.run import RelativeTransferHook, build_apt_loss, build_sac_loss, make_updater


def diagnostics(sources: int) -> tuple[str, ...]:
    """Logged at every evaluation: APTLoss's transfer diagnostics (each source's too) and SAC's
    temperature and entropy; A_S - A_T = q_gap - alpha * log_prob_gap (soft form, `eq:adv`)."""
    return (*diagnostics_of(sources), "alpha", "entropy")


@hydra.main(config_path="config", config_name="apt", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    if cfg.tau.mode not in ("live", "off"):
        raise ValueError(f"tau.mode must be live or off, got {cfg.tau.mode!r}.")
    launch = Launch(cfg)
    cfg = launch.cfg
    validate(cfg, "apt")
    torch.set_num_threads(cfg.threads)
    sources, sac, options = source_paths(cfg), sac_settings(cfg), apt_options(cfg)
    label = "apt" if options["beta"] == "advantage" else f"apt-beta{options['beta']:g}"

    def build_apt(env):
        return build_apt_loss(env, sources, sac, **options)

    tracked = diagnostics(len(sources))
    runs = build_runs(cfg, label, build_apt, tracked=tracked, source_eval=True, launch=launch)
    updaters, hooks = [make_updater(runs, cfg.fast, cfg.compile)], []
    if cfg.baseline is not None:
        baseline = Path(hydra.utils.to_absolute_path(cfg.baseline))
        hooks = [RelativeTransferHook.reference(run, baseline, tau_options(cfg)) for run in runs]
    elif cfg.tau.mode == "live":
        scratch = build_runs(
            cfg, "sac", lambda env: build_sac_loss(env, sac), siblings_of=runs, launch=launch
        )
        updaters.append(make_updater(scratch, cfg.fast, cfg.compile))
        hooks = [
            RelativeTransferHook.sibling(run, sibling, tau_options(cfg))
            for run, sibling in zip(runs, scratch, strict=True)
        ]
    train(cfg, updaters, hooks, shown=len(runs), launch=launch)


if __name__ == "__main__":
    exit_on_help("apt", __doc__)
    main()
