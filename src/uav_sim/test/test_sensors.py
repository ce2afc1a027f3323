"""Sensor readings against the truth they model."""
import math

import numpy as np
import pytest

from uav_sim.airframe import load_airframe
from uav_sim.rotations import R_nb, euler_to_R_nb
from uav_sim.scenarios import get_scenario
from uav_sim.sensors import SensorConfig
from uav_sim.simulator import SimConfig, Simulator, WindConfig

NOISE_FREE = SensorConfig(accel_noise=0.0, gnss_velocity_noise=0.0, pitot_noise=0.0)


def test_noise_free_sensors_in_still_air_trim():
    """Level trim, no wind: the accelerometer reads -g along body 'up' (f = -g R^T e_z),
    the pitot the trim u_r, the GNSS the velocity of the trim."""
    sim = Simulator(load_airframe("x8"), get_scenario("straight"),
                    SimConfig(wind=WindConfig(0.0, 0.0, 0.0), sensors=NOISE_FREE))
    s = sim.sample()
    tr = sim.trim
    R = euler_to_R_nb(*s.reading.attitude)
    np.testing.assert_allclose(s.reading.accel, -9.81 * R.T @ [0, 0, 1], atol=1e-9)
    assert s.reading.pitot == pytest.approx(18.0 * math.cos(tr.alpha) * math.cos(tr.beta), rel=1e-12)
    np.testing.assert_allclose(s.reading.gnss_velocity, R_nb(sim.x[6:10]) @ sim.x[3:6], atol=1e-12)
    assert s.reading.altitude == 100.0
    assert s.airspeed == pytest.approx(18.0) and s.alpha == pytest.approx(tr.alpha)


def test_pitot_scale_and_noise_levels():
    cfg = SimConfig(sensors=SensorConfig(pitot_scale=1.15), seed=5)
    sim = Simulator(load_airframe("x8"), get_scenario("straight"), cfg)
    truth = Simulator(load_airframe("x8"), get_scenario("straight"),
                      SimConfig(sensors=SensorConfig(pitot_scale=1.15, accel_noise=0.0,
                                                     gnss_velocity_noise=0.0, pitot_noise=0.0), seed=5))
    a, b = sim.run(60.0), truth.run(60.0)
    # same seed, same turbulence: the only difference is the sensor noise
    np.testing.assert_allclose([s.wind for s in a], [s.wind for s in b], atol=1e-12)
    pitot_err = np.array([x.reading.pitot - y.reading.pitot for x, y in zip(a, b)])
    accel_err = np.array([x.reading.accel - y.reading.accel for x, y in zip(a, b)])
    gnss_err = np.array([x.reading.gnss_velocity - y.reading.gnss_velocity for x, y in zip(a, b)])
    assert pitot_err.std() == pytest.approx(0.001, rel=0.15)
    assert accel_err.std(axis=0) == pytest.approx([0.1] * 3, rel=0.15)
    assert gnss_err.std(axis=0) == pytest.approx([0.001] * 3, rel=0.15)
    # u_r^m = u_r / gamma
    s = b[-1]
    R = euler_to_R_nb(*s.reading.attitude)
    ur = (R.T @ (s.reading.gnss_velocity - s.wind))[0]
    assert s.reading.pitot == pytest.approx(ur / 1.15, rel=1e-9)


# --- presets, slowly varying errors and faults (sensors.Sensors on synthetic truth) ------------
from uav_sim.airframe import SensorErrors  # noqa: E402
from uav_sim.sensors import (SENSOR_PRESETS, Fault, SensorError, Sensors, parse_fault,  # noqa: E402
                             parse_sensor_override, sensor_config)


def _read_series(cfg, n=6000, faults=(), ur=lambda t: 18.0, seed=3, dt=0.1):
    sensors = Sensors(cfg, np.random.default_rng(seed), SensorErrors(), cfg.pitot_scale or 1.0, faults)
    t = np.arange(n) * dt
    readings = [sensors.read(ti, [0.0, 0.0, -9.81], [0.0, 0.0, 0.0], [18.0, 0.0, 0.0], ur(ti),
                             [0.0, 0.05, 1.0], 100.0) for ti in t]
    return t, readings


def test_paper_preset_is_the_default_and_realistic_has_the_documented_values():
    assert SENSOR_PRESETS["paper"] == SensorConfig()
    r = SENSOR_PRESETS["realistic"]
    assert (r.pitot_scale, r.pitot_offset, r.pitot_noise) == (1.15, 0.3, 0.15)
    assert (r.gnss_velocity_noise, r.gnss_velocity_latency, r.accel_noise, r.altitude_noise) == (0.08, 0.1, 0.3, 1.0)
    assert r.attitude_error_roll_pitch == pytest.approx(math.radians(0.5))
    assert r.attitude_error_yaw == pytest.approx(math.radians(2.0)) and r.attitude_error_tau == 30.0
    assert sensor_config("realistic", {"pitot_noise": 0.2}).pitot_noise == 0.2


def test_realistic_readings_have_the_configured_statistics():
    cfg = SENSOR_PRESETS["realistic"]
    t, rs = _read_series(cfg, n=36000)  # one hour at 10 Hz
    pitot = np.array([r.pitot for r in rs])
    assert np.mean(pitot) == pytest.approx(18.0 / 1.15 + 0.3, abs=0.01)
    assert np.std(pitot) == pytest.approx(0.15, rel=0.05)
    assert all(r.pitot_healthy == pytest.approx(18.0 / 1.15 + 0.3) for r in rs[:10])
    gnss = np.array([r.gnss_velocity for r in rs])
    assert np.std(gnss, axis=0) == pytest.approx([0.08] * 3, rel=0.05)
    att_err = np.array([r.attitude for r in rs]) - [0.0, 0.05, 1.0]
    # first-order Gauss-Markov: stationary std as configured, correlation exp(-1) after tau
    assert np.std(att_err, axis=0) == pytest.approx([math.radians(0.5)] * 2 + [math.radians(2.0)], rel=0.35)
    lag = int(30.0 / 0.1)
    corr = [np.corrcoef(att_err[:-lag, i], att_err[lag:, i])[0, 1] for i in range(3)]
    assert np.mean(corr) == pytest.approx(math.exp(-1.0), abs=0.15)
    accel = np.array([r.accel for r in rs]) - [0.0, 0.0, -9.81]
    # white 0.3 m/s^2 plus a random-walk bias (0.002 m/s^2/sqrt(s): ~0.1 m/s^2 after an hour)
    assert np.std(np.diff(accel, axis=0), axis=0) == pytest.approx([0.3 * math.sqrt(2)] * 3, rel=0.05)
    drift = np.abs(accel[-3000:].mean(axis=0) - accel[:3000].mean(axis=0))
    assert np.all(drift < 0.5) and np.any(drift > 0.01)


def test_pitot_faults_freeze_decay_and_drop_the_reading():
    cfg = SensorConfig(pitot_noise=0.15)
    ur = lambda t: 18.0 + 2.0 * math.sin(0.1 * t)  # noqa: E731
    t, blocked = _read_series(cfg, n=1200, faults=(Fault("pitot_blocked", 50.0),), ur=ur)
    after = np.array([r.pitot for r in blocked])[t >= 50.0]
    assert np.mean(after) == pytest.approx(ur(50.0), abs=0.02) and np.std(after) == pytest.approx(0.15, rel=0.1)
    assert all(r.pitot_healthy == pytest.approx(ur(ti)) for ti, r in zip(t, blocked))  # the truth still moves
    t, drift = _read_series(SensorConfig(pitot_noise=0.0), n=1200, faults=(Fault("pitot_drift", 50.0),), ur=ur)
    reading = np.array([r.pitot for r in drift])
    assert reading[t == 49.0][0] == pytest.approx(ur(49.0))
    assert reading[np.isclose(t, 80.0)][0] == pytest.approx(0.5 * ur(80.0))
    assert np.all(reading[t >= 110.0] == 0.0)
    t, drop = _read_series(cfg, n=1200, faults=(Fault("pitot_dropout", 50.0),))
    reading = np.array([r.pitot for r in drop])
    assert np.all(np.isfinite(reading[t < 50.0 - 1e-9])) and np.all(np.isnan(reading[t >= 50.0]))


@pytest.mark.parametrize("call, message", [
    (lambda: parse_fault("pitot_blocked"), "--fault expects KIND@SECONDS"),
    (lambda: parse_fault("pitot_melted@10"), "unknown fault 'pitot_melted'"),
    (lambda: parse_fault("pitot_drift@-1"), "non-negative"),
    (lambda: parse_sensor_override("pitot_noise"), "--sensor expects NAME=VALUE"),
    (lambda: sensor_config("realistic", {"pitot_nose": 0.1}), "unknown sensor setting 'pitot_nose'"),
    (lambda: sensor_config("perfect"), "unknown sensor preset 'perfect'"),
    (lambda: sensor_config("paper", {"pitot_noise": -1.0}), "'pitot_noise' must be a finite number >= 0"),
    (lambda: Sensors(SensorConfig(), np.random.default_rng(0), faults=(Fault("pitot_drift", 1.0),
                                                                       Fault("pitot_drift", 2.0))), "once"),
])
def test_sensor_and_fault_errors_are_user_errors(call, message):
    with pytest.raises(SensorError, match=message) as info:
        call()
    assert info.value.user_error


def test_gnss_latency_shifts_the_velocity_in_time():
    """0.1 s receiver latency: the reading at t is the latency-free reading at t - 0.1 s (same
    seed, so the same flight; the sensors do not act on the dynamics)."""
    def run(latency):
        cfg = SimConfig(sensors=sensor_config("paper", {"gnss_velocity_noise": 0.0, "gnss_velocity_latency": latency}),
                        seed=2)
        return np.array([s.reading.gnss_velocity for s in Simulator(load_airframe("x8"), get_scenario("paper"),
                                                                    cfg).run(20.0)])
    late, prompt = run(0.1), run(0.0)
    np.testing.assert_allclose(late[1:], prompt[:-1], atol=1e-9)
    assert np.max(np.abs(late - prompt)) > 0.01
