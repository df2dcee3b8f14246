"""tau_t of a run against a baseline run, from the two runs' eval rows (paper Section 4.1).

tau_t = rho_t(run) - rho_t(baseline) for the four measures of `measures`, computed at the
run's last evaluation; the baseline's return at that frame is interpolated from its rows.
Pure functions of `metrics.csv` rows: the `Driver` (a scratch-SAC sibling run), the torchrl
`RelativeTransferHook` and the analysis scripts all call `relative_transfer_row`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .measures import MEASURES, Curve, tau


@dataclass(frozen=True)
class TauOptions:
    """n_threshold's return threshold (None: not computed), n_asymptote's last k evals and
    relative tolerance."""

    threshold: float | None = None
    last_k: int = 5
    tolerance: float = 0.05

    def __post_init__(self) -> None:
        if self.last_k < 1:
            raise ValueError(f"last_k must be >= 1, got {self.last_k}.")
        if not 0 <= self.tolerance < 1:
            raise ValueError(f"tolerance must be in [0, 1), got {self.tolerance}.")


DEFAULT_TAU = TauOptions()


def curve_of(rows: list[dict[str, float]]) -> Curve:
    return Curve([r["frames"] for r in rows], [r["eval_return"] for r in rows])


def return_at(rows: list[dict[str, float]], frames: float) -> float:
    """The eval return at `frames`, linearly interpolated (NaN outside the rows' range)."""
    curve = curve_of(rows)
    if frames < curve.frames[0] or frames > curve.frames[-1]:
        return math.nan
    return float(np.interp(frames, curve.frames, curve.returns))


def relative_transfer_row(
    rows: list[dict[str, float]],
    baseline_rows: list[dict[str, float]],
    options: TauOptions = DEFAULT_TAU,
) -> dict[str, float]:
    """frames, the baseline's return there and tau_<measure> at the last of `rows`.

    A measure that cannot be computed yet (no overlap with the baseline, no threshold) is NaN.
    """
    frames = rows[-1]["frames"]
    row = {"frames": frames, "baseline_return": return_at(baseline_rows, frames)}
    run, base = curve_of(rows), curve_of(baseline_rows)
    kwargs = asdict(options)
    for measure in MEASURES:
        if measure == "n_threshold" and options.threshold is None:
            row[f"tau_{measure}"] = math.nan
            continue
        try:
            row[f"tau_{measure}"] = tau(measure, run, base, **kwargs)
        except ValueError:  # no overlap yet (a reference run starting later)
            row[f"tau_{measure}"] = math.nan
    return row
