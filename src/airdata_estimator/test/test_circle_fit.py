"""The circle fit and the cross-check it gives (circle_fit.py, air_data.with_cross_check)."""
import math

import numpy as np
import pytest

from airdata_estimator.air_data import AirDataEstimator, with_cross_check
from airdata_estimator.circle_fit import CircleFit, CircleFitResult, disagreement_covariance, pull_toward_fit
from airdata_estimator.samples import Estimate, Sample, SolverInfo, rotation_nb
from airdata_estimator.settings import SettingsError, load_settings

GAMMA, C, WIND = 1.13, 0.05, np.array([-3.0, 7.0])  # the truth of the synthetic circle (NED wind, m/s)
OK = SolverInfo("test", True, "ok", 1, 0.0, 0.0)


def _circle_samples(duration, turn_rate=2 * math.pi / 80.0, dt=0.1, roll=0.35, noise=0.0, seed=0):
    """Samples of a steady banked circle in a steady wind, exactly the fit's model: the
    air-relative velocity in body axes is (gamma r, 0, c r), the ground velocity that plus
    the wind; pitot r 17 m/s."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(int(round(duration / dt))):
        t = k * dt
        euler = (roll, 0.04, math.remainder(turn_rate * t, 2 * math.pi))
        R = rotation_nb(*euler)
        r = 17.0 + 0.5 * math.sin(0.3 * t)  # the airspeed varies a little: gamma and the wind are apart
        v_ned = R.T @ np.array([GAMMA * r, 0.0, C * r]) + np.array([*WIND, 0.0]) + noise * rng.standard_normal(3)
        out.append(Sample(t, -9.81, 0.0, tuple(v_ned), euler, r, 100.0))
    return out


def test_a_full_circle_recovers_gamma_c_and_the_wind_exactly():
    fit = CircleFit(span=90.0, dt=0.1)
    for s in _circle_samples(100.0):
        fit.add(s)
    res = fit.fit()
    assert res is not None and res.t == pytest.approx(99.9)
    assert res.gamma == pytest.approx(GAMMA, abs=1e-9) and res.c == pytest.approx(C, abs=1e-9)
    np.testing.assert_allclose(res.wind_ne, WIND, atol=1e-9)
    assert res.rms < 1e-9


def test_noise_gives_a_small_error_and_half_a_circle_gives_none():
    fit = CircleFit(span=90.0, dt=0.1)
    for s in _circle_samples(45.0):  # 45 s of an 80 s circle: heading spans 200 deg
        fit.add(s)
    assert fit.fit() is None
    noisy = CircleFit(span=90.0, dt=0.1)
    for s in _circle_samples(100.0, noise=0.5, seed=3):
        noisy.add(s)
    res = noisy.fit()
    assert res is not None and np.linalg.norm(res.wind_ne - WIND) < 0.1 and abs(res.gamma - GAMMA) < 0.01
    assert res.rms == pytest.approx(0.5, rel=0.1)  # the residual is the noise


def test_samples_without_a_reading_are_left_out_and_too_few_give_none():
    fit = CircleFit(span=90.0, dt=0.1)
    for i, s in enumerate(_circle_samples(100.0)):
        fit.add(s if i % 5 else Sample(s.t, s.fz, s.q, s.v_ned, s.euler, math.nan, s.h))  # 20 % missing
    assert fit.fit() is None  # below the 90 % share of the span
    fit = CircleFit(span=90.0, dt=0.1)
    for i, s in enumerate(_circle_samples(100.0)):
        fit.add(s if i % 20 else Sample(s.t, s.fz, s.q, s.v_ned, s.euler, math.nan, s.h))  # 5 % missing
    res = fit.fit()
    assert res is not None and res.gamma == pytest.approx(GAMMA, abs=1e-9)


def test_disagreement_covariance_is_the_excess_along_the_difference():
    assert not disagreement_covariance(np.array([0.6, 0.8]), 1.0).any()  # |d| = 1: explained by the fit
    d = np.array([3.0, 4.0])  # |d| = 5
    extra = disagreement_covariance(d, 1.0)
    np.testing.assert_allclose(extra, 24.0 / 25.0 * np.outer(d, d))
    assert extra @ np.array([4.0, -3.0]) == pytest.approx(np.zeros(2))  # nothing across d
    assert float(np.array([0.6, 0.8]) @ extra @ np.array([0.6, 0.8])) == pytest.approx(24.0)  # 25 - 1


def _estimate(wind_ne, valid=True):
    p = np.array([*wind_ne, 0.0, 0.0118, 0.549, 1.1])
    return Estimate(10.0, np.zeros(3), p, np.diag([1e-2] * 6 + [1e-8, 1e-6, 1e-6]), 18.0, 0.03, 0.03, 0.0, valid, OK)


def test_with_cross_check_widens_only_the_steady_wind_and_leaves_the_estimate():
    e = _estimate((0.0, 5.0))
    assert with_cross_check(e, None, 1.0) is e
    assert with_cross_check(e, np.array([0.5, 5.0]), 1.0) is e  # within the fit's error
    assert with_cross_check(_estimate((0.0, 5.0), valid=False), np.array([4.0, 5.0]), 1.0).cov[3, 3] == 1e-2
    out = with_cross_check(e, np.array([3.0, 5.0]), 1.0)  # 3 m/s north of the estimate
    np.testing.assert_array_equal(out.p, e.p)
    assert out.cov[3, 3] == pytest.approx(1e-2 + 8.0) and out.cov[4, 4] == pytest.approx(1e-2)
    diff = out.cov - e.cov
    diff[3, 3] = 0.0
    assert not diff.any()


def test_the_estimator_publishes_the_same_estimates_with_wider_stds_where_they_disagree():
    """On the synthetic circle the MHE starts with no wind; with the cross-check its airspeed
    and steady-wind standard deviations are at least as large on every tick and its estimates
    the same; off (span 0), nothing at all changes."""
    samples = _circle_samples(130.0)
    off = AirDataEstimator("ekf", load_settings("default", cross_check_span=0.0))
    # the monitor's factor at 1: with it the pitot monitor would decide differently, and so
    # would the estimator (tested in test_air_data.py)
    on = AirDataEstimator("ekf", load_settings("default", cross_check_span=90.0, cross_check_fault_factor=1.0))
    assert off.circle is None
    wider = 0
    for s in samples:
        a, b = off.step(s), on.step(s)
        np.testing.assert_array_equal(a.estimate.p, b.estimate.p)
        assert b.airspeed_std >= a.airspeed_std - 1e-12
        assert b.estimate.p_std[0] >= a.estimate.p_std[0] - 1e-12
        wider += b.estimate.p_std[0] > a.estimate.p_std[0] + 1e-6 or b.estimate.p_std[1] > a.estimate.p_std[1] + 1e-6
    assert on.circle_fit is not None and np.linalg.norm(on.circle_fit.wind_ne - WIND) < 1e-6
    assert wider > 0  # some tick was off by more than the fit's error
    assert off.cross_check_status() == (False, "off")
    widening, message = on.cross_check_status()
    d = np.linalg.norm(WIND - on.last.p[0:2])
    assert on.cross_check_distance == pytest.approx(d)
    assert widening == (d > 1.0) and message.startswith("steady wind" if widening else "agrees with the circle fit")


def test_cross_check_status_before_the_first_circle():
    on = AirDataEstimator("ekf", load_settings("default", cross_check_span=90.0))
    for s in _circle_samples(30.0):
        on.step(s)
    assert on.circle_fit is None and on.cross_check_status() == (False, "no full circle yet")


def test_the_monitor_is_told_while_the_cross_check_widens():
    on = AirDataEstimator("ekf", load_settings("default", cross_check_span=90.0))
    for s in _circle_samples(130.0):
        on.step(s)
        assert on.monitor.lift_suspect == (on.cross_check_distance > 1.0)  # NaN (no fit): False


def test_the_pull_moves_wind_and_gamma_by_the_unexplained_part_only():
    fit = CircleFitResult(t=0.0, gamma=1.13, c=0.05, wind_ne=np.array([3.0, 4.0]), rms=0.5)
    p = np.array([0.0, 0.0, 0.1, 0.01, 0.5, 1.03])
    step = pull_toward_fit(p, fit, fit_error=1.0, a=0.1)  # |d| = 5: f = 0.1 (1 - 1/5) = 0.08
    np.testing.assert_allclose(step, [0.08 * 3.0, 0.08 * 4.0, 0.0, 0.0, 0.0, 0.08 * 0.10], atol=1e-12)
    assert np.linalg.norm(step[0:2]) == pytest.approx(0.1 * (5.0 - 1.0))  # a times the excess
    np.testing.assert_array_equal(pull_toward_fit(np.array([2.5, 3.5, 0, 0, 0, 1.0]), fit, 1.0, 0.1), np.zeros(6))


@pytest.mark.parametrize("name", ["ekf", "mhe"])
def test_pulled_toward_the_fit_the_steady_wind_gets_there(name):
    """On the synthetic circle (the fit exact), with the pull the estimator's steady wind ends
    nearer the truth than without, and the pull leaves it alone within the fit's error."""
    ends, gammas = {}, {}
    for tau in (0.0, 5.0):
        est = AirDataEstimator(name, load_settings("default", cross_check_span=90.0, cross_check_pull_tau=tau,
                                                   cross_check_fault_factor=1.0))
        for s in _circle_samples(160.0):
            est.step(s)
        ends[tau], gammas[tau] = np.linalg.norm(est.last.p[0:2] - WIND), est.last.p[5]
        published = est.step(_circle_samples(160.1)[-1]).estimate.p_std[0:2]
        assert (160.0 - est.last_pull_t <= 90.0) == (tau > 0.0)  # pulled within cross_check_span
        if tau > 0.0:  # then the published steady wind is known to the fit's error (1 m/s), no better
            assert np.all(published >= 1.0)
    # the pull brings the wind within the fit's error (1 m/s; measured 0.86-0.94 against 2.4-2.6)
    assert ends[5.0] < 1.0 < ends[0.0], ends
    assert abs(gammas[5.0] - GAMMA) < abs(gammas[0.0] - GAMMA) - 0.05, gammas  # and gamma toward the fit's
    with pytest.raises(SettingsError, match="cross_check_span"):
        load_settings("default", cross_check_span=0.0, cross_check_pull_tau=5.0)
