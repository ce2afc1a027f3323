"""K*C_Lalpha's width from alpha's excitation (slope_excitation.py): analytic cases."""
import math

import numpy as np
import pytest

from airdata_estimator.slope_excitation import AlphaExcitation, slope_std


def test_the_ratio_is_the_stated_error_over_alphas_spread():
    """alpha alternating a0 +- 0.02 rad (standard deviation 0.02) with a stated 0.01 rad: r = 0.5;
    the same with a stated error growing from 0.005 to 0.015 rad takes its rms."""
    ex = AlphaExcitation()
    for k in range(200):
        ex.update(0.03 + (0.02 if k % 2 else -0.02), 0.01)
    assert ex.mean == pytest.approx(0.03, abs=1e-12)
    assert ex.ratio == pytest.approx(0.5, rel=1e-9)
    ex.reset()
    stds = np.linspace(0.005, 0.015, 100)
    rng = np.random.default_rng(3)
    alphas = rng.normal(0.05, 0.01, 100)
    for a, s in zip(alphas, stds):
        ex.update(float(a), float(s))
    assert ex.ratio == pytest.approx(math.sqrt(np.mean(stds ** 2)) / np.std(alphas), rel=1e-9)
    ex.update(math.nan, 0.01)  # skipped
    ex.update(0.05, math.inf)
    assert ex.ratio == pytest.approx(math.sqrt(np.mean(stds ** 2)) / np.std(alphas), rel=1e-9)


def test_nothing_learnt_is_nothing_known():
    """Before any update the ratio is NaN and the width 0 (nothing to say yet); a constant alpha
    has not excited the slope at all: r infinite and the width the whole scale S."""
    ex = AlphaExcitation()
    assert math.isnan(ex.ratio) and math.isnan(ex.mean)
    assert slope_std(0.015, 0.5, ex.mean, ex.ratio, 0.4, 0.05) == 0.0
    for _ in range(50):
        ex.update(0.04, 0.01)
    assert ex.ratio == math.inf
    # S = max(0.5, (0.015 + 0.5 * 0.04) / 0.05 = 0.7)
    assert slope_std(0.015, 0.5, ex.mean, ex.ratio, 0.4, 0.05) == pytest.approx(0.7, rel=1e-12)


def test_the_width_scales_with_the_larger_of_the_slope_and_a_typical_one():
    """S min(1, k r): S is |K*C_Lalpha| where that is the larger, else the slope of the line
    through the operating point with zero lift lift_angle below it; k = 0 is off."""
    # operating point K*C_L = 0.01 + 2.0 * 0.02 = 0.05; / 0.05 rad = 1.0 < 2.0
    assert slope_std(0.01, 2.0, 0.02, 0.5, 0.4, 0.05) == pytest.approx(2.0 * 0.4 * 0.5, rel=1e-12)
    # a collapsed slope (the lift in K*C_L0): 0.03 + 0.01 * 0.03 = 0.0303; / 0.05 = 0.606
    assert slope_std(0.03, 0.01, 0.03, 0.5, 0.4, 0.05) == pytest.approx(0.606 * 0.2, rel=1e-12)
    assert slope_std(0.03, 0.01, 0.03, 10.0, 0.4, 0.05) == pytest.approx(0.606, rel=1e-12)  # capped at S
    assert slope_std(0.03, 0.5, 0.03, 0.5, 0.0, 0.05) == 0.0
