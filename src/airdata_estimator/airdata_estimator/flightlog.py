"""Reading the canonical flight log (CSV; format in README) into estimator samples.

Only the required columns are read; truth columns (``true_*``) and unknown columns are
ignored by construction. Rows whose required values are missing, NaN or Inf are skipped
and counted, as are rows whose time does not increase; the one exception is the pitot, whose
empty or NaN value means "no pitot sample" (a dropout): the row is kept, its ``pitot`` is NaN
and the estimators run without it there (counted as ``pitot_missing``). A log at another rate than the
estimator's (20 Hz, 50 Hz, irregular) is resampled onto the estimator's grid by linear
interpolation (yaw unwrapped first), never extrapolated: grid points beyond the first
and last row, or inside a gap of more than ``max_gap`` seconds between rows, are left out
(and counted).

``gnss_latency`` (s; ``Settings.gnss_latencies``): a GNSS receiver reports the
velocity it measured this long ago (ArduPilot's GPS_DELAY_MS, PX4's EKF2_GPS_DELAY). The
velocity columns are then read ``gnss_latency`` later than the other columns (vn, ve by the
horizontal latency and vd by the vertical one where the two are given apart), so that every
sample pairs quantities of the same instant; the last seconds of the log, which have no
such velocity yet, are left out.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import pathlib

import numpy as np

from .samples import Sample, wrap_angle

REQUIRED = ("t", "fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h")


class FlightLogError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class LogReport:
    rows: int  # data rows in the file
    skipped_bad: int  # rows with a missing, NaN or Inf required value
    skipped_time: int  # rows whose t did not increase
    resampled: bool
    grid_dropped: int  # estimator grid points left out (gaps)
    pitot_missing: int = 0  # estimator ticks without a pitot reading

    def summary(self) -> str:
        parts = [f"{self.rows} rows"]
        if self.skipped_bad:
            parts.append(f"{self.skipped_bad} skipped (NaN/Inf/missing in a required column)")
        if self.skipped_time:
            parts.append(f"{self.skipped_time} skipped (time not increasing)")
        if self.resampled:
            parts.append("resampled to the estimator rate")
        if self.grid_dropped:
            parts.append(f"{self.grid_dropped} ticks left out inside gaps")
        if self.pitot_missing:
            parts.append(f"{self.pitot_missing} ticks without a pitot reading")
        return ", ".join(parts)


def import_hint(path: pathlib.Path) -> str:
    """For a log in another format (an autopilot's or a bag), the ``airdata import`` that turns it
    into a flight log (CSV), as a sentence; "" where the path looks like none of them."""
    if path.is_dir():
        source = ("rosbag" if (path / "metadata.yaml").exists() or any(path.glob("*.bag")) else
                  "alfa" if any(path.glob("*mavros-imu-data_raw.csv")) else "")
    else:
        source = {".ulg": "px4", ".bin": "ardupilot", ".bag": "rosbag", ".mcap": "rosbag", ".db3": "rosbag"}.get(
            path.suffix.lower(), "")
    return f" Convert it first: ./airdata import {source} {path} --out flight.csv" if source else ""


def read_columns(path: pathlib.Path | str, required=REQUIRED) -> tuple[dict[str, np.ndarray], int]:
    """The ``required`` columns of a CSV as float arrays (unparseable -> NaN), and the row count."""
    path = pathlib.Path(path)
    try:
        return _read_columns(path, required)
    except UnicodeDecodeError:
        raise FlightLogError(f"{path}: not a CSV flight log (binary data).{import_hint(path)}") from None
    except OSError as exc:
        raise FlightLogError(f"cannot read {path}: {exc.strerror}.{import_hint(path)}") from None


def _read_columns(path: pathlib.Path, required) -> tuple[dict[str, np.ndarray], int]:
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise FlightLogError(f"{path}: empty file") from None
        missing = [c for c in required if c not in header]
        if missing:
            raise FlightLogError(f"{path}: missing required column(s): {' '.join(missing)}")
        cols = [header.index(c) for c in required]
        data = []
        for row in reader:
            if not row:
                continue
            values = []
            for i in cols:
                try:
                    values.append(float(row[i]))
                except (ValueError, IndexError):
                    values.append(math.nan)
            data.append(values)
    arr = np.array(data, dtype=float).reshape(-1, len(required))
    return {name: arr[:, k] for k, name in enumerate(required)}, arr.shape[0]


def _usable_rows(cols: dict[str, np.ndarray], n_rows: int) -> tuple[dict[str, np.ndarray], int, int]:
    """The rows with every required value finite (the pitot may be NaN: a dropout) and an
    increasing time; and how many were skipped for each reason."""
    good = np.all([np.isfinite(cols[c]) for c in REQUIRED if c != "pitot"], axis=0) if n_rows else np.zeros(0, bool)
    good &= ~np.isinf(cols["pitot"])
    skipped_bad = int(n_rows - good.sum())
    cols = {k: v[good] for k, v in cols.items()}
    t = cols["t"]
    keep = np.ones(t.size, bool)
    last = -math.inf
    for i, ti in enumerate(t):  # drop rows whose time does not increase
        if ti <= last:
            keep[i] = False
        else:
            last = ti
    skipped_time = int((~keep).sum())
    return {k: v[keep] for k, v in cols.items()}, skipped_bad, skipped_time


def kinematics_of(cols: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A flight log's columns as t (N,; s), specific force (N, 3; FRD, m/s^2), attitude (N, 3;
    roll, pitch, yaw, rad), GNSS velocity (N, 3; NED, m/s) and altitude (N,; m): what
    ``gnss_latency.fit_gnss_latency`` (the first four) and ``log_check.check_log`` take."""
    return (cols["t"], *(np.column_stack([cols[c] for c in names])
                         for names in (("fx", "fy", "fz"), ("roll", "pitch", "yaw"), ("vn", "ve", "vd"))), cols["h"])


def read_kinematics(path: pathlib.Path | str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The log's usable rows as :func:`kinematics_of` gives them, as logged (no latency shift, no
    resampling)."""
    cols, _, _ = _usable_rows(*read_columns(path))
    return kinematics_of(cols)


def read_flight_log(path: pathlib.Path | str, rate: float = 10.0, max_gap: float = 0.5,
                    gnss_latency: float | tuple[float, float] = 0.0) -> tuple[list[Sample], LogReport]:
    """``gnss_latency``: s, or (horizontal, vertical) s (``Settings.gnss_latencies``)."""
    cols, n_rows = read_columns(path)
    cols, skipped_bad, skipped_time = _usable_rows(cols, n_rows)
    t = cols["t"]
    lat_h, lat_v = (gnss_latency, gnss_latency) if np.isscalar(gnss_latency) else gnss_latency
    if max(lat_h, lat_v) > 0.0 and t.size:
        aligned = t + max(lat_h, lat_v) <= t[-1] + 1e-9
        for name, lat in (("vn", lat_h), ("ve", lat_h), ("vd", lat_v)):
            cols[name] = np.interp(t + lat, t, cols[name])
        cols = {k: v[aligned] for k, v in cols.items()}
        t = cols["t"]
    if t.size < 2:
        raise FlightLogError(f"{path}: fewer than two usable rows ({n_rows} rows, {skipped_bad} with bad values)")
    period = 1.0 / rate
    steps = np.diff(t)
    on_grid = np.allclose(steps, period, atol=1e-6 * period + 1e-9)
    grid_dropped = 0
    if on_grid:
        grid, values = t, cols
    else:
        grid = t[0] + period * np.arange(int(math.floor((t[-1] - t[0]) / period + 1e-9)) + 1)
        # no interpolation across gaps longer than max_gap
        right = np.clip(np.searchsorted(t, grid, side="left"), 1, t.size - 1)
        gap = t[right] - t[right - 1]
        exact = np.isclose(t[np.clip(np.searchsorted(t, grid), 0, t.size - 1)], grid, atol=1e-9)
        ok = (gap <= max_gap + 1e-9) | exact
        grid_dropped = int((~ok).sum())
        grid = grid[ok]
        values = {}
        for name, v in cols.items():
            series = np.unwrap(v) if name == "yaw" else v
            interp = np.interp(grid, t, series)
            values[name] = wrap_angle(interp) if name == "yaw" else interp
        values["t"] = grid
    samples = [
        Sample(float(values["t"][i]), float(values["fz"][i]), float(values["q"][i]),
               (float(values["vn"][i]), float(values["ve"][i]), float(values["vd"][i])),
               (float(values["roll"][i]), float(values["pitch"][i]), float(values["yaw"][i])),
               float(values["pitot"][i]), float(values["h"][i]))
        for i in range(len(values["t"]))
    ]
    missing = sum(not math.isfinite(s.pitot) for s in samples)
    return samples, LogReport(n_rows, skipped_bad, skipped_time, not on_grid, grid_dropped, missing)


def write_columns(path: pathlib.Path | str, cols: dict[str, np.ndarray]) -> int:
    """Write equal-length columns as a canonical flight log (required columns first, then the
    others in their order); the file appears whole or not at all. Returns the row count."""
    path = pathlib.Path(path)
    missing = [c for c in REQUIRED if c not in cols]
    if missing:
        raise FlightLogError(f"cannot write {path}: no column(s) {' '.join(missing)}")
    names = list(REQUIRED) + [c for c in cols if c not in REQUIRED]
    data = np.column_stack([np.asarray(cols[c], dtype=float) for c in names])
    tmp = path.with_name(path.name + ".partial")
    try:
        with open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(names)
            for row in data:
                writer.writerow([f"{v:.10g}" for v in row])
        tmp.replace(path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise FlightLogError(f"cannot write {path}: {exc.strerror}") from None
    return data.shape[0]


def write_json(path: pathlib.Path | str, data) -> None:
    """Write ``data`` as indented JSON; an unwritable path is a FlightLogError naming it."""
    import json
    try:
        pathlib.Path(path).write_text(json.dumps(data, indent=2))
    except OSError as exc:
        raise FlightLogError(f"cannot write {path}: {exc.strerror}") from None
