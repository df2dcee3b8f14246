"""The four-room toy problem (paper Fig. `fig:toy_problem`): `python trainers/fourroom.py`.

Draws the source and both targets, tau_t of Q-learning initialised from the source's Q*
against Q-learning from scratch (mean over seeds, with a 95% band), and e^{A_T(s, pi_S(s))}
in each target; prints the early and overall mean tau.
"""

from __future__ import annotations

from pathlib import Path

import hydra
import matplotlib
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from aptrl_torchrl.analysis.fourroom import (  # noqa: E402
    LAYOUTS,
    FourRoom,
    relative_transfer,
    source_advantage_map,
)


def draw_layout(ax, task: FourRoom, title: str) -> None:
    walls = np.array([[c == "#" for c in row] for row in task.grid], dtype=float)
    ax.imshow(walls, cmap="Greys", vmin=0, vmax=1.3)
    for char, marker in (("S", "o"), ("G", "*")):
        i, j = next((i, r.index(char)) for i, r in enumerate(task.grid) if char in r)
        ax.plot(j, i, marker, color="tab:blue", markersize=12)
    ax.set_title(title)
    ax.set_xticks([])
    ax.set_yticks([])


@hydra.main(config_path="config", config_name="fourroom", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    out = Path(hydra.utils.to_absolute_path(cfg.out))
    tasks = {name: FourRoom.from_text(text) for name, text in LAYOUTS.items()}

    fig, axes = plt.subplots(2, 3, figsize=(13, 8))
    for ax, (name, label) in zip(
        axes[0],
        (("S", "(a) source S"), ("T1", "(b) target T1"), ("T2", "(c) target T2")),
        strict=True,
    ):
        draw_layout(ax, tasks[name], label)
    ax = axes[1, 0]
    for name in ("T1", "T2"):
        taus, steps = relative_transfer(tasks["S"], tasks[name], seeds=cfg.seeds, steps=cfg.steps)
        mean, sem = taus.mean(0), taus.std(0, ddof=1) / np.sqrt(len(taus))
        (line,) = ax.plot(steps, mean, label=f"tau_{name[1]}")
        ax.fill_between(
            steps, mean - 1.96 * sem, mean + 1.96 * sem, alpha=0.2, color=line.get_color()
        )
        print(
            f"{name}: mean tau over the first {cfg.early} evals = "
            f"{mean[: cfg.early].mean():.3f}, over all {len(mean)} = {mean.mean():.3f} "
            f"({cfg.seeds} seeds, {cfg.steps} steps)"
        )
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("Q-learning step")
    ax.set_ylabel("tau_t (greedy discounted return)")
    ax.set_title("(d) relative transfer performance")
    ax.legend()
    for ax, name, label in ((axes[1, 1], "T1", "(e)"), (axes[1, 2], "T2", "(f)")):
        image = ax.imshow(
            source_advantage_map(tasks["S"], tasks[name]), cmap="viridis", vmin=0, vmax=1
        )
        ax.set_title(f"{label} e^A(s, pi_S(s)) in {name}")
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(image, ax=ax, fraction=0.046)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    exit_on_help("fourroom", __doc__)
    main()
