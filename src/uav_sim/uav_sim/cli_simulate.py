"""``airdata simulate``: fly a scenario and write the canonical flight log (see flightlog.py)."""
from __future__ import annotations

import argparse
import math
import sys
import time

from .airframe import load_airframe
from .effects import CATALOGUE, EffectError, apply_effects, parse_effect
from .flightlog import check_writable, write_flight_log
from .scenarios import SCENARIOS, get_scenario
from .sensors import FAULT_KINDS, SENSOR_PRESETS, SensorError, parse_fault, parse_sensor_override, sensor_config
from .simulator import SimConfig, Simulator, SimulationError, WindConfig


def _number(kind: str, minimum: float | None = None, strict: bool = False):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{kind} must be a number, not '{text}'") from None
        if not math.isfinite(value) or (minimum is not None and (value < minimum or (strict and value == minimum))):
            bound = f"> {minimum}" if strict else f">= {minimum}"
            raise argparse.ArgumentTypeError(f"{kind} must be a finite number {bound if minimum is not None else ''}, "
                                             f"not '{text}'")
        return value
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="paper", help=f"mission: {', '.join(SCENARIOS)} (default paper)")
    parser.add_argument("--airframe", default="x8", help="x8 (default), aerosonde, or a path to an airframe .yaml")
    parser.add_argument("--duration", type=_number("duration", 0.0),
                        help="seconds to fly (default: the scenario's, 700 s for paper)")
    parser.add_argument("--seed", type=int, default=0, help="random seed of turbulence and sensor noise (default 0)")
    parser.add_argument("--wind-speed", type=_number("wind speed", 0.0), default=6.0,
                        help="steady wind speed, m/s (default 6)")
    parser.add_argument("--wind-from", type=_number("wind direction"), default=90.0,
                        help="direction the wind blows FROM, deg clockwise from north (default 90: from the east)")
    parser.add_argument("--w6", type=_number("W6", 0.0), default=None,
                        help="wind speed 6 m above ground driving the turbulence, m/s (default: --wind-speed)")
    parser.add_argument("--pitot-scale", type=_number("pitot scale", 0.0, strict=True), default=None,
                        help="true pitot scale gamma: reading = u_r / gamma (default: the airframe's, 1)")
    parser.add_argument("--sensors", default="paper", choices=sorted(SENSOR_PRESETS),
                        help="sensor preset: paper (the seed's near-perfect sensors, default) or realistic "
                             "(sensors.py and README: pitot scale 1.15 and offset, GNSS noise and latency, vibration, "
                             "AHRS errors)")
    parser.add_argument("--sensor", action="append", default=[], metavar="NAME=VALUE",
                        help="override one value of the sensor preset (repeatable), e.g. pitot_noise=0.2")
    parser.add_argument("--fault", action="append", default=[], metavar="KIND@T",
                        help=f"a sensor fault from T seconds on (repeatable): {', '.join(FAULT_KINDS)}; "
                             "the log does not reveal it")
    parser.add_argument("--hidden-effect", action="append", default=[], metavar="NAME=VALUE",
                        help="fly with a catalogue effect added to the truth (repeatable; effects.py and README: "
                             f"{', '.join(CATALOGUE)}); the log does not reveal it")
    parser.add_argument("--out", required=True, help="flight log to write (CSV)")


def main(args: argparse.Namespace) -> int:
    scenario = get_scenario(args.scenario)
    hidden = dict(parse_effect(text) for text in args.hidden_effect)
    if len(hidden) < len(args.hidden_effect):
        raise EffectError("--hidden-effect: each effect may be given once")
    airframe = apply_effects(load_airframe(args.airframe), hidden)
    duration = scenario.duration if args.duration is None else args.duration
    check_writable(args.out)
    w6 = args.wind_speed if args.w6 is None else args.w6
    overrides = dict(parse_sensor_override(text) for text in args.sensor)
    if len(overrides) < len(args.sensor):
        raise SensorError("--sensor: each setting may be given once")
    if args.pitot_scale is not None:
        overrides["pitot_scale"] = args.pitot_scale
    faults = tuple(parse_fault(text) for text in args.fault)
    config = SimConfig(wind=WindConfig(args.wind_speed, args.wind_from, w6),
                       sensors=sensor_config(args.sensors, overrides), seed=args.seed, faults=faults)
    sim = Simulator(airframe, scenario, config)
    t0 = time.monotonic()
    n = int(round(duration * config.rate))
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=n, unit="sample", desc=f"simulate {scenario.name}", file=sys.stderr)
    try:
        samples = sim.run(duration, progress=bar.update if bar else None)
    finally:
        if bar:
            bar.close()
    rows = write_flight_log(args.out, samples)
    print(f"simulate: {airframe.name}, scenario {scenario.name}, {duration:g} s, seed {args.seed}, "
          f"wind {args.wind_speed:g} m/s from {args.wind_from:g} deg, W6 {w6:g} m/s"
          f", sensors {args.sensors}{' (with overrides)' if overrides else ''}"
          f"{''.join(f', fault {f.kind}@{f.t:g}' for f in faults)}"
          f"{f', {len(hidden)} hidden effect(s)' if hidden else ''}: "
          f"{rows} rows -> {args.out} ({time.monotonic() - t0:.1f} s)")
    return 0


__all__ = ["add_arguments", "main", "SimulationError"]
