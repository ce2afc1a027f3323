"""``airdata discrepancy-check``: how often the discrepancy workflow names the right effect.

For each catalogue effect and each seed, the ``sysid`` scenario is flown with that effect
hidden at a realistic magnitude of random sign (effects.py ``realistic``), in a steady wind
of random speed (3-8 m/s) and direction, and the workflow (the same code path as
``airdata discrepancy``: estimator wind, nominal X8) is run on the log's sensor columns.
Also: seeds with no hidden effect (false discoveries) and pairs of effects (both named?).
Reports per effect the rate of "named first", the rate of a >= 50 % shrink of the gap on
the effect's channel, and the parameter error; writes every run with ``--json``.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import pathlib
import time

PAIRS = [("pitot_scale", "accel_bias_z"), ("elevator_lift", "gnss_velocity_delay"), ("air_density", "accel_bias_x"),
         ("pitch_rate_lift", "pitot_offset"), ("accel_scale_z", "accel_bias_y")]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seeds", type=int, default=10, help="seeds per effect and for the null case (default 10)")
    parser.add_argument("--effects", default="all", help="comma-separated effect ids, or all (default)")
    parser.add_argument("--first-seed", type=int, default=0, help="first seed (default 0; more runs: --first-seed 10)")
    parser.add_argument("--no-pairs", action="store_true", help="skip the two-effect cases")
    parser.add_argument("--no-null", action="store_true", help="skip the flights with no hidden effect")
    parser.add_argument("--w6", type=float, default=0.0, help="turbulence W6, m/s (default 0: calm air, as sysid "
                                                              "flights are flown)")
    parser.add_argument("--estimator", choices=("mhe", "ekf"), default="mhe")
    parser.add_argument("--duration", type=float, default=480.0, help="seconds of sysid flight (default 480)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    parser.add_argument("--json", help="write every run as JSON")


def _case(args):
    hidden, seed, w6, estimator, duration = args
    import numpy as np

    from airdata_estimator.discrepancy import WorkflowSettings
    from airdata_estimator.settings import load_settings
    from uav_sim.airframe import load_airframe
    from uav_sim.effects import CATALOGUE, apply_effects
    from uav_sim.flightlog import COLUMNS, sample_row
    from uav_sim.scenarios import get_scenario
    from uav_sim.simulator import SimConfig, Simulator, SimulationError, WindConfig

    from cmd_discrepancy import analyse
    from sim_bridge import to_estimator_sample

    rng = np.random.default_rng([seed, 7])
    speed, from_deg = float(rng.uniform(3.0, 8.0)), float(rng.uniform(0.0, 360.0))
    t0 = time.perf_counter()
    out = {"hidden": hidden, "seed": seed, "wind_speed": speed, "wind_from": from_deg, "w6": w6}
    try:
        flown = Simulator(apply_effects(load_airframe("x8"), hidden), get_scenario("sysid"),
                          SimConfig(wind=WindConfig(speed, from_deg, w6), seed=seed)).run(duration)
    except SimulationError as exc:  # the effect made the mission unflyable (e.g. an early stall in slow flight)
        return {**out, "crashed": str(exc), "seconds": time.perf_counter() - t0}
    rows = np.array([sample_row(s) for s in flown])
    cols = {c: rows[:, i] for i, c in enumerate(COLUMNS) if not c.startswith("true_")}  # the log's sensors only
    run = analyse(cols, [to_estimator_sample(s) for s in flown], load_airframe("x8"), load_settings("default"),
                  estimator, 60.0, WorkflowSettings(), 60.0)
    r = run.result
    out.update({"named": r.named, "parameters": r.parameters, "gap_before": r.gap_before, "gap_after": r.gap_after,
                "ranking": r.ranking, "seconds": time.perf_counter() - t0})
    for name in hidden:
        ch = CATALOGUE[name].channel
        out.setdefault("shrink", {})[name] = 1.0 - r.gap_after[ch] / r.gap_before[ch]
    return out


def main(args: argparse.Namespace) -> int:
    import numpy as np

    from uav_sim.effects import CATALOGUE, get_effect

    names = list(CATALOGUE) if args.effects == "all" else [get_effect(n.strip()).id for n in args.effects.split(",")]
    cases = []
    for i, name in enumerate(names):
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            value = CATALOGUE[name].realistic_value(np.random.default_rng([seed, 1000 + i]))
            cases.append(({name: value}, seed))
    if not args.no_null:
        cases += [({}, 100 + seed) for seed in range(args.first_seed, args.first_seed + args.seeds)]
    if not args.no_pairs:
        for j, (a, b) in enumerate(PAIRS):
            rng = np.random.default_rng([j, 2000])
            cases.append(({a: CATALOGUE[a].realistic_value(rng), b: CATALOGUE[b].realistic_value(rng)}, 200 + j))
    work = [(h, s, args.w6, args.estimator, args.duration) for h, s in cases]
    t0 = time.monotonic()
    results = []
    print(f"discrepancy-check: {len(work)} flights of {args.duration:g} s on {args.jobs} worker(s)", flush=True)
    with multiprocessing.get_context("spawn").Pool(max(1, args.jobs)) as pool:
        for k, res in enumerate(pool.imap_unordered(_case, work), 1):
            results.append(res)
            outcome = f"CRASHED ({res['crashed']})" if "crashed" in res else f"named {res['named'] or 'none'}"
            print(f"  [{k}/{len(work)}] hidden {res['hidden'] or 'none'} -> {outcome} ({res['seconds']:.0f} s)",
                  flush=True)
            if args.json:  # after every flight: an interrupted check keeps what it measured
                pathlib.Path(args.json).write_text(json.dumps(results, indent=1) + "\n")
    print(summary(results, names))
    print(f"discrepancy-check: {time.monotonic() - t0:.0f} s")
    return 0


def summary(results: list[dict], names: list[str]) -> str:
    crashed = [r for r in results if "crashed" in r]
    results = [r for r in results if "crashed" not in r]
    lines = ["| hidden effect | runs | named first | gap shrink >= 50 % | median shrink | median abs. error |",
             "|---|---|---|---|---|---|"]
    for name in names:
        runs = [r for r in results if list(r["hidden"]) == [name]]
        if not runs:
            continue
        first = sum(bool(r["named"]) and r["named"][0] == name for r in runs)
        shrink = [r["shrink"][name] for r in runs]
        errors = [abs(r["parameters"][name] - r["hidden"][name]) for r in runs if name in r["parameters"]]
        med_err = f"{sorted(errors)[len(errors) // 2]:.3g}" if errors else "n/a"
        lines.append(f"| {name} | {len(runs)} | {first}/{len(runs)} | {sum(s >= 0.5 for s in shrink)}/{len(runs)} | "
                     f"{sorted(shrink)[len(shrink) // 2]:.2f} | {med_err} |")
    null = [r for r in results if not r["hidden"]]
    if null:
        lines.append(f"| (none) | {len(null)} | nothing named: {sum(not r['named'] for r in null)}/{len(null)} | | | |")
    pairs = [r for r in results if len(r["hidden"]) == 2]
    if pairs:
        both = sum(set(r["hidden"]) <= set(r["named"]) for r in pairs)
        lines.append(f"| pairs | {len(pairs)} | both named: {both}/{len(pairs)} | | | |")
    for r in crashed:
        lines.append(f"| (crashed, not counted) {r['hidden']} seed {r['seed']} | | {r['crashed']} | | | |")
    return "\n".join(lines)

