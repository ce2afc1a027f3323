"""The paper mission, closed loop, with 6 m/s wind from 90 deg and W6 = 6 m/s turbulence."""
import csv

import numpy as np
import pytest

from uav_sim.airframe import load_airframe
from uav_sim.flightlog import COLUMNS, REQUIRED, write_flight_log
from uav_sim.rotations import wrap_angle
from uav_sim.scenarios import get_scenario
from uav_sim.simulator import SimConfig, Simulator

SETTLE = 30.0  # s after a command (or the altitude reference) reached its target


@pytest.fixture(scope="module")
def paper_run():
    sim = Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=3))
    return sim, sim.run(sim.scenario.duration)


def _steady_masks(scenario, t, climb_rate):
    """Per phase: when its altitude and its course count as steady."""
    alt = np.zeros(t.shape, bool)
    crs = np.zeros(t.shape, bool)
    phases = scenario.phases
    h_prev = scenario.start_altitude
    for i, ph in enumerate(phases):
        end = phases[i + 1].start if i + 1 < len(phases) else np.inf
        reach = ph.start + abs(ph.altitude - h_prev) / climb_rate
        alt |= (t >= reach + SETTLE) & (t < end)
        crs |= (t >= ph.start + SETTLE) & (t < end)
        h_prev = ph.altitude
    return alt, crs


def test_altitude_and_course_hold_in_steady_phases(paper_run):
    sim, samples = paper_run
    t = np.array([s.t for s in samples])
    h = np.array([-s.position[2] for s in samples])
    h_cmd = np.array([s.command.altitude for s in samples])
    chi_err = np.degrees([wrap_angle(s.course - s.command.course) for s in samples])
    alt, crs = _steady_masks(sim.scenario, t, sim.config.tuning.climb_rate_max)
    assert alt.sum() > 3000 and crs.sum() > 4000  # most of the 700 s are checked
    assert np.max(np.abs(h - h_cmd)[alt]) < 5.0
    assert np.max(np.abs(chi_err)[crs]) < 5.0
    # the circles too (a ramp in course, flown with the coordinated-turn feed-forward)
    circles = (t > 60.0) & (t < 220.0)
    assert np.max(np.abs(chi_err)[circles]) < 5.0
    # and every commanded altitude is reached
    for target in (100.0, 150.0, 250.0):
        assert np.any(np.abs(h - target) < 1.0)


def test_flight_is_plausible(paper_run):
    _, samples = paper_run
    Va = np.array([s.airspeed for s in samples])
    alpha = np.degrees([s.alpha for s in samples])
    thr = np.array([s.deflections.throttle for s in samples])
    assert abs(np.mean(Va[100:]) - 18.0) < 0.3 and np.std(Va[100:]) < 1.5
    assert -5.0 < alpha.min() and alpha.max() < 10.0  # far from stall (alpha0 = 15.3 deg)
    assert 0.0 <= thr.min() and thr.max() <= 1.0
    wind = np.array([s.wind - s.wind_steady for s in samples])
    assert 0.2 < wind[:, 0].std() < 1.5 and 0.1 < wind[:, 2].std() < 1.0  # turbulence present


def test_written_log_has_all_columns_and_no_nan(paper_run, tmp_path):
    _, samples = paper_run
    path = tmp_path / "flight.csv"
    rows = write_flight_log(path, samples)
    assert rows == 7001
    with open(path) as fh:
        reader = csv.reader(fh)
        header = next(reader)
        data = np.array([[float(v) for v in row] for row in reader])
    assert tuple(header) == COLUMNS and set(REQUIRED) <= set(header)
    assert data.shape == (7001, len(COLUMNS)) and np.all(np.isfinite(data))
    np.testing.assert_allclose(np.diff(data[:, 0]), 0.1, atol=1e-9)  # 10 Hz
