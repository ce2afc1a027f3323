"""gust_mean.py: the lasting gust's mean and offsets against analytic values."""
import dataclasses
import math

import numpy as np
import pytest

from airdata_estimator.air_data import AirDataEstimator
from airdata_estimator.gust_mean import GustMean, gust_offsets, lift_line_q
from airdata_estimator.samples import Estimate, Sample, SolverInfo
from airdata_estimator.settings import SettingsError, load_settings

OK = SolverInfo("test", True, "ok", 1, 0.0, 0.0)


def test_the_mean_is_the_running_mean_until_tau_then_first_order():
    m = GustMean(tau=2.0, dt=0.1)  # 20 ticks
    values = np.arange(1.0, 21.0)
    for v in values:
        out = m.update(np.array([v, -v, 0.0]))
    assert out == pytest.approx([values.mean(), -values.mean(), 0.0])
    for _ in range(30):  # then a = dt / tau = 0.05 toward a constant
        out = m.update(np.zeros(3))
    assert out[0] == pytest.approx(values.mean() * 0.95 ** 30)
    out[0] = 99.0
    assert m.mean[0] != 99.0  # update returns a copy
    m.reset()
    assert m.update(np.array([3.0, 2.0, 1.0])) == pytest.approx([3.0, 2.0, 1.0])
    with pytest.raises(ValueError):
        GustMean(0.0, 0.1)


def _level_north(gust, wind=(0.0, 0.0, 0.0), va=18.0):
    """Level flight north at pitch 0 through steady ``wind`` (NED) and turbulence ``gust``
    (NED), the ground velocity such that the steady wind alone gives airspeed ``va``."""
    v = np.array([va, 0.0, 0.0]) + np.asarray(wind, float)
    p = np.array([*wind, 0.0118, 0.549, 1.1])
    e = Estimate(0.0, np.asarray(gust, float), p, np.eye(9) * 1e-4, 0.0, 0.0, 0.0, 0.0, True, OK)
    fz = -va ** 2 * (0.0118 + 0.549 * 0.02)  # the lift of alpha = 0.02 rad at va
    return e, Sample(0.0, fz, 0.0, tuple(v), (0.0, 0.0, 0.0), va / 1.1, 100.0)


def test_offsets_are_each_output_minus_its_value_with_the_steady_wind_alone():
    s = load_settings("default")
    e, sample = _level_north((0.0, 0.0, 0.0), wind=(-3.0, 2.0, 0.0))
    d = gust_offsets(e, sample, s)
    assert d[0] == pytest.approx(0.0, abs=1e-12) and d[2] == pytest.approx(0.0, abs=1e-12)
    assert d[1] == pytest.approx(0.02, abs=1e-9)  # alpha_aero from f_z, the wind-triangle alpha 0
    e, sample = _level_north((-2.0, 0.0, 1.5))  # a 2 m/s head gust (air moving south), 1.5 m/s down
    d = gust_offsets(e, sample, s)
    assert d[0] == pytest.approx(math.hypot(20.0, 1.5) - 18.0, rel=1e-9)
    # v_r = (20, 0, -1.5) in body axes: alpha_wind = atan2(-1.5, 20); with the steady wind alone 0
    assert d[2] == pytest.approx(math.atan2(-1.5, 20.0), rel=1e-9)


def test_the_estimate_is_unchanged_and_only_the_standard_deviations_grow():
    """Two AirDataEstimators, gust_mean_tau off and on, on the same samples: the same estimates
    but for gamma's published standard deviation; the airspeed's variance larger by the lasting
    d_Va^2 exactly, gamma's by (gamma d_Va / Va)^2 (air_data.with_steady_wind_floor)."""
    from airdata_estimator.samples import COLUMNS
    i_gamma_std = COLUMNS.index("gamma_std")
    def sample(k):
        t = 0.1 * k
        gust = 0.8 * math.sin(0.3 * t) + 0.5  # a gust along the flight path with a lasting part
        va = 18.0 + gust
        return Sample(t, -va ** 2 * (0.0118 + 0.549 * 0.03), 0.0, (18.0, 0.0, 0.0), (0.0, 0.03, 0.0),
                      va * math.cos(0.03) / 1.1, 100.0)
    off = AirDataEstimator("mhe", load_settings("default"))
    on = AirDataEstimator("mhe", load_settings("default", gust_mean_tau=5.0))
    for k in range(80):
        a, b = off.step(sample(k)), on.step(sample(k))
        ra, rb = a.estimate.row(), b.estimate.row()
        assert ra[:i_gamma_std] + ra[i_gamma_std + 1:] == rb[:i_gamma_std] + rb[i_gamma_std + 1:]
    assert b.estimate.valid and np.all(on.lasting != 0.0)
    gamma, va = b.estimate.p[5], b.estimate.airspeed
    assert b.estimate.p_std[5] ** 2 - a.estimate.p_std[5] ** 2 == pytest.approx((gamma * on.lasting[0] / va) ** 2,
                                                                                  rel=1e-9)
    assert b.airspeed_std ** 2 - a.airspeed_std ** 2 == pytest.approx(on.lasting[0] ** 2, rel=1e-9)
    assert b.alpha_aero_std ** 2 - a.alpha_aero_std ** 2 == pytest.approx(on.lasting[1] ** 2, rel=1e-9)
    assert np.all(off.lasting == 0.0)


def test_the_lift_line_drifts_as_the_square_of_the_lasting_alpha_offset():
    Q = np.array([0.1, 0.1, 0.1, 1e-7, 1e-7, 1e-13, 1e-13, 1e-21, 1e-10])
    drift = (1e-10, 1e-7)
    assert lift_line_q(Q, drift, 0.0, 0.035) == pytest.approx(Q, rel=1e-12)  # no lasting gust: Q's
    half = lift_line_q(Q, drift, -0.0175, 0.035)  # half of d_ref, either sign: a quarter of the way
    assert half[6:8] == pytest.approx([1e-13 + 0.25 * (1e-10 - 1e-13), 1e-21 + 0.25 * (1e-7 - 1e-21)], rel=1e-12)
    assert np.array_equal(np.delete(half, [6, 7]), np.delete(Q, [6, 7]))  # nothing else moves
    assert lift_line_q(Q, drift, 0.1, 0.035)[6:8] == pytest.approx(drift, rel=1e-12)  # capped at the drift
    assert Q[7] == 1e-21  # the input is not changed


def test_the_estimator_uses_the_drifting_q_where_the_gust_lasts():
    """An AirDataEstimator whose lasting alpha offset is at d_ref runs its core with the drift Q;
    with no lasting gust, with Q's; and lift_drift_Q needs the lasting gust."""
    s = load_settings("default", gust_mean_tau=5.0, lift_drift_Q=(1e-10, 1e-7), lift_drift_alpha=0.035)
    est = AirDataEstimator("mhe", s)
    e, sample = _level_north((0.0, 0.0, 0.0))
    est.step(sample)
    assert np.diag(est.core.Q) == pytest.approx(s.Q, rel=1e-12)  # no lasting gust yet
    est.gust_mean.update(np.array([0.0, 0.035, 0.0]))
    est.step(dataclasses.replace(sample, t=0.1))
    assert np.diag(est.core.Q)[6:8] == pytest.approx([1e-10, 1e-7], rel=1e-12)
    assert est.lift_drift == 1.0
    assert not est.monitor.lift_suspect  # never pulled: the lift line's drift alone is no suspicion
    est.last_pull_t = -60.0  # as if the pull toward the circle fit had acted (test_circle_fit.py)
    est.step(dataclasses.replace(sample, t=0.15))
    assert not est.monitor.lift_suspect  # ... more than pitot_bias_tau (60 s) ago: no suspicion
    est.last_pull_t = -59.0
    est.step(dataclasses.replace(sample, t=0.17))
    assert est.monitor.lift_suspect  # within it: the wind was off and the lift line is being learnt again
    warn, message = est.lasting_gust_status()  # diagnostics: the lift line is being learnt again
    assert warn and message.endswith("; lift line drifting (100 % of lift_drift_Q)"), message
    est.gust_mean.update(np.zeros(3))  # the second of two samples: the running mean, 0.035 / 2
    assert est.lift_drift == pytest.approx(0.25)  # (1/2)^2
    warn, message = est.lasting_gust_status()
    assert not warn and "alpha_aero +1.00 deg owed to a lasting gust; lift line drifting (25 %" in message, message
    est.step(dataclasses.replace(sample, t=0.2))  # no circle fit yet: not suspect once under d_ref, pulled or not
    assert not est.monitor.lift_suspect
    off = AirDataEstimator("mhe", load_settings("default"))
    assert off.lift_drift == 0.0 and off.lasting_gust_status() == (False, "off")
    with pytest.raises(SettingsError, match="gust_mean_tau"):
        load_settings("default", lift_drift_Q=(1e-10, 1e-7))
