"""Across-seed statistics for experiment reports, through rliable (Agarwal et al. 2021).

Scores are arrays of shape (runs, tasks) (final returns, AUCs) or (runs, tasks, points)
(learning curves). Every interval is rliable's stratified bootstrap (runs resampled within
each task, tasks kept) with percentile intervals; `CI_METHOD` says so in a report's words.
With 5 runs a percentile bootstrap is still narrow (it under-covers); fewer than 5 is refused
by the report, not here.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
from rliable import library, metrics

# bootstrap resamples of every interval; APTRL_BOOTSTRAP_REPS overrides it (the tests use 200)
REPS = int(os.environ.get("APTRL_BOOTSTRAP_REPS", "2000"))


def ci_method(reps: int = REPS) -> str:
    return f"95% stratified percentile bootstrap CI (rliable, {reps} resamples over seeds)"


@dataclass(frozen=True)
class Estimate:
    """A point estimate and its 95% CI."""

    point: float
    low: float
    high: float

    def format(self, digits: int = 0) -> str:
        return f"{self.point:.{digits}f} [{self.low:.{digits}f}, {self.high:.{digits}f}]"


AGGREGATES: Mapping[str, Callable[[np.ndarray], float]] = {
    "IQM": metrics.aggregate_iqm,
    "mean": metrics.aggregate_mean,
    "median": metrics.aggregate_median,
}


@contextmanager
def _seeded(seed: int) -> Iterator[None]:
    """numpy's global generator seeded with `seed` inside, as it was outside. rliable 1.2's
    bootstraps draw their indices from it (`np.random.choice`) and ignore `random_state`, so
    without this an interval would depend on whatever drew before it."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def _each_alone(
    scores: Mapping[str, object],
    estimate: Callable[[dict], tuple[dict, dict]],
    seed: int,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """`estimate` (an rliable call on a {key: scores} dict, returning two dicts by key) for
    each key on its own, drawn from `seed`: one algorithm's interval does not change when
    another is added."""
    first, second = {}, {}
    for key, value in scores.items():
        with _seeded(seed):
            a, b = estimate({key: value})
        first[key], second[key] = a[key], b[key]
    return first, second


def _interval_estimates(
    scores: Mapping[str, object], function: Callable, reps: int, seed: int
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """rliable's point estimates and percentile intervals, each key's on its own."""
    return _each_alone(
        scores, lambda one: library.get_interval_estimates(one, function, reps=reps), seed
    )


def aggregate_estimates(
    scores: Mapping[str, np.ndarray],
    aggregate: str = "IQM",
    reps: int = REPS,
    seed: int = 0,
) -> dict[str, Estimate]:
    """`aggregate` (IQM, mean or median over all runs and tasks) of each algorithm's
    (runs, tasks) scores, with its CI."""
    function = AGGREGATES[aggregate]
    points, intervals = _interval_estimates(
        {k: np.asarray(v, dtype=float) for k, v in scores.items()},
        lambda x: np.array([function(x)]),
        reps,
        seed,
    )
    return {k: Estimate(float(points[k][0]), *map(float, intervals[k][:, 0])) for k in scores}


def curve_bands(
    curves: Mapping[str, np.ndarray], reps: int = REPS, seed: int = 0
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Mean over runs (and tasks) at each point of (runs, tasks, points) curves: (mean, low,
    high) arrays of the points' length."""
    points, intervals = _interval_estimates(
        {k: np.asarray(v, dtype=float) for k, v in curves.items()},
        lambda x: x.mean(axis=(0, 1)),
        reps,
        seed,
    )
    return {k: (points[k], intervals[k][0], intervals[k][1]) for k in curves}


def contrast_band(
    groups: Sequence[np.ndarray], signs: Sequence[float], reps: int = REPS, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sum_k signs[k] * mean(groups[k]) over the runs (axis 0) of each group, with a
    percentile-bootstrap 95% CI that resamples every group's runs independently."""
    groups = [np.asarray(g, dtype=float) for g in groups]
    rng = np.random.default_rng(seed)

    def contrast(samples: list[np.ndarray]) -> np.ndarray:
        return sum(sign * g.mean(0) for sign, g in zip(signs, samples, strict=True))

    resampled = np.stack(
        [contrast([g[rng.integers(0, len(g), len(g))] for g in groups]) for _ in range(reps)]
    )
    low, high = np.percentile(resampled, [2.5, 97.5], axis=0)
    return contrast(groups), low, high


def difference_band(
    algorithm: np.ndarray, base: np.ndarray, reps: int = REPS, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The difference of the means of two sets of (runs, points) curves at each point (tau_t
    of the return when `base` is scratch SAC): the seeds of both resampled independently."""
    return contrast_band([algorithm, base], [1.0, -1.0], reps, seed)


def improvement_probability(
    x: np.ndarray, y: np.ndarray, reps: int = REPS, seed: int = 0
) -> Estimate:
    """P(X > Y): the probability that a run of algorithm X beats a run of Y on a task
    (ties count half), averaged over tasks; x and y are (runs, tasks)."""
    points, intervals = _interval_estimates(
        {"xy": [np.asarray(x, dtype=float), np.asarray(y, dtype=float)]},
        lambda a, b: np.array([metrics.probability_of_improvement(a, b)]),
        reps,
        seed,
    )
    return Estimate(float(points["xy"][0]), *map(float, intervals["xy"][:, 0]))


def performance_profiles(
    scores: Mapping[str, np.ndarray],
    thresholds: Sequence[float],
    reps: int = REPS,
    seed: int = 0,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The fraction of runs whose score exceeds each threshold, with CIs (rliable), each
    algorithm's drawn on its own from `seed`."""
    return _each_alone(
        {k: np.asarray(v, dtype=float) for k, v in scores.items()},
        lambda one: library.create_performance_profile(one, np.asarray(thresholds), reps=reps),
        seed,
    )
