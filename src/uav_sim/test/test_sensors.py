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
