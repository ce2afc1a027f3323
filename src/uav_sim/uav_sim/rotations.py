"""Attitude helpers. Frames: NED (north, east, down) and body FRD (forward, right, down).

Quaternions are ``(e0, e1, e2, e3)``, scalar first, rotating body FRD vectors into NED.
Euler angles are ZYX (yaw psi, pitch theta, roll phi) of body FRD relative to NED.
``R_nb(e)`` maps body -> NED; its transpose maps NED -> body (the seed's R_n^b).
"""
from __future__ import annotations

import math

import numpy as np


def euler_to_quaternion(phi: float, theta: float, psi: float) -> np.ndarray:
    """Quaternion (e0, e1, e2, e3) of ZYX Euler angles, rad."""
    c0, s0 = math.cos(psi / 2), math.sin(psi / 2)
    c1, s1 = math.cos(theta / 2), math.sin(theta / 2)
    c2, s2 = math.cos(phi / 2), math.sin(phi / 2)
    return np.array([
        c0 * c1 * c2 + s0 * s1 * s2,
        c0 * c1 * s2 - s0 * s1 * c2,
        c0 * s1 * c2 + s0 * c1 * s2,
        s0 * c1 * c2 - c0 * s1 * s2,
    ])


def quaternion_to_euler(e) -> tuple[float, float, float]:
    """ZYX Euler angles (phi, theta, psi), rad, of quaternion ``e`` (need not be unit)."""
    e0, e1, e2, e3 = (float(v) for v in e)
    n = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)
    e0, e1, e2, e3 = e0 / n, e1 / n, e2 / n, e3 / n
    phi = math.atan2(2.0 * (e0 * e1 + e2 * e3), e0 * e0 + e3 * e3 - e1 * e1 - e2 * e2)
    theta = math.asin(max(-1.0, min(1.0, 2.0 * (e0 * e2 - e1 * e3))))
    psi = math.atan2(2.0 * (e0 * e3 + e1 * e2), e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3)
    return phi, theta, psi


def R_nb(e) -> np.ndarray:
    """Rotation matrix body FRD -> NED of unit quaternion ``e`` (3x3)."""
    e0, e1, e2, e3 = (float(v) for v in e)
    return np.array([
        [e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3, 2 * (e1 * e2 - e3 * e0), 2 * (e1 * e3 + e2 * e0)],
        [2 * (e1 * e2 + e3 * e0), e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3, 2 * (e2 * e3 - e1 * e0)],
        [2 * (e1 * e3 - e2 * e0), 2 * (e2 * e3 + e1 * e0), e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2],
    ])


def euler_to_R_nb(phi: float, theta: float, psi: float) -> np.ndarray:
    """Rotation matrix body FRD -> NED of ZYX Euler angles (3x3)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array([
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ])


def wrap_angle(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
