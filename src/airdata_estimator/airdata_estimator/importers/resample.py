"""Stamped topic series -> the canonical flight log's uniform grid, for every importer.

A series is ``(t, values)``: times (s, any origin) and an (n, k) array. ``clean`` sorts it
and drops rows with a non-finite value or a repeated time. The grid is ``RATE`` Hz (the
estimator's rate); an instant is kept only inside every required series' span and not
inside a gap of more than ``MAX_GAP`` s of any of them (``covered``): nothing is
extrapolated and no gap is bridged. Values are linear interpolations (``interp``); the
attitude is interpolated on the rotation group (``euler_at``: slerp of the quaternions of
FRD relative to NED; ROS's ENU/FLU ones are turned into those by ``quaternion_ned_frd``, with
ros_inputs.py's frame matrices).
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
    data = np.asarray(values, dtype=float)
    data = data.reshape(t.size, -1) if t.size else data.reshape(0, data.shape[1] if data.ndim == 2 else 1)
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


def euler_at(t_att: np.ndarray, quat_ned_frd: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """The attitude at ``grid`` (inside [t_att[0], t_att[-1]]): (n, 3) roll, pitch, yaw (ZYX, FRD
    relative to NED, rad) by slerp of the (m, 4) quaternions (x, y, z, w) of FRD relative to NED
    stamped ``t_att`` (ROS's ENU/FLU ones through :func:`quaternion_ned_frd` first)."""
    return Slerp(t_att, Rotation.from_quat(quat_ned_frd))(grid).as_euler("ZYX")[:, ::-1]


def unit_quaternions(quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Which of the (n, 4) quaternions are orientations (norm within 0.1 of 1, as the node
    accepts them; a message without one carries zeros), and those normalised: (mask (n,), (m, 4))."""
    norms = np.linalg.norm(quat, axis=1)
    good = np.abs(norms - 1.0) < 0.1
    return good, quat[good] / norms[good, None]


_ENU_NED, _FLU_FRD = Rotation.from_matrix(R_ENU_NED), Rotation.from_matrix(R_FLU_FRD)


def quaternion_ned_frd(quat_enu_flu: np.ndarray) -> np.ndarray:
    """(n, 4) quaternions (x, y, z, w) of FLU relative to ENU (ROS) -> of FRD relative to NED (PX4's
    frames, the estimator's)."""
    return (_ENU_NED * Rotation.from_quat(quat_enu_flu) * _FLU_FRD).as_quat()


Series = tuple  # (t (n,) s, values (n, k)): one topic's stamped values, cleaned


def assemble(imu: Series, attitude: Series, velocity: Series, altitude: Series, vertical: Series | None = None,
             pitot: Series | None = None, wind: Series | None = None) -> tuple[dict[str, np.ndarray], list[str]]:
    """The canonical flight log's columns on the grid, from series already in the estimator's
    frames: ``imu`` (n, 6) specific force (m/s^2) then rates (rad/s), FRD; ``attitude`` (n, 4)
    quaternions (x, y, z, w) of FRD relative to NED, by slerp; ``velocity`` (n, 3) over ground,
    NED, m/s; ``altitude`` (n, 1) m; optional ``vertical`` (n, 1) the down velocity from its own
    source, m/s; ``pitot`` (n, 1) the reading, m/s; ``wind`` (n, 2) a reference wind, north and
    east, m/s (``ref_wind_n ref_wind_e``). The grid covers where every required series (and
    ``vertical``) has data; the pitot and the wind are NaN where they have none (a pitot dropout
    is not a hole in the log). Returns the columns and notes for the user."""
    required = [imu, attitude, velocity, altitude] + ([vertical] if vertical is not None else [])
    grid = grid_until(max(s[0][-1] for s in required))
    ok = np.ones(grid.size, bool)
    for t_src, _ in required:
        ok &= covered(t_src, grid)
    dropped, grid = int((~ok).sum()), grid[ok]
    if grid.size < 2:
        raise ValueError("the required inputs do not overlap in time")
    f = interp(imu[0], imu[1], grid)
    euler = euler_at(attitude[0], attitude[1], grid)
    v = interp(velocity[0], velocity[1], grid)
    if vertical is not None:
        v[:, 2] = interp(vertical[0], vertical[1], grid)[:, 0]
    cols = {"t": grid, "fx": f[:, 0], "fy": f[:, 1], "fz": f[:, 2], "p": f[:, 3], "q": f[:, 4], "r": f[:, 5],
            "vn": v[:, 0], "ve": v[:, 1], "vd": v[:, 2], "roll": euler[:, 0], "pitch": euler[:, 1],
            "yaw": euler[:, 2], "pitot": np.full(grid.size, np.nan), "h": interp(altitude[0], altitude[1], grid)[:, 0]}
    notes = [f"{grid.size} rows at {RATE:g} Hz from t = {grid[0]:.1f} to {grid[-1]:.1f} s ({dropped} grid instants "
             f"outside a required input's span or inside a gap > {MAX_GAP:g} s left out)"]
    if pitot is not None and pitot[0].size >= 2:
        has = covered(pitot[0], grid)
        cols["pitot"] = np.where(has, interp(pitot[0], pitot[1], grid)[:, 0], np.nan)
        if not has.all():
            notes.append(f"pitot empty on {int((~has).sum())} rows (no reading within a gap of {MAX_GAP:g} s): "
                         "the estimator runs without it there")
    else:
        notes.append("no pitot readings: the pitot column is empty (the estimator runs without it)")
    if wind is not None and wind[0].size >= 2:
        has = covered(wind[0], grid)
        w = interp(wind[0], wind[1], grid)
        cols["ref_wind_n"], cols["ref_wind_e"] = np.where(has, w[:, 0], np.nan), np.where(has, w[:, 1], np.nan)
    return cols, notes
