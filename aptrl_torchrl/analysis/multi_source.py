"""The report's section on APT-RL with several sources: against the better single source and
scratch SAC, and which source each run weighted early (each source's beta_i over time).

A multi-source cell is one whose metrics hold ``beta0``; its single-source counterparts are the
``apt*`` cells of the same target whose runs used exactly one of its checkpoints (read from the
runs' `config.yaml` ``source``, by file name; null is the task's shipped source).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml

from ..checkpoint import resolve_source
from .claims import difference, outcome
from .experiment_results import ExperimentResults
from .report_figures import draw_band, figure_grid, plt, save_figure
from .statistics import curve_bands

EARLY_FRAMES = 5000  # "the weights favour the helpful source within the first 5k frames"
# the AUC, and the AUC without the frame-0 evaluation: before any target frame a run of
# several sources can only deploy the one listed first, whichever helps
AUC_MEASURES = ("auc", "auc_after_frame0")


# a source's own baselines: (cell name prefix, what the cell did with the source)
SOURCE_BASELINES = (("finetune", "fine-tuned"), ("zeroshot", "unchanged"))


def multi_source_algorithms(results: ExperimentResults, task: str) -> list[str]:
    """The cells of `task` whose runs had several sources (a ``beta0`` column)."""
    if "beta0" not in results.curves:
        return []
    cells = results.curves[results.curves["task"] == task]
    has = cells.groupby("algorithm")["beta0"].apply(lambda c: c.notna().any())
    return [a for a in results.algorithms(task) if bool(has.get(a, False))]


def cell_sources(results: ExperimentResults, task: str, algorithm: str) -> list[str]:
    """The checkpoint file names a cell's runs transferred from, in source order (its first
    run's `config.yaml`)."""
    seed = results.seeds(task, algorithm)[0]
    config = results.root / task / algorithm / f"seed{seed}" / "config.yaml"
    if not config.exists():
        return []
    source = yaml.safe_load(config.read_text()).get("source")
    listed = source if isinstance(source, list) else [source]
    return [resolve_source(task, s).name for s in listed]


def single_source_cells(
    results: ExperimentResults, task: str, sources: Sequence[str], prefix: str = "apt"
):
    """{source file name: the cell of `task` named `prefix`... that used it alone} (the first
    such): APT-RL's (``apt``), fine-tuning's (``finetune``) or the unchanged source's
    (``zeroshot``)."""
    singles: dict[str, str] = {}
    several = set(multi_source_algorithms(results, task))
    for algorithm in results.algorithms(task):
        if algorithm.startswith(prefix) and algorithm not in several:
            used = cell_sources(results, task, algorithm)
            if len(used) == 1 and used[0] in sources:
                singles.setdefault(used[0], algorithm)
    return singles


def early_weights(results: ExperimentResults, task: str, algorithm: str, sources: int):
    """Each source's beta_i: the mean over seeds of its mean over the evaluations up to
    `EARLY_FRAMES` frames that follow an update (the NaN rows before any are skipped)."""
    weights = []
    for i in range(sources):
        frames, values = results.curve_matrix(task, algorithm, f"beta{i}")
        early = values[:, (frames > 0) & (frames <= EARLY_FRAMES)]
        weights.append(float(np.nanmean(early)) if early.size else float("nan"))
    return weights


def multi_source_section(results: ExperimentResults) -> list[str]:
    """The report's lines on every multi-source cell: AUC against the better single source
    (the one of higher mean AUC on that target; against each that ran, until every source's
    has), that source fine-tuned and unchanged (until it is known: every source's fine-tuned
    and unchanged cells; each where it ran), the target's
    multi-source cells listed before it, and SAC, with and without the
    frame-0 evaluation (`AUC_MEASURES`), and the early weights."""
    lines: list[str] = []
    for task in results.tasks:
        several = multi_source_algorithms(results, task)
        for index, algorithm in enumerate(several):
            sources = cell_sources(results, task, algorithm)
            singles = single_source_cells(results, task, sources)
            aucs = {s: float(results.scores("auc", a, [task]).mean()) for s, a in singles.items()}
            complete = len(singles) == len(sources)  # the helpful one is known
            helpful = max(aucs, key=aucs.get) if complete else None
            weights = early_weights(results, task, algorithm, len(sources))
            bases = (
                [("better single source", singles[helpful])]
                if complete
                else [(f"{source} alone", cell) for source, cell in singles.items()]
            )
            # the helpful source (until it is known: each source) fine-tuned, and unchanged
            for source in [helpful] if complete else sources:
                for prefix, done in SOURCE_BASELINES:
                    cell = single_source_cells(results, task, [source], prefix).get(source)
                    if cell is not None:
                        name = "the helpful source" if complete else source
                        bases.append((f"{name} {done}", cell))
            # a later multi-source form (CUP's choice, say) against each one listed before it
            others = [("multi-source", other) for other in several[:index]]
            rows = []
            for name, base in [*bases, *others, ("SAC", "sac")]:
                cells = [difference(results, task, algorithm, base, m) for m in AUC_MEASURES]
                if None not in cells:
                    text = " | ".join(f"{e.format()} | {outcome(e)}" for e in cells)
                    rows.append(f"| {name} (`{base}`) | {text} |")
            table = (
                [
                    f"| `{algorithm}` minus | AUC difference, 95% CI | outcome "
                    "| the same after frame 0 | outcome |",
                    "|---|---|---|---|---|",
                    *rows,
                ]
                if rows
                else ["No cell to compare with has run on this target yet."]
            )
            favoured = int(np.nanargmax(weights)) if not np.isnan(weights).all() else None
            pairs = enumerate(zip(sources, weights, strict=True))
            weights_text = ", ".join(f"beta{i} ({s}) {w:.3g}" for i, (s, w) in pairs)
            verdict = "a source not yet known to help (not every single-source cell ran)"
            if helpful is not None and favoured is not None:
                right = sources[favoured] == helpful
                verdict = "the helpful source" if right else "**not** the helpful source"
            lines += [
                f"### `{algorithm}` on {task}",
                "",
                f"Sources: {', '.join(f'{i}: `{s}`' for i, s in enumerate(sources))}. "
                + (
                    f"The helpful one (higher single-source AUC): `{helpful}`."
                    if complete
                    else "Single-source cells ran for "
                    + (", ".join(f"`{s}`" for s in singles) or "none")
                    + " only."
                ),
                "",
                *table,
                "",
                f"Mean weights up to {EARLY_FRAMES} frames: {weights_text}: they favour {verdict}.",
                "",
            ]
    if lines:
        lines = ["## Several sources", "", *lines]
    return lines


def source_weights_figure(results: ExperimentResults, path: Path) -> Path | None:
    """Each multi-source cell's beta_i over frames per target (mean over seeds, 95% CI)."""
    tasks = [t for t in results.tasks if multi_source_algorithms(results, t)]
    if not tasks:
        return None
    fig, axes = figure_grid(len(tasks), "each source's beta_i, mean over seeds (band: 95% CI)")
    for ax, task in zip(axes, tasks, strict=False):
        index = 0
        several = multi_source_algorithms(results, task)
        for algorithm in several:
            for i, source in enumerate(cell_sources(results, task, algorithm)):
                frames, values = results.curve_matrix(task, algorithm, f"beta{i}")
                keep = ~np.isnan(values).any(0)
                frames, values = frames[keep], values[:, keep]
                if values.size == 0:
                    continue
                if len(values) > 1:
                    mean, low, high = curve_bands({"x": values[:, None, :]})["x"]
                else:
                    mean, low, high = values[0], None, None
                label = f"beta{i}: {Path(source).stem}"
                if len(several) > 1:
                    label = f"{algorithm} {label}"
                draw_band(ax, frames, mean, low, high, label, plt.get_cmap("tab10")(index % 10))
                index += 1
        ax.set_title(task, fontsize=9)
        ax.set_xlabel("frames")
        ax.set_ylabel("beta_i (mean since the last eval)")
    return save_figure(fig, path)
