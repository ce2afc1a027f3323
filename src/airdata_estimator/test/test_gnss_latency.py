"""gnss_latency: the GNSS velocity's lag recovered from a log's own kinematics, on an
analytic flight whose acceleration, attitude and velocity agree exactly (fixed seeds)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from airdata_estimator.gnss_latency import (G, LatencyError, LatencyMonitor, fit_gnss_latencies, fit_gnss_latency,
                                            kinematic_acceleration)
from airdata_estimator.samples import rotation_nb

V = 18.0  # m/s


TURN, CLIMB = 20.0, 5.0  # s: periods of the alternating turns and of the climb oscillation


def _heading(t):
    """Alternating turns: turn rate 0.25 sin(2 pi t / TURN) rad/s, integrated."""
    return -0.25 * TURN / (2.0 * math.pi) * np.cos(2.0 * math.pi * t / TURN)


def _velocity(t):
    psi = _heading(t)
    return np.column_stack([V * np.cos(psi), V * np.sin(psi), 1.0 * np.sin(2.0 * math.pi * t / CLIMB)])


def flight(latency, duration=300.0, rate=10.0, accel_noise=0.3, gnss_noise=0.08, seed=1, t=None):
    """t, specific force (FRD), attitude, GNSS velocity lagging by ``latency`` (s)."""
    if t is None:
        t = np.arange(0.0, duration + 1e-9, 1.0 / rate)
    psi = _heading(t)
    rate_psi = 0.25 * np.sin(2.0 * math.pi * t / TURN)
    a = np.column_stack([-V * np.sin(psi) * rate_psi, V * np.cos(psi) * rate_psi,
                         1.0 * 2.0 * math.pi / CLIMB * np.cos(2.0 * math.pi * t / CLIMB)])
    euler = np.column_stack([np.arctan(V * rate_psi / G), 0.05 + 0.02 * np.sin(t / 7.0), psi])
    f_b = np.array([rotation_nb(*e) @ (ak - np.array([0.0, 0.0, G])) for e, ak in zip(euler, a)])
    rng = np.random.default_rng(seed)
    f_b += accel_noise * rng.standard_normal(f_b.shape)
    v = _velocity(t - latency) + gnss_noise * rng.standard_normal((t.size, 3))
    return t, f_b, euler, v


def test_kinematic_acceleration_is_the_velocity_derivative():
    t, f_b, euler, _ = flight(0.0, duration=10.0, accel_noise=0.0, gnss_noise=0.0)
    a = kinematic_acceleration(f_b, euler)
    dv = np.gradient(_velocity(t), t, axis=0)
    assert np.max(np.abs(a[5:-5] - dv[5:-5])) < 0.01


@pytest.mark.parametrize("latency", [0.0, 0.13, 0.3])
def test_the_latency_is_recovered_with_a_std_that_covers_it(latency):
    fit = fit_gnss_latency(*flight(latency))
    assert abs(fit.latency_s - latency) < 0.015
    assert abs(fit.latency_s - latency) < 3.0 * fit.std_s and fit.std_s < 0.03
    assert fit.windows > 250 and 0.1 < fit.residual_rms < 0.2
    assert fit.taus[np.argmin(fit.rms)] == pytest.approx(round(latency, 1), abs=0.051)


def test_noise_free_flight_is_exact_to_the_resolution():
    fit = fit_gnss_latency(*flight(0.25, accel_noise=0.0, gnss_noise=0.0))
    assert abs(fit.latency_s - 0.25) < 0.005


def test_an_irregular_log_is_resampled():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.07, 0.13, 3000))
    fit = fit_gnss_latency(*flight(0.2, t=t))
    assert abs(fit.latency_s - 0.2) < 0.03


def test_a_flight_that_never_changes_its_acceleration_is_refused():
    t = np.arange(0.0, 300.0, 0.1)
    rng = np.random.default_rng(2)
    f_b = np.array([0.0, 0.0, -G]) + 0.3 * rng.standard_normal((t.size, 3))
    euler = np.zeros((t.size, 3))
    v = np.array([V, 0.0, 0.0]) + 0.08 * rng.standard_normal((t.size, 3))
    with pytest.raises(LatencyError, match="change too little"):
        fit_gnss_latency(t, f_b, euler, v)


def test_short_logs_and_latencies_beyond_the_search_are_refused():
    with pytest.raises(LatencyError, match="too short"):
        fit_gnss_latency(*flight(0.1, duration=15.0))
    with pytest.raises(LatencyError, match="outside the searched"):
        fit_gnss_latency(*flight(1.5))


def test_a_vertical_velocity_of_its_own_latency_is_found_apart():
    """The horizontal velocity 0.25 s late, the vertical from another source on time: the
    whole's fit lies between, the two apart split and are each recovered."""
    t, f_b, euler, v = flight(0.25, duration=300.0)
    v[:, 2] = flight(0.0, duration=300.0, seed=5)[3][:, 2]
    fits = fit_gnss_latencies(t, f_b, euler, v)
    assert fits.split and 0.0 < fits.all.latency_s < 0.25
    h, vert = fits.latencies()
    assert abs(h - 0.25) < 0.03 and abs(vert - 0.0) < 0.03
    assert "the horizontal and the vertical velocity disagree" in fits.summary()
    same = fit_gnss_latencies(*flight(0.25, duration=300.0))
    assert not same.split and same.latencies() == (same.all.latency_s,) * 2


def test_the_monitor_measures_what_the_configured_latency_leaves_and_warns():
    """The node's samples pair each velocity with the inputs ``configured`` s earlier: a
    receiver 0.3 s late under a config of 0.1 s leaves 0.2 s, which the monitor adds back."""
    t, f_b, euler, v = flight(0.3, duration=200.0)
    for configured, shift in ((0.1, 1), (0.3, 3)):  # whole samples at 10 Hz
        monitor = LatencyMonitor(configured_s=configured, min_span_s=120.0, every_s=30.0)
        for k in range(t.size - shift):
            monitor.add(t[k], f_b[k], euler[k], v[k + shift])
            if k == 1000:  # 100 s: too little yet
                monitor.update()
                assert monitor.measured is None and monitor.status() == (False, "not measured yet (needs 120 s of flight)")
        monitor.update()
        warn, message = monitor.status()
        (h, vert), _ = monitor.measured
        assert abs(h - 0.3) < 0.015 and h == vert
        if configured == 0.1:
            assert warn and "configured 0.100 s: set gnss_velocity_latency to 0.30" in message, message
        else:
            assert not warn and "configured 0.300 s agrees" in message, message


def test_the_monitor_names_both_latencies_where_they_differ():
    """ALFA's case: the horizontal 0.14 s late, the vertical on time, under a config of 0.1."""
    t, f_b, euler, v = flight(0.14, duration=200.0)
    v[:, 2] = flight(0.0, duration=200.0, seed=5)[3][:, 2]
    paired = np.column_stack([np.interp(t + 0.1, t, v[:, i]) for i in range(3)])
    monitor = LatencyMonitor(configured_s=(0.1, 0.1))
    for k in range(t.size - 1):
        monitor.add(t[k], f_b[k], euler[k], paired[k])
    monitor.update()
    warn, message = monitor.status()
    (h, vert), _ = monitor.measured
    assert abs(h - 0.14) < 0.03 and abs(vert) < 0.03
    assert warn and "and gnss_vertical_velocity_latency to 0.0" in message, message


def test_the_monitor_starts_afresh_after_a_gap():
    """A gap of 2 s (a reset, a dropout) drops what came before: 148 s are left of 200."""
    t, f_b, euler, v = flight(0.0, duration=200.0)
    monitor = LatencyMonitor(configured_s=0.0)
    for k in range(t.size):
        if not 500 <= k < 520:
            monitor.add(t[k], f_b[k], euler[k], v[k])
    monitor.update()
    assert monitor.fits is not None and monitor.fits.all.windows < 150


def test_the_monitor_does_not_ask_for_a_latency_below_zero():
    """A velocity 0.05 s early under a config of 0: the measured latency is below 0, which no
    config can be, so (as `estimate`, which takes the measured one at least 0) no warning."""
    t, f_b, euler, v = flight(-0.05, duration=200.0)
    monitor = LatencyMonitor(configured_s=0.0)
    for k in range(t.size):
        monitor.add(t[k], f_b[k], euler[k], v[k])
    monitor.update()
    (h, _), _ = monitor.measured
    assert h == pytest.approx(-0.05, abs=0.015)
    assert monitor.status()[0] is False and "configured 0.000 s agrees" in monitor.status()[1]
