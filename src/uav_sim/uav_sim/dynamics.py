"""6-DOF rigid-body equations of motion (Beard & McLain ch. 3) and the RK4 integrator.

State (13): ``[pn, pe, pd, u, v, w, e0, e1, e2, e3, p, q, r]``: NED position (m), body
FRD velocity over ground (m/s), unit quaternion body -> NED (scalar first), body rates
(rad/s). Wind: the steady part in NED and a gust in body axes are combined into one NED
wind vector by the caller (see :func:`derivatives`).
"""
from __future__ import annotations

import dataclasses
import warnings

import casadi as ca
import numpy as np

from .aerodynamics import Airflow, Deflections, ForcesMoments, airflow_from_relative, forces_and_moments
from .airframe import Airframe

N_STATE = 13


@dataclasses.dataclass(frozen=True)
class InertiaTerms:
    """Beard & McLain eq. 3.13: the Gamma coefficients of the rotational dynamics."""

    G: tuple[float, ...]  # Gamma_1 .. Gamma_8 (index 0 unused)
    Jy: float

    @classmethod
    def of(cls, af: Airframe) -> "InertiaTerms":
        Jx, Jy, Jz, Jxz = af.inertia.Jx, af.inertia.Jy, af.inertia.Jz, af.inertia.Jxz
        gam = Jx * Jz - Jxz ** 2
        G = (
            0.0,
            Jxz * (Jx - Jy + Jz) / gam,
            (Jz * (Jz - Jy) + Jxz ** 2) / gam,
            Jz / gam,
            Jxz / gam,
            (Jz - Jx) / Jy,
            Jxz / Jy,
            ((Jx - Jy) * Jx + Jxz ** 2) / gam,
            Jx / gam,
        )
        return cls(G, Jy)


def airflow_of_state(x, wind_ned) -> Airflow:
    """Airflow (Va, alpha, beta) from the state and the total wind in NED (seed eq. 2-5)."""
    e0, e1, e2, e3 = x[6], x[7], x[8], x[9]
    wn, we, wd = wind_ned
    # v_r^b = v^b - R_n^b v_w^n, with R_n^b the transpose of R_nb.
    ur = x[3] - ((e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3) * wn + 2 * (e1 * e2 + e3 * e0) * we
                 + 2 * (e1 * e3 - e2 * e0) * wd)
    vr = x[4] - (2 * (e1 * e2 - e3 * e0) * wn + (e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3) * we
                 + 2 * (e2 * e3 + e1 * e0) * wd)
    wr = x[5] - (2 * (e1 * e3 + e2 * e0) * wn + 2 * (e2 * e3 - e1 * e0) * we
                 + (e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2) * wd)
    return airflow_from_relative(ur, vr, wr)


def gravity_direction(x) -> tuple[float, float, float]:
    """The unit vector of gravity (NED down) in body axes: third row of R_nb."""
    e0, e1, e2, e3 = x[6], x[7], x[8], x[9]
    return (2 * (e1 * e3 - e2 * e0), 2 * (e2 * e3 + e1 * e0), e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2)


def rigid_body_derivatives(x, fm: ForcesMoments, af: Airframe, inertia: InertiaTerms) -> list[float]:
    """Beard & McLain eq. 3.14-3.17 with the quaternion kinematics (their eq. B.3)."""
    u, v, w = x[3], x[4], x[5]
    e0, e1, e2, e3 = x[6], x[7], x[8], x[9]
    p, q, r = x[10], x[11], x[12]
    m = af.mass
    # position: R_nb v^b
    pn_dot = (e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3) * u + 2 * (e1 * e2 - e3 * e0) * v + 2 * (e1 * e3 + e2 * e0) * w
    pe_dot = 2 * (e1 * e2 + e3 * e0) * u + (e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3) * v + 2 * (e2 * e3 - e1 * e0) * w
    pd_dot = 2 * (e1 * e3 - e2 * e0) * u + 2 * (e2 * e3 + e1 * e0) * v + (e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2) * w
    u_dot = r * v - q * w + fm.fx / m
    v_dot = p * w - r * u + fm.fy / m
    w_dot = q * u - p * v + fm.fz / m
    e0_dot = 0.5 * (-p * e1 - q * e2 - r * e3)
    e1_dot = 0.5 * (p * e0 + r * e2 - q * e3)
    e2_dot = 0.5 * (q * e0 - r * e1 + p * e3)
    e3_dot = 0.5 * (r * e0 + q * e1 - p * e2)
    G = inertia.G
    p_dot = G[1] * p * q - G[2] * q * r + G[3] * fm.Mx + G[4] * fm.Mz
    q_dot = G[5] * p * r - G[6] * (p * p - r * r) + fm.My / inertia.Jy
    r_dot = G[7] * p * q - G[1] * q * r + G[4] * fm.Mx + G[8] * fm.Mz
    return [pn_dot, pe_dot, pd_dot, u_dot, v_dot, w_dot, e0_dot, e1_dot, e2_dot, e3_dot, p_dot, q_dot, r_dot]


def derivatives(x, delta: Deflections, wind_ned, af: Airframe, inertia: InertiaTerms | None = None):
    """State derivative and the forces/moments, for the total wind ``wind_ned`` (m/s, NED)."""
    inertia = inertia or InertiaTerms.of(af)
    flow = airflow_of_state(x, wind_ned)
    fm = forces_and_moments(af, gravity_direction(x), (x[10], x[11], x[12]), flow, delta)
    return rigid_body_derivatives(x, fm, af, inertia), fm, flow


def rk4_step(x, dt: float, delta: Deflections, wind_ned, af: Airframe, inertia: InertiaTerms):
    """One classical RK4 step with inputs and wind held over the step; renormalises the
    quaternion. ``x``: a NumPy array (13,), or a CasADi SX column, from which :class:`RK4`
    builds its compiled step."""
    symbolic = isinstance(x, ca.SX)
    vector = ca.vertcat if symbolic else (lambda *parts: np.asarray(parts, float))

    def f(state):
        return vector(*derivatives(state, delta, wind_ned, af, inertia)[0])

    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    xn = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    quaternion = xn[6:10] / np.sqrt(xn[6] ** 2 + xn[7] ** 2 + xn[8] ** 2 + xn[9] ** 2)
    if symbolic:
        return ca.vertcat(xn[0:6], quaternion, xn[10:13])
    return np.concatenate([xn[0:6], quaternion, xn[10:13]])


class RK4:
    """:func:`rk4_step` for one airframe and dt as a CasADi function, built once from the same
    equations (:func:`derivatives` on SX symbols) and run by CasADi's SX virtual machine on
    arrays this object owns (``Function.buffer()``: no conversion per call): the NumPy step's
    arithmetic to rounding (1e-15 per step) in a tenth of its time. Not thread-safe (one
    buffer)."""

    def __init__(self, af: Airframe, inertia: InertiaTerms, dt: float):
        arg = ca.SX.sym("x_delta_wind", N_STATE + 4 + 3)  # state, (elevator, aileron, rudder, throttle), wind NED
        x, d, w = arg[:N_STATE], arg[N_STATE:N_STATE + 4], arg[N_STATE + 4:]
        with warnings.catch_warnings():  # NumPy ufuncs on SX: CasADi's legacy dispatch, as intended
            warnings.simplefilter("ignore", FutureWarning)
            xn = rk4_step(x, dt, Deflections(d[0], d[1], d[2], d[3]), (w[0], w[1], w[2]), af, inertia)
        self._f = ca.Function("rk4_step", [arg], [xn])
        self._arg, self._res = np.zeros(arg.shape[0]), np.zeros(N_STATE)
        self._buffer, self._evaluate = self._f.buffer()
        self._buffer.set_arg(0, memoryview(self._arg))
        self._buffer.set_res(0, memoryview(self._res))

    def __call__(self, x: np.ndarray, delta: Deflections, wind_ned) -> np.ndarray:
        """The state one step on (a new array)."""
        a = self._arg
        a[:N_STATE] = x
        a[N_STATE:N_STATE + 4] = (delta.elevator, delta.aileron, delta.rudder, delta.throttle)
        a[N_STATE + 4:] = wind_ned
        self._evaluate()
        return self._res.copy()
