"""Aerodynamic and propulsive forces and moments (Beard & McLain ch. 4; seed eq. 47-52).

All in body FRD. Every function takes scalars, NumPy arrays of samples or CasADi SX symbols
alike (the simulator's RK4 step is built once from them as a CasADi function, dynamics.py;
the discrepancy workflow calls them once for a whole flight): no branch on a value.
The seed's nonlinear lift and drag (eq. 47-51) act in the stability
frame and are rotated into the body by alpha (eq. 52); the lateral force and the moments
are linear in the stability derivatives. Gravity is added by :func:`forces_and_moments`
so that its result is the total external force, as in Beard & McLain.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .airframe import Airframe

MIN_AIRSPEED = 1e-300  # m/s: the divisor of beta's v_r / Va in still air


@dataclasses.dataclass(frozen=True)
class Deflections:
    """Control inputs: surfaces in rad (positive trailing edge down for elevator; Beard &
    McLain's signs), throttle 0..1. For an elevon airframe, elevator and aileron are the
    mixed virtual commands; rudder is then 0."""

    elevator: float = 0.0
    aileron: float = 0.0
    rudder: float = 0.0
    throttle: float = 0.0


@dataclasses.dataclass(frozen=True)
class Airflow:
    Va: float  # airspeed, m/s
    alpha: float  # angle of attack, rad
    beta: float  # sideslip, rad
    ur: float  # body-x velocity relative to the air, m/s
    vr: float
    wr: float


def airflow_from_relative(ur: float, vr: float, wr: float) -> Airflow:
    """Seed eq. 2-4: Va = |v_r|, alpha = atan(w_r / u_r), beta = asin(v_r / Va) (0 in still air:
    there v_r = 0 too, and 0 / MIN_AIRSPEED = 0)."""
    Va = np.sqrt(ur * ur + vr * vr + wr * wr)
    alpha = np.arctan2(wr, ur)
    beta = np.arcsin(vr / np.fmax(Va, MIN_AIRSPEED))
    return Airflow(Va, alpha, beta, ur, vr, wr)


def blending(alpha: float, M: float, alpha0: float) -> float:
    """Seed eq. 47: the sigmoid zeta(alpha), ~0 below stall, ~1 beyond +-alpha0.

    With A = e^{-M(alpha - alpha0)} and B = e^{M(alpha + alpha0)}, eq. 47 is
    (1 + A + B) / ((1 + A)(1 + B)) = 1 - A B / ((1 + A)(1 + B)) = 1 - s(ln A) s(ln B),
    s the logistic function, s(y) = (1 + tanh(y / 2)) / 2; this form never overflows.
    """
    return 1.0 - 0.25 * (1.0 + np.tanh(-0.5 * M * (alpha - alpha0))) * (1.0 + np.tanh(0.5 * M * (alpha + alpha0)))


def lift_coefficient(af: Airframe, alpha: float) -> float:
    """Seed eq. 48: C_L(alpha) = (1 - zeta)(C_L0 + C_Lalpha alpha) + zeta 2 sign(a) sin^2 a cos a."""
    lf = af.lift
    zeta = blending(alpha, lf.M, lf.alpha0)
    flat_plate = 2.0 * np.sign(alpha) * np.sin(alpha) ** 2 * np.cos(alpha)
    return (1.0 - zeta) * (lf.C_L0 + lf.C_Lalpha * alpha) + zeta * flat_plate


def drag_coefficient(af: Airframe, alpha: float) -> float:
    """Seed eq. 50: C_D(alpha) = C_Dp + (1-zeta)(C_L0 + C_Lalpha a)^2/(pi e AR) + zeta 2 sign(a) sin^3 a."""
    lf = af.lift
    zeta = blending(alpha, lf.M, lf.alpha0)
    induced = (lf.C_L0 + lf.C_Lalpha * alpha) ** 2 / (math.pi * af.drag.e * af.aspect_ratio)
    flat_plate = 2.0 * np.sign(alpha) * np.sin(alpha) ** 3
    return af.drag.C_Dp + (1.0 - zeta) * induced + zeta * flat_plate


def _elevator_drag(af: Airframe, delta_e: float) -> float:
    form = af.drag.delta_e_form
    if form == "abs":
        return af.drag.C_Ddelta_e * abs(delta_e)
    if form == "square":
        return af.drag.C_Ddelta_e * delta_e * delta_e
    return af.drag.C_Ddelta_e * delta_e


def propeller(af: Airframe, Va: float, throttle: float) -> tuple[float, float]:
    """Thrust T (N, along body x) and torque Q (N m, the roll moment is -Q)."""
    pr = af.propulsion
    rho = af.environment.rho
    if pr.model == "simple":
        Vd = Va + throttle * (pr.k_motor - Va)
        thrust = 0.5 * rho * pr.S_prop * pr.C_prop * Vd * (Vd - Va)
        torque = pr.k_T_P * (pr.k_Omega * throttle) ** 2
        return thrust, torque
    # motor_propeller: Beard & McLain 2nd ed., eq. 4.19-4.22
    D = pr.D_prop
    KV = (1.0 / pr.KV_rpm_per_volt) * 60.0 / (2.0 * math.pi)  # V s / rad
    KQ = KV
    V_in = pr.V_max * throttle
    a = pr.C_Q0 * rho * D ** 5 / (2.0 * math.pi) ** 2
    b = pr.C_Q1 * rho * D ** 4 * Va / (2.0 * math.pi) + KQ * KV / pr.R_motor
    c = pr.C_Q2 * rho * D ** 3 * Va ** 2 - KQ * V_in / pr.R_motor + KQ * pr.i0
    omega = (-b + np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
    thrust = (rho * D ** 4 * pr.C_T0 * omega ** 2 / (4.0 * math.pi ** 2)
              + rho * D ** 3 * pr.C_T1 * Va * omega / (2.0 * math.pi)
              + rho * D ** 2 * pr.C_T2 * Va ** 2)
    torque = (rho * D ** 5 * pr.C_Q0 * omega ** 2 / (4.0 * math.pi ** 2)
              + rho * D ** 4 * pr.C_Q1 * Va * omega / (2.0 * math.pi)
              + rho * D ** 3 * pr.C_Q2 * Va ** 2)
    return thrust, torque


@dataclasses.dataclass(frozen=True)
class ForcesMoments:
    """Total external force (N) and moment (N m) in body FRD, and the propeller's T and Q."""

    fx: float
    fy: float
    fz: float
    Mx: float
    My: float
    Mz: float
    thrust: float
    torque: float

    def as_list(self) -> list[float]:
        return [self.fx, self.fy, self.fz, self.Mx, self.My, self.Mz]


def forces_and_moments(af: Airframe, gravity_body: tuple[float, float, float], rates: tuple[float, float, float],
                       flow: Airflow, delta: Deflections) -> ForcesMoments:
    """Total force and moment on the airframe.

    ``gravity_body``: the unit gravity direction in body axes (third row of R_nb), so that
    the weight is m g * gravity_body. ``rates``: body rates (p, q, r), rad/s.
    """
    p, q, r = rates
    Va, alpha, beta = flow.Va, flow.alpha, flow.beta
    g = af.environment.g
    geo = af.geometry
    qbar_S = 0.5 * af.environment.rho * Va * Va * geo.S
    c_2V = geo.c / (2.0 * Va)
    b_2V = geo.b / (2.0 * Va)
    de, da, dr = delta.elevator, delta.aileron, delta.rudder

    # Seed eq. 49 and 51: lift and drag with pitch-rate and elevator terms.
    lift = qbar_S * (lift_coefficient(af, alpha) + af.lift.C_Lq * c_2V * q + af.lift.C_Ldelta_e * de)
    drag = qbar_S * (drag_coefficient(af, alpha) + af.drag.C_Dq * c_2V * q + _elevator_drag(af, de))
    # Seed eq. 52 (as forces): stability axes -> body axes.
    ca, sa = np.cos(alpha), np.sin(alpha)
    fx_aero = -ca * drag + sa * lift
    fz_aero = -sa * drag - ca * lift

    def lateral(cs) -> float:
        return cs.C0 + cs.Cbeta * beta + cs.Cp * b_2V * p + cs.Cr * b_2V * r + cs.Cdelta_a * da + cs.Cdelta_r * dr

    fy_aero = qbar_S * lateral(af.side_force)
    thrust, torque = propeller(af, Va, delta.throttle)
    weight = af.mass * g
    fx = weight * gravity_body[0] + fx_aero + thrust
    fy = weight * gravity_body[1] + fy_aero
    fz = weight * gravity_body[2] + fz_aero

    pm = af.pitch
    Mx = qbar_S * geo.b * lateral(af.roll_moment) - torque
    My = qbar_S * geo.c * (pm.C_m0 + pm.C_malpha * alpha + pm.C_mq * c_2V * q + pm.C_mdelta_e * de)
    Mz = qbar_S * geo.b * lateral(af.yaw_moment)
    return ForcesMoments(fx, fy, fz, Mx, My, Mz, thrust, torque)
