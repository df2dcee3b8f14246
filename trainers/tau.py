"""Transferability table and tau_t plot for finished runs against scratch-SAC baselines.

    python trainers/tau.py runs/apt/.../seed0-* runs/apt/.../seed1-* --baseline runs/sac/...

Each RUN is a run folder (`metrics.csv`, `summary.json`); runs are grouped by their algorithm
label. The baseline curve is the mean of the baseline runs' eval curves (each interpolated onto
the union of their frame grids); tau is computed for each run against it, then summarised
across the runs of an algorithm (mean, std, bootstrap 95% CI, IQM). The n_threshold threshold
defaults to the baseline's mean final return. The plot shows tau_t of the average return with
a 95% confidence band where an algorithm has several runs.
"""

from __future__ import annotations

import argparse
import json
import math
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from aptrl_torchrl.analysis.measures import (  # noqa: E402
    HIGHER_IS_BETTER,
    MEASURES,
    Curve,
    align,
    rho,
    summarize_seeds,
    tau,
    tau_curve,
)
from aptrl_torchrl.analysis.relative_transfer import curve_of  # noqa: E402
from aptrl_torchrl.run.metrics import MetricsTable  # noqa: E402


def read_run(run_dir: Path) -> tuple[str, Curve]:
    rows = MetricsTable(run_dir / "metrics.csv").rows()
    if not rows:
        raise SystemExit(f"{run_dir} has no metrics.csv rows: is it a run folder?")
    summary_path = run_dir / "summary.json"
    label = "sac" if run_dir.name == "scratch" else run_dir.name
    if summary_path.exists():
        label = json.loads(summary_path.read_text()).get("algorithm", label)
    return label, curve_of(rows)


def mean_curve(curves: list[Curve]) -> Curve:
    """Pointwise mean of curves on the union of their grids, where all are defined."""
    merged = curves[0]
    for curve in curves[1:]:
        merged, _ = align(merged, curve)
    aligned = [align(merged, c)[1].returns for c in curves]
    return Curve(merged.frames, np.mean(aligned, axis=0))


def format_stat(values: list[float]) -> str:
    s = summarize_seeds(values)
    if not math.isfinite(s.mean):
        return f"{s.mean:g}"
    ci = "" if s.n < 2 or math.isnan(s.ci_low) else f" [{s.ci_low:.4g}, {s.ci_high:.4g}]"
    return f"{s.mean:.4g} ± {s.std:.3g}{ci}"


def table(groups: dict[str, list[Curve]], base: Curve, options: dict) -> list[list[str]]:
    rows = [["algorithm", "runs", *[f"rho {m}" for m in MEASURES], *[f"tau {m}" for m in MEASURES]]]
    rows.append(
        [
            "baseline (mean)",
            "-",
            *[f"{rho(m, base, **options):.4g}" for m in MEASURES],
            *["-"] * len(MEASURES),
        ]
    )
    for label, curves in groups.items():
        rhos = [format_stat([rho(m, c, **options) for c in curves]) for m in MEASURES]
        taus = [format_stat([tau(m, c, base, **options) for c in curves]) for m in MEASURES]
        rows.append([label, str(len(curves)), *rhos, *taus])
    return rows


def print_table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def plot_tau(groups: dict[str, list[Curve]], base: Curve, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, curves in groups.items():
        series = [tau_curve("return", c, base) for c in curves]
        grid = series[0][0]  # the others interpolated onto the first run's grid
        values = np.array([np.interp(grid, f, v) for f, v in series])
        mean = values.mean(axis=0)
        (line,) = ax.plot(grid, mean, label=f"{label} (n={len(curves)})")
        if len(curves) > 1:
            bands = [summarize_seeds(values[:, i]) for i in range(len(grid))]
            ax.fill_between(
                grid,
                [b.ci_low for b in bands],
                [b.ci_high for b in bands],
                color=line.get_color(),
                alpha=0.2,
            )
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("frames")
    ax.set_ylabel("tau_t (average return)")
    ax.set_title("Relative transfer performance against scratch SAC")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders to compare")
    parser.add_argument(
        "--baseline",
        nargs="+",
        type=Path,
        required=True,
        help="scratch-SAC run folders (e.g. <apt run>/scratch)",
    )
    parser.add_argument(
        "--threshold",
        type=float,
        default=None,
        help="n_threshold's return threshold (default: baseline's final return)",
    )
    parser.add_argument("--last-k", type=int, default=5)
    parser.add_argument("--tolerance", type=float, default=0.05)
    parser.add_argument("--plot", type=Path, default=Path("tau.png"))
    parser.add_argument(
        "--wandb",
        choices=("offline", "online"),
        default=None,
        help="also log the table and plot to W&B",
    )
    args = parser.parse_args()

    base = mean_curve([read_run(p)[1] for p in args.baseline])
    groups: dict[str, list[Curve]] = defaultdict(list)
    for run in args.runs:
        label, curve = read_run(run)
        groups[label].append(curve)
    threshold = args.threshold if args.threshold is not None else float(base.returns[-1])
    options = {"threshold": threshold, "last_k": args.last_k, "tolerance": args.tolerance}
    rows = table(groups, base, options)
    print(
        f"baseline: {len(args.baseline)} run(s); n_threshold threshold = {threshold:.4g}; "
        f"n_asymptote: last {args.last_k} evals, tolerance {args.tolerance:.0%}"
    )
    print(
        "higher is better: "
        + ", ".join(m for m in MEASURES if HIGHER_IS_BETTER[m])
        + "; lower is better: "
        + ", ".join(m for m in MEASURES if not HIGHER_IS_BETTER[m])
    )
    print(print_table(rows))
    plot_tau(groups, base, args.plot)
    print(f"tau_t plot: {args.plot}")
    if args.wandb:
        import wandb

        run = wandb.init(project="aptrl-torchrl", job_type="tau", mode=args.wandb)
        run.log(
            {
                "tau_table": wandb.Table(columns=rows[0], data=rows[1:]),
                "tau_plot": wandb.Image(str(args.plot)),
            }
        )
        run.finish()


if __name__ == "__main__":
    main()
