import math

import numpy as np
import pytest

from uav_sim.airframe import load_airframe
from uav_sim.aerodynamics import Deflections, airflow_from_relative
from uav_sim.dynamics import RK4, InertiaTerms, rk4_step
from uav_sim.rotations import euler_to_quaternion
from uav_sim.trim import TrimError, compute_trim


def test_x8_trim_at_18_mps():
    trim = compute_trim(load_airframe("x8"), 18.0)
    assert trim.residual < 1e-6
    assert math.radians(0.0) < trim.alpha < math.radians(6.0)  # cruise alpha of a flying wing
    assert 0.1 < trim.throttle < 0.6
    assert trim.theta == pytest.approx(trim.alpha, abs=1e-3)  # level: gamma = theta - alpha ~ 0
    assert abs(trim.phi) < math.radians(1.0) and trim.rudder == 0.0  # no rudder


def test_trim_holds_when_integrated():
    """Open loop from the trim in still air: after 2 s the airspeed, attitude and rates barely move."""
    af = load_airframe("x8")
    trim = compute_trim(af, 18.0)
    x = trim.state(altitude=100.0)
    x0 = x.copy()
    inertia = InertiaTerms.of(af)
    for _ in range(200):
        x = rk4_step(x, 0.01, trim.deflections, (0.0, 0.0, 0.0), af, inertia)
    np.testing.assert_allclose(x[3:], x0[3:], atol=1e-6)
    assert x[0] == pytest.approx(36.0, rel=1e-6) and x[2] == pytest.approx(-100.0, abs=1e-6)


@pytest.mark.parametrize("name", ["x8", "aerosonde"])
def test_compiled_rk4_step_is_the_numpy_step(name):
    """The simulator's RK4 (one CasADi function built from the same equations) against the
    NumPy step, at drawn states (roll to 60 deg; body w up to +-10 m/s and wind, so alpha
    beyond the X8's stall blending), controls and winds: the same to rounding."""
    af = load_airframe(name)
    inertia = InertiaTerms.of(af)
    compiled = RK4(af, inertia, 0.01)
    rng = np.random.default_rng(7)
    for _ in range(50):
        x = compute_trim(af, 18.0 if name == "x8" else 25.0).state(altitude=100.0)
        x[3:6] += rng.normal(0.0, [3.0, 2.0, 5.0])
        roll, pitch, yaw = rng.uniform(-1.0, 1.0, 3) * [1.05, 0.4, math.pi]
        x[6:10] = euler_to_quaternion(roll, pitch, yaw)
        x[10:13] = rng.normal(0.0, 0.5, 3)
        delta = Deflections(*rng.uniform(-0.3, 0.3, 3), rng.uniform(0.0, 1.0))
        wind = rng.normal(0.0, 5.0, 3)
        np.testing.assert_allclose(compiled(x, delta, wind), rk4_step(x, 0.01, delta, wind, af, inertia),
                                   rtol=1e-12, atol=1e-12)


def test_sideslip_in_still_air_is_zero():
    assert airflow_from_relative(0.0, 0.0, 0.0).beta == 0.0
    flows = airflow_from_relative(np.array([0.0, 10.0]), np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    np.testing.assert_allclose(flows.beta, [0.0, math.asin(1.0 / math.sqrt(101.0))], rtol=1e-15)


@pytest.mark.parametrize("name, speed", [("x8", 18.0), ("aerosonde", 25.0)])
def test_climbing_trim_climbs(name, speed):
    af = load_airframe(name)
    gamma = 0.05
    trim = compute_trim(af, speed, gamma)
    level = compute_trim(af, speed, 0.0)
    assert trim.residual < 1e-6
    assert trim.throttle > level.throttle
    x = trim.state()
    inertia = InertiaTerms.of(af)
    h0 = -x[2]
    for _ in range(100):
        x = rk4_step(x, 0.01, trim.deflections, (0.0, 0.0, 0.0), af, inertia)
    assert -x[2] - h0 == pytest.approx(speed * math.sin(gamma), rel=1e-4)


def test_infeasible_climb_is_an_error():
    with pytest.raises(TrimError, match="throttle"):
        compute_trim(load_airframe("x8"), 18.0, 0.4)
