"""`curves.png` of a run (eval return; APT-RL's beta_t and source return, and its actor choice:
who acted, who was deployed and why; the tau baseline) and of the seeds of one launch (each seed
and their mean)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

Rows = list[dict[str, float]]


def _column(rows: Rows, key: str) -> tuple[list[float], list[float]]:
    points = [(r["frames"], r[key]) for r in rows if key in r and np.isfinite(r[key])]
    return [p[0] for p in points], [p[1] for p in points]


def source_count(rows: Rows) -> int:
    """How many sources a run's rows hold (`source<i>_eval_return`; 1 for `source_eval_return`
    alone, 0 for none)."""
    keys = set().union(*(r.keys() for r in rows)) if rows else set()
    several = sum(1 for key in keys if key.startswith("source") and key.endswith("_eval_return"))
    several -= "source_eval_return" in keys
    return several or int("source_eval_return" in keys)


def _sources(rows: Rows) -> list[tuple[str, str, str]]:
    """(return column, beta column, label) of each source of the rows."""
    count = source_count(rows)
    if count <= 1:
        return [("source_eval_return", "beta", "source actor")] if count else []
    return [(f"source{i}_eval_return", f"beta{i}", f"source {i}") for i in range(count)]


def plot_run(rows: Rows, path: str | Path, title: str, baseline: Rows | None = None) -> Path:
    """Eval return over frames (APT-RL: the deployed policy's, beside its target and source
    actors', every source with several; the baseline's when given) and, for APT-RL, beta_t
    (each source's beta_i) in a second panel and the actor choice in a third (`plot_choice`)."""
    has_beta = any("beta" in r for r in rows)
    has_choice = any("source_acted" in r for r in rows)
    panels = 1 + has_beta + has_choice
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 3.6), squeeze=False)
    axes = axes[0]
    ax = axes[0]
    sources = _sources(rows)
    both = any("target_eval_return" in r for r in rows)
    if both:  # the actors in colour, the deployed one traced over them in black
        ax.plot(
            *_column(rows, "target_eval_return"), marker=".", lw=3, alpha=0.6, label="target actor"
        )
        for key, _, label in sources:
            ax.plot(*_column(rows, key), marker=".", lw=3, alpha=0.6, label=label)
        ax.plot(*_column(rows, "eval_return"), color="k", ls=":", lw=1.5, label="deployed policy")
    else:
        ax.plot(*_column(rows, "eval_return"), marker=".", label="eval return")
        for key, _, label in sources:
            ax.plot(*_column(rows, key), marker=".", label=label)
    if baseline:
        ax.plot(*_column(baseline, "eval_return"), marker=".", ls="--", label="scratch SAC")
    ax.set_xlabel("frames")
    ax.set_ylabel("deterministic return")
    ax.legend()
    ax.set_title(title)
    if has_beta:
        if len(sources) > 1:
            for _, key, label in sources:
                axes[1].plot(*_column(rows, key), marker=".", label=label)
            axes[1].legend()
        else:
            axes[1].plot(*_column(rows, "beta"), marker=".", color="tab:purple")
        axes[1].set_xlabel("frames")
        axes[1].set_ylabel("beta_t (mean since the last eval)")
    if has_choice:
        plot_choice(rows, axes[-1])
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def plot_choice(rows: Rows, ax) -> None:
    """Who acted (the share of training frames since the last evaluation the source played),
    who was deployed (1: a source), and, where the rule keeps them, the lower bounds on each
    actor's fresh training returns it deployed by (`EvidenceChoice`, right axis)."""
    ax.plot(*_column(rows, "source_acted"), marker=".", color="tab:green", label="source acted")
    frames, deployed = _column(rows, "deployed_source")
    ax.step(frames, deployed, where="post", color="k", ls=":", label="source deployed")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("frames")
    ax.set_ylabel("share of frames / deployed")
    bounds = sorted({k for r in rows for k in r if k.startswith("lower_bound_")})
    if bounds:
        twin = ax.twinx()
        colours = {"target": "tab:blue", "source": "tab:orange"}  # the return panel's
        for key in bounds:
            actor = key.removeprefix("lower_bound_")
            twin.plot(*_column(rows, key), ls="--", color=colours.get(actor), label=actor)
        twin.set_ylabel("lower bound of fresh training returns")
        twin.legend(loc="lower right", fontsize=8)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("the actor choice")


def plot_seeds(runs: Sequence[tuple[int, Rows]], path: str | Path, title: str) -> Path:
    """Every seed's eval return and their mean (on the frames all of them reached)."""
    fig, ax = plt.subplots(figsize=(6, 3.6))
    curves = []
    for seed, rows in runs:
        frames, returns = _column(rows, "eval_return")
        ax.plot(frames, returns, alpha=0.4, label=f"seed {seed}")
        curves.append((frames, returns))
    common = min(len(f) for f, _ in curves)
    if common:
        mean = np.mean([r[:common] for _, r in curves], axis=0)
        ax.plot(curves[0][0][:common], mean, color="k", lw=2, label="mean")
    ax.set_xlabel("frames")
    ax.set_ylabel("deterministic return")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)
