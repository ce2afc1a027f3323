"""``airdata evaluate``: RMSE of an estimate against a simulated flight's truth, beside the
trivial baselines and the paper's figures; JSON and PNG plots on request."""
from __future__ import annotations

import argparse
import math
import pathlib

from .evaluation import airframe_reference, evaluate, format_table, read_estimate, read_truth
from .flightlog import FlightLogError, write_json
from .settings import Settings


def _airframe_file(name_or_path: str) -> pathlib.Path:
    path = pathlib.Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    try:
        share = pathlib.Path(get_package_share_directory("uav_sim"))
    except PackageNotFoundError:
        raise FlightLogError(f"airframe '{name_or_path}': give the path of its .yaml file") from None
    path = share / "airframes" / f"{name_or_path}.yaml"
    if not path.is_file():
        raise FlightLogError(f"unknown airframe '{name_or_path}' (give the path of its .yaml file)")
    return path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("estimate", help="estimate CSV (from airdata estimate)")
    parser.add_argument("--truth", required=True, help="the simulated flight log with its true_* columns")
    parser.add_argument("--skip", type=float, default=100.0, help="seconds left out at the start (default 100)")
    parser.add_argument("--airframe", default="x8", help="airframe (name or .yaml) of the lift-coefficient references")
    parser.add_argument("--fault-at", type=float, metavar="T",
                        help="a pitot fault's start, s, where known (the simulator's --fault KIND@T): alarms from then "
                             "on are not false, the airspeed RMSE during the fault counts from then")
    parser.add_argument("--stall-alpha", type=float, metavar="RAD", default=Settings.stall_alpha,
                        help="the estimate's stall angle (the estimator's stall_alpha), rad, to score its stall "
                             f"margin (default {Settings.stall_alpha:g}, the settings' default)")
    parser.add_argument("--compare", help="a second estimate CSV (e.g. the EKF's) to plot beside the first")
    parser.add_argument("--json", help="write the metrics as JSON")
    parser.add_argument("--plots", help="folder for PNG figures 5-10")


def main(args: argparse.Namespace) -> int:
    if not args.skip >= 0.0:
        raise FlightLogError(f"--skip must be a non-negative number of seconds, not {args.skip}")
    if args.fault_at is not None and not args.fault_at >= 0.0:
        raise FlightLogError(f"--fault-at must be a non-negative number of seconds, not {args.fault_at}")
    if not (-math.pi / 2 < args.stall_alpha < math.pi / 2):
        raise FlightLogError(f"--stall-alpha must be an angle in radians within +-pi/2, not {args.stall_alpha}")
    truth = read_truth(args.truth)
    reference = airframe_reference(_airframe_file(args.airframe))
    label = pathlib.Path(args.estimate).stem
    ev = evaluate(read_estimate(args.estimate), truth, args.skip, reference, args.fault_at, args.stall_alpha)
    print(format_table(ev, label[:10]))
    evs = {label: ev}
    if args.compare:
        label2 = pathlib.Path(args.compare).stem
        ev2 = evaluate(read_estimate(args.compare), truth, args.skip, reference, args.fault_at, args.stall_alpha)
        print()
        print(format_table(ev2, label2[:10]))
        evs[label2] = ev2
    if args.json:
        payload = ev.as_json()
        if args.compare:
            payload["compare"] = {label2: evs[label2].as_json()}
        write_json(args.json, payload)
    if args.plots:
        from .plots import write_plots
        paths = write_plots(evs, pathlib.Path(args.plots))
        print(f"plots: {len(paths)} PNG files in {args.plots}")
    return 0
