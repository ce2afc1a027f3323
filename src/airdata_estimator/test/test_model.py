"""The model functions (seed eq. 1-24) against values derived by hand."""
import math

import numpy as np
import pytest

from airdata_estimator.model import FUNCTIONS

F = FUNCTIONS


def _u(vb=(18.0, 0.0, 1.0), pitot=18.0, euler=(0.0, 0.0, 0.0), h=100.0):
    return np.array([*vb, pitot, *euler, h])


def test_level_north_no_wind():
    x, p, u = np.zeros(3), np.array([0, 0, 0, 0.01, 0.5, 1.0]), _u()
    Va, a_aero, a_wind, beta = np.asarray(F["outputs"](x, u, p, -9.81)).ravel()
    assert Va == pytest.approx(math.hypot(18.0, 1.0))
    assert a_wind == pytest.approx(math.atan2(1.0, 18.0))
    assert beta == 0.0
    # eq. 1 inverted: f_z = -Va^2 (K C_L0 + K C_La alpha)
    assert a_aero == pytest.approx((9.81 / Va ** 2 - 0.01) / 0.5)
    fz, ub = np.asarray(F["h"](x, u, p)).ravel()
    assert fz == pytest.approx(-(18.0 ** 2 + 1.0) * (0.01 + 0.5 * math.atan2(1.0, 18.0)))
    assert ub == pytest.approx(18.0)  # no wind: u^b = gamma u_r^m


def test_wind_triangle_with_yaw_and_steady_plus_turbulent_wind():
    """Heading east (yaw 90 deg): body x = east, body y = south. Wind from the east at 6 m/s
    (NED (0, -6, 0)) plus a turbulent gust of 1 m/s north."""
    yaw = math.pi / 2
    vb = (12.0, 0.0, 0.0)  # ground speed 12 m/s east
    u = _u(vb=vb, pitot=18.0, euler=(0.0, 0.0, yaw))
    p = np.array([0.0, -6.0, 0.0, 0.01, 0.5, 1.0])
    x = np.array([1.0, 0.0, 0.0])
    # v_r^b = v^b - R_n^b v_w^n: wind (1, -6, 0) NED = body (x: -6, y: -1)  -> v_r = (18, 1, 0)
    Va, _, a_wind, beta = np.asarray(F["outputs"](x, u, p, -9.81)).ravel()
    assert Va == pytest.approx(math.hypot(18.0, 1.0))
    assert beta == pytest.approx(math.asin(1.0 / Va))
    assert a_wind == pytest.approx(0.0, abs=1e-12)
    # V_a-bar (eq. 22) uses the steady wind only: (18, 0, 0)
    assert float(F["vbar"](u, p)) == pytest.approx(18.0)
    fz, ub = np.asarray(F["h"](x, u, p)).ravel()
    assert fz == pytest.approx(-18.0 ** 2 * 0.01)  # alpha = 0 from the total wind
    assert ub == pytest.approx(-6.0 + 18.0)  # body-x wind + gamma * pitot


def test_pitot_scale_enters_row_two():
    p = np.array([0, 0, 0, 0.01, 0.5, 1.15])
    assert float(F["h"](np.zeros(3), _u(pitot=10.0), p)[1]) == pytest.approx(11.5)


def test_turbulence_dynamics_and_noise_scaling():
    """Eq. 19: f = -V_a-bar x / L; eq. 20 (as eq. 8) with the MIL-F-8785C intensities."""
    h = 100.0
    Lu = h / (0.177 + 0.0027 * h) ** 1.2
    u, p = _u(vb=(18.0, 0.0, 0.0), h=h), np.array([0, 0, 0, 0.01, 0.5, 1.0])
    x = np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(np.asarray(F["f"](x, u, p)).ravel(), -18.0 * x / [Lu, Lu, h])
    w6, dt = 6.0, 0.1
    sigma_w = 0.6
    sigma_u = sigma_w / (0.177 + 0.0027 * h) ** 0.4
    w = np.asarray(F["w"](u, p, np.ones(3), dt, w6)).ravel()
    np.testing.assert_allclose(w, [sigma_u * math.sqrt(2 * dt * 18 / Lu)] * 2 + [sigma_w * math.sqrt(2 * dt * 18 / h)])


def test_alpha_aero_falls_back_while_lift_slope_is_zero():
    x, p, u = np.zeros(3), np.array([0, 0, 0, 0.01, 0.0, 1.0]), _u()
    _, a_aero, a_wind, _ = np.asarray(F["outputs"](x, u, p, -9.81)).ravel()
    assert a_aero == a_wind and math.isfinite(a_aero)


@pytest.mark.parametrize("kcla", [0.0, 0.001])
def test_alpha_aero_falls_back_outside_the_linear_lift_range(kcla):
    """Eq. 1 inverted with an unlearnt K*C_Lalpha would give alpha of hundreds of degrees:
    alpha_aero is then alpha_wind (model.ALPHA_AERO_MAX)."""
    x, p, u = np.zeros(3), np.array([0, 0, 0, 0.01, kcla, 1.0]), _u()
    Va, a_aero, a_wind, beta = np.asarray(F["outputs"](x, u, p, -9.81)).ravel()
    assert a_aero == a_wind


def test_evaluate_gives_the_functions_numbers():
    """model.evaluate (buffered, no DM conversion) against the ordinary call, at drawn inputs."""
    from airdata_estimator.model import evaluate
    rng = np.random.default_rng(3)
    for _ in range(50):
        x = rng.normal(0.0, 1.0, 3)
        u = _u(vb=rng.normal((18.0, 0.0, 1.0), 2.0), pitot=rng.uniform(10, 25),
               euler=rng.uniform(-1.0, 1.0, 3), h=rng.uniform(0.0, 400.0))
        p = np.array([*rng.normal(0.0, 5.0, 3), rng.uniform(0, 0.05), rng.uniform(0.1, 1.0), rng.uniform(0.8, 1.3)])
        fz, w6 = rng.uniform(-15.0, -5.0), rng.uniform(0.0, 12.0)
        np.testing.assert_array_equal(evaluate("outputs", x, u, p, fz), np.asarray(F["outputs"](x, u, p, fz)).ravel())
        np.testing.assert_array_equal(evaluate("h", x, u, p), np.asarray(F["h"](x, u, p)).ravel())
        np.testing.assert_array_equal(evaluate("sigma", u[7], w6), np.asarray(F["sigma"](u[7], w6)).ravel())


def test_evaluate_is_safe_across_threads():
    """Each thread has its own buffers: concurrent calls do not mix their numbers."""
    import concurrent.futures
    from airdata_estimator.model import evaluate

    def run(k):
        x, p = np.full(3, 0.1 * k), np.array([k, -k, 0.0, 0.01, 0.5, 1.0])
        return all(np.array_equal(evaluate("h", x, _u(), p), np.asarray(F["h"](x, _u(), p)).ravel())
                   for _ in range(300))

    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        assert all(pool.map(run, range(8)))
