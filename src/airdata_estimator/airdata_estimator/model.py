"""The estimation model of the seed paper, eq. 1-24, as CasADi expressions.

Frames: NED for winds, body FRD for velocities and the specific force (as the paper).

- state ``x`` (3): turbulent wind v_t^n = (u_t, v_t, w_t), NED, m/s (eq. 13);
- parameters ``p`` (6): steady wind v_s^n (3, NED, m/s), K*C_L0 (1/m), K*C_Lalpha
  (1/(m rad)), pitot scale gamma (eq. 14);
- input ``u`` (8): velocity over ground in body axes u^b, v^b, w^b (m/s, from GNSS and
  the attitude), the pitot reading u_r^m (m/s), roll, pitch, yaw (rad, ZYX, FRD relative
  to NED; the paper's R_n^b), altitude above ground h (m) (eq. 15);
- input noise ``eta_u`` (4): on u^b, v^b, w^b and u_r^m (eq. 16-18); attitude and altitude
  are taken as exact (as the paper assumes);
- measurement ``z`` (2): the z specific force f_z (m/s^2) and the longitudinal body
  velocity over ground u^b (m/s) (eq. 23).

Choices where the paper is ambiguous (see ../shared/notes/seed-errata.md):
- eq. 1 sign: lift points to -z in FRD, so f_z = -K Va^2 (C_L0 + C_Lalpha alpha) (as eq. 24).
- eq. 24 row 1 uses V_a-bar (eq. 22: steady wind only) and alpha from the total wind
  (eq. 2 with v_s + v_t): that split is what separates steady from turbulent wind.
- eq. 24 row 2: d1 = [1 0 0]; u^b = [R_n^b (v_s + v_t)]_x + gamma u_r^m.
- eq. 19-20: the turbulence is a first-order Gauss-Markov process per NED axis with time
  constant L/V_a-bar, L from eq. 9-10, and w = sigma sqrt(2 dT V_a-bar / L) eta_vt with
  eta_vt weighted by W_q (eq. 59) (eq. 20 as printed puts V_a-bar/L outside the root; the
  erratum reads it as eq. 8). sigma follows MIL-F-8785C (the simulator's choice too):
  sigma_w = 0.1 W6, sigma_u = sigma_v = sigma_w / (0.177 + 0.0027 h)^0.4. The paper's eq. 11
  lacks the factor 0.1; its W_q = (1e-2, 1e-2, 1) with that eq. 11 gives exactly the same
  noise power as W_q = (1, 1, 1) with the standard's: our presets use the latter.
  W6 (the wind speed 6 m above ground) is an input of the estimator: see Settings.turbulence_w6.
- h is clamped to [3.048, 304.8] m (the low-altitude Dryden model's range) inside L.
"""
from __future__ import annotations

import threading

import casadi as ca
import numpy as np

from .buffered import BufferedCall

NX, NP, NU, NETA_U, NZ = 3, 6, 8, 4, 2
H_MIN, H_MAX = 3.048, 304.8  # m
ALPHA_AERO_MAX = 0.5  # rad: eq. 1 is inverted only inside the linear lift range (outputs)


def rotation_nb(roll, pitch, yaw):
    """R_n^b: NED -> body FRD, from ZYX Euler angles (3x3 CasADi matrix)."""
    cf, sf = ca.cos(roll), ca.sin(roll)
    ct, st = ca.cos(pitch), ca.sin(pitch)
    cp, sp = ca.cos(yaw), ca.sin(yaw)
    R_bn = ca.vertcat(  # body -> NED
        ca.horzcat(ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp),
        ca.horzcat(ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp),
        ca.horzcat(-st, sf * ct, cf * ct),
    )
    return R_bn.T


def split_input(u):
    """(v^b (3), u_r^m, R_n^b (3x3), h) of an input vector u (8)."""
    return u[0:3], u[3], rotation_nb(u[4], u[5], u[6]), u[7]


def corrected_input(u_tilde, eta_u):
    """u = u-tilde - eta_u (eq. 18): the noise applies to u^b, v^b, w^b and u_r^m."""
    return ca.vertcat(u_tilde[0:4] - eta_u, u_tilde[4:8])


def length_scales(h):
    """(L_u, L_v, L_w), m (eq. 9-10), with h clamped to the model's altitude range."""
    hc = ca.fmin(ca.fmax(h, H_MIN), H_MAX)
    Lu = hc / (0.177 + 0.0027 * hc) ** 1.2
    return ca.vertcat(Lu, Lu, hc)


def vbar_a(u, p):
    """Eq. 22: the low-frequency airspeed ||v^b - R_n^b v_s^n||, m/s."""
    vb, _, R, _ = split_input(u)
    return ca.norm_2(vb - R @ p[0:3])


def relative_velocity(x, u, p):
    """Eq. 5: v_r^b = v^b - R_n^b (v_s + v_t), m/s (3)."""
    vb, _, R, _ = split_input(u)
    return vb - R @ (p[0:3] + x)


def turbulence_rate(x, u, p):
    """Eq. 19: f(x, u, p) = -V_a-bar (u_t/L_u, v_t/L_v, w_t/L_w), m/s^2."""
    return -vbar_a(u, p) * x / length_scales(u[7])


def turbulence_intensity(h, w6):
    """(sigma_u, sigma_v, sigma_w), m/s (eq. 11-12 with the MIL-F-8785C factor 0.1)."""
    hc = ca.fmin(ca.fmax(h, H_MIN), H_MAX)
    sigma_w = 0.1 * w6
    sigma_u = sigma_w / (0.177 + 0.0027 * hc) ** 0.4
    return ca.vertcat(sigma_u, sigma_u, sigma_w)


def turbulence_noise(u, p, eta_vt, dt, w6):
    """Eq. 20 (read as eq. 8): w = sigma sqrt(2 dT V_a-bar / L) * eta_vt, m/s."""
    return turbulence_intensity(u[7], w6) * ca.sqrt(2.0 * dt * vbar_a(u, p) / length_scales(u[7])) * eta_vt


def measurement(x, u, p):
    """Eq. 24: the predicted (f_z, u^b).

    The lift uses V_a-bar (eq. 22), as the paper does. (We tried the total airspeed
    ||v_r|| of eq. 4, which eq. 1 states physically: on the paper scenario K*C_Lalpha then
    ran into its bound and alpha errors tripled, as the paper's argument for V_a-bar
    predicts: with it, the gradients with respect to v_s and v_t differ.)"""
    vr = relative_velocity(x, u, p)
    alpha = ca.atan2(vr[2], vr[0])
    Va_bar = vbar_a(u, p)
    fz = -Va_bar ** 2 * (p[3] + p[4] * alpha)
    _, ur_m, R, _ = split_input(u)
    ub = (R @ (p[0:3] + x))[0] + p[5] * ur_m
    return ca.vertcat(fz, ub)


def outputs(x, u, p, fz):
    """Airspeed (eq. 4), alpha from the wind triangle (eq. 2), alpha from the aerodynamic
    model (eq. 1 inverted at the measured f_z and the estimated airspeed), sideslip (eq. 3).

    Eq. 1 cannot be inverted while K*C_Lalpha is (near) zero, as at the paper's initial
    guess (eq. 54), and its inverse means nothing outside the linear lift range: alpha_aero
    falls back to alpha_wind when K*C_Lalpha <= 1e-4 or the inverse is beyond
    ALPHA_AERO_MAX (0.5 rad, ~29 deg; e.g. on a real log before K*C_Lalpha is learnt, where
    a K*C_Lalpha of 0.001 turned f_z noise into alpha of thousands of degrees)."""
    vr = relative_velocity(x, u, p)
    Va = ca.norm_2(vr)
    alpha_wind = ca.atan2(vr[2], vr[0])
    inverse = (-fz / Va ** 2 - p[3]) / ca.fmax(p[4], 1e-4)
    alpha_aero = ca.if_else(ca.logic_and(p[4] > 1e-4, ca.fabs(inverse) <= ALPHA_AERO_MAX), inverse, alpha_wind)
    beta = ca.asin(vr[1] / Va)
    return ca.vertcat(Va, alpha_aero, alpha_wind, beta)


def _symbols():
    return ca.SX.sym("x", NX), ca.SX.sym("u", NU), ca.SX.sym("p", NP)


def _functions():
    x, u, p = _symbols()
    eta_vt = ca.SX.sym("eta_vt", NX)
    dt = ca.SX.sym("dt")
    fz = ca.SX.sym("fz")
    w6 = ca.SX.sym("w6")
    h = ca.SX.sym("h")
    return {
        "f": ca.Function("f", [x, u, p], [turbulence_rate(x, u, p)]),
        "w": ca.Function("w", [u, p, eta_vt, dt, w6], [turbulence_noise(u, p, eta_vt, dt, w6)]),
        "h": ca.Function("h", [x, u, p], [measurement(x, u, p)]),
        "outputs": ca.Function("outputs", [x, u, p, fz], [outputs(x, u, p, fz)]),
        "vbar": ca.Function("vbar", [u, p], [vbar_a(u, p)]),
        "sigma": ca.Function("sigma", [h, w6], [turbulence_intensity(h, w6)]),
    }


FUNCTIONS = _functions()
_NUMERIC = threading.local()  # per thread: a BufferedCall's arrays serve one call at a time


def evaluate(name: str, *args) -> np.ndarray:
    """FUNCTIONS[name] at numbers (NumPy arrays or floats), its first output flattened (a new
    array). The same numbers as ``FUNCTIONS[name](*args)``, without its per-call DM conversions
    (buffered.py): 11-15 us a call instead of 50-105 us, for the estimators' per-tick
    evaluations outside the NLP."""
    calls = _NUMERIC.__dict__
    call = calls.get(name)
    if call is None:
        call = calls[name] = BufferedCall(FUNCTIONS[name])
    return call(*args)[0].ravel(order="F")
