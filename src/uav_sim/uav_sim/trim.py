"""Trim: wings-level (straight) and climbing flight at a given airspeed and flight-path angle.

Unknowns: angle of attack alpha, sideslip beta, pitch theta, elevator, aileron, throttle,
and either the rudder (airframes with one; bank phi = 0) or the bank phi (flying wings
without a rudder: the propeller torque is then balanced by a small bank and sideslip).
Equations (7): u_dot = v_dot = w_dot = 0, p_dot = q_dot = r_dot = 0 and
h_dot = Va sin(gamma), in still air, with heading 0 and zero body rates. Solved by
Levenberg-Marquardt (scipy.optimize.least_squares) to machine precision.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import least_squares

from .aerodynamics import Deflections
from .airframe import Airframe
from .dynamics import InertiaTerms, derivatives
from .rotations import euler_to_quaternion


class TrimError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class Trim:
    airspeed: float  # m/s
    flight_path_angle: float  # rad
    alpha: float
    beta: float
    phi: float
    theta: float
    elevator: float
    aileron: float
    rudder: float
    throttle: float
    residual: float  # 2-norm of the state-derivative error at the trim

    @property
    def deflections(self) -> Deflections:
        return Deflections(self.elevator, self.aileron, self.rudder, self.throttle)

    def state(self, altitude: float = 100.0, heading: float = 0.0) -> np.ndarray:
        """The 13-state of this trim at ``altitude`` (m above ground) and ``heading`` (rad)."""
        return trim_state(self.airspeed, self.alpha, self.beta, self.phi, self.theta, heading, altitude)

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def trim_state(Va, alpha, beta, phi, theta, psi=0.0, altitude=100.0) -> np.ndarray:
    x = np.zeros(13)
    x[2] = -altitude
    x[3] = Va * math.cos(alpha) * math.cos(beta)
    x[4] = Va * math.sin(beta)
    x[5] = Va * math.sin(alpha) * math.cos(beta)
    x[6:10] = euler_to_quaternion(phi, theta, psi)
    return x


def _unpack(z, has_rudder):
    if has_rudder:
        alpha, beta, theta, de, da, dr, dt = z
        phi = 0.0
    else:
        alpha, beta, phi, theta, de, da, dt = z
        dr = 0.0
    return alpha, beta, phi, theta, de, da, dr, dt




def compute_trim(af: Airframe, airspeed: float, flight_path_angle: float = 0.0) -> Trim:
    if not (airspeed > 0.0 and math.isfinite(airspeed)):
        raise TrimError(f"airspeed must be a positive number of m/s, not {airspeed}")
    if abs(flight_path_angle) >= math.pi / 4:
        raise TrimError(f"flight-path angle {flight_path_angle} rad is outside +-pi/4")
    inertia = InertiaTerms.of(af)
    has_rudder = af.controls.has_rudder
    climb = airspeed * math.sin(flight_path_angle)

    def full_error(z):
        alpha, beta, phi, theta, de, da, dr, dt = _unpack(z, has_rudder)
        x = trim_state(airspeed, alpha, beta, phi, theta)
        xdot, _, _ = derivatives(x, Deflections(de, da, dr, dt), (0.0, 0.0, 0.0), af, inertia)
        err = np.array(xdot)
        err[0:3] = 0.0  # position derivatives are free ...
        err[2] = -xdot[2] - climb  # ... except the climb rate
        return err

    def residuals(z):
        e = full_error(z)
        return np.concatenate([e[2:6], e[10:13]])

    alpha0 = 0.05
    z0 = ([alpha0, 0.0, alpha0 + flight_path_angle, 0.0, 0.0, 0.0, 0.5] if has_rudder
          else [alpha0, 0.0, 0.0, alpha0 + flight_path_angle, 0.0, 0.0, 0.5])
    sol = least_squares(residuals, z0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=20000)
    alpha, beta, phi, theta, de, da, dr, dt = _unpack(sol.x, has_rudder)
    residual = float(np.linalg.norm(full_error(sol.x)))
    trim = Trim(airspeed, flight_path_angle, alpha, beta, phi, theta, de, da, dr, dt, residual)
    if residual > 1e-6:
        raise TrimError(f"no trim found for {af.name} at {airspeed} m/s, gamma {flight_path_angle} rad "
                        f"(residual {residual:.2e})")
    if not 0.0 <= dt <= 1.0:
        raise TrimError(f"{af.name} cannot fly {airspeed} m/s at gamma {flight_path_angle} rad: "
                        f"trim throttle would be {dt:.3f} (outside 0..1)")
    limits = af.controls
    if abs(de) > limits.max_elevator or abs(da) > limits.max_aileron or (has_rudder and abs(dr) > limits.max_rudder):
        raise TrimError(f"{af.name} trim at {airspeed} m/s needs deflections beyond the surface limits "
                        f"(elevator {de:.3f}, aileron {da:.3f}, rudder {dr:.3f} rad)")
    return trim
