"""The node's ROS-free input side: frame conversions and time alignment."""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from airdata_estimator.ros_inputs import (InputBuffer, SampleAssembler, airspeed_from_differential_pressure,
                                          enu_to_ned, flu_to_frd, quaternion_enu_flu_to_euler_ned_frd)


def test_frames():
    np.testing.assert_allclose(enu_to_ned([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0])  # east, north, up -> N, E, D
    np.testing.assert_allclose(flu_to_frd([1.0, 2.0, 3.0]), [1.0, -2.0, -3.0])
    # level, nose north: ENU yaw 90 deg
    q = Rotation.from_euler("ZYX", [math.pi / 2, 0.0, 0.0]).as_quat()
    np.testing.assert_allclose(quaternion_enu_flu_to_euler_ned_frd(*q), [0.0, 0.0, 0.0], atol=1e-12)
    # nose 10 deg up, right wing 20 deg down, heading east (NED yaw 90 deg = ENU yaw 0)
    q = Rotation.from_euler("ZYX", [0.0, -math.radians(10), math.radians(20)]).as_quat()
    np.testing.assert_allclose(quaternion_enu_flu_to_euler_ned_frd(*q),
                               [math.radians(20), math.radians(10), math.pi / 2], atol=1e-12)


def test_quaternion_conversion_matches_scipy_on_random_attitudes():
    """The closed form against scipy's Rotation (the reference), on 500 random attitudes with
    pitch within +-85 deg, and for a quaternion 5 % off unit length (normalised)."""
    rng = np.random.default_rng(3)
    R_enu_ned = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    for _ in range(500):
        roll, yaw = rng.uniform(-math.pi, math.pi, 2)
        pitch = rng.uniform(-math.radians(85), math.radians(85))
        R_ned_frd = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
        q = Rotation.from_matrix(R_enu_ned @ R_ned_frd @ np.diag([1.0, -1.0, -1.0])).as_quat()
        got = quaternion_enu_flu_to_euler_ned_frd(*q)
        np.testing.assert_allclose(np.angle(np.exp(1j * (np.array(got) - [roll, pitch, yaw]))), 0.0, atol=1e-9)
        np.testing.assert_allclose(quaternion_enu_flu_to_euler_ned_frd(*(1.05 * q)), got, atol=1e-12)


def test_pitot_pressure():
    assert airspeed_from_differential_pressure(0.5 * 1.225 * 18.0 ** 2, 1.225) == pytest.approx(18.0)
    assert airspeed_from_differential_pressure(-0.5 * 1.225 * 4.0, 1.225) == pytest.approx(-2.0)


def test_interpolation_no_extrapolation_and_hold():
    b = InputBuffer(1, max_age=0.5)
    for t in (0.0, 0.2, 0.4):
        b.add(t, (10.0 * t,))
    assert b.at(-0.1) is None  # before the first message: nothing
    assert b.at(0.3)[0] == pytest.approx(3.0)  # interpolated
    assert b.at(0.6)[0] == pytest.approx(4.0)  # latest-before, 0.2 s old: held
    assert b.at(1.0) is None  # 0.6 s old: stale


def test_angles_interpolate_across_pi_and_bad_messages_are_rejected():
    b = InputBuffer(1, angles=(0,), max_age=0.5)
    b.add(0.0, (math.pi - 0.1,))
    b.add(0.1, (-math.pi + 0.1,))
    assert abs(b.at(0.05)[0]) == pytest.approx(math.pi)
    assert not b.add(0.2, (math.nan,))
    assert not b.add(0.1, (0.0,))  # duplicate stamp
    assert not b.add(-1.0, (0.0,))  # far too old
    assert b.add(0.15, (-math.pi + 0.2,))  # slightly out of order: inserted
    assert b.stats.rejected == 3 and b.stats.received == 6


def test_sample_needs_every_role():
    a = SampleAssembler()
    sample, missing = a.sample(0.0)
    assert sample is None and set(missing) == {"imu", "attitude", "gnss_velocity", "pitot", "altitude"}
    for t in (0.0, 0.1):
        a.buffers["imu"].add(t, (0.0, 0.0, -9.8, 0.01))
        a.buffers["attitude"].add(t, (0.0, 0.05, 1.0))
        a.buffers["gnss_velocity"].add(t, (10.0, 5.0, 0.0))
        a.buffers["pitot"].add(t, (17.0,))
    a.buffers["altitude"].add(0.0, (100.0,))
    sample, missing = a.sample(0.05)
    assert missing == [] and sample.fz == pytest.approx(-9.8) and sample.h == 100.0
    assert sample.euler == pytest.approx((0.0, 0.05, 1.0)) and sample.v_ned == pytest.approx((10.0, 5.0, 0.0))


def test_a_pitot_gone_for_the_timeout_forms_samples_without_it():
    """A late pitot is waited for (no sample); one silent for pitot_timeout (s) is gone: the
    sample is formed with pitot NaN."""
    a = SampleAssembler(pitot_timeout=2.0)
    for k in range(40):
        t = 0.1 * k
        a.buffers["imu"].add(t, (0.0, 0.0, -9.8, 0.0))
        a.buffers["attitude"].add(t, (0.0, 0.0, 0.0))
        a.buffers["gnss_velocity"].add(t, (18.0, 0.0, 0.0))
        a.buffers["altitude"].add(t, (100.0,))
        if k <= 5:
            a.buffers["pitot"].add(t, (18.0,))
    sample, missing = a.sample(1.5)  # pitot last at 0.5 s: stale, but not gone
    assert sample is None and missing == ["pitot"]
    sample, missing = a.sample(2.6)  # 2.1 s without a pitot message: gone
    assert missing == ["pitot"] and math.isnan(sample.pitot) and sample.h == 100.0
    b = SampleAssembler(pitot_timeout=2.0)  # never a pitot message
    for k in range(40):
        t = 0.1 * k
        for role, v in (("imu", (0.0, 0.0, -9.8, 0.0)), ("attitude", (0.0, 0.0, 0.0)), ("gnss_velocity", (18.0, 0.0, 0.0)),
                        ("altitude", (100.0,))):
            b.buffers[role].add(t, v)
    assert b.sample(1.0)[0] is None and b.sample(2.5)[0] is None  # 1.5 s since the first sample time
    assert math.isnan(b.sample(3.1)[0].pitot)


def test_ready_when_every_role_has_reached_the_sample_time():
    """``ready(t)``: the node may run t on its last input; GNSS must reach t + latency; a gone
    pitot does not hold a sample up, a late one does."""
    a = SampleAssembler(gnss_latency=0.1, pitot_timeout=2.0)
    inputs = {"imu": (0.0, 0.0, -9.8, 0.0), "attitude": (0.0, 0.0, 0.0), "gnss_velocity": (18.0, 0.0, 0.0),
              "altitude": (100.0,), "pitot": (18.0,)}
    for role in inputs:
        a.buffers[role].add(1.0, inputs[role])
    assert not a.ready(1.0)  # the GNSS velocity of 1.0 s arrives stamped 1.1 s
    a.buffers["gnss_velocity"].add(1.1, inputs["gnss_velocity"])
    assert a.ready(1.0) and not a.ready(1.05)
    sample, missing = a.sample(1.0)
    assert missing == [] and sample.pitot == 18.0
    for k in range(1, 30):  # the pitot falls silent after 1.0 s
        for role in ("imu", "attitude", "altitude"):
            a.buffers[role].add(1.0 + 0.1 * k, inputs[role])
        a.buffers["gnss_velocity"].add(1.1 + 0.1 * k, inputs["gnss_velocity"])
    assert not a.ready(2.0)  # 1 s without a pitot: late, waited for
    assert a.ready(3.1)  # 2.1 s: gone
    assert math.isnan(a.sample(3.1)[0].pitot)


def test_first_time_is_the_first_grid_time_every_role_reaches():
    """The node's grid starts at the earliest multiple of the period at which every role has a
    message at or before it (GNSS: its stamp less the latency); None while a role is silent."""
    a = SampleAssembler(gnss_latency=0.1)
    inputs = {"imu": (0.0, 0.0, -9.8, 0.0), "attitude": (0.0, 0.0, 0.0), "gnss_velocity": (18.0, 0.0, 0.0),
              "altitude": (100.0,), "pitot": (18.0,)}
    firsts = {"imu": 12.21, "attitude": 12.25, "gnss_velocity": 12.4, "altitude": 12.0}
    for role, t in firsts.items():
        a.buffers[role].add(t, inputs[role])
    assert a.first_time(0.1) is None  # no pitot yet
    a.buffers["pitot"].add(12.33, inputs["pitot"])
    assert a.first_time(0.1) == pytest.approx(12.4)  # the pitot's 12.33, rounded up to the grid
    a.buffers["pitot"].add(12.2, inputs["pitot"])  # an older one, out of order
    assert a.first_time(0.1) == pytest.approx(12.3)  # now the GNSS: 12.4 s is the velocity of 12.3 s
    assert a.sample(12.3)[1] == [] and a.sample(12.2)[0] is None  # formable there, not before
    b = SampleAssembler()
    for role in inputs:
        b.buffers[role].add(0.0, inputs[role])
    assert b.first_time(0.1) == 0.0  # on the grid already: not rounded up
    assert b.ready(b.first_time(0.1))


def test_covariance_ned_to_enu():
    from airdata_estimator.ros_inputs import covariance_ned_to_enu
    cov = np.array([[1.0, 0.1, 0.2], [0.1, 2.0, 0.3], [0.2, 0.3, 3.0]])  # N, E, D
    enu = covariance_ned_to_enu(cov)
    # E, N, U: variances swapped in x, y; a covariance with down changes sign with up
    np.testing.assert_allclose(enu, [[2.0, 0.1, -0.3], [0.1, 1.0, -0.2], [-0.3, -0.2, 3.0]])


def test_horizontal_and_vertical_velocity_each_at_their_own_latency():
    """Settings.gnss_latencies (0.2, 0.0): north and east from the message stamped t + 0.2,
    down from t; ready once the later of the two has come."""
    a = SampleAssembler(gnss_latency=(0.2, 0.0))
    for k in range(30):
        t = 0.1 * k
        for role, v in (("imu", (0.0, 0.0, -9.8, 0.0)), ("attitude", (0.0, 0.0, 0.0)), ("altitude", (100.0,)),
                        ("pitot", (18.0,))):
            a.buffers[role].add(t, v)
        a.buffers["gnss_velocity"].add(t, (10.0 * t, 0.0, t))  # north and down: their stamp's time
    assert a.ready(2.7) and not a.ready(2.75)
    sample, missing = a.sample(1.0)
    assert missing == [] and sample.v_ned[0] == pytest.approx(12.0) and sample.v_ned[2] == pytest.approx(1.0)


def test_a_vertical_velocity_of_its_own_source_gives_the_down_velocity():
    """``vertical_velocity``: north and east from the GNSS message (at the horizontal latency),
    down from the other role (at the vertical one); a sample waits for both."""
    a = SampleAssembler(gnss_latency=(0.2, 0.0), vertical_velocity=True)
    for k in range(30):
        t = 0.1 * k
        for role, v in (("imu", (0.0, 0.0, -9.8, 0.0)), ("attitude", (0.0, 0.0, 0.0)), ("altitude", (100.0,)),
                        ("pitot", (18.0,))):
            a.buffers[role].add(t, v)
        a.buffers["gnss_velocity"].add(t, (10.0 * t, 0.0, 0.0))  # the raw message: no vertical velocity
        if k < 20:
            a.buffers["vertical_velocity"].add(t, (t,))
    sample, missing = a.sample(1.0)
    assert missing == [] and sample.v_ned[0] == pytest.approx(12.0) and sample.v_ned[2] == pytest.approx(1.0)
    assert a.ready(1.9) and not a.ready(2.0)  # the down velocity has come up to 1.9 s only
