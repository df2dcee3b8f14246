"""The figures of an experiment report: learning curves, tau_t, beta_t and the source actor's
return with 95% CI bands across seeds, performance profiles and similarity bars."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from aptrl_torchrl.analysis.experiment_results import ExperimentResults  # noqa: E402
from aptrl_torchrl.analysis.statistics import (  # noqa: E402
    Estimate,
    aggregate_estimates,
    curve_bands,
    difference_band,
)

COLORS = dict(
    zip(
        [
            "sac",
            "apt",
            "apt_authors",
            "finetune",
            "zeroshot",
            "repaint",
            "ppo",
            "apt_beta0.5",
            "apt_beta1",
            "apt_beta2",
        ],
        plt.get_cmap("tab10").colors,
        strict=True,
    )
)


def color(algorithm: str, index: int):
    """The named algorithms' tab10 colour; any other takes tab20b's `index`-th (20 colours
    apart from tab10's) and is drawn dashed (`line_style`)."""
    return COLORS.get(algorithm, plt.get_cmap("tab20b").colors[index % 20])


def line_style(algorithm: str) -> str:
    return "-" if algorithm in COLORS else "--"


def figure_grid(count: int, title: str) -> tuple[plt.Figure, np.ndarray]:
    """A figure of `count` panels, at most four a row, titled `title`; the panels, flat."""
    columns = min(count, 4)
    rows = -(-count // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.4 * rows), squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    fig.suptitle(textwrap.fill(title, 50 * columns), fontsize=10)
    return fig, axes.flat


def draw_band(ax, frames, mean, low, high, label, c) -> None:
    """A mean curve in colour `c` and, when `low` is given, its confidence band."""
    ax.plot(frames, mean, color=c, label=label, lw=1.6, ls=line_style(label))
    if low is not None:
        ax.fill_between(frames, low, high, color=c, alpha=0.18, lw=0)


def save_figure(fig: plt.Figure, path: Path) -> Path:
    """Write `fig` to `path` with one legend for all its panels, and close it."""
    handles, labels = {}, []
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, handle)
    labels = list(handles)
    fig.legend(
        [handles[k] for k in labels],
        labels,
        loc="lower center",
        ncol=min(len(labels), 6),
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def curves_figure(
    results: ExperimentResults,
    tasks: Sequence[str],
    algorithms: Sequence[str],
    path: Path,
    column: str = "eval_return",
    ylabel: str = "deterministic return",
    title: str = "",
) -> Path | None:
    """`column` over frames per task: each algorithm's mean over seeds and its 95% CI band."""
    fig, axes = figure_grid(len(tasks), title)
    drawn = False
    for ax, task in zip(axes, tasks, strict=False):
        for index, algorithm in enumerate(algorithms):
            if algorithm not in results.algorithms(task):
                continue
            frames, values = results.curve_matrix(task, algorithm, column)
            if values.size == 0:
                continue
            drawn = True
            if len(values) > 1:
                mean, low, high = curve_bands({"x": values[:, None, :]})["x"]
            else:
                mean, low, high = values[0], None, None
            draw_band(ax, frames, mean, low, high, algorithm, color(algorithm, index))
        ax.set_title(task, fontsize=9)
        ax.set_xlabel("frames")
        ax.set_ylabel(ylabel)
    if not drawn:
        plt.close(fig)
        return None
    return save_figure(fig, path)


def tau_figure(
    results: ExperimentResults,
    tasks: Sequence[str],
    algorithms: Sequence[str],
    path: Path,
    base: str = "sac",
) -> Path | None:
    """tau_t of the return (each algorithm's mean minus the base's, on their common frames)
    with a two-sample bootstrap 95% CI band."""
    fig, axes = figure_grid(
        len(tasks),
        f"tau_t = return(algorithm) - return({base}), difference of the seed means (band: 95%"
        " two-sample bootstrap CI)",
    )
    drawn = False
    for ax, task in zip(axes, tasks, strict=False):
        if base not in results.algorithms(task):
            continue
        base_frames, base_values = results.curve_matrix(task, base)
        for index, algorithm in enumerate(algorithms):
            if algorithm == base or algorithm not in results.algorithms(task):
                continue
            frames, values = results.curve_matrix(task, algorithm)
            common, a, b = np.intersect1d(frames, base_frames, return_indices=True)
            if len(common) == 0:
                continue
            drawn = True
            mean, low, high = difference_band(values[:, a], base_values[:, b])
            draw_band(ax, common, mean, low, high, algorithm, color(algorithm, index))
        ax.axhline(0, color="k", lw=0.7)
        ax.set_title(task, fontsize=9)
        ax.set_xlabel("frames")
        ax.set_ylabel("tau_t (return)")
    if not drawn:
        plt.close(fig)
        return None
    return save_figure(fig, path)


def profile_figure(
    profiles: Mapping[str, np.ndarray],
    cis: Mapping[str, np.ndarray],
    thresholds: np.ndarray,
    path: Path,
    xlabel: str,
) -> Path:
    """Performance profiles: the fraction of runs above each normalised score."""
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for index, (algorithm, profile) in enumerate(profiles.items()):
        c = color(algorithm, index)
        ax.plot(thresholds, profile, color=c, label=algorithm, ls=line_style(algorithm))
        ax.fill_between(thresholds, cis[algorithm][0], cis[algorithm][1], color=c, alpha=0.18)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction of runs with score > x")
    ax.set_title("performance profiles (band: 95% stratified bootstrap CI)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def similarity_figure(table: pd.DataFrame, path: Path, title: str) -> Path:
    """The paper's Fig. `fig:task_sim`: Xi^P and Xi^R per target, mean over seeds with 95%
    bootstrap CIs as error bars. `table` has columns target, seed, xi_p, xi_r."""
    targets = list(dict.fromkeys(table["target"]))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for ax, column, name in ((axes[0], "xi_p", "dynamics Xi^P"), (axes[1], "xi_r", "reward Xi^R")):
        estimates: list[Estimate] = []
        for target in targets:
            values = table[table["target"] == target][column].to_numpy(dtype=float)
            estimates.append(aggregate_estimates({"x": values[:, None]}, "mean")["x"])
        means = np.array([e.point for e in estimates])
        errors = np.array([[e.point - e.low, e.high - e.point] for e in estimates]).T
        ax.bar(range(len(targets)), means, yerr=errors, capsize=4, color="tab:blue")
        ax.set_xticks(range(len(targets)), targets)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("mean L2 error")
    seeds = table["seed"].nunique()
    fig.suptitle(f"{title} (mean of {seeds} seeds; bars: 95% bootstrap CI)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
