"""``airdata estimate``: run the MHE or the EKF over a canonical flight log.

The CSV has ``samples.COLUMNS`` (the estimate), then ``air_data.OUTPUT_COLUMNS`` (standard
deviations of airspeed, alphas and beta; pitot_fault, beta_valid, stall_margin,
stall_margin_std, stall_warning; the total wind's standard deviations and wind_valid;
alpha_valid, airspeed_valid; wind_d_valid), then
the solver's columns ``EXTRA``.

The GNSS velocity's latency is measured from the log's own kinematics on every run
(``gnss_latency.fit_gnss_latencies``: all three axes, and the horizontal and the vertical
apart) and printed beside the one used: the config's (``Settings.gnss_latencies``), or
``--gnss-latency`` (seconds, ``H,V`` seconds, or ``auto``: the measured ones). A config that
the log contradicts (more than 0.02 s and 3 standard deviations off, or a vertical velocity
whose latency is not the horizontal's) is warned about, since a latency 0.1 s off triples
alpha_aero's error. The log's frames and signs are checked against each other first
(``log_check``: the GNSS velocity's changes against the IMU and attitude, the altitude's
against the down velocity); a log that fails is warned about, and estimated anyway."""
from __future__ import annotations

import argparse
import csv
import dataclasses
import pathlib
import sys
import time

import numpy as np

from .air_data import ALL_COLUMNS, VALIDITY_FLAGS, AirDataEstimator
from .estimators import ESTIMATORS
from .flightlog import FlightLogError, read_flight_log, read_kinematics
from .gnss_latency import fit_gnss_latencies
from .log_check import check_log
from .settings import load_settings

EXTRA = ("valid", "solver_ok", "iterations", "solve_time_ms")


def _latency_arg(text: str) -> str | tuple[float, float]:
    """'auto', 'S' (both) or 'H,V' (horizontal, vertical), s, each in [0, 1]."""
    if text == "auto":
        return text
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects 'auto', seconds or H,V seconds, not '{text}'") from None
    if len(values) not in (1, 2):
        raise argparse.ArgumentTypeError(f"expects 'auto', seconds or H,V seconds, not '{text}'")
    if not all(0.0 <= v <= 1.0 for v in values):
        raise argparse.ArgumentTypeError(f"must be in [0, 1] s, not {text}")
    return (values[0], values[-1])


def _pair(latencies: tuple[float, float]) -> str:
    h, v = latencies
    return f"{h:.3f} s" if h == v else f"{h:.3f} s horizontal, {v:.3f} s vertical"


def gnss_latency_choice(flight, kinematics, configured: tuple[float, float],
                        requested: str | tuple[float, float] | None) -> tuple[tuple[float, float], str]:
    """The (horizontal, vertical) GNSS latency (s) to use, and a line saying what the log's
    kinematics (``flightlog.read_kinematics``) measured (``gnss_latency.fit_gnss_latencies``)."""
    fits = fit_gnss_latencies(*kinematics[:4])
    measured = fits.latencies()
    if requested == "auto":
        if measured is None:
            raise FlightLogError(f"{flight}: --gnss-latency auto: {fits.reason}")
        return measured, f"{fits.summary()}; using {_pair(measured)} (--gnss-latency auto)"
    used = configured if requested is None else requested
    source = "the config's" if requested is None else "--gnss-latency"
    line = f"{fits.summary()}; using {source} {_pair(used)}"
    off = fits.contradiction(used)
    if off:
        line += (f". WARNING: {off:.3f} s off what the log says ({_pair(measured)}); a latency 0.1 s "
                 f"off triples alpha's error: set gnss_velocity_latency (and gnss_vertical_velocity_latency) "
                 f"or rerun with --gnss-latency auto")
    return used, line


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("flight", help="canonical flight log (CSV); truth columns are never read")
    parser.add_argument("--estimator", choices=sorted(ESTIMATORS), default="mhe")
    parser.add_argument("--window", type=int, help="MHE window L (intervals; default from the config)")
    parser.add_argument("--config", default="default",
                        help="estimator settings: a preset (default, paper, real) or a YAML path")
    parser.add_argument("--gnss-latency", type=_latency_arg, metavar="auto|S|H,V",
                        help="GNSS velocity latency, s (H,V: horizontal and vertical apart), in place of the "
                             "config's; auto: the one measured from the log's own kinematics (apart where the "
                             "horizontal and the vertical velocity disagree)")
    parser.add_argument("--out", required=True, help="estimate CSV to write")


def main(args: argparse.Namespace) -> int:
    if args.window is not None and args.window < 1:
        raise FlightLogError(f"--window must be at least 1, not {args.window}")
    settings = load_settings(args.config, window=args.window)
    out = pathlib.Path(args.out)
    if not out.parent.exists() or out.is_dir():
        raise FlightLogError(f"cannot write {out}: {'it is a directory' if out.is_dir() else 'no such folder'}")
    kinematics = read_kinematics(args.flight)
    for problem in check_log(*kinematics).problems():  # the log's frames and signs (log_check.py)
        print(f"estimate: WARNING: {problem}")
    latency, latency_line = gnss_latency_choice(args.flight, kinematics, settings.gnss_latencies, args.gnss_latency)
    print(f"estimate: {latency_line}")
    if latency != settings.gnss_latencies:
        settings = dataclasses.replace(settings, gnss_velocity_latency=latency[0],
                                       gnss_vertical_velocity_latency=latency[1])
    samples, report = read_flight_log(args.flight, rate=settings.rate, gnss_latency=settings.gnss_latencies)
    estimator = AirDataEstimator(args.estimator, settings)
    tmp = out.with_name(out.name + ".partial")
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=len(samples), unit="tick", desc=f"estimate {args.estimator}", file=sys.stderr)
    t0 = time.monotonic()
    times, failures, fault_ticks = [], 0, 0
    flagged = dict.fromkeys(VALIDITY_FLAGS, 0)  # ticks each validity flag was up
    try:
        with open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(ALL_COLUMNS + EXTRA)
            for sample in samples:
                air = estimator.step(sample)
                e = air.estimate
                fault_ticks += air.pitot_fault
                for name in VALIDITY_FLAGS:
                    flagged[name] += getattr(air, name)
                if e.valid:
                    times.append(e.solver.solve_time)
                    failures += not e.solver.success
                writer.writerow([f"{v:.10g}" for v in air.full_row()]
                                + [int(e.valid), int(e.solver.success), e.solver.iterations,
                                   f"{e.solver.solve_time * 1e3:.3f}"])
                if bar:
                    bar.update(1)
        tmp.replace(out)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise FlightLogError(f"cannot write {out}: {exc.strerror}") from None
    finally:
        if bar:
            bar.close()
    ms = 1e3 * np.array(times) if times else np.array([np.nan])
    print(f"estimate: {args.estimator} (config {args.config}, L = {settings.window}) on {args.flight}: "
          f"{report.summary()}; {len(samples)} ticks -> {out}; solve time median {np.median(ms):.1f} ms, "
          f"max {np.max(ms):.1f} ms; {failures} solver failures; pitot declared faulty in {fault_ticks} ticks "
          f"({estimator.monitor.detections} detections); {estimator.resets} resets to the prior"
          f"{f' (last: {estimator.reset_reason})' if estimator.resets else ''}; {time.monotonic() - t0:.1f} s")
    print("estimate: flagged valid on " + ", ".join(
        f"{name} {100 * n / max(len(samples), 1):.0f} %" for name, n in flagged.items())
        + " of the ticks (a flag down: not known to its bound, or no better than doing nothing; README)")
    return 0
