"""PX4 flight logs (ULog, ``.ulg``, as the PX4 logger writes them on the SD card) -> the
canonical flight log, read with the ``pyulog`` library. PX4 works in NED/FRD as the
estimator does: no frame is converted, only quaternions to Euler angles.

| input | ULog topic (instance 0) | fields | columns |
|---|---|---|---|
| IMU | ``sensor_combined`` | ``accelerometer_m_s2[0..2]`` (stamped ``timestamp + accelerometer_timestamp_relative``), ``gyro_rad[0..2]`` (``timestamp``), FRD | fx fy fz, p q r |
| attitude | ``vehicle_attitude`` | ``q[0..3]`` (w, x, y, z: FRD to NED), at ``timestamp_sample`` where logged; slerp | roll pitch yaw |
| GNSS velocity | ``vehicle_gps_position``, else ``sensor_gps`` | ``vel_n_m_s vel_e_m_s vel_d_m_s`` where ``vel_ned_valid`` | vn ve vd |
| pitot | ``differential_pressure`` | ``differential_pressure_pa`` (older logs: ``differential_pressure_filtered_pa``): sqrt(2 dp / rho), signed; ``-p pitot=airspeed`` or ``airspeed_validated``: that topic's ``indicated_airspeed_m_s`` (PX4's scale ASPD_SCALE_n applied) | pitot |
| altitude | ``vehicle_local_position`` | ``-z`` where ``z_valid`` (above the EKF's origin) | h |
| reference wind | ``wind``, else ``wind_estimate`` | ``windspeed_north windspeed_east`` (EKF2's wind, the air's velocity) | ref_wind_n ref_wind_e |

Message definitions: PX4-Autopilot ``msg/`` (SensorCombined, VehicleAttitude, SensorGps,
DifferentialPressure, Airspeed, VehicleLocalPosition, Wind), main branch, 2025-2026.

**Time.** The log's microseconds since boot; t = 0 at the first ``sensor_combined`` sample.
The GNSS velocity is stamped when the flight controller received it, so it is late by the
receiver's latency; the log's ``EKF2_GPS_DELAY`` (what PX4 was told, ms) is printed, and
``./airdata estimate`` measures it (``--gnss-latency auto``). The grid and the gap rules are
resample.py's, as for every importer.
"""
from __future__ import annotations

import pathlib

import numpy as np

from ..ros_inputs import airspeed_from_differential_pressure
from . import ImportError_, Imported, autopilot_params, library
from .resample import assemble, clean, unit_quaternions

DESCRIPTION = "PX4 ULog (.ulg): sensor_combined, vehicle_attitude, GNSS, differential_pressure, local position, wind"
OPTIONS = ("params",)
TOPICS = ("sensor_combined", "vehicle_attitude", "vehicle_gps_position", "sensor_gps", "differential_pressure",
          "airspeed", "airspeed_validated", "vehicle_local_position", "wind", "wind_estimate")
RELATIVE_TIMESTAMP_INVALID = 2147483647  # SensorCombined.msg


def _open(path: pathlib.Path):
    ULog = library("pyulog", "pyulog", "PX4 ULog files").ULog
    if not path.is_file():
        raise ImportError_(f"{path}: {'not a file' if path.exists() else 'no such file'} (give a PX4 .ulg log)")
    try:
        return ULog(str(path), message_name_filter_list=list(TOPICS))
    except Exception as exc:  # pyulog raises its ULogException, or struct/index errors on a torn file
        raise ImportError_(f"{path}: not a readable ULog file ({exc or type(exc).__name__})") from None


def _fields(data: dict, topic: str, fields: tuple[str, ...], path) -> np.ndarray:
    missing = [f for f in fields if f not in data]
    if missing:
        raise ImportError_(f"{path}: topic {topic} has no field {missing[0]} (fields: {', '.join(sorted(data))})")
    return np.column_stack([np.asarray(data[f], dtype=float) for f in fields])


PITOTS = ("differential_pressure", "airspeed", "airspeed_validated")


def read(path, params: dict[str, str] | None = None) -> Imported:
    path = pathlib.Path(path)
    params, rho = autopilot_params(params, "px4", PITOTS)
    ulog = _open(path)
    topics = {}
    for d in ulog.data_list:  # instance 0 of each
        if d.multi_id == 0 and len(d.data.get("timestamp", ())) > 0:
            topics.setdefault(d.name, d.data)
    imported = from_topics(topics, params["pitot"], rho, f"{path}: ", "the log")
    delay = ulog.initial_parameters.get("EKF2_GPS_DELAY")
    if delay is not None:
        imported.notes.append(f"the log's EKF2_GPS_DELAY: {float(delay):g} ms (the GNSS latency PX4 was told; "
                              "`estimate` measures it, --gnss-latency auto uses the measurement)")
    return imported


def from_topics(topics: dict[str, dict], pitot: str, rho: float, where: str = "", source: str = "the log") -> Imported:
    """The canonical columns from PX4's topics by their uORB names (each a dict of field ->
    array, array fields flattened as ``q[0]``...): what a ULog holds, and what a ROS 2 bag of the
    uXRCE-DDS bridge's ``/fmu/out/`` topics holds (``rosbag``'s px4 profile). ``pitot``: which
    topic gives the pitot (``PITOTS``); ``where`` prefixes the errors, ``source`` names the
    container in them."""
    found = {}

    def need(role: str, names: tuple[str, ...], optional: bool = False):
        for name in names:
            if name in topics:
                found[role] = (name, len(topics[name]["timestamp"]))
                return topics[name], name
        if not optional:
            raise ImportError_(f"{where}no {' or '.join(names)} in {source} (the {role}); its topics: "
                               + ", ".join(sorted(topics)))
        return None, None

    path = where.rstrip(": ") or source
    imu, _ = need("IMU", ("sensor_combined",))
    att, _ = need("attitude", ("vehicle_attitude",))
    gps, gps_name = need("GNSS velocity", ("vehicle_gps_position", "sensor_gps"))
    pos, _ = need("altitude", ("vehicle_local_position",))
    dp, dp_name = need("pitot", (pitot,), optional=True)
    wind, wind_name = need("reference wind", ("wind", "wind_estimate"), optional=True)

    t_us = np.asarray(imu["timestamp"], dtype=np.int64)
    t0 = int(t_us.min())

    def series(t, values, valid=None):
        t = (np.asarray(t, dtype=np.int64) - t0)
        values = np.asarray(values, dtype=float).reshape(t.size, -1)
        if valid is not None:
            t, values = t[valid], values[valid]
        t, values = clean(t, values)
        return t * 1e-6, values

    gyro = _fields(imu, "sensor_combined", tuple(f"gyro_rad[{i}]" for i in range(3)), path)
    accel = _fields(imu, "sensor_combined", tuple(f"accelerometer_m_s2[{i}]" for i in range(3)), path)
    rel = np.asarray(imu.get("accelerometer_timestamp_relative", np.zeros(t_us.size)), dtype=np.int64)
    ok_acc = rel != RELATIVE_TIMESTAMP_INVALID
    t_g, gyro = series(t_us, gyro)
    t_a, accel = series(t_us + np.where(ok_acc, rel, 0), accel, ok_acc)
    if t_g.size < 2 or t_a.size < 2:
        raise ImportError_(f"{path}: sensor_combined has fewer than 2 usable samples")
    accel_at_gyro = np.column_stack([np.interp(t_g, t_a, accel[:, i]) for i in range(3)])
    inside = (t_g >= t_a[0]) & (t_g <= t_a[-1])  # no accelerometer value extrapolated
    imu_series = (t_g[inside], np.hstack([accel_at_gyro, gyro])[inside])

    q = _fields(att, "vehicle_attitude", tuple(f"q[{i}]" for i in range(4)), path)  # w, x, y, z
    good, q_xyzw = unit_quaternions(q[:, [1, 2, 3, 0]])
    t_att, q_xyzw = series(np.asarray(att.get("timestamp_sample", att["timestamp"]))[good], q_xyzw)

    vel = _fields(gps, gps_name, ("vel_n_m_s", "vel_e_m_s", "vel_d_m_s"), path)
    valid = np.asarray(gps["vel_ned_valid"], bool) if "vel_ned_valid" in gps else \
        np.asarray(gps.get("fix_type", np.full(vel.shape[0], 3)), int) >= 3
    vel_series = series(gps["timestamp"], vel, valid)
    if vel_series[0].size < 2:
        raise ImportError_(f"{path}: {gps_name} has no valid NED velocity (vel_ned_valid never set)")

    z = _fields(pos, "vehicle_local_position", ("z",), path)[:, 0]
    z_ok = np.asarray(pos["z_valid"], bool) if "z_valid" in pos else np.ones(z.size, bool)
    alt_series = series(pos["timestamp"], -z, z_ok)

    notes = ["topics: " + ", ".join(f"{role} {name} ({n} samples)" for role, (name, n) in found.items())]
    pitot_series = None
    if dp is not None and pitot != "differential_pressure":
        pitot_series = series(dp.get("timestamp_sample", dp["timestamp"]),
                              _fields(dp, dp_name, ("indicated_airspeed_m_s",), path))
    elif dp is not None:
        field = "differential_pressure_pa" if "differential_pressure_pa" in dp else "differential_pressure_filtered_pa"
        pa = _fields(dp, "differential_pressure", (field,), path)[:, 0]
        speed = np.array([airspeed_from_differential_pressure(x, rho) for x in pa])
        pitot_series = series(dp.get("timestamp_sample", dp["timestamp"]), speed)
        notes.append(f"pitot from differential_pressure.{field} with rho {rho:g} kg/m^3")
    wind_series = None
    if wind is not None:
        wind_series = series(wind["timestamp"], _fields(wind, wind_name, ("windspeed_north", "windspeed_east"), path))
    try:
        cols, grid_notes = assemble(imu_series, (t_att, q_xyzw), vel_series, alt_series, pitot=pitot_series,
                                    wind=wind_series)
    except ValueError as exc:
        raise ImportError_(f"{path}: {exc}") from None
    notes[1:1] = grid_notes
    if wind_series is not None:
        notes.append(f"PX4's wind estimate ({wind_name}) in ref_wind_n ref_wind_e (NED, the air's velocity; no "
                     "estimator reads them)")
    return Imported(cols, notes)
