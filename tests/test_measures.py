"""The four rho measures and tau on curves with answers worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aptrl_torchrl.analysis.measures import (
    NEVER,
    Curve,
    align,
    area_under_curve,
    rho,
    rho_curve,
    samples_to_asymptote,
    samples_to_threshold,
    summarize_seeds,
    tau,
    tau_curve,
)

STEP = Curve([0, 100, 200, 300], [0.0, 5.0, 10.0, 8.0])


def test_average_return_is_the_last_eval():
    assert rho("return", STEP) == 8.0


def test_area_under_curve_by_hand():
    # trapezoids 0.5*100*5 + 0.5*100*15 + 0.5*100*18 = 1900, over 300 frames
    assert area_under_curve(STEP) == pytest.approx(1900 / 300)
    assert area_under_curve(Curve([0, 10, 20], [0, 10, 10])) == pytest.approx(150 / 20)
    # without the frame-0 point: the area over [10, 20] only
    assert area_under_curve(Curve([0, 10, 20], [-90, 10, 20]).after(0)) == pytest.approx(15)


def test_samples_to_threshold_and_never():
    assert samples_to_threshold(STEP, 9.0) == 200
    assert samples_to_threshold(STEP, 5.0) == 100
    assert samples_to_threshold(STEP, 11.0) == NEVER
    assert rho("n_threshold", STEP, threshold=11.0) == math.inf


def test_samples_to_asymptote_by_hand():
    curve = Curve(np.arange(8) * 1000, [0, 50, 90, 100, 98, 102, 100, 100])
    # asymptote = mean(100, 98, 102, 100, 100) = 100; within 5%: first return >= 95
    assert samples_to_asymptote(curve, last_k=5, tolerance=0.05) == 3000
    assert samples_to_asymptote(curve, last_k=5, tolerance=0.0) == 3000
    falling = Curve([0, 1, 2], [-10.0, -20.0, -30.0])  # negative asymptote -25 +- 1.25
    assert samples_to_asymptote(falling, last_k=2) == 0


def test_rho_curve_uses_only_evals_up_to_t():
    np.testing.assert_array_equal(
        rho_curve("n_threshold", STEP, threshold=9.0), [NEVER, NEVER, 200, 200]
    )
    np.testing.assert_array_equal(rho_curve("return", STEP), STEP.returns)


def test_tau_sign():
    better = Curve(STEP.frames, STEP.returns + 3)
    assert tau("return", better, STEP) == pytest.approx(3.0)
    assert tau("auc", better, STEP) == pytest.approx(3.0)
    assert tau("n_threshold", better, STEP, threshold=8.0) == 100 - 200  # fewer samples: < 0
    assert tau("return", STEP, better) < 0


def test_tau_never_reached():
    flat = Curve(STEP.frames, np.zeros(4))
    assert tau("n_threshold", flat, STEP, threshold=9.0) == math.inf
    assert tau("n_threshold", STEP, flat, threshold=9.0) == -math.inf
    assert math.isnan(tau("n_threshold", flat, flat, threshold=9.0))


def test_curves_on_different_grids_are_aligned():
    a = Curve([0, 100, 200], [0, 10, 20])
    b = Curve([0, 50, 150, 250], [0, 0, 10, 20])
    a2, b2 = align(a, b)
    np.testing.assert_array_equal(a2.frames, [0, 50, 100, 150, 200])
    np.testing.assert_allclose(a2.returns, [0, 5, 10, 15, 20])
    np.testing.assert_allclose(b2.returns, [0, 0, 5, 10, 15])
    frames, values = tau_curve("return", a, b)
    np.testing.assert_allclose(values, [0, 5, 5, 5, 5])
    with pytest.raises(ValueError, match="do not overlap"):
        align(Curve([0, 1], [0, 0]), Curve([5, 6], [0, 0]))


def test_bad_curves_are_refused():
    with pytest.raises(ValueError, match="increasing"):
        Curve([0, 0], [1, 2])
    with pytest.raises(ValueError, match="finite"):
        Curve([0, 1], [1, float("nan")])
    with pytest.raises(ValueError, match="Unknown measure"):
        rho("median", STEP)
    with pytest.raises(ValueError, match="threshold"):
        rho("n_threshold", STEP)


def test_seed_summary():
    s = summarize_seeds([1.0, 2.0, 3.0, 100.0])
    assert s.mean == pytest.approx(26.5)
    assert s.iqm == pytest.approx(2.5)  # the middle two
    assert s.std == pytest.approx(np.std([1, 2, 3, 100], ddof=1))
    assert s.ci_low < s.mean < s.ci_high
    one = summarize_seeds([4.0])
    assert one.mean == 4.0 and one.std == 0.0 and math.isnan(one.ci_low)
    assert summarize_seeds([1.0, NEVER]).mean == math.inf


@pytest.mark.parametrize("n", [1, 2, 4, 5, 7, 10])
def test_interquartile_mean_is_scipys_trimmed_mean(n):
    from scipy import stats

    from aptrl_torchrl.analysis.measures import interquartile_mean

    x = np.random.default_rng(n).normal(size=n) * 100
    assert interquartile_mean(x) == pytest.approx(float(stats.trim_mean(x, 0.25)))
