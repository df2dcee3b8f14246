"""The 10k-frame transfer comparison as a markdown table and figures, from run results.

    python trainers/transfer_table.py results/transfer_10k   # writes table.md and <task>.png

RESULTS holds `<robot task>/<cell>/seed<k>/metrics.csv` (e.g. `damping/T2/apt/seed0`), as
`results/transfer_10k/run_cell.sh` writes them. For each task and cell it gives the final
eval return, tau_return and tau_auc against the task's `sac` cell (the difference of the seed
means, with a two-sample percentile-bootstrap 95% CI that resamples both algorithms' seeds),
the source actor's return after about 1k and 8k updates (APT-RL) and the mean beta. Each
task's figure shows, per cell, the target actor's and the source actor's eval return over
frames: the mean across seeds and the range (min to max) of the seeds as a band.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from aptrl_torchrl.analysis.measures import Curve, rho  # noqa: E402
from aptrl_torchrl.run.metrics import MetricsTable  # noqa: E402

BASELINE = "sac"
ORDER = [BASELINE, "apt", "apt_authors_loss", "apt_shared", "finetune"]
CI_METHOD = "two-sample percentile bootstrap of the difference of means, 10,000 resamples"


def ordered_cells(task_dir: Path) -> list[Path]:
    """The task's cell folders, the baseline and the issue's algorithms first."""
    cells = [c for c in task_dir.iterdir() if c.is_dir()]
    return sorted(
        cells, key=lambda c: (ORDER.index(c.name) if c.name in ORDER else len(ORDER), c.name)
    )


def seed_rows(cell: Path) -> list[list[dict[str, float]]]:
    return [MetricsTable(d / "metrics.csv").rows() for d in sorted(cell.glob("seed*"))]


def curve(rows: list[dict[str, float]]) -> Curve:
    return Curve([r["frames"] for r in rows], [r["eval_return"] for r in rows])


def tau_with_ci(values: list[float], base: list[float]) -> str:
    """mean(values) - mean(base) [95% CI]."""
    diff = float(np.mean(values) - np.mean(base))
    if len(values) < 2 or len(base) < 2:
        return f"{diff:+.0f}"
    ci = stats.bootstrap(
        (np.asarray(values), np.asarray(base)),
        lambda x, y, axis: np.mean(x, axis=axis) - np.mean(y, axis=axis),
        n_resamples=10_000,
        method="percentile",
        random_state=0,
    ).confidence_interval
    return f"{diff:+.0f} [{ci.low:+.0f}, {ci.high:+.0f}]"


def source_return_after(rows: list[dict[str, float]], updates: int) -> float:
    """The source actor's eval return at the first eval with at least `updates` updates."""
    hit = [r for r in rows if r["updates"] >= updates and "source_eval_return" in r]
    return hit[0]["source_eval_return"] if hit else math.nan


def mean_std(values: list[float], digits: int = 0) -> str:
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "–"
    std = np.std(values, ddof=1) if len(values) > 1 else 0.0
    return f"{np.mean(values):.{digits}f} ± {std:.{digits}f}"


def task_table(task_dir: Path) -> list[str]:
    cells = {cell.name: seed_rows(cell) for cell in ordered_cells(task_dir)}
    base = cells.get(BASELINE)
    lines = [
        "| algorithm | seeds | frames | final return | tau_return vs SAC | tau_auc vs SAC "
        "| source return, ~1k updates | source return, ~8k updates | mean beta |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, runs in cells.items():
        runs = [r for r in runs if r]
        if not runs:
            continue
        finals = [rho("return", curve(r)) for r in runs]
        aucs = [rho("auc", curve(r)) for r in runs]
        if base and name != BASELINE:
            base_finals = [rho("return", curve(r)) for r in base if r]
            base_aucs = [rho("auc", curve(r)) for r in base if r]
            tau_return, tau_auc = tau_with_ci(finals, base_finals), tau_with_ci(aucs, base_aucs)
        else:
            tau_return = tau_auc = "0" if name == BASELINE else "–"
        betas = [
            np.mean(values)
            for r in runs
            if (values := [row["beta"] for row in r if math.isfinite(row.get("beta", math.nan))])
        ]
        lines.append(
            f"| {name} | {len(runs)} | {int(runs[0][-1]['frames'])} | {mean_std(finals)} "
            f"| {tau_return} | {tau_auc} "
            f"| {mean_std([source_return_after(r, 1000) for r in runs])} "
            f"| {mean_std([source_return_after(r, 8000) for r in runs])} "
            f"| {mean_std(betas, 2)} |"
        )
    return lines


def plot_task(task_dir: Path, path: Path) -> None:
    """Target and source eval return over frames for every cell of a task."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharex=True)
    for index, cell in enumerate(ordered_cells(task_dir)):
        color = f"C{index}"  # one colour per cell in both panels
        runs = [r for r in seed_rows(cell) if r]
        if not runs:
            continue
        for ax, key in zip(axes, ("eval_return", "source_eval_return"), strict=True):
            if key not in runs[0][-1]:
                continue
            length = min(len(r) for r in runs)
            frames = np.array([row["frames"] for row in runs[0][:length]])
            values = np.array([[row[key] for row in r[:length]] for r in runs])
            ax.plot(frames, values.mean(0), color=color, label=f"{cell.name} ({len(runs)})")
            ax.fill_between(frames, values.min(0), values.max(0), alpha=0.15, color=color)
    axes[0].set_title("target actor pi_phi: deterministic eval return")
    axes[1].set_title("source actor mu_psi: deterministic eval return")
    for ax in axes:
        ax.set_xlabel("frames")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, title="cell (seeds); band: seed range")
    fig.suptitle(f"halfcheetah/{task_dir.parent.name}/{task_dir.name}, 10k frames")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="e.g. results/transfer_10k")
    args = parser.parse_args()
    out = []
    for task_dir in sorted(p.parent for p in args.results.glob("*/*/sac")):
        out += [f"### halfcheetah/{task_dir.relative_to(args.results)}", ""]
        out += task_table(task_dir) + [""]
        name = str(task_dir.relative_to(args.results)).replace("/", "_")
        plot_task(task_dir, args.results / f"{name}.png")
        out += [f"![{name}]({name}.png)", ""]
    out.append(f"Mean ± std across seeds; tau CIs: {CI_METHOD}.")
    text = "\n".join(out) + "\n"
    (args.results / "table.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
