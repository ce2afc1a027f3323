"""What goes into an estimator and what comes out of it, shared by the MHE and the EKF.

A :class:`Sample` holds one tick's raw sensor data (NED/FRD, SI). The model's input and
measurement vectors are formed here (seed eq. 15, 23): the GNSS velocity is rotated into
the body frame with the attitude; u^b is both an input and a measurement.
An :class:`Estimate` is one tick's result; ``COLUMNS`` are the columns of ``estimate``'s
CSV output, in order.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .model import evaluate


@dataclasses.dataclass(frozen=True)
class Sample:
    t: float  # s
    fz: float  # specific force, body z (FRD), m/s^2
    q: float  # pitch rate, rad/s (selects R, eq. 57-58)
    v_ned: tuple[float, float, float]  # GNSS velocity over ground, NED, m/s
    euler: tuple[float, float, float]  # roll, pitch, yaw, rad (ZYX, FRD relative to NED)
    pitot: float  # pitot reading u_r^m, m/s
    h: float  # altitude above ground, m


def rotation_nb(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R_n^b (NED -> body FRD) of ZYX Euler angles."""
    cf, sf, ct, st, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), \
        math.cos(yaw), math.sin(yaw)
    return np.array([
        [ct * cp, ct * sp, -st],
        [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
        [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
    ])


def wrap_angle(a):
    """An angle (rad; a float or an array) brought into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def heading_range(yaw) -> float:
    """max - min of the headings ``yaw`` (rad) unwrapped (each step taken the short way round),
    rad: np.unwrap's, in plain floats (a twentieth of its time on an MHE window's 21 values)."""
    turned = low = high = 0.0
    for a, b in zip(yaw, yaw[1:]):
        turned += wrap_angle(b - a)
        low, high = min(low, turned), max(high, turned)
    return high - low


def slow_std(x: np.ndarray, n_mean: int) -> float:
    """The standard deviation of the n_mean-sample running means of ``x`` less the part white
    noise explains (its variance from successive differences, divided by n_mean), floored at 0:
    how much ``x`` moves slowly. The noise part cancels a white-noise series's to about
    sqrt(2 / len(x)) of its variance."""
    means = np.convolve(x, np.ones(n_mean) / n_mean, mode="valid")
    noise = 0.5 * float(np.mean(np.diff(x) ** 2))
    return math.sqrt(max(float(np.var(means, ddof=1)) - noise / n_mean, 0.0))


def fz_gate(s, residual: float) -> float:
    """Settings.fz_huber_k: the factor on a sample's f_z variance. A residual r = f_z - h_fz
    (predicted from the newest estimate when the sample enters the window) beyond k sigma
    (sigma^2 = R_normal[0]) gets the Huber weight k sigma / |r|: its variance is multiplied
    by |r| / (k sigma), so vibration and manoeuvre spikes pull linearly, not quadratically.
    1 inside the band and when off (k = 0)."""
    limit = s.fz_huber_k * s.R_normal[0] ** 0.5
    r = abs(residual)
    return r / limit if limit > 0.0 and r > limit else 1.0


def model_sample(s: Sample, settings, x, p) -> tuple[Sample, bool]:
    """The sample as the estimation model takes it (both estimators call this first) and
    whether it has a pitot reading: the AHRS attitude turned from the IMU's axes to the
    airframe's (``imu_pitch_offset``); a missing pitot (NaN) filled with the reading the
    estimate (x, p) predicts (the estimators give it no weight); the known pitch-rate lift
    moved to the measurement side (``lift_pitch_rate``)."""
    s = with_imu_pitch_offset(s, settings.imu_pitch_offset)
    has_pitot = math.isfinite(s.pitot)
    if not has_pitot:
        s = dataclasses.replace(s, pitot=predicted_pitot(s, x, p))
    return with_known_lift(s, settings.lift_pitch_rate, settings.p0[5]), has_pitot


def with_imu_pitch_offset(s: Sample, offset: float) -> Sample:
    """Settings.imu_pitch_offset (rad, the IMU's x axis above the airframe's reference axis,
    from which alpha counts): the attitude of the airframe, R_n^b(airframe) = R_n^b(IMU)
    rotated by -offset about body y (exact at any bank). The specific force is left in the
    IMU's axes: its f_z differs from the airframe's by f_x sin(offset) (< 0.1 m/s^2 for
    offsets of a few degrees at cruise, where |f_x| < 1 m/s^2), which the f_z noise covers."""
    if offset == 0.0:
        return s
    from scipy.spatial.transform import Rotation

    roll, pitch, yaw = s.euler
    body = Rotation.from_euler("ZYX", [yaw, pitch, roll]) * Rotation.from_euler("Y", -offset)
    yaw, pitch, roll = body.as_euler("ZYX")
    return dataclasses.replace(s, euler=(float(roll), float(pitch), float(yaw)))


def with_known_lift(s: Sample, k_q: float, gamma: float) -> Sample:
    """The sample with a known pitch-rate lift moved to the measurement side (Settings.
    lift_pitch_rate): f_z + k_q Va q, so that eq. 1's lift model sees only the part it
    models. Va is taken as gamma times the pitot reading (the term is ~0.1-0.3 m/s^2, so
    the few per cent this misses are negligible)."""
    if k_q == 0.0:
        return s
    return dataclasses.replace(s, fz=s.fz + k_q * gamma * s.pitot * s.q)


def input_vector(s: Sample) -> np.ndarray:
    """u-tilde (8): v^b (GNSS velocity in body axes), u_r^m, roll, pitch, yaw, h (eq. 15)."""
    vb = rotation_nb(*s.euler) @ np.asarray(s.v_ned, dtype=float)
    return np.array([vb[0], vb[1], vb[2], s.pitot, s.euler[0], s.euler[1], s.euler[2], s.h])


def predicted_pitot(sample: Sample, x: np.ndarray, p: np.ndarray) -> float:
    """The pitot reading u_r^m the estimate (x, p) predicts at ``sample`` (eq. 24 row 2 solved
    for u_r^m), m/s; for samples without a reading."""
    R = rotation_nb(*sample.euler)
    ur = (R @ (np.asarray(sample.v_ned, float) - np.asarray(p[0:3], float) - np.asarray(x, float)))[0]
    return float(ur / max(p[5], 1e-3))


def measurement_vector(s: Sample, u_tilde: np.ndarray) -> np.ndarray:
    """z (2): measured f_z and u^b (eq. 23)."""
    return np.array([s.fz, u_tilde[0]])


ESTIMATE_FIELDS = ("airspeed", "alpha_aero", "alpha_wind", "beta", "wind_n", "wind_e", "wind_d",
                   "wind_s_n", "wind_s_e", "wind_s_d", "kcl0", "kclalpha", "gamma")
STD_FIELDS = ("wind_s_n", "wind_s_e", "wind_s_d", "kcl0", "kclalpha", "gamma")
COLUMNS = ("t",) + ESTIMATE_FIELDS + tuple(f"{n}_std" for n in STD_FIELDS)


@dataclasses.dataclass(frozen=True)
class SolverInfo:
    name: str  # e.g. "ipopt", "ekf"
    success: bool
    status: str
    iterations: int
    solve_time: float  # s
    cost: float


@dataclasses.dataclass(frozen=True)
class Estimate:
    t: float
    x: np.ndarray  # turbulent wind, NED (3)
    p: np.ndarray  # (u_s, v_s, w_s, K C_L0, K C_Lalpha, gamma)
    cov: np.ndarray  # (9, 9) covariance of (x, p): the MHE's arrival covariance, the EKF's P
    airspeed: float
    alpha_aero: float
    alpha_wind: float
    beta: float
    valid: bool  # False until the estimator has a full window / converged start
    solver: SolverInfo

    def is_finite(self) -> bool:
        """All outputs, the turbulence and the parameters are finite (never publish otherwise)."""
        values = np.concatenate([[self.airspeed, self.alpha_aero, self.alpha_wind, self.beta], self.x, self.p])
        return bool(np.all(np.isfinite(values)))

    @property
    def p_std(self) -> np.ndarray:
        """(6) standard deviations of p."""
        return np.sqrt(np.clip(np.diag(self.cov)[3:], 0.0, None))

    @property
    def wind(self) -> np.ndarray:
        return self.p[0:3] + self.x

    def row(self) -> list[float]:
        values = [self.t, self.airspeed, self.alpha_aero, self.alpha_wind, self.beta, *self.wind,
                  *self.p[0:3], self.p[3], self.p[4], self.p[5], *self.p_std]
        return [float(v) for v in values]


def make_estimate(t: float, x, p, cov, u: np.ndarray, fz: float, valid: bool, solver: SolverInfo) -> Estimate:
    """The outputs at one sample from the state, parameters and the (corrected) input."""
    Va, alpha_aero, alpha_wind, beta = (float(v) for v in evaluate("outputs", x, u, p, fz))
    return Estimate(t, np.asarray(x, float).ravel(), np.asarray(p, float).ravel(), np.array(cov, float),
                    Va, alpha_aero, alpha_wind, beta, valid, solver)
