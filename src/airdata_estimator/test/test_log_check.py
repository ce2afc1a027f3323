"""log_check: a flight log's frames and signs against each other, on trajectories built here
with known kinematics (the specific force made from the acceleration and the attitude)."""
import numpy as np
import pytest

from airdata_estimator.gnss_latency import G
from airdata_estimator.log_check import check_log
from airdata_estimator.samples import rotation_nb


def flight(duration=300.0, rate=10.0, turning=True, climbing=True, seed=1, noise=True):
    """Circles of 60 s at 18 m/s (or straight north), a 4 m/s climb and descent every 40 s, the
    attitude banked into the turn; GNSS velocity noise 0.08 m/s, specific-force noise 0.3 m/s^2,
    altitude noise 1 m (the realistic sensors), with a fixed seed."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, 1.0 / rate)
    w = 2 * np.pi / 60.0 if turning else 0.0
    course = w * t
    vd = -4.0 * np.sin(2 * np.pi * t / 40.0) if climbing else np.zeros_like(t)
    v = np.column_stack([18.0 * np.cos(course), 18.0 * np.sin(course), vd])
    a = np.column_stack([-18.0 * w * np.sin(course), 18.0 * w * np.cos(course), np.gradient(vd, t)])
    euler = np.column_stack([np.full_like(t, np.arctan(18.0 * w / G)), np.arctan2(-vd, 18.0) + 0.05,
                             np.angle(np.exp(1j * course))])
    f = np.array([rotation_nb(*e) @ (acc - np.array([0.0, 0.0, G])) for e, acc in zip(euler, a)])
    h = 100.0 + np.concatenate([[0.0], np.cumsum(0.5 * (-vd[1:] - vd[:-1]) / rate)])
    if noise:
        v = v + rng.normal(0.0, 0.08, v.shape)
        f = f + rng.normal(0.0, 0.3, f.shape)
        h = h + rng.normal(0.0, 1.0, h.shape)
    return t, f, euler, v, h


def test_a_right_log_passes_every_axis():
    check = check_log(*flight())
    assert [a.tested for a in check.axes] == [True] * 4, check.summary()
    for a in check.axes:
        assert a.slope == pytest.approx(1.0, abs=0.25), check.summary()
    assert check.problems() == []


@pytest.mark.parametrize("change, axes", [
    (lambda t, f, e, v, h: (t, f, e, v * [1, 1, -1], h), ["down velocity", "altitude"]),  # VZ read as up
    (lambda t, f, e, v, h: (t, f, e, v[:, [1, 0, 2]], h), ["north velocity", "east velocity"]),  # ENU for NED
    (lambda t, f, e, v, h: (t, f * [1, -1, -1], e, v, h), ["north velocity", "east velocity", "down velocity"]),
    (lambda t, f, e, v, h: (t, f, e, v, -h), ["altitude"]),  # depth for height
])
def test_a_wrong_convention_is_named(change, axes):
    problems = check_log(*change(*flight())).problems()
    assert [p.split(" ")[1] + (" velocity" if " velocity " in p.split(" what ")[0] else "") for p in problems] == axes, \
        problems
    assert all("check the log's frames, signs and units" in p for p in problems)


def test_a_late_receiver_is_no_error():
    """The GNSS velocity 0.3 s late (read as of 0.3 s before): each axis takes its best shift."""
    t, f, e, v, h = flight()
    late = np.column_stack([np.interp(t - 0.3, t, v[:, i]) for i in range(3)])
    check = check_log(t, f, e, late, h)
    assert check.problems() == [] and all(a.tested for a in check.axes), check.summary()


def test_a_reversed_axis_says_reversed():
    problems = check_log(*(lambda t, f, e, v, h: (t, f, e, v * [1, 1, -1], h))(*flight())).problems()
    assert problems[0].startswith("the down velocity runs against what the IMU and the attitude predict (slope -")


def test_straight_level_flight_tests_nothing_and_passes():
    """Straight and level: the changes are the sensors' noise, whose slope means nothing."""
    check = check_log(*flight(turning=False, climbing=False))
    assert not any(a.tested for a in check.axes) and check.problems() == []
    assert "north velocity untested (too little motion)" in check.summary()


def test_a_velocity_in_cm_per_s_is_too_large():
    problems = check_log(*(lambda t, f, e, v, h: (t, f, e, v * 100.0, h))(*flight(noise=False))).problems()
    assert any(p.startswith("the north velocity is larger than what the IMU and the attitude predict") for p in problems)


def test_gaps_are_not_integrated_over():
    """A log with a 30 s hole: windows spanning it are left out, the rest still checks."""
    t, f, e, v, h = flight()
    keep = (t < 100.0) | (t > 130.0)
    check = check_log(t[keep], f[keep], e[keep], v[keep], h[keep])
    assert check.problems() == [] and all(a.tested for a in check.axes), check.summary()


def test_a_log_too_short_is_untested():
    check = check_log(*(x[:30] for x in flight()))
    assert not any(a.tested for a in check.axes) and check.problems() == []
