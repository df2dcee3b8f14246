"""Transferability measures (paper Section `sec:analysis`, Table `table:transferability`).

An eval curve is a pair (frames, returns): deterministic eval returns at increasing frame
counts. Four evaluation measures rho summarise a curve up to its last point:

* ``"return"``: the average return G_t, the curve's last value (higher is better);
* ``"auc"``: the area under the reward curve Delta_t, a trapezoid integral over frames,
  divided by the frames covered so that it reads as a mean return (higher is better);
* ``"n_threshold"``: n_th, the first frame at which the return reaches a threshold
  (lower is better);
* ``"n_asymptote"``: n_inf, the first frame at which the return comes within `tolerance`
  (relative to the asymptote's magnitude, default 5%) of the asymptote, the mean of the last
  `last_k` evals (default 5); this reads "reached its final level", robust to one lucky eval.

A curve that never reaches the level returns ``NEVER`` (``inf``), never an error.
`rho_curve` evaluates a measure at every point t of a curve, using only evals up to t, and
`tau_curve` gives the relative transfer performance tau_t = rho_t(algorithm) - rho_t(base)
(Definition "Relative transfer performance"). Its sign follows the paper's definition: tau > 0
is better for "return" and "auc", tau < 0 (fewer samples) for the sample counts; where both
runs never reach the level, tau is NaN.

Curves sampled at different frames are aligned by linear interpolation of both onto the
union of their frame grids, restricted to the range both cover.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

NEVER = float("inf")
MEASURES = ("return", "auc", "n_threshold", "n_asymptote")
HIGHER_IS_BETTER = {"return": True, "auc": True, "n_threshold": False, "n_asymptote": False}


@dataclass(frozen=True)
class Curve:
    """Eval returns at increasing frame counts."""

    frames: np.ndarray
    returns: np.ndarray

    def __post_init__(self) -> None:
        frames = np.asarray(self.frames, dtype=float)
        returns = np.asarray(self.returns, dtype=float)
        if frames.ndim != 1 or frames.shape != returns.shape or len(frames) == 0:
            raise ValueError("frames and returns must be 1-d arrays of the same, non-zero length.")
        if np.any(np.diff(frames) <= 0):
            raise ValueError("frames must be strictly increasing.")
        if not np.all(np.isfinite(returns)):
            raise ValueError("returns must be finite (no NaN or inf).")
        object.__setattr__(self, "frames", frames)
        object.__setattr__(self, "returns", returns)

    def prefix(self, end: int) -> Curve:
        """The curve's first `end` points."""
        return Curve(self.frames[:end], self.returns[:end])

    def after(self, frame: float) -> Curve:
        """The curve's points past `frame` frames (at least one must be)."""
        keep = self.frames > frame
        return Curve(self.frames[keep], self.returns[keep])


def average_return(curve: Curve) -> float:
    """G_t: the return at the curve's last eval."""
    return float(curve.returns[-1])


def area_under_curve(curve: Curve) -> float:
    """Delta_t: trapezoid area under returns over frames, per frame covered (a mean return)."""
    if len(curve.frames) == 1:
        return float(curve.returns[0])
    span = curve.frames[-1] - curve.frames[0]
    return float(np.trapezoid(curve.returns, curve.frames) / span)


def samples_to_threshold(curve: Curve, threshold: float) -> float:
    """n_th: the first frame whose return is >= threshold; NEVER if none is."""
    hits = np.flatnonzero(curve.returns >= threshold)
    return float(curve.frames[hits[0]]) if len(hits) else NEVER


def asymptote(curve: Curve, last_k: int = 5) -> float:
    """The mean of the last `last_k` evals."""
    return float(np.mean(curve.returns[-last_k:]))


def samples_to_asymptote(curve: Curve, last_k: int = 5, tolerance: float = 0.05) -> float:
    """n_inf: the first frame within `tolerance` * |asymptote| below the asymptote, or above."""
    level = asymptote(curve, last_k)
    return samples_to_threshold(curve, level - tolerance * abs(level))


def rho(
    measure: str,
    curve: Curve,
    threshold: float | None = None,
    last_k: int = 5,
    tolerance: float = 0.05,
) -> float:
    """One of the four measures on a whole curve (`threshold` is needed for n_threshold)."""
    if measure == "return":
        return average_return(curve)
    if measure == "auc":
        return area_under_curve(curve)
    if measure == "n_threshold":
        if threshold is None:
            raise ValueError("n_threshold needs a threshold.")
        return samples_to_threshold(curve, threshold)
    if measure == "n_asymptote":
        return samples_to_asymptote(curve, last_k, tolerance)
    raise ValueError(f"Unknown measure {measure!r}; choose one of {MEASURES}.")


def rho_curve(measure: str, curve: Curve, **options) -> np.ndarray:
    """rho_t at every eval t, each from the evals up to t."""
    return np.array(
        [rho(measure, curve.prefix(t + 1), **options) for t in range(len(curve.frames))]
    )


def align(a: Curve, b: Curve) -> tuple[Curve, Curve]:
    """Both curves, linearly interpolated onto the union of their grids where both are defined."""
    start, end = max(a.frames[0], b.frames[0]), min(a.frames[-1], b.frames[-1])
    if start > end:
        raise ValueError(
            f"The curves do not overlap: frames [{a.frames[0]}, {a.frames[-1]}] and "
            f"[{b.frames[0]}, {b.frames[-1]}]."
        )
    grid = np.union1d(a.frames, b.frames)
    grid = grid[(grid >= start) & (grid <= end)]
    return (
        Curve(grid, np.interp(grid, a.frames, a.returns)),
        Curve(grid, np.interp(grid, b.frames, b.returns)),
    )


def tau_curve(
    measure: str, algorithm: Curve, base: Curve, **options
) -> tuple[np.ndarray, np.ndarray]:
    """(frames, tau_t): tau_t = rho_t(algorithm) - rho_t(base) on the aligned grid."""
    algorithm, base = align(algorithm, base)
    rho_a, rho_b = rho_curve(measure, algorithm, **options), rho_curve(measure, base, **options)
    with np.errstate(invalid="ignore"):
        tau = rho_a - rho_b  # inf - inf is NaN: neither run reached the level
    return algorithm.frames, tau


def tau(measure: str, algorithm: Curve, base: Curve, **options) -> float:
    """tau at the last frame both curves cover."""
    return float(tau_curve(measure, algorithm, base, **options)[1][-1])


@dataclass(frozen=True)
class SeedSummary:
    """Mean, std, bootstrap 95% confidence interval and interquartile mean across seeds."""

    mean: float
    std: float
    ci_low: float
    ci_high: float
    iqm: float
    n: int


def interquartile_mean(x: np.ndarray) -> float:
    """The mean of the middle half: int(n / 4) values cut from each end of the sorted values,
    as `scipy.stats.trim_mean(x, 0.25)`."""
    cut = int(0.25 * x.size)
    return float(np.sort(x)[cut : x.size - cut].mean())


def summarize_seeds(values: Sequence[float], seed: int = 0, resamples: int = 2000) -> SeedSummary:
    """Across-seed statistics; the CI is scipy's percentile bootstrap (NaN for one seed).

    Non-finite values (a run that never reached a level) are kept: the mean is then inf or
    NaN, which is the honest answer.
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("No values to summarise.")
    with np.errstate(invalid="ignore"):  # inf - inf in the std of never-reached levels
        std = float(x.std(ddof=1)) if x.size > 1 else 0.0
    low = high = float("nan")
    if x.size > 1 and np.all(np.isfinite(x)) and std > 0:
        from scipy import stats  # here: scipy.stats costs every script a second to import

        ci = stats.bootstrap(
            (x,),
            np.mean,
            confidence_level=0.95,
            n_resamples=resamples,
            method="percentile",
            random_state=np.random.default_rng(seed),
        ).confidence_interval
        low, high = float(ci.low), float(ci.high)
    elif x.size > 1 and np.all(np.isfinite(x)):
        low = high = float(x.mean())
    iqm = interquartile_mean(x) if np.all(np.isfinite(x)) else float(np.mean(x))
    return SeedSummary(float(np.mean(x)), std, low, high, iqm, int(x.size))
