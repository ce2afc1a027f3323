"""The canonical flight log: CSV with a header row, one row per sample, SI units, NED/FRD.

Required columns (what an estimator may read):
  t (s); fx fy fz (specific force, body FRD, m/s^2); p q r (body rates, rad/s);
  vn ve vd (GNSS velocity over ground, NED, m/s); roll pitch yaw (rad, ZYX Euler angles of
  body FRD relative to NED); pitot (m/s, the pitot reading u_r^m); h (altitude above
  ground, m).
Optional inputs: elevator aileron rudder throttle (rad, rad, rad, 0..1).
Truth (never read by an estimator): true_wind_n true_wind_e true_wind_d (total wind, NED,
m/s), true_wind_s_n true_wind_s_e true_wind_s_d (steady part), true_airspeed (m/s),
true_alpha true_beta (rad); true_pitot (m/s: what a healthy pitot would read, noise-free: the
reference for pitot faults); and, for plots, true_pn true_pe true_pd (position, NED, m).
A pitot without a sample (pitot_dropout) is written as nan.
Readers ignore unknown columns.
"""
from __future__ import annotations

import csv
import pathlib
from typing import Iterable

from .simulator import Sample

REQUIRED = ("t", "fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h")
INPUTS = ("elevator", "aileron", "rudder", "throttle")
TRUTH = ("true_wind_n", "true_wind_e", "true_wind_d", "true_wind_s_n", "true_wind_s_e", "true_wind_s_d",
         "true_airspeed", "true_alpha", "true_beta", "true_pitot", "true_pn", "true_pe", "true_pd")
COLUMNS = REQUIRED + INPUTS + TRUTH


class FlightLogError(ValueError):
    user_error = True


def sample_row(s: Sample) -> list[float]:
    r, d = s.reading, s.deflections
    return [s.t, *r.accel, *r.gyro, *r.gnss_velocity, *r.attitude, r.pitot, r.altitude,
            d.elevator, d.aileron, d.rudder, d.throttle,
            *s.wind, *s.wind_steady, s.airspeed, s.alpha, s.beta, r.pitot_healthy, *s.position]


def write_flight_log(path: pathlib.Path | str, samples: Iterable[Sample]) -> int:
    """Write ``samples`` to ``path``; returns the number of rows. The file appears whole
    or not at all (written to a temporary name, then renamed)."""
    path = pathlib.Path(path)
    tmp = path.with_name(path.name + ".partial")
    try:
        with open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(COLUMNS)
            n = 0
            for s in samples:
                writer.writerow([f"{v:.12g}" for v in sample_row(s)])
                n += 1
        tmp.replace(path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise FlightLogError(f"cannot write {path}: {exc.strerror}") from None
    return n


def check_writable(path: pathlib.Path | str) -> None:
    """Fail early (before a long simulation) if ``path`` cannot be written."""
    path = pathlib.Path(path)
    if path.is_dir():
        raise FlightLogError(f"cannot write {path}: it is a directory")
    if not path.parent.exists():
        raise FlightLogError(f"cannot write {path}: folder {path.parent} does not exist")
    try:
        with open(path.with_name(path.name + ".partial"), "w"):
            pass
        path.with_name(path.name + ".partial").unlink()
    except OSError as exc:
        raise FlightLogError(f"cannot write {path}: {exc.strerror}") from None
