"""The one place where uav_sim converts its NED/FRD core quantities to ROS REP-103 frames.

REP-103: world frame ENU (x east, y north, z up; frame id ``map``), body frame FLU (x
forward, y left, z up; frame id ``base_link``). Quaternions in ROS order (x, y, z, w).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

# ENU <- NED and FLU <- FRD: both swap/flip axes and are their own inverses.
R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
R_FLU_FRD = np.diag([1.0, -1.0, -1.0])


def ned_to_enu(v) -> np.ndarray:
    """A vector in NED -> the same vector in ENU."""
    return R_ENU_NED @ np.asarray(v, dtype=float)


def frd_to_flu(v) -> np.ndarray:
    """A vector in body FRD -> the same vector in body FLU."""
    return R_FLU_FRD @ np.asarray(v, dtype=float)


def euler_ned_frd_to_quaternion_enu_flu(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """ZYX Euler angles of FRD relative to NED -> quaternion (x, y, z, w) of FLU relative to ENU."""
    R_ned_frd = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    R_enu_flu = R_ENU_NED @ R_ned_frd @ R_FLU_FRD
    return Rotation.from_matrix(R_enu_flu).as_quat()
