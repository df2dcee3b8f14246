"""Transferability table and tau_t plot for finished runs against scratch-SAC baselines.

    python trainers/tau.py runs/apt/.../seed0-* runs/apt/.../seed1-* baseline=[runs/sac/...]

Each RUN is a run folder (`metrics.csv`, `summary.json`); runs are grouped by their algorithm
label. The baseline curve is the mean of the baseline runs' eval curves (each interpolated onto
the union of their frame grids); tau is computed for each run against it, then summarised
across the runs of an algorithm (mean, std, IQM, and a percentile-bootstrap 95% CI from 5 runs
on). The n_threshold threshold defaults to the baseline's mean final return. The plot shows
tau_t of the average return, with a 95% percentile-bootstrap band where an algorithm has 5 runs
or more.
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from pathlib import Path

import hydra
import matplotlib
from omegaconf import DictConfig
from script_support.cli import exit_on_help, positional_argument, script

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
from aptrl_torchrl.analysis.report import MIN_SEEDS_FOR_CI  # noqa: E402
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
    ci = (
        ""
        if s.n < MIN_SEEDS_FOR_CI or math.isnan(s.ci_low)
        else f" [{s.ci_low:.4g}, {s.ci_high:.4g}]"
    )
    iqm = f" IQM {s.iqm:.4g}" if s.n > 1 else ""
    return f"{s.mean:.4g} ± {s.std:.3g}{ci}{iqm}"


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
        if len(curves) >= MIN_SEEDS_FOR_CI:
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


@hydra.main(config_path="config", config_name="tau", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    if not cfg.runs or not cfg.baseline:
        raise ValueError("give run folders and baseline=[<scratch SAC run>, ...].")
    absolute = [Path(hydra.utils.to_absolute_path(p)) for p in cfg.runs]
    baseline = [Path(hydra.utils.to_absolute_path(p)) for p in cfg.baseline]
    plot = Path(hydra.utils.to_absolute_path(cfg.plot))

    base = mean_curve([read_run(p)[1] for p in baseline])
    groups: dict[str, list[Curve]] = defaultdict(list)
    for run in absolute:
        label, curve = read_run(run)
        groups[label].append(curve)
    threshold = cfg.threshold if cfg.threshold is not None else float(base.returns[-1])
    options = {"threshold": threshold, "last_k": cfg.last_k, "tolerance": cfg.tolerance}
    rows = table(groups, base, options)
    print(
        f"baseline: {len(baseline)} run(s); n_threshold threshold = {threshold:.4g}; "
        f"n_asymptote: last {cfg.last_k} evals, tolerance {cfg.tolerance:.0%}"
    )
    print(
        "higher is better: "
        + ", ".join(m for m in MEASURES if HIGHER_IS_BETTER[m])
        + "; lower is better: "
        + ", ".join(m for m in MEASURES if not HIGHER_IS_BETTER[m])
    )
    print(print_table(rows))
    plot_tau(groups, base, plot)
    print(f"tau_t plot: {plot}")
    if cfg.wandb:
        import wandb

        run = wandb.init(project="aptrl-torchrl", job_type="tau", mode=cfg.wandb)
        run.log(
            {
                "tau_table": wandb.Table(columns=rows[0], data=rows[1:]),
                "tau_plot": wandb.Image(str(plot)),
            }
        )
        run.finish()


if __name__ == "__main__":
    exit_on_help("tau", __doc__)
    positional_argument("runs", many=True)
    main()
