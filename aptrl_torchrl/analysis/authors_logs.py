"""The authors' own APT-RL against SAC logs beside ours: the mean deterministic eval return of
APT-RL minus scratch SAC over a window of frames, target by target.

Their values come from the public logs of the authors' code (one seed per algorithm and target,
their settings: their own HalfCheetah source, 10k random warm-up frames, lr 1e-3, fixed alpha
0.2, 10 eval episodes every 1000 frames). Ours are differences of seed means with a bootstrap
CI, over the evaluations inside the same window.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from aptrl_torchrl.analysis.experiment_results import ExperimentResults
from aptrl_torchrl.analysis.statistics import Estimate, difference_band

Window = tuple[int, int]
# target: {(first frame, last frame): their APT minus SAC mean eval return}
AUTHORS_APT_MINUS_SAC: dict[str, dict[Window, float]] = {
    "halfcheetah/damping/T1": {(10_000, 20_000): -397, (10_000, 30_000): -385,
                               (10_000, 50_000): 219, (10_000, 100_000): 252},
    "halfcheetah/damping/T2": {(10_000, 20_000): 13, (10_000, 30_000): 410,
                               (10_000, 50_000): 343, (10_000, 100_000): 159},
    "halfcheetah/damping/T3": {(10_000, 20_000): 141, (10_000, 30_000): 285,
                               (10_000, 50_000): 100, (10_000, 100_000): 135},
    "halfcheetah/damping/T4": {(10_000, 20_000): -124, (10_000, 30_000): -48,
                               (10_000, 50_000): 27, (10_000, 100_000): 176},
}  # fmt: skip
WINDOWS: tuple[Window, ...] = ((10_000, 30_000), (10_000, 100_000))  # the two
AUTHORS_SETTING = (
    "their own source, their code's settings (`preset=authors`: lr 1e-3, a fixed alpha 0.2) "
    "with a 10k-frame random warm-up, one seed, 10 eval episodes every 1000 frames"
)


def window_means(
    results: ExperimentResults, task: str, algorithm: str, window: Window
) -> np.ndarray | None:
    """Each seed's mean eval return over the evaluations in `window` (both ends included);
    None when the cell's runs do not reach the window's end."""
    if algorithm not in results.algorithms(task):
        return None
    frames, returns = results.curve_matrix(task, algorithm)
    inside = (frames >= window[0]) & (frames <= window[1])
    if frames.size == 0 or frames.max() < window[1] or not inside.any():
        return None
    return returns[:, inside].mean(axis=1)


def window_gap(
    results: ExperimentResults, task: str, algorithm: str, window: Window, base: str = "sac"
) -> Estimate | None:
    """mean over seeds of `algorithm`'s window mean minus `base`'s, with its 95% CI."""
    ours, theirs = (window_means(results, task, a, window) for a in (algorithm, base))
    if ours is None or theirs is None:
        return None
    mean, low, high = difference_band(ours[:, None], theirs[:, None])
    return Estimate(float(mean[0]), float(low[0]), float(high[0]))


def _agreement(ours: Estimate, theirs: float) -> str:
    """Whether our CI is on the side of 0 where their single value is."""
    if ours.low <= 0 <= ours.high:
        return "ours: no sign"
    return "same sign" if (ours.point > 0) == (theirs > 0) else "opposite sign"


def authors_log_section(
    results: ExperimentResults,
    algorithms: Sequence[str] = ("apt", "apt_authors"),
    windows: Sequence[Window] = WINDOWS,
) -> list[str]:
    """A markdown table of ours against the authors' log, for the targets and windows both
    have (empty when none)."""
    rows = []
    for task in results.tasks:
        config_task = results.runs[results.runs.task == task].config_task.iloc[0]
        logged = AUTHORS_APT_MINUS_SAC.get(config_task, {})
        for window in windows:
            if window not in logged:
                continue
            gaps = [window_gap(results, task, a, window) for a in algorithms]
            if all(g is None for g in gaps):
                continue
            theirs = logged[window]
            cells = ["–" if g is None else f"{g.format()} ({_agreement(g, theirs)})" for g in gaps]
            span = f"{window[0] // 1000}k-{window[1] // 1000}k"
            rows.append(f"| {task} | {span} | " + " | ".join(cells) + f" | {theirs:+.0f} |")
    if not rows:
        return []
    header = " | ".join(f"ours: {a} - sac [95% CI]" for a in algorithms)
    return [
        "## Against the authors' own logs",
        "",
        "Mean deterministic eval return over the evaluations inside each window of frames, "
        "APT-RL minus scratch SAC: ours as the difference of the seed means with its 95% CI, "
        f"theirs from their public logs ({AUTHORS_SETTING}). *Same sign*: our CI lies on the "
        "side of 0 where their value is.",
        "",
        f"| target | frames | {header} | authors' log |",
        "|---|---|" + "---|" * len(algorithms) + "---|",
        *rows,
        "",
        "Where the two differ, the settings differ too: their source policy is not ours, their "
        "warm-up is 10k random frames (ours: 2k, of which `apt` acts with the source for 1000), "
        "and one seed of theirs carries the noise our seeds average out.",
        "",
    ]
