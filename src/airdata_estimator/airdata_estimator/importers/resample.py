"""Stamped topic series -> the canonical flight log's uniform grid, for every importer.

A series is ``(t, values)``: times (s, any origin) and an (n, k) array. ``clean`` sorts it
and drops rows with a non-finite value or a repeated time. The grid is ``RATE`` Hz (the
estimator's rate); an instant is kept only inside every required series' span and not
inside a gap of more than ``MAX_GAP`` s of any of them (``covered``): nothing is
extrapolated and no gap is bridged. Values are linear interpolations (``interp``); the
attitude is interpolated on the rotation group (``euler_at``: slerp of the quaternions,
then the frames of ros_inputs.py, the one place where they are converted).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from ..ros_inputs import R_ENU_NED, R_FLU_FRD

RATE = 10.0  # Hz: the estimator's (Settings.dt = 0.1 s in every preset)
MAX_GAP = 1.0  # s: as the node, which bridges no gap of more than 2 max_age (0.5 s)


def clean(t, values) -> tuple[np.ndarray, np.ndarray]:
    """(t, values) sorted by t (stable), without rows that have a non-finite value or repeat a
    time. ``t`` may be integer nanoseconds (kept exact) or float seconds; values (n, k)."""
    t = np.asarray(t)
    data = np.asarray(values, dtype=float).reshape(t.size, -1)
    order = np.argsort(t, kind="stable")
    t, data = t[order], data[order]
    finite = np.all(np.isfinite(data), axis=1)
    t, data = t[finite], data[finite]
    keep = np.concatenate([[True], np.diff(t) > 0]) if t.size else np.zeros(0, bool)
    return t[keep], data[keep]


def grid_until(t_last: float) -> np.ndarray:
    """The ``RATE`` grid from 0 to ``t_last`` (s)."""
    return np.arange(int(np.floor(t_last * RATE + 1e-9)) + 1) / RATE


def covered(t_src: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Grid instants inside the source's span and not inside a gap longer than MAX_GAP."""
    if t_src.size < 2:
        return np.zeros(grid.size, bool)
    inside = (grid >= t_src[0]) & (grid <= t_src[-1])
    right = np.clip(np.searchsorted(t_src, grid), 1, len(t_src) - 1)
    return inside & (t_src[right] - t_src[right - 1] <= MAX_GAP)


def interp(t_src: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """(len(grid), k) linear interpolation of each column of ``values`` (n, k)."""
    return np.column_stack([np.interp(grid, t_src, values[:, i]) for i in range(values.shape[1])])


def euler_ned_frd(quat_enu_flu: np.ndarray) -> np.ndarray:
    """(n, 4) quaternions (x, y, z, w) of FLU relative to ENU -> (n, 3) roll, pitch, yaw of FRD
    relative to NED (ZYX Euler angles, rad): ros_inputs.quaternion_enu_flu_to_euler_ned_frd on arrays."""
    R = R_ENU_NED @ Rotation.from_quat(quat_enu_flu).as_matrix() @ R_FLU_FRD
    return Rotation.from_matrix(R).as_euler("ZYX")[:, ::-1]


def euler_at(t_att: np.ndarray, quat_enu_flu: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """The attitude at ``grid`` (inside [t_att[0], t_att[-1]]): (n, 3) roll, pitch, yaw (NED/FRD,
    rad) by slerp of the (m, 4) quaternions (x, y, z, w, FLU relative to ENU) stamped ``t_att``."""
    return euler_ned_frd(Slerp(t_att, Rotation.from_quat(quat_enu_flu))(grid).as_quat())
