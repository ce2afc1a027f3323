"""ALFA flights (CMU AirLab Failure and Anomaly dataset; ArduPlane through mavros on ROS 1,
each topic exported by ``rostopic echo -p`` as one CSV) -> the canonical flight log.

Conversions (frames: ros_inputs.py, the one place): rates and specific force from
``mavros-imu-data_raw`` (FLU -> FRD); attitude from the orientation of ``mavros-imu-data``
(FLU relative to ENU -> ZYX Euler angles of FRD relative to NED; ~2.5 Hz, interpolated
by slerp); GNSS velocity north/east from ``mavros-global_position-raw-gps_vel`` (x east,
y north; its z is not set), down from ``mavros-local_position-velocity`` (ENU z, the
autopilot's fused vertical velocity: the raw GNSS message has none); ``pitot`` = the
measured airspeed of ``mavros-nav_info-airspeed``; ``h`` = ``mavros-global_position-
rel_alt``. Extra columns: ``engine_failure`` (1 while ``failure_status-engines`` says the
engine is off, else 0) and ``ref_wind_n ref_wind_e`` (ArduPilot's own wind estimate,
``mavros-wind_estimation``, as the velocity of the air mass in NED; no estimator reads them).

ArduPilot's wind in this log points where the wind comes FROM, not where the air goes
(:func:`ardupilot_air_velocity_enu`): mavros' wind plugin as first merged (mavlink/mavros
PR #1014, April 2018, with a "TODO: check math's") published speed * (sin d, cos d) with d
the WIND message's direction, which is "the direction the wind is coming from"; PR #1432
(May 2020) added the missing 180 deg. This flight was logged on 2018-07-18, in between.
The data agree: negated, ArduPilot's wind and ours (`--config real`) differ by 0.9 m/s RMS
per axis after 60 s; as logged, by 3.5 m/s north (about 165 deg apart).

Time: every topic on the receive clock ``%time`` (ns); t = 0 at the first ``%time`` of
``mavros-imu-data_raw``. The 10 Hz grid keeps only instants inside every required topic's
span and not inside a gap of more than ``MAX_GAP`` s of any of them: nothing extrapolated
(resample.py, shared with the rosbag importer).
"""
from __future__ import annotations

import csv
import pathlib

import numpy as np

from ..ros_inputs import R_FLU_FRD
from . import ImportError_, Imported
from .resample import MAX_GAP, RATE, clean, covered, euler_at, grid_until, interp, quaternion_ned_frd

DESCRIPTION = "ALFA dataset folder of mavros CSVs (rostopic echo -p)"


def ardupilot_air_velocity_enu(x, y):
    """The air mass's velocity (east, north) from this log's ``wind_estimation`` twist
    (x, y): the 2018 mavros published the direction the wind comes from (module docstring)."""
    return -np.asarray(x, float), -np.asarray(y, float)


TOPICS = {  # role -> file-name suffix
    "imu_raw": "mavros-imu-data_raw.csv",
    "imu": "mavros-imu-data.csv",
    "gps_vel": "mavros-global_position-raw-gps_vel.csv",
    "velocity": "mavros-local_position-velocity.csv",
    "airspeed": "mavros-nav_info-airspeed.csv",
    "rel_alt": "mavros-global_position-rel_alt.csv",
}
OPTIONAL = {"engines": "failure_status-engines.csv", "wind": "mavros-wind_estimation.csv"}


def _find(folder: pathlib.Path, suffix: str) -> pathlib.Path | None:
    hits = sorted(folder.glob(f"*{suffix}"))
    if len(hits) > 1:
        raise ImportError_(f"{folder}: {len(hits)} files end in {suffix} (one flight per folder)")
    return hits[0] if hits else None


def _read(path: pathlib.Path, fields: tuple[str, ...], min_rows: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """(%time in integer ns, (n, len(fields)) values) of one topic CSV, sorted, rows with
    bad values or repeated times dropped. (Integer ns: as floats in seconds since the epoch,
    times would carry 0.2 us of rounding.)"""
    try:
        with open(path, newline="") as fh:
            reader = csv.reader(fh)
            header = next(reader, [])
            missing = [f for f in ("%time",) + fields if f not in header]
            if missing:
                raise ImportError_(f"{path}: missing column(s) {' '.join(missing)}")
            it, idx = header.index("%time"), [header.index(f) for f in fields]
            times, rows = [], []
            for row in reader:
                try:
                    values = [float(row[i]) for i in idx]
                    stamp = int(row[it])
                except (ValueError, IndexError):
                    continue
                times.append(stamp)
                rows.append(values)
    except OSError as exc:
        raise ImportError_(f"cannot read {path}: {exc.strerror}") from None
    t, data = clean(np.array(times, dtype=np.int64), np.array(rows, dtype=float).reshape(-1, len(idx)))
    if t.size < min_rows:
        raise ImportError_(f"{path}: fewer than {min_rows} usable rows")
    return t, data


def read(folder) -> Imported:
    folder = pathlib.Path(folder)
    if not folder.is_dir():
        raise ImportError_(f"{folder}: not a folder (give the folder of one ALFA flight's CSVs)")
    paths = {role: _find(folder, suffix) for role, suffix in TOPICS.items()}
    missing = [TOPICS[r] for r, p in paths.items() if p is None]
    if missing:
        raise ImportError_(f"{folder}: no file ending in {', '.join(missing)}")
    vec = ("x", "y", "z")
    t_raw, raw = _read(paths["imu_raw"], tuple(f"field.angular_velocity.{a}" for a in vec)
                       + tuple(f"field.linear_acceleration.{a}" for a in vec))
    t_att, quat = _read(paths["imu"], tuple(f"field.orientation.{a}" for a in ("x", "y", "z", "w")))
    t_gps, gps = _read(paths["gps_vel"], ("field.twist.linear.x", "field.twist.linear.y"))
    t_vel, vel = _read(paths["velocity"], ("field.twist.linear.z",))
    t_air, air = _read(paths["airspeed"], ("field.measured",))
    t_alt, alt = _read(paths["rel_alt"], ("field.data",))
    t0_ns = t_raw[0]
    t_raw, t_att, t_gps, t_vel, t_air, t_alt = ((t - t0_ns) * 1e-9 for t in (t_raw, t_att, t_gps, t_vel, t_air, t_alt))
    norms = np.linalg.norm(quat, axis=1)
    good = norms > 0.5  # imu/data must carry an orientation
    if good.sum() < 2:
        raise ImportError_(f"{paths['imu']}: no orientation in the messages")
    t_att, quat = t_att[good], quat[good] / norms[good, None]

    grid = grid_until(t_raw[-1])
    ok = np.ones(grid.size, bool)
    for t_src in (t_raw, t_att, t_gps, t_vel, t_air, t_alt):
        ok &= covered(t_src, grid)
    grid = grid[ok]
    if grid.size < 2:
        raise ImportError_(f"{folder}: the topics do not overlap in time")

    rates = interp(t_raw, raw[:, 0:3], grid) @ R_FLU_FRD  # R_FLU_FRD is symmetric: rows @ R = (R @ v)^T
    force = interp(t_raw, raw[:, 3:6], grid) @ R_FLU_FRD
    euler = euler_at(t_att, quaternion_ned_frd(quat), grid)
    gps_g = interp(t_gps, gps, grid)
    vd = -interp(t_vel, vel, grid)[:, 0]
    cols = {
        "t": grid,
        "fx": force[:, 0], "fy": force[:, 1], "fz": force[:, 2],
        "p": rates[:, 0], "q": rates[:, 1], "r": rates[:, 2],
        "vn": gps_g[:, 1], "ve": gps_g[:, 0], "vd": vd,
        "roll": euler[:, 0], "pitch": euler[:, 1], "yaw": euler[:, 2],
        "pitot": interp(t_air, air, grid)[:, 0],
        "h": interp(t_alt, alt, grid)[:, 0],
    }
    notes = [f"{grid.size} rows at {RATE:g} Hz from t = {cols['t'][0]:.1f} to {cols['t'][-1]:.1f} s "
             f"({int((~ok).sum())} grid instants outside a topic's span or inside a gap > {MAX_GAP:g} s left out)",
             "vd from local_position/velocity (gps_vel has no vertical component)"]
    eng = _find(folder, OPTIONAL["engines"])
    if eng is not None:
        t_e, on = _read(eng, ("field.data",), min_rows=1)  # events: one message may be all
        t_e = (t_e - t0_ns) * 1e-9
        idx = np.searchsorted(t_e, grid, side="right") - 1  # latest status at or before
        cols["engine_failure"] = np.where(idx >= 0, on[np.clip(idx, 0, None), 0] > 0.5, False).astype(float)
        failed = cols["t"][cols["engine_failure"] > 0]
        notes.append(f"engine failure marked from t = {failed[0]:.1f} s to {failed[-1]:.1f} s"
                     if failed.size else "engine never marked failed")
    wind = _find(folder, OPTIONAL["wind"])
    if wind is not None:
        t_w, w = _read(wind, ("field.twist.linear.x", "field.twist.linear.y"))
        t_w = (t_w - t0_ns) * 1e-9
        inside = covered(t_w, grid)
        east, north = ardupilot_air_velocity_enu(*interp(t_w, w, grid).T)
        cols["ref_wind_n"] = np.where(inside, north, np.nan)
        cols["ref_wind_e"] = np.where(inside, east, np.nan)
        notes.append("ArduPilot's wind estimate in ref_wind_n ref_wind_e (NED, velocity of the air; the 2018 "
                     "mavros published where the wind comes from: negated)")
    return Imported(cols, notes)
