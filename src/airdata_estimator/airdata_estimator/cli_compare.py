"""``airdata compare``: an estimate against a real flight's reference wind (reference.py)."""
from __future__ import annotations

import argparse
import pathlib

from .evaluation import read_estimate
from .flightlog import FlightLogError, write_json
from .reference import compare, format_comparison, plot_comparison, read_reference


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("estimate", help="estimate CSV (from airdata estimate)")
    parser.add_argument("--reference", required=True,
                        help="the flight log with reference wind columns ref_wind_n ref_wind_e (airdata import)")
    parser.add_argument("--skip", type=float, default=60.0, help="seconds left out at the start (default 60)")
    parser.add_argument("--json", help="write the comparison as JSON")
    parser.add_argument("--plots", help="folder for wind_vs_reference.png and alpha.png")


def main(args: argparse.Namespace) -> int:
    if not args.skip >= 0.0:
        raise FlightLogError(f"--skip must be a non-negative number of seconds, not {args.skip}")
    c = compare(read_estimate(args.estimate), read_reference(args.reference), args.skip)
    print(format_comparison(c))
    if args.json:
        write_json(args.json, c.as_json())
    if args.plots:
        paths = plot_comparison(c, pathlib.Path(args.plots))
        print(f"plots: {', '.join(p.name for p in paths)} in {args.plots}")
    return 0
