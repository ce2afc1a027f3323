"""``airdata trim``: the wings-level or climbing trim of an airframe."""
from __future__ import annotations

import argparse
import json
import math

from .airframe import load_airframe
from .cli_simulate import _number
from .trim import compute_trim

KEYS = ("alpha", "theta", "elevator", "aileron", "rudder", "throttle")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--airframe", default="x8", help="x8 (default), aerosonde, or a path to an airframe .yaml")
    parser.add_argument("--airspeed", type=_number("airspeed", 0.0, strict=True), required=True, help="m/s")
    parser.add_argument("--flight-path-angle", type=_number("flight-path angle"), default=0.0,
                        help="rad, positive climbing (default 0)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")


def main(args: argparse.Namespace) -> int:
    airframe = load_airframe(args.airframe)
    trim = compute_trim(airframe, args.airspeed, args.flight_path_angle)
    result = {key: float(getattr(trim, key)) for key in KEYS}
    result.update(beta=float(trim.beta), phi=float(trim.phi), residual=float(trim.residual))
    if args.json:
        print(json.dumps({"airframe": airframe.name, "airspeed": args.airspeed,
                          "flight_path_angle": args.flight_path_angle, **result}, indent=2))
        return 0
    print(f"trim of {airframe.name} at {args.airspeed:g} m/s, flight-path angle {args.flight_path_angle:g} rad")
    units = {"throttle": "(0..1)", "residual": "(norm of the state-derivative error)"}
    for key, value in result.items():
        deg = "" if key in ("throttle", "residual") else f"  ({math.degrees(value):+.3f} deg)"
        print(f"  {key:9s} {value:+.6g} {units.get(key, 'rad')}{deg}")
    return 0
