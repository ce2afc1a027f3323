"""The paper mission, closed loop, with 6 m/s wind from 90 deg and W6 = 6 m/s turbulence."""
import csv
import math

import numpy as np
import pytest

from uav_sim.airframe import load_airframe
from uav_sim.flightlog import COLUMNS, REQUIRED, write_flight_log
from uav_sim.rotations import wrap_angle
from uav_sim.scenarios import get_scenario
from uav_sim.simulator import SimConfig, Simulator, WindConfig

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
    alt, crs = _steady_masks(sim.scenario, t, sim.af.autopilot.climb_rate_max)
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


def _calm(airframe: str, scenario: str, duration: float):
    sim = Simulator(load_airframe(airframe), get_scenario(scenario), SimConfig(wind=WindConfig(0.0, 0.0, 0.0), seed=1))
    samples = sim.run(duration)
    t = np.array([s.t for s in samples])
    return sim, samples, t


def test_aerosonde_flies_steady_circles():
    """The paper scenario's 6 deg/s circles in calm air: a steady coordinated turn. With the
    X8's outer-loop bandwidths the Aerosonde limit-cycled there (roll 5-34 deg, alpha -0.3..6.4
    deg, period 2.8 s); its file's autopilot section is the book's simulator's."""
    _, samples, t = _calm("aerosonde", "paper", 200.0)
    circles = (t > 100.0) & (t < 200.0)
    roll = np.degrees([s.euler[0] for s in samples])[circles]
    alpha = np.degrees([s.alpha for s in samples])[circles]
    h = np.array([-s.position[2] for s in samples])[circles]
    # coordinated turn at 25 m/s and 2 pi / 60 rad/s: atan(V omega / g) = 15.0 deg
    assert np.ptp(roll) < 1.0 and abs(np.mean(roll) - 15.0) < 1.0
    assert np.ptp(alpha) < 0.5 and np.max(np.abs(h - 100.0)) < 1.0


def test_sysid_airspeeds_follow_the_airframe_and_slow_flight_holds_its_altitude():
    """sysid's airspeeds are fractions of the trim airspeed (X8: 12-24 m/s; Aerosonde, trimmed
    at 25 m/s: 16.7-33.3), and its slowest phase (2/3 of trim, 290-340 s at 120 m) is flown
    level. Until 2026-12-20 the Aerosonde was commanded the X8's 18 m/s at 20 s and sank into
    the ground at 124 s."""
    sim, samples, t = _calm("aerosonde", "sysid", 340.0)
    assert sim.scenario.command(300.0, 18.0).airspeed == 12.0  # the X8's numbers, exactly
    slow = (t > 320.0)
    va = np.array([s.airspeed for s in samples])[slow]
    h = np.array([-s.position[2] for s in samples])[slow]
    assert abs(np.mean(va) - 25.0 * 12.0 / 18.0) < 0.2 and np.max(np.abs(h - 120.0)) < 2.0


def test_survey_flies_its_lawnmower_legs_in_crosswind():
    """The survey mission with the default 6 m/s wind from 90 deg (across its north-south legs)
    and W6 6: the course of each 60-s leg held from 20 s after it starts (measured, seed 3:
    within 0.4 deg) and through its 180-deg turns, the altitude within 0.4 m of 100, and each
    turn steps over eastward, the same way right after a northbound leg and left after a
    southbound one (measured 240-257 m: the 344-m air-relative turn diameter less the 180 m the
    wind drifts the aircraft west in the turn's 30 s)."""
    sim = Simulator(load_airframe("x8"), get_scenario("survey"), SimConfig(seed=3))
    samples = sim.run(sim.scenario.duration)
    t = np.array([s.t for s in samples])
    east = np.array([s.position[1] for s in samples])
    h = np.array([-s.position[2] for s in samples])
    chi_err = np.degrees([wrap_angle(s.course - s.command.course) for s in samples])
    assert sim.scenario.duration == 600.0 and t[-1] == pytest.approx(600.0)
    middles = []
    for k in range(7):  # legs 1-7 start at 20 + 90 k s
        start = 20.0 + 90.0 * k
        leg = (t > start + 20.0) & (t < start + 60.0)
        assert np.max(np.abs(chi_err[leg])) < 2.0 and np.max(np.abs(h[leg] - 100.0)) < 2.0
        commanded = np.degrees(sim.scenario.command(start + 30.0, 18.0).course)
        assert commanded == pytest.approx(0.0 if k % 2 == 0 else 180.0)
        middles.append(east[np.argmin(np.abs(t - (start + 40.0)))])
    turns = np.zeros(t.shape, bool)
    for k in range(6):
        turns |= (t > 85.0 + 90.0 * k) & (t < 110.0 + 90.0 * k)
    assert np.max(np.abs(chi_err[turns])) < 2.0
    steps = np.diff(middles)
    assert np.all((steps > 150.0) & (steps < 350.0))


@pytest.mark.parametrize("wind_from", [30.0, 330.0])
def test_straight_flies_level_on_its_course_in_a_quartering_headwind(wind_from):
    """9 m/s from 30 or 330 deg, no turbulence: from a nose-on start (until 2026-12-25) the X8
    never came out of the first seconds' roll-yaw transient on these two (sideslip 57-60 deg,
    full throttle, climbing; scenarios.py). Crabbed into the wind it holds course 0, 100 m and
    the trim airspeed from 20 s on."""
    sim = Simulator(load_airframe("x8"), get_scenario("straight"),
                    SimConfig(wind=WindConfig(9.0, wind_from, 0.0), seed=1))
    samples = sim.run(120.0)
    late = [s for s in samples if s.t >= 20.0]
    assert max(abs(math.degrees(s.beta)) for s in samples) < 5.0
    assert max(abs(-s.position[2] - 100.0) for s in late) < 2.0
    assert max(abs(math.degrees(wrap_angle(s.course))) for s in late) < 2.0
    assert max(abs(s.airspeed - 18.0) for s in late) < 0.5
