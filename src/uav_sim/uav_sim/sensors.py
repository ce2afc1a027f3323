"""Sensor models: what an autopilot's sensors read, sampled at the log rate (10 Hz).

- accelerometer: specific force (aerodynamic + propulsive force over mass), body FRD, m/s^2;
- gyro: body rates, rad/s;
- GNSS: velocity over ground, NED, m/s;
- pitot-static tube: the longitudinal relative airspeed u_r scaled by the true pitot
  scale, reading = u_r / gamma_true (the estimator models u_r = gamma u_r^m, seed eq. 24);
- AHRS: ZYX Euler angles;
- altitude above ground, m.

The aircraft's installation errors (airframe.SensorErrors: pitot offset and density
ratio, accelerometer biases and z scale; the GNSS delay is applied by the simulator, which
keeps the velocity history) enter before the noise:
pitot = u_r / gamma_true * sqrt(density ratio) + offset, f = (f_x, f_y, s_z f_z) + bias.

Two presets (``SENSOR_PRESETS``; ``airdata simulate --sensors``), every value overridable
(``--sensor NAME=VALUE``, the field names of :class:`SensorConfig`):

- ``paper`` (default): the seed's section IV-C: white noise only, pitot 0.001 m/s,
  z-accelerometer 0.1 m/s^2 (we use it on all three axes), GNSS velocity 0.001 m/s; gyro,
  attitude and altitude noise-free.
- ``realistic``: a small UAV's sensors as flown (values from the realistic-sensors issue;
  typical of MEMS IMUs on a vibrating airframe, u-blox class GNSS, a pitot installed without
  calibration): pitot scale gamma_true 1.15 (reading = u_r / 1.15 + 0.3 m/s + noise 0.15 m/s),
  GNSS velocity noise 0.08 m/s per axis and 0.1 s latency, accelerometer noise 0.3 m/s^2
  (propeller vibration) plus a bias random walk of 0.002 m/s^2/sqrt(s) per axis (~0.05 m/s^2
  after 10 min), AHRS errors as first-order Gauss-Markov processes (stationary standard
  deviation 0.5 deg roll and pitch, 2 deg yaw, time constant 30 s), altitude noise 1 m.

Faults (``--fault KIND@T``; :class:`Fault`), not revealed by the log:

- ``pitot_blocked@T``: the trapped pressure freezes the reading at its noise-free value at T;
  the transducer's own noise stays on top (a real blocked tube does not read a constant);
- ``pitot_drift@T``: the reading decays linearly toward zero over 60 s (icing), noise on top;
- ``pitot_dropout@T``: no pitot samples from T on (the log's pitot column is empty: NaN).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .airframe import SensorErrors


class SensorError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class SensorConfig:
    accel_noise: float = 0.1  # m/s^2, each axis, white
    gyro_noise: float = 0.0  # rad/s
    gnss_velocity_noise: float = 0.001  # m/s, each axis
    pitot_noise: float = 0.001  # m/s
    attitude_noise: float = 0.0  # rad, white, each angle
    altitude_noise: float = 0.0  # m
    pitot_scale: float | None = None  # true gamma; None: the airframe's pitot_scale
    pitot_offset: float = 0.0  # m/s added to the reading (beside the airframe's sensor_errors)
    gnss_velocity_latency: float = 0.0  # s (beside the airframe's gnss_velocity_delay)
    accel_bias_walk: float = 0.0  # m/s^2/sqrt(s): random walk of each axis' bias
    attitude_error_roll_pitch: float = 0.0  # rad, stationary std of the Gauss-Markov error
    attitude_error_yaw: float = 0.0  # rad
    attitude_error_tau: float = 30.0  # s, time constant of the attitude errors

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if v is None:
                continue
            if not math.isfinite(v) or (f.name != "pitot_offset" and v < 0.0):
                raise SensorError(f"sensor setting '{f.name}' must be a finite number"
                                  f"{'' if f.name == 'pitot_offset' else ' >= 0'}, not {v}")
        if self.pitot_scale is not None and not self.pitot_scale > 0.0:
            raise SensorError(f"sensor setting 'pitot_scale' must be positive, not {self.pitot_scale}")
        if not self.attitude_error_tau > 0.0:
            raise SensorError("sensor setting 'attitude_error_tau' must be positive")
        if self.gnss_velocity_latency > 2.0:
            raise SensorError(f"sensor setting 'gnss_velocity_latency' must be at most 2 s, not {self.gnss_velocity_latency}")


SENSOR_PRESETS = {
    "paper": SensorConfig(),
    "realistic": SensorConfig(accel_noise=0.3, gnss_velocity_noise=0.08, pitot_noise=0.15, altitude_noise=1.0,
                              pitot_scale=1.15, pitot_offset=0.3, gnss_velocity_latency=0.1,
                              accel_bias_walk=0.002, attitude_error_roll_pitch=math.radians(0.5),
                              attitude_error_yaw=math.radians(2.0), attitude_error_tau=30.0),
}


def sensor_config(preset: str = "paper", overrides: dict[str, float] | None = None) -> SensorConfig:
    """A preset with field overrides (unknown preset or field: SensorError)."""
    if preset not in SENSOR_PRESETS:
        raise SensorError(f"unknown sensor preset '{preset}' (presets: {', '.join(SENSOR_PRESETS)})")
    names = {f.name for f in dataclasses.fields(SensorConfig)}
    for name in overrides or {}:
        if name not in names:
            raise SensorError(f"unknown sensor setting '{name}' (settings: {', '.join(sorted(names))})")
    return dataclasses.replace(SENSOR_PRESETS[preset], **(overrides or {}))


def parse_sensor_override(text: str) -> tuple[str, float]:
    """'NAME=VALUE' -> (name, value)."""
    name, sep, value = text.partition("=")
    try:
        if not sep:
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise SensorError(f"--sensor expects NAME=VALUE with a number, not '{text}'") from None


FAULT_KINDS = ("pitot_blocked", "pitot_drift", "pitot_dropout")
DRIFT_DURATION = 60.0  # s, pitot_drift: from the full reading to zero


@dataclasses.dataclass(frozen=True)
class Fault:
    kind: str  # one of FAULT_KINDS
    t: float  # s, when it starts

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise SensorError(f"unknown fault '{self.kind}' (faults: {', '.join(FAULT_KINDS)})")
        if not (math.isfinite(self.t) and self.t >= 0.0):
            raise SensorError(f"fault time must be a non-negative number of seconds, not {self.t}")


def parse_fault(text: str) -> Fault:
    """'KIND@T' -> Fault."""
    kind, sep, t = text.partition("@")
    try:
        if not sep:
            raise ValueError
        t_value = float(t)
    except ValueError:
        raise SensorError(f"--fault expects KIND@SECONDS (e.g. pitot_blocked@300), not '{text}'") from None
    return Fault(kind.strip(), t_value)


@dataclasses.dataclass(frozen=True)
class Reading:
    """One 10 Hz sample of every sensor."""

    accel: np.ndarray  # (3,) specific force, body FRD, m/s^2
    gyro: np.ndarray  # (3,) rad/s
    gnss_velocity: np.ndarray  # (3,) NED, m/s
    pitot: float  # m/s (NaN: no sample, pitot_dropout)
    attitude: np.ndarray  # (3,) roll, pitch, yaw, rad
    altitude: float  # m above ground
    pitot_healthy: float = math.nan  # truth for evaluation: what a healthy pitot would read, noise-free


class Sensors:
    """The sensor suite with its slowly varying errors (bias walk, AHRS errors) and faults.

    ``read`` is called once per sample, in time order. Random draws come from ``rng`` in a
    fixed order; the stateful errors draw only when configured, so the ``paper`` preset
    reads exactly what it always has for a given seed."""

    def __init__(self, cfg: SensorConfig, rng: np.random.Generator, errors: SensorErrors = SensorErrors(),
                 pitot_scale: float = 1.0, faults: tuple[Fault, ...] = ()):
        self.cfg, self.rng, self.errors, self.pitot_scale = cfg, rng, errors, pitot_scale
        kinds = [f.kind for f in faults]
        if len(set(kinds)) < len(kinds):
            raise SensorError("each fault kind may be given once")
        self.faults = {f.kind: f.t for f in faults}
        self.accel_bias = np.zeros(3)
        sd = np.array([cfg.attitude_error_roll_pitch, cfg.attitude_error_roll_pitch, cfg.attitude_error_yaw])
        self._att_sd = sd
        self.attitude_error = sd * rng.standard_normal(3) if np.any(sd > 0) else np.zeros(3)
        self._t_last: float | None = None
        self._frozen: float | None = None

    def _noisy(self, value, sd):
        value = np.asarray(value, dtype=float)
        return value + sd * self.rng.standard_normal(value.shape) if sd > 0.0 else value.copy()

    def _advance(self, dt: float) -> None:
        cfg = self.cfg
        if dt <= 0.0:
            return
        if cfg.accel_bias_walk > 0.0:
            self.accel_bias = self.accel_bias + cfg.accel_bias_walk * math.sqrt(dt) * self.rng.standard_normal(3)
        if np.any(self._att_sd > 0):  # exact discretisation of the first-order Gauss-Markov process
            a = math.exp(-dt / cfg.attitude_error_tau)
            self.attitude_error = a * self.attitude_error + self._att_sd * math.sqrt(1 - a * a) * self.rng.standard_normal(3)

    def _pitot_truth(self, t: float, healthy: float) -> float:
        """The noise-free reading with the faults applied (NaN: no sample)."""
        f = self.faults
        if "pitot_dropout" in f and t >= f["pitot_dropout"] - 1e-9:
            return math.nan
        if "pitot_blocked" in f and t >= f["pitot_blocked"] - 1e-9:
            if self._frozen is None:
                self._frozen = healthy
            return self._frozen
        if "pitot_drift" in f and t >= f["pitot_drift"] - 1e-9:
            return healthy * max(0.0, 1.0 - (t - f["pitot_drift"]) / DRIFT_DURATION)
        return healthy

    def read(self, t: float, specific_force, rates, v_ned, ur: float, euler, altitude: float) -> Reading:
        """The readings at time ``t`` (s) of the true values (installation errors, noise, faults)."""
        cfg, e = self.cfg, self.errors
        if self._t_last is not None:
            self._advance(t - self._t_last)
        self._t_last = t
        healthy = ur / self.pitot_scale * e.pitot_density_ratio ** 0.5 + e.pitot_offset + cfg.pitot_offset
        accel = self._noisy(np.asarray(specific_force, dtype=float) * (1.0, 1.0, e.accel_scale_z)
                            + (e.accel_bias_x, e.accel_bias_y, e.accel_bias_z), cfg.accel_noise)
        gyro = self._noisy(rates, cfg.gyro_noise)
        gnss = self._noisy(v_ned, cfg.gnss_velocity_noise)
        pitot = float(self._noisy(self._pitot_truth(t, healthy), cfg.pitot_noise))
        attitude = self._noisy(euler, cfg.attitude_noise)
        altitude_reading = float(self._noisy(altitude, cfg.altitude_noise))
        attitude = attitude + self.attitude_error
        attitude[2] = (attitude[2] + math.pi) % (2 * math.pi) - math.pi
        return Reading(accel=accel + self.accel_bias, gyro=gyro, gnss_velocity=gnss, pitot=pitot,
                       attitude=attitude, altitude=altitude_reading, pitot_healthy=healthy)
