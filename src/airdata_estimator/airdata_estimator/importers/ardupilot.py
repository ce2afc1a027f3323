"""ArduPilot dataflash logs (``.bin``, as ArduPlane writes them on the SD card) -> the canonical
flight log, read with pymavlink's ``DFReader``. ArduPilot's body frame is FRD and its earth
frame NED, as the estimator's: nothing is converted but the GNSS velocity's speed and course.

| input | log message (instance 0) | fields | columns |
|---|---|---|---|
| IMU | ``IMU`` | ``GyrX GyrY GyrZ`` (rad/s), ``AccX AccY AccZ`` (m/s^2), FRD | p q r, fx fy fz |
| attitude | ``ATT`` | ``Roll Pitch Yaw`` (deg; ZYX, FRD relative to NED) | roll pitch yaw |
| GNSS velocity | ``GPS`` | ``Spd`` (ground speed) and ``GCrs`` (course, deg) -> north, east; ``VZ`` (down); where ``Status`` >= 3 (3D fix) | vn ve vd |
| pitot | ``ARSP`` | ``DiffPress`` (Pa, the offset taken out): sqrt(2 dp / rho), signed; ``-p pitot=airspeed``: ``Airspeed`` (ARSPD_RATIO applied) | pitot |
| altitude | ``POS`` | ``RelHomeAlt`` (m above home), else ``BARO`` ``Alt`` | h |
| reference wind | ``XKF2`` (EKF3), else ``NKF2`` (EKF2), core 0 | ``VWN VWE`` (the EKF's wind, the air's velocity) | ref_wind_n ref_wind_e |

Field definitions: ArduPilot's ``LogStructure.h`` files (libraries/AP_GPS, AP_InertialSensor,
AP_AHRS, AP_Airspeed, AP_NavEKF3), master branch, 2025-2026.

**Time.** ``TimeUS``, microseconds since boot; t = 0 at the first IMU sample. The GNSS
velocity is logged when the autopilot received it, late by the receiver's latency: the log's
``GPS_DELAY_MS`` (``GPS1_DELAY_MS`` on newer firmware; 0: the driver's default) is printed,
and ``./airdata estimate`` measures the latency (``--gnss-latency auto``). The grid and the
gap rules are resample.py's.
"""
from __future__ import annotations

import collections
import contextlib
import io
import os
import pathlib
import sys
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

from ..ros_inputs import airspeed_from_differential_pressure
from . import ImportError_, Imported, autopilot_params, library
from .resample import assemble, clean

DESCRIPTION = "ArduPilot dataflash log (.bin): IMU, ATT, GPS, ARSP, POS, XKF2"
OPTIONS = ("params",)
FIELDS = {  # message -> the fields read (TimeUS first)
    "IMU": ("TimeUS", "GyrX", "GyrY", "GyrZ", "AccX", "AccY", "AccZ"),
    "ATT": ("TimeUS", "Roll", "Pitch", "Yaw"),
    "GPS": ("TimeUS", "Status", "Spd", "GCrs", "VZ"),
    "ARSP": ("TimeUS", "DiffPress", "Airspeed"),
    "POS": ("TimeUS", "RelHomeAlt"),
    "BARO": ("TimeUS", "Alt"),
    "XKF2": ("TimeUS", "VWN", "VWE"),
    "NKF2": ("TimeUS", "VWN", "VWE"),
}
INSTANCE = {"IMU": "I", "GPS": "I", "ARSP": "I", "BARO": "I", "XKF2": "C", "NKF2": "C"}  # instance 0 only


@contextlib.contextmanager
def _captured_stderr(into: list):
    """Standard error, Python's and the C library's (pymavlink's fast indexer prints a line per bad
    byte, "bad header ..."), captured into ``into`` as text instead of reaching the user."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 2)
        buffer = io.StringIO()
        try:
            with contextlib.redirect_stderr(buffer):
                yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            into.append(tmp.read().decode(errors="replace") + buffer.getvalue())


def _read(path: pathlib.Path, progress: bool):
    """message -> (n, k) rows of FIELDS[message] (instance 0), the log's parameters, the messages
    whose format lacks a field read, and the bad bytes skipped (a torn or padded log)."""
    DFReader = library("pymavlink.DFReader", "pymavlink", "ArduPilot dataflash logs")
    from tqdm import tqdm

    if not path.is_file():
        raise ImportError_(f"{path}: {'not a file' if path.exists() else 'no such file'} (give an ArduPilot .bin log)")
    chatter: list[str] = []
    try:
        with _captured_stderr(chatter), contextlib.redirect_stdout(io.StringIO()):
            log = DFReader.DFReader_binary(str(path), zero_time_base=False)
    except Exception as exc:  # pymavlink raises struct errors, IndexError, ValueError on a torn or foreign file
        raise ImportError_(f"{path}: not a readable dataflash log ({exc or type(exc).__name__})") from None
    if len(log.formats) <= 1:
        raise ImportError_(f"{path}: not a dataflash log (no FMT message defines a message format)")
    rows = collections.defaultdict(list)
    formats = {f.name: f for f in log.formats.values()}
    missing_fields = {}
    for name, fields in FIELDS.items():
        if name in formats:
            absent = [c for c in fields if c not in formats[name].columns]
            if absent:
                missing_fields[name] = absent
    with tqdm(total=log.data_len, unit="B", unit_scale=True, desc="import ardupilot", disable=not progress,
              mininterval=1.0, leave=False) as bar:
        while True:
            try:
                with contextlib.redirect_stderr(io.StringIO()):
                    m = log.recv_match(type=list(FIELDS))
            except Exception as exc:
                raise ImportError_(f"{path}: a message at byte {log.offset} cannot be read ({exc})") from None
            if m is None:
                break
            bar.update(log.offset - bar.n)
            name = m.get_type()
            if name in missing_fields:
                continue
            key = INSTANCE.get(name)
            if key is not None and getattr(m, key, 0) != 0:
                continue
            rows[name].append(tuple(float(getattr(m, c)) for c in FIELDS[name]))
    arrays = {name: np.array(r, dtype=float) for name, r in rows.items()}
    return arrays, dict(log.params), missing_fields, "".join(chatter).count("bad header")


def read(path, params: dict[str, str] | None = None, progress: bool = True) -> Imported:
    path = pathlib.Path(path)
    params, rho = autopilot_params(params, "ardupilot")
    data, log_params, missing_fields, skipped = _read(path, progress)

    def need(*names, role):
        for name in names:
            if name in missing_fields:
                raise ImportError_(f"{path}: {name} has no field {missing_fields[name][0]}")
            if name in data and len(data[name]) >= 2:
                return name, data[name]
        raise ImportError_(f"{path}: no {' or '.join(names)} messages in the log (the {role}; check LOG_BITMASK); "
                           f"it has: {', '.join(sorted(n for n in data)) or 'none of IMU ATT GPS ARSP POS BARO XKF2'}")

    _, imu = need("IMU", role="IMU")
    _, att = need("ATT", role="attitude")
    _, gps = need("GPS", role="GNSS velocity")
    alt_name, alt = need("POS", "BARO", role="altitude")
    t0 = imu[:, 0].min()

    def series(rows, columns, keep=None):
        rows = rows if keep is None else rows[keep]
        t, v = clean(rows[:, 0] - t0, rows[:, columns])
        return t * 1e-6, v

    t_imu, imu_v = series(imu, [4, 5, 6, 1, 2, 3])  # accelerometer first, as the flight log
    t_att, euler_deg = series(att, [3, 2, 1])  # yaw, pitch, roll
    quat = Rotation.from_euler("ZYX", np.radians(euler_deg)).as_quat()
    t_gps, g = series(gps, [2, 3, 4], keep=gps[:, 1] >= 3)
    if t_gps.size < 2:
        raise ImportError_(f"{path}: GPS has no 3D fix (Status >= 3) in the log")
    course = np.radians(g[:, 1])
    vel = np.column_stack([g[:, 0] * np.cos(course), g[:, 0] * np.sin(course), g[:, 2]])
    alt_series = series(alt, [1])
    notes = ["messages: " + ", ".join(f"{n} ({len(data[n])})" for n in FIELDS if n in data)]
    pitot_series = None
    if "ARSP" in data and len(data["ARSP"]) >= 2:
        t_p, p = series(data["ARSP"], [1, 2])
        if params["pitot"] == "airspeed":
            pitot_series = (t_p, p[:, 1:2])
        else:
            pitot_series = (t_p, np.array([[airspeed_from_differential_pressure(x, rho)] for x in p[:, 0]]))
            notes.append(f"pitot from ARSP.DiffPress with rho {rho:g} kg/m^3")
    wind_series, wind_name = None, None
    for name in ("XKF2", "NKF2"):
        if name in data and len(data[name]) >= 2:
            wind_series, wind_name = series(data[name], [1, 2]), name
            break
    try:
        cols, grid_notes = assemble((t_imu, imu_v), (t_att, quat), (t_gps, vel), alt_series, pitot=pitot_series,
                                    wind=wind_series)
    except ValueError as exc:
        raise ImportError_(f"{path}: {exc}") from None
    notes[1:1] = grid_notes
    if skipped:
        notes.append(f"{skipped} bad bytes skipped (a torn write or the log's padding)")
    notes.append(f"h from {'POS.RelHomeAlt' if alt_name == 'POS' else 'BARO.Alt'}")
    if wind_name:
        notes.append(f"ArduPilot's wind estimate ({wind_name}.VWN VWE, core 0) in ref_wind_n ref_wind_e (NED, the "
                     "air's velocity; no estimator reads them)")
    for key in ("GPS_DELAY_MS", "GPS1_DELAY_MS", "ARSPD_RATIO", "ARSPD_USE"):
        if key in log_params:
            notes.append(f"the log's {key}: {float(log_params[key]):g}")
    return Imported(cols, notes)
