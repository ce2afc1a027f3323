import math

import numpy as np
import pytest

from airdata_estimator.above_noise import FACTOR, AboveNoise
from airdata_estimator.settings import SettingsError, load_settings


def _run(truth_sigma, noise_sigma, n=12000, seed=3, tau=60.0, dt=0.1):
    """An estimate = truth + independent noise, each white Gaussian (fixed seed), fed with the
    noise's standard deviation as its std; the detector and the estimate's RMSE against zero's."""
    rng = np.random.default_rng(seed)
    truth = truth_sigma * rng.standard_normal(n)
    est = truth + noise_sigma * rng.standard_normal(n)
    det = AboveNoise(tau, dt)
    for v in est:
        det.update(float(v), noise_sigma)
    return det, float(np.sqrt(np.mean((est - truth) ** 2))), float(np.sqrt(np.mean(truth ** 2)))


@pytest.mark.parametrize("truth_sigma, up", [(0.5, True), (0.25, True), (0.15, False), (0.02, False)])
def test_up_exactly_where_the_estimate_beats_zero(truth_sigma, up):
    """Noise 0.2: the mean square of the estimate is truth^2 + 0.04, over the variance 0.04
    (module docstring): 7.25, 2.56, 1.56, 1.01 for a truth of 0.5, 0.25, 0.15, 0.02; up above 2,
    which is where the estimate's error (0.2) is below the truth's RMS (zero's error)."""
    det, rmse, zero = _run(truth_sigma, 0.2)
    expected = (truth_sigma ** 2 + 0.04) / 0.04
    assert det.ratio == pytest.approx(expected, rel=0.12)  # the 60-s mean of 600 samples: 6 % sd
    assert det.up is up
    assert (rmse < zero) is up


def test_nothing_before_tau_seconds_then_the_plain_mean():
    """Up only once tau / dt updates are in, and during them a plain mean (each counts the
    same: one large value at the start is not forgotten at once); non-finite updates skipped."""
    det = AboveNoise(tau=1.0, dt=0.1)
    assert math.isnan(det.ratio) and not det.up
    det.update(3.0, 1.0)  # 9 against 1
    for _ in range(8):
        det.update(0.0, 1.0)
        det.update(math.nan, 1.0)
        det.update(1.0, math.inf)
    assert det.ratio == pytest.approx(1.0) and not det.up  # 9 updates: a plain mean of 9 / 9
    det.update(2.0, 1.0)  # the tenth: (9 + 4) / 10 = 1.3
    assert det.ratio == pytest.approx(1.3) and not det.up
    det.update(10.0, 1.0)  # first order from here: weight dt / tau = 0.1
    assert det.ratio == pytest.approx(1.3 + 0.1 * (100.0 - 1.3)) and det.ratio > FACTOR and det.up
    det.reset()
    assert math.isnan(det.ratio) and not det.up
    with pytest.raises(ValueError):
        AboveNoise(tau=0.0, dt=0.1)


def test_the_setting():
    assert load_settings("default").wind_d_valid_tau == 60.0 == load_settings("real").wind_d_valid_tau
    assert load_settings("default", wind_d_valid_tau=0.0).wind_d_valid_tau == 0.0
    with pytest.raises(SettingsError, match="wind_d_valid_tau"):
        load_settings("default", wind_d_valid_tau=-1.0)
