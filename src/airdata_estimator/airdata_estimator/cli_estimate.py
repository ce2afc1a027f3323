"""``airdata estimate``: run the MHE or the EKF over a canonical flight log.

The CSV has ``samples.COLUMNS`` (the estimate), then ``air_data.OUTPUT_COLUMNS`` (standard
deviations of airspeed, alphas and beta; pitot_fault, beta_valid, stall_margin,
stall_margin_std, stall_warning; the total wind's standard deviations and wind_valid;
alpha_valid, airspeed_valid), then
the solver's columns ``EXTRA``.

The GNSS velocity's latency is measured from the log's own kinematics on every run
(``gnss_latency``) and printed beside the one used: the config's ``gnss_velocity_latency``,
or ``--gnss-latency`` (a number of seconds, or ``auto``: the measured one). A config that
the log contradicts (``LatencyFit.contradicts``: more than 0.02 s and 3 standard deviations
off) is warned about, since a latency 0.1 s off triples alpha_aero's error."""
from __future__ import annotations

import argparse
import csv
import pathlib
import sys
import time

import numpy as np

from .air_data import ALL_COLUMNS, AirDataEstimator
from .estimators import ESTIMATORS
from .flightlog import FlightLogError, read_flight_log, read_kinematics
from .gnss_latency import LatencyError, fit_gnss_latency
from .settings import load_settings

EXTRA = ("valid", "solver_ok", "iterations", "solve_time_ms")


def _latency_arg(text: str) -> str | float:
    if text == "auto":
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects 'auto' or seconds, not '{text}'") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be in [0, 1] s, not {text}")
    return value


def gnss_latency_choice(flight, configured: float, requested: str | float | None) -> tuple[float, str]:
    """The GNSS latency (s) to use and a line saying what the log's kinematics measured."""
    try:
        fit = fit_gnss_latency(*read_kinematics(flight))
    except LatencyError as exc:
        if requested == "auto":
            raise FlightLogError(f"{flight}: --gnss-latency auto: {exc}") from None
        return (configured if requested is None else requested), f"not measured: {exc}"
    if requested == "auto":
        used = min(max(fit.latency_s, 0.0), 1.0)
        return used, f"{fit.summary()}; using {used:.3f} s (--gnss-latency auto)"
    used = configured if requested is None else requested
    source = "the config's" if requested is None else "--gnss-latency"
    line = f"{fit.summary()}; using {source} {used:.3f} s"
    if fit.contradicts(used):
        line += (f". WARNING: {abs(used - fit.latency_s):.3f} s off what the log says; a latency 0.1 s off "
                 f"triples alpha's error: set gnss_velocity_latency or rerun with --gnss-latency auto")
    return used, line


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("flight", help="canonical flight log (CSV); truth columns are never read")
    parser.add_argument("--estimator", choices=sorted(ESTIMATORS), default="mhe")
    parser.add_argument("--window", type=int, help="MHE window L (intervals; default from the config)")
    parser.add_argument("--config", default="default",
                        help="estimator settings: a preset (default, paper, real) or a YAML path")
    parser.add_argument("--gnss-latency", type=_latency_arg, metavar="auto|S",
                        help="GNSS velocity latency, s, in place of the config's gnss_velocity_latency; "
                             "auto: the one measured from the log's own kinematics")
    parser.add_argument("--out", required=True, help="estimate CSV to write")


def main(args: argparse.Namespace) -> int:
    if args.window is not None and args.window < 1:
        raise FlightLogError(f"--window must be at least 1, not {args.window}")
    settings = load_settings(args.config, window=args.window)
    out = pathlib.Path(args.out)
    if not out.parent.exists() or out.is_dir():
        raise FlightLogError(f"cannot write {out}: {'it is a directory' if out.is_dir() else 'no such folder'}")
    latency, latency_line = gnss_latency_choice(args.flight, settings.gnss_velocity_latency, args.gnss_latency)
    print(f"estimate: {latency_line}")
    if latency != settings.gnss_velocity_latency:
        settings = load_settings(args.config, window=args.window, gnss_velocity_latency=latency)
    samples, report = read_flight_log(args.flight, rate=settings.rate,
                                      gnss_latency=settings.gnss_velocity_latency)
    estimator = AirDataEstimator(args.estimator, settings)
    tmp = out.with_name(out.name + ".partial")
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=len(samples), unit="tick", desc=f"estimate {args.estimator}", file=sys.stderr)
    t0 = time.monotonic()
    times, failures, fault_ticks = [], 0, 0
    try:
        with open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(ALL_COLUMNS + EXTRA)
            for sample in samples:
                air = estimator.step(sample)
                e = air.estimate
                fault_ticks += air.pitot_fault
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
    return 0
