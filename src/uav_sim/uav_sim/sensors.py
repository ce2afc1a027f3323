"""Sensor models: what an autopilot's sensors read, sampled at the log rate (10 Hz).

- accelerometer: specific force (aerodynamic + propulsive force over mass), body FRD, m/s^2;
- gyro: body rates, rad/s;
- GNSS: velocity over ground, NED, m/s;
- pitot-static tube: the longitudinal relative airspeed u_r scaled by the true pitot
  scale, reading = u_r / gamma_true (the estimator models u_r = gamma u_r^m, seed eq. 24);
- AHRS: ZYX Euler angles (noise-free by default, as the seed assumes);
- altitude above ground, m.

The aircraft's installation errors (airframe.SensorErrors: pitot offset and density
ratio, accelerometer biases and z scale; the GNSS delay is applied by the simulator, which
keeps the velocity history) enter before the noise:
pitot = u_r / gamma_true * sqrt(density ratio) + offset, f = (f_x, f_y, s_z f_z) + bias.

Default noise levels (standard deviations of additive white Gaussian noise) are the
seed's, section IV-C: pitot 0.001 m/s, z-accelerometer 0.1 m/s^2 (we use it on all three
axes), GNSS velocity 0.001 m/s; gyro, attitude and altitude are noise-free there.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .airframe import SensorErrors


@dataclasses.dataclass(frozen=True)
class SensorConfig:
    accel_noise: float = 0.1  # m/s^2, each axis
    gyro_noise: float = 0.0  # rad/s
    gnss_velocity_noise: float = 0.001  # m/s, each axis
    pitot_noise: float = 0.001  # m/s
    attitude_noise: float = 0.0  # rad
    altitude_noise: float = 0.0  # m
    pitot_scale: float | None = None  # true gamma; None: the airframe's pitot_scale


@dataclasses.dataclass(frozen=True)
class Reading:
    """One 10 Hz sample of every sensor."""

    accel: np.ndarray  # (3,) specific force, body FRD, m/s^2
    gyro: np.ndarray  # (3,) rad/s
    gnss_velocity: np.ndarray  # (3,) NED, m/s
    pitot: float  # m/s
    attitude: np.ndarray  # (3,) roll, pitch, yaw, rad
    altitude: float  # m above ground


def read_sensors(cfg: SensorConfig, rng: np.random.Generator, specific_force, rates, v_ned, ur: float,
                 euler, altitude: float, pitot_scale: float, errors: SensorErrors = SensorErrors()) -> Reading:
    """Apply the installation errors and add the configured noise to the true values."""
    def noisy(value, sd):
        value = np.asarray(value, dtype=float)
        return value + sd * rng.standard_normal(value.shape) if sd > 0.0 else value.copy()

    return Reading(
        accel=noisy(np.asarray(specific_force, dtype=float) * (1.0, 1.0, errors.accel_scale_z)
                    + (errors.accel_bias_x, errors.accel_bias_y, errors.accel_bias_z), cfg.accel_noise),
        gyro=noisy(rates, cfg.gyro_noise),
        gnss_velocity=noisy(v_ned, cfg.gnss_velocity_noise),
        pitot=float(noisy(ur / pitot_scale * errors.pitot_density_ratio ** 0.5 + errors.pitot_offset,
                          cfg.pitot_noise)),
        attitude=noisy(euler, cfg.attitude_noise),
        altitude=float(noisy(altitude, cfg.altitude_noise)),
    )
