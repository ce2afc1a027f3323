"""``airdata reproduce``: the paper's results table over several seeds and winds.

For each case (the paper's wind 6 m/s from 90 deg with seeds 0..4, and three other winds:
3 m/s from 0 deg, 8 m/s from 225 deg, 10 m/s from 300 deg, each with seed 0 and W6 equal
to the wind speed) it simulates the ``paper`` scenario, runs the MHE and the EKF and
evaluates them (first 100 s skipped), then prints a markdown table of the RMSEs beside
the trivial baselines and the paper, with mean and spread (standard deviation) over the
seeds. ``--json`` keeps every number. The simulator and the estimator meet here, as in
every command of this folder.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import pathlib
import statistics
import sys
import time

CASES = [("paper", s, 6.0, 90.0) for s in range(5)] + [
    ("wind 3 from 0", 0, 3.0, 0.0), ("wind 8 from 225", 0, 8.0, 225.0), ("wind 10 from 300", 0, 10.0, 300.0)]
KEYS = ("alpha_aero_deg", "alpha_wind_deg", "airspeed_mps", "beta_deg")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", default="default", help="estimator settings (preset or YAML)")
    parser.add_argument("--duration", type=float, default=700.0, help="seconds per flight (default 700)")
    parser.add_argument("--skip", type=float, default=100.0)
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    parser.add_argument("--json", help="write all numbers as JSON")


def _run_case(args):
    label, seed, speed, from_deg, config, duration, skip = args
    from airdata_estimator.estimators import make_estimator
    from airdata_estimator.evaluation import evaluate
    from airdata_estimator.settings import load_settings
    from uav_sim.airframe import load_airframe
    from uav_sim.scenarios import get_scenario
    from uav_sim.simulator import SimConfig, Simulator, WindConfig

    from sim_bridge import run_estimator, truth_columns

    samples = Simulator(load_airframe("x8"), get_scenario("paper"),
                        SimConfig(wind=WindConfig(speed, from_deg, speed), seed=seed)).run(duration)
    truth = truth_columns(samples)
    result = {"label": label, "seed": seed, "wind_speed": speed, "wind_from": from_deg}
    for name in ("mhe", "ekf"):
        t0 = time.perf_counter()
        est = run_estimator(make_estimator(name, load_settings(config)), samples)
        elapsed = time.perf_counter() - t0
        ev = evaluate(est, truth, skip)
        result[name] = {"rmse": ev.rmse, "coefficients": ev.coefficients,
                        "ms_per_tick": 1e3 * elapsed / len(samples)}
        result["baselines"] = ev.baselines
    return result


def _fmt(values) -> str:
    if len(values) == 1:
        return f"{values[0]:.3f}"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f}"


def main(args: argparse.Namespace) -> int:
    jobs = [(label, seed, speed, frm, args.config, args.duration, args.skip) for label, seed, speed, frm in CASES]
    t0 = time.monotonic()
    with multiprocessing.get_context("spawn").Pool(max(1, args.jobs)) as pool:
        results = []
        for i, res in enumerate(pool.imap(_run_case, jobs), 1):
            results.append(res)
            sys.stderr.write(f"reproduce: {i}/{len(jobs)} {res['label']} seed {res['seed']} done "
                             f"({time.monotonic() - t0:.0f} s)\n")
    groups = {"paper wind, 5 seeds": [r for r in results if r["label"] == "paper"]}
    for r in results:
        if r["label"] != "paper":
            groups[r["label"]] = [r]
    print(f"RMSE after {args.skip:g} s, config {args.config} (mean ± standard deviation over seeds)\n")
    print("| case | quantity | our MHE | our EKF | trivial baseline | paper MHE | paper EKF |")
    print("|---|---|---|---|---|---|---|")
    paper = {"alpha_aero_deg": (0.25, 1.16), "alpha_wind_deg": (0.93, None), "airspeed_mps": (0.08, 0.18),
             "beta_deg": (1.06, 9.34)}
    for name, rs in groups.items():
        for k in KEYS:
            pm, pe = paper[k]
            print(f"| {name} | {k} | {_fmt([r['mhe']['rmse'][k] for r in rs])} | {_fmt([r['ekf']['rmse'][k] for r in rs])} "
                  f"| {_fmt([r['baselines'][k] for r in rs])} | {pm} | {pe if pe is not None else '-'} |")
    ms = [r["mhe"]["ms_per_tick"] for r in results]
    print(f"\nMHE time per tick: mean {statistics.mean(ms):.1f} ms over {len(results)} runs (L from the config)")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=2))
    return 0
