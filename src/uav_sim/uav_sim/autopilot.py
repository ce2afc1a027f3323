"""Autopilot after Beard & McLain chapter 6: successive loop closure.

Lateral: course -> roll command (PI, plus the coordinated-turn roll for a commanded course
rate), roll -> aileron (PD with a small integrator). Longitudinal: altitude -> pitch
command (PI, plus the flight-path angle of the commanded climb rate), pitch -> elevator
(PD); airspeed -> throttle (PI). Airframes with a rudder also hold zero sideslip (P).
All outputs saturate, and integrators stop while their loop saturates (anti-windup by
conditional integration). The commanded altitude moves toward its target at a limited
climb rate (the reference the loops track), so a step command does not saturate the pitch.

**Gains are derived from the trim-linearised model** (Beard & McLain section 6.1): the
coefficients a_phi1, a_phi2, a_theta1..3, a_V1, a_V2 of the transfer functions are the
partial derivatives of the full nonlinear model at the trim, by central differences
(``design_gains``), and the gains follow from the book's formulas for the chosen
bandwidths and damping (``Tuning``: the airframe file's ``autopilot`` section, the X8's
defaults unless it says otherwise). The autopilot reads the true state (as the seed's
simulated autopilot does); the estimator never sees it.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .aerodynamics import Deflections
from .airframe import Airframe
from .dynamics import InertiaTerms, airflow_of_state, derivatives
from .rotations import R_nb, quaternion_to_euler, wrap_angle
from .trim import Trim, trim_state


@dataclasses.dataclass(frozen=True)
class Gains:
    kp_phi: float
    kd_phi: float
    ki_phi: float
    kp_chi: float
    ki_chi: float
    kp_theta: float
    kd_theta: float
    kp_h: float
    ki_h: float
    kp_V: float
    ki_V: float
    kp_beta: float
    # the linearised-model coefficients the gains come from
    a_phi1: float
    a_phi2: float
    a_theta1: float
    a_theta2: float
    a_theta3: float
    a_V1: float
    a_V2: float


def _partial(f, x0: float, h: float) -> float:
    return (f(x0 + h) - f(x0 - h)) / (2.0 * h)


def design_gains(af: Airframe, trim: Trim) -> Gains:
    """Gains from the linearised model at ``trim`` (Beard & McLain eq. 6.x, see module doc)
    with the airframe's tuning (its file's ``autopilot`` section)."""
    inertia = InertiaTerms.of(af)
    Va = trim.airspeed
    x0 = trim.state()
    d0 = trim.deflections
    g = af.environment.g

    def xdot(x=x0, d=d0):
        return derivatives(x, d, (0.0, 0.0, 0.0), af, inertia)[0]

    def with_state(i, value):
        x = x0.copy()
        x[i] = value
        return x

    # roll: p_dot = -a_phi1 p + a_phi2 delta_a
    a_phi1 = -_partial(lambda p: xdot(with_state(10, p))[10], 0.0, 1e-4)
    a_phi2 = _partial(lambda da: xdot(d=dataclasses.replace(d0, aileron=da))[10], d0.aileron, 1e-4)
    # pitch: q_dot = -a_theta1 q - a_theta2 theta + a_theta3 delta_e (alpha follows theta)
    a_theta1 = -_partial(lambda q: xdot(with_state(11, q))[11], 0.0, 1e-4)

    def q_dot_at_alpha(alpha):
        return xdot(trim_state(Va, alpha, trim.beta, trim.phi, trim.theta))[11]

    a_theta2 = -_partial(q_dot_at_alpha, trim.alpha, 1e-4)
    a_theta3 = _partial(lambda de: xdot(d=dataclasses.replace(d0, elevator=de))[11], d0.elevator, 1e-4)

    # airspeed: V_dot = -a_V1 V + a_V2 delta_t
    def V_dot(x, d):
        xd = xdot(x, d)
        return (x[3] * xd[3] + x[4] * xd[4] + x[5] * xd[5]) / math.sqrt(x[3] ** 2 + x[4] ** 2 + x[5] ** 2)

    a_V1 = -_partial(lambda V: V_dot(trim_state(V, trim.alpha, trim.beta, trim.phi, trim.theta), d0), Va, 1e-3)
    a_V2 = _partial(lambda dt: V_dot(x0, dataclasses.replace(d0, throttle=dt)), d0.throttle, 1e-4)

    t = af.autopilot
    kp_phi = t.delta_a_max / t.e_phi_max * math.copysign(1.0, a_phi2)
    wn_phi = math.sqrt(abs(a_phi2) * t.delta_a_max / t.e_phi_max)
    kd_phi = (2.0 * t.zeta_phi * wn_phi - a_phi1) / a_phi2
    wn_chi = wn_phi / t.W_chi
    kp_chi = 2.0 * t.zeta_chi * wn_chi * Va / g
    ki_chi = wn_chi ** 2 * Va / g

    kp_theta = t.delta_e_max / t.e_theta_max * math.copysign(1.0, a_theta3)
    wn_theta = math.sqrt(a_theta2 + t.delta_e_max / t.e_theta_max * abs(a_theta3))
    kd_theta = (2.0 * t.zeta_theta * wn_theta - a_theta1) / a_theta3
    K_theta_DC = kp_theta * a_theta3 / (a_theta2 + kp_theta * a_theta3)
    wn_h = wn_theta / t.W_h
    kp_h = 2.0 * t.zeta_h * wn_h / (K_theta_DC * Va)
    ki_h = wn_h ** 2 / (K_theta_DC * Va)

    ki_V = t.omega_V ** 2 / a_V2
    kp_V = (2.0 * t.zeta_V * t.omega_V - a_V1) / a_V2

    kp_beta = t.delta_r_max / t.e_beta_max if af.controls.has_rudder else 0.0
    return Gains(kp_phi, kd_phi, t.ki_phi * kp_phi, kp_chi, ki_chi, kp_theta, kd_theta, kp_h, ki_h,
                 kp_V, ki_V, kp_beta, a_phi1, a_phi2, a_theta1, a_theta2, a_theta3, a_V1, a_V2)


@dataclasses.dataclass(frozen=True)
class Command:
    airspeed: float  # m/s
    altitude: float  # m above ground
    course: float  # rad, from north, clockwise
    course_rate: float = 0.0  # rad/s, feed-forward for circles


def saturate(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


class PI:
    """PI with output limits [lo, hi] and conditional integration (anti-windup): the
    integrator only moves while the output is inside its limits or the error drives it back."""

    def __init__(self, kp: float, ki: float, lo: float, hi: float):
        self.kp, self.ki, self.lo, self.hi = kp, ki, lo, hi
        self.integral = 0.0

    def update(self, error: float, dt: float, feedforward: float = 0.0) -> float:
        trial = feedforward + self.kp * error + self.ki * (self.integral + error * dt)
        if self.lo < trial < self.hi or (trial >= self.hi) != (self.ki * error > 0.0):
            self.integral += error * dt
        return min(self.hi, max(self.lo, feedforward + self.kp * error + self.ki * self.integral))


class Autopilot:
    """``update(x, wind_ned, command, dt) -> Deflections``, called every integration step."""

    def __init__(self, af: Airframe, trim: Trim):
        self.af = af
        self.trim = trim
        self.tuning = tuning = af.autopilot
        self.gains = design_gains(af, trim)
        gn = self.gains
        self._course = PI(gn.kp_chi, gn.ki_chi, -tuning.phi_max, tuning.phi_max)
        self._roll_i = 0.0
        self._altitude = PI(gn.kp_h, gn.ki_h, -tuning.theta_max, tuning.theta_max)
        self._speed = PI(gn.kp_V, gn.ki_V, 0.0, 1.0)
        self._h_ref: float | None = None

    def update(self, x: np.ndarray, wind_ned, cmd: Command, dt: float) -> Deflections:
        af, gn, t = self.af, self.gains, self.tuning
        phi, theta, _psi = quaternion_to_euler(x[6:10])
        p, q = x[10], x[11]
        flow = airflow_of_state(x, wind_ned)
        h = -x[2]
        # ground velocity (NED) and course
        v_n = R_nb(x[6:10]) @ x[3:6]
        Vg = math.hypot(v_n[0], v_n[1])
        chi = math.atan2(v_n[1], v_n[0])

        # lateral: course -> roll -> aileron
        phi_ff = math.atan(Vg * cmd.course_rate / af.environment.g)
        phi_c = self._course.update(wrap_angle(cmd.course - chi), dt, feedforward=phi_ff)
        e_phi = phi_c - phi
        aileron = gn.kp_phi * e_phi - gn.kd_phi * p + gn.ki_phi * self._roll_i
        if abs(aileron) < af.controls.max_aileron:
            self._roll_i += e_phi * dt
        aileron = saturate(self.trim.aileron + aileron, af.controls.max_aileron)
        rudder = 0.0
        if af.controls.has_rudder:
            rudder = saturate(self.trim.rudder - gn.kp_beta * flow.beta, af.controls.max_rudder)

        # longitudinal: altitude reference (rate limited) -> pitch -> elevator
        if self._h_ref is None:
            self._h_ref = h
        step = saturate(cmd.altitude - self._h_ref, t.climb_rate_max * dt)
        self._h_ref += step
        climb_rate = step / dt
        gamma_ff = math.asin(saturate(climb_rate / max(flow.Va, 1.0), 0.5))
        theta_c = self._altitude.update(self._h_ref - h, dt, feedforward=self.trim.theta - self.trim.flight_path_angle
                                        + gamma_ff)
        elevator = saturate(self.trim.elevator + gn.kp_theta * (theta_c - theta) - gn.kd_theta * q,
                            af.controls.max_elevator)
        # airspeed -> throttle (PI about the trim throttle, limited to 0..1)
        throttle = self._speed.update(cmd.airspeed - flow.Va, dt, feedforward=self.trim.throttle)
        return mix_controls(af, Deflections(elevator, aileron, rudder, throttle))


def mix_controls(af: Airframe, d: Deflections) -> Deflections:
    """Actuator limits. Elevon airframes: mix to elevons (right = e - a, left = e + a),
    limit each elevon, unmix back to the virtual elevator and aileron."""
    if af.controls.mixing != "elevon":
        return d
    lim = af.controls.max_elevon
    right = saturate(d.elevator - d.aileron, lim)
    left = saturate(d.elevator + d.aileron, lim)
    return Deflections(0.5 * (right + left), 0.5 * (left - right), 0.0, d.throttle)
