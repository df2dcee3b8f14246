"""beta_t, the target actor's and the source actor's eval return of APT-RL runs, side by side.

    python trainers/plot_beta.py results/beta_curves          # writes beta_curves.png there

Each subfolder of RESULTS with a `metrics.csv` is one run, labelled by the folder's name; beta
in `metrics.csv` is the mean over the updates since the previous evaluation.
"""

from __future__ import annotations

import hydra
import matplotlib
from omegaconf import DictConfig
from script_support.cli import exit_on_help, input_folder, positional_argument, script

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from aptrl_torchrl.run.metrics import MetricsTable  # noqa: E402

PANELS = (
    ("beta", "beta_t (mean since the previous eval)"),
    ("eval_return", "target actor: eval return"),
    ("source_eval_return", "source actor: eval return"),
)


@hydra.main(config_path="config", config_name="plot_beta", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    folder = input_folder(cfg, "plot_beta", "a folder of run folders")
    runs = {p.parent.name: MetricsTable(p).rows() for p in sorted(folder.glob("*/metrics.csv"))}
    if not runs:
        raise SystemExit(f"No */metrics.csv under {folder}.")
    fig, axes = plt.subplots(1, len(PANELS), figsize=(5 * len(PANELS), 4))
    for name, rows in runs.items():
        for ax, (key, _) in zip(axes, PANELS, strict=True):
            points = [(r["frames"], r[key]) for r in rows if key in r]
            if points:
                ax.plot(*zip(*points, strict=True), marker=".", label=name)
    for ax, (_, title) in zip(axes, PANELS, strict=True):
        ax.set_title(title)
        ax.set_xlabel("frames")
        ax.grid(alpha=0.3)
    axes[0].axhline(1.0, color="grey", lw=0.8, ls="--")
    axes[0].legend(title="run")
    fig.tight_layout()
    out = folder / f"{folder.name}.png"
    fig.savefig(out, dpi=110)
    print(f"Saved {out}")


if __name__ == "__main__":
    exit_on_help("plot_beta", __doc__)
    positional_argument("folder", many=False)
    main()
