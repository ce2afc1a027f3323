import math

import numpy as np
import pytest

from airdata_estimator.samples import Estimate, SolverInfo
from airdata_estimator.settings import SettingsError, load_settings
from airdata_estimator.turbulence_meter import MeasuredW6


def _estimate(w_t, valid=True):
    return Estimate(0.0, np.array([0.0, 0.0, w_t]), np.zeros(6), np.eye(9), 18.0, 0.03, 0.03, 0.0, valid,
                    SolverInfo("mhe", True, "ok", 1, 0.0, 0.0))


def test_settings_w6_measured_falls_back_to_auto_and_is_floored():
    s = load_settings("default", turbulence_w6="measured")
    wind = (3.0, 4.0, 0.0)
    assert s.w6(wind) == pytest.approx(5.0)  # no measurement yet: auto's |steady wind|
    assert s.w6(wind, 2.5) == pytest.approx(2.5)
    assert s.w6(wind, 0.3) == pytest.approx(s.turbulence_w6_min)
    assert load_settings("default").w6(wind, 2.5) == pytest.approx(5.0)  # auto ignores it
    assert load_settings("default", turbulence_w6="7").w6(wind, 2.5) == pytest.approx(7.0)
    with pytest.raises(SettingsError, match="auto, measured, capped or"):
        load_settings("default", turbulence_w6="gusty")
    with pytest.raises(SettingsError, match="turbulence_w6_tau"):
        load_settings("default", turbulence_w6="measured", turbulence_w6_tau=0.0)


def test_measured_w6_is_ten_times_the_vertical_turbulence_rms():
    """eq. 12 inverted: sigma_w = 0.1 W6. From a start of 10 m/s, 20 min of w_t with an RMS of
    0.3 m/s (a first-order Gauss-Markov process, 2-s time constant, fixed seed) give W6 = 3
    to the sampling error of the 60-s mean; invalid estimates do not count."""
    meter = MeasuredW6(tau=60.0, dt=0.1)
    meter.update(_estimate(5.0, valid=False), start_w6=10.0)
    assert meter.value is None
    rng = np.random.default_rng(7)
    a = math.exp(-0.1 / 2.0)
    w = 0.0
    meter.update(_estimate(w), start_w6=10.0)
    assert meter.value == pytest.approx(10.0, rel=1e-2)  # the start
    values = []
    for _ in range(12000):
        w = a * w + 0.3 * math.sqrt(1.0 - a * a) * rng.normal()
        meter.update(_estimate(w), start_w6=10.0)
        meter.update(_estimate(99.0, valid=False), start_w6=10.0)
        values.append(meter.value)
    assert np.mean(values[3000:]) == pytest.approx(3.0, rel=0.1)
    assert values[-1] == pytest.approx(3.0, rel=0.35)


def test_one_wild_solve_moves_the_measured_w6_by_little():
    """Each tick's w_t^2 counts up to CLIP^2 (9) times the mean square: 50 ticks (5 s, the
    divergence check's time) of a diverging solve's w_t = 500 m/s from a W6 of 6 m/s raise it
    to 6 (1 + 8/600)^25 = 8.4 m/s, not to hundreds (unclipped: 6.2 -> 397 m/s in one
    realistic flight, seed 416); a steady 1-sigma w_t leaves it where it is."""
    meter = MeasuredW6(tau=60.0, dt=0.1)
    meter.update(_estimate(0.6), start_w6=6.0)
    start = meter.value
    for _ in range(50):
        meter.update(_estimate(500.0), start_w6=6.0)
    assert meter.value == pytest.approx(start * (1.0 + 8.0 / 600.0) ** 25, rel=1e-9)
    assert 8.0 < meter.value < 8.8
    steady = MeasuredW6(tau=60.0, dt=0.1)
    for _ in range(100):
        steady.update(_estimate(0.6), start_w6=6.0)
    assert steady.value == pytest.approx(6.0, rel=1e-9)


def test_settings_w6_capped_only_lowers_auto():
    """capped: auto's |steady wind|, at most turbulence_w6_margin (1.5) times the measured W6,
    floored; never above auto; auto's value while there is no measurement."""
    s = load_settings("default", turbulence_w6="capped")
    wind = (6.0, 8.0, 0.0)  # auto: 10 m/s
    assert s.w6(wind) == pytest.approx(10.0)
    assert s.w6(wind, 2.0) == pytest.approx(3.0)  # 1.5 x 2
    assert s.w6(wind, 9.0) == pytest.approx(10.0)  # turbulence stronger than the wind: auto's
    assert s.w6(wind, 0.1) == pytest.approx(s.turbulence_w6_min)
    assert s.replace(turbulence_w6_margin=2.0).w6(wind, 2.0) == pytest.approx(4.0)
    with pytest.raises(SettingsError, match="turbulence_w6_margin"):
        load_settings("default", turbulence_w6="capped", turbulence_w6_margin=0.9)


def test_capped_meter_starts_from_the_data_after_a_plain_mean_over_tau():
    """from_data: no value for the first tau seconds of valid estimates (600 ticks at 10 Hz),
    then the plain mean square of those ticks (here w_t alternating +-0.4 m/s after one 0: W6 about 4,
    whatever start_w6 says, and a first w_t of 0, the prior's, does not clip the rest), first
    order over tau after; invalid estimates do not count."""
    meter = MeasuredW6(tau=60.0, dt=0.1, from_data=True)
    meter.update(_estimate(0.0), start_w6=1.0)
    for k in range(598):
        meter.update(_estimate(0.4 if k % 2 else -0.4), start_w6=1.0)
        meter.update(_estimate(50.0, valid=False), start_w6=1.0)
        assert meter.value is None
    meter.update(_estimate(0.4), start_w6=1.0)
    mean_square = 0.16 * 599 / 600
    assert meter.value == pytest.approx(10.0 * math.sqrt(mean_square), rel=1e-12)
    meter.update(_estimate(0.0), start_w6=1.0)  # first order now: 1/600 of the way to 0
    assert meter.value == pytest.approx(10.0 * math.sqrt(mean_square * (1.0 - 1.0 / 600.0)), rel=1e-12)
