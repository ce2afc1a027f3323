"""``airdata tune-check``: is a preset within 20 % of the best tuning on flights it never saw?

The real-sensor preset (``--config real``) was chosen on realistic flights with seeds 1-2
and 20-24 (real.yaml). This command flies the reported seeds (default 3-7; the flights of
``reproduce-realistic``), estimates each with the preset and with every variant of
``VARIANTS`` (each knob of the preset's tuning moved down and up, one at a time, by a factor
4 for variances and weights, 100 for the process noise Q, the zero-mean turbulence time
constant to 30 and 120 s, the pitot's log-Jacobian weight halved and doubled, the lift line's
Q the paper's: the neighbourhood a user tuning by hand would try), and compares,
per seed and per
metric (alpha_aero, airspeed, RMSE after ``--skip`` s):

- "best per flight": the best of all variants on that very seed (an oracle that tunes to
  each flight: the strictest reference);
- "best single tuning": the one variant with the lowest mean over the seeds (tuned on the
  reported flights themselves, as a user with those logs and truth would).

The preset passes when its RMSE is at most 1.2 x the reference on every seed (per flight)
and in the mean (single tuning). Prints the tables and MET/MISSED; ``--json`` keeps every number.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import pathlib
import statistics
import sys
import tempfile
import time

METRICS = ("alpha_aero_deg", "airspeed_mps")
BOUND = 1.2


def _scaled(field: str, indices, factor: float):
    def change(s):
        values = list(getattr(s, field))
        for i in indices:
            values[i] *= factor
        return {field: tuple(values)}
    return change


def _set(**changes):
    return lambda s: changes


def _arrival(factor: float):
    def change(s):
        excited = None if s.arrival_weight_excited is None else s.arrival_weight_excited * factor
        return {"arrival_weight": s.arrival_weight * factor, "arrival_weight_excited": excited}
    return change


def _lift_q(factor: float):
    """The lift line's process noise times ``factor``: Q's K*C_L0 and K*C_Lalpha and, where
    it drifts (Settings.lift_drift_Q), the drift's."""
    def change(s):
        q = _scaled("Q", (6, 7), factor)(s)
        return {**q, "lift_drift_Q": tuple(v * factor for v in s.lift_drift_Q)} if s.lift_drifts else q
    return change


def _paper_q(start: int, stop: int) -> tuple:
    """Entries start:stop of the paper preset's process noise Q."""
    from airdata_estimator.settings import load_settings
    return tuple(load_settings("paper").Q[start:stop])


def _measurement_variance(index: int, factor: float):
    """R_normal and R_maneuver entry ``index`` (0: f_z, 1: u^b) times ``factor``."""
    def change(s):
        return {name: tuple(v * factor if i == index else v for i, v in enumerate(getattr(s, name)))
                for name in ("R_normal", "R_maneuver")}
    return change


# name -> settings -> changes. Vector orders as settings.py: W = (3 turbulence, u^b v^b w^b,
# u_r^m); Q/P0 = (3 turbulence, 3 steady wind, K*C_L0, K*C_Lalpha, gamma).
VARIANTS = {
    "preset": lambda s: {},
    "fz_var/4": _measurement_variance(0, 0.25), "fz_var*4": _measurement_variance(0, 4.0),
    "ub_var/4": _measurement_variance(1, 0.25), "ub_var*4": _measurement_variance(1, 4.0),
    "turb_W/4": _scaled("W", (0, 1, 2), 0.25), "turb_W*4": _scaled("W", (0, 1, 2), 4.0),
    "input_W/4": _scaled("W", (3, 4, 5, 6), 0.25), "input_W*4": _scaled("W", (3, 4, 5, 6), 4.0),
    "arrival_c/4": _arrival(0.25), "arrival_c*4": _arrival(4.0),
    "lift_Q/100": _lift_q(0.01), "lift_Q*100": _lift_q(100.0),
    # the lift line a constant: the paper preset's Q for K*C_L0 and K*C_Lalpha, never drifting
    # (what `real` had until 2026-12-18)
    "lift_Q paper": lambda s: {"Q": s.Q[:6] + _paper_q(6, 8) + s.Q[8:], "lift_drift_Q": (0.0, 0.0)},
    # the lift line always drifting at lift_drift_Q (what `real` had on 2026-12-18, late)
    "lift_drift always": lambda s: {"Q": s.Q[:6] + tuple(s.lift_drift_Q) + s.Q[8:], "lift_drift_Q": (0.0, 0.0)},
    "wind_Q/100": _scaled("Q", (3, 4, 5), 0.01), "wind_Q*100": _scaled("Q", (3, 4, 5), 100.0),
    "gamma_Q/100": _scaled("Q", (8,), 0.01), "gamma_Q*100": _scaled("Q", (8,), 100.0),
    "mean_tau 30": _set(turbulence_mean_tau=30.0), "mean_tau 120": _set(turbulence_mean_tau=120.0),
    # the fixed log-Jacobian weight (gamma_jacobian_auto off: what `real` had until 2026-12-18), half and twice it
    "gamma_jac fixed": _set(gamma_jacobian_auto=False),
    "gamma_jac/2": lambda s: {"gamma_jacobian_auto": False, "gamma_jacobian_weight": s.gamma_jacobian_weight / 2.0},
    "gamma_jac*2": lambda s: {"gamma_jacobian_auto": False,
                              "gamma_jacobian_weight": min(1.0, s.gamma_jacobian_weight * 2.0)},
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", default="real", help="the preset to check (default real)")
    parser.add_argument("--seeds", type=int, default=5, help="flights (default 5)")
    parser.add_argument("--first-seed", type=int, default=3, help="first seed (default 3; 1-2 and 20-24 chose real)")
    parser.add_argument("--duration", type=float, default=700.0, help="flight length, s (default 700)")
    parser.add_argument("--skip", type=float, default=100.0)
    parser.add_argument("--variants", help=f"comma-separated subset of: {', '.join(VARIANTS)}")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    parser.add_argument("--json", help="write all numbers as JSON")


class TuneCheckError(ValueError):
    user_error = True


def _simulate(job):
    from cmd_reproduce_realistic import simulate_flight
    path, seed, duration = job
    simulate_flight(path, seed, duration)
    return seed


def _estimate(job):
    from airdata_estimator.settings import load_settings
    from cmd_reproduce_realistic import estimate_and_score
    path, seed, config, variant, skip = job
    base = load_settings(config)
    settings = base.replace(**VARIANTS[variant](base))
    scores = estimate_and_score(path, settings, skip)
    return {"seed": seed, "variant": variant, "rmse": scores["rmse"], "baselines": scores["baselines"]}


def _pool(jobs_n: int):
    return multiprocessing.get_context("spawn").Pool(max(1, jobs_n))


def main(args: argparse.Namespace) -> int:
    names = list(VARIANTS) if not args.variants else ["preset"] + [v.strip() for v in args.variants.split(",")
                                                                  if v.strip() != "preset"]
    unknown = [v for v in names if v not in VARIANTS]
    if unknown:
        raise TuneCheckError(f"tune-check: unknown variant {unknown[0]!r} (--variants takes: {', '.join(VARIANTS)})")
    from airdata_estimator.settings import load_settings
    load_settings(args.config)  # a bad --config fails here, before minutes of simulation
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    t0 = time.monotonic()
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        paths = {s: str(pathlib.Path(tmp) / f"seed{s}.csv") for s in seeds}
        with _pool(args.jobs) as pool:
            for seed in pool.imap_unordered(_simulate, [(paths[s], s, args.duration) for s in seeds]):
                sys.stderr.write(f"tune-check: flew seed {seed} ({time.monotonic() - t0:.0f} s)\n")
            jobs = [(paths[s], s, args.config, v, args.skip) for v in names for s in seeds]
            for i, res in enumerate(pool.imap_unordered(_estimate, jobs), 1):
                results.append(res)
                sys.stderr.write(f"tune-check: {i}/{len(jobs)} {res['variant']} seed {res['seed']} "
                                 f"({time.monotonic() - t0:.0f} s)\n")
    table = {(r["variant"], r["seed"]): r for r in results}
    report = _report(args, names, seeds, table)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"report": report, "runs": results}, indent=2))
    return 0


def _report(args, names, seeds, table) -> dict:
    print(f"Tuning check of config {args.config}: paper scenario, --sensors realistic, seeds {seeds[0]}-{seeds[-1]}, "
          f"{args.duration:g} s, RMSE after {args.skip:g} s; {len(names) - 1} variants around the preset\n")
    report = {}
    for m in METRICS:
        rmse = {v: [table[v, s]["rmse"][m] for s in seeds] for v in names}
        base = [table["preset", s]["baselines"][m] for s in seeds]
        print(f"{m} (trivial baseline per seed: {', '.join(f'{b:.3f}' for b in base)})\n")
        print("| variant | " + " | ".join(f"seed {s}" for s in seeds) + " | mean |")
        print("|---|" + "---|" * (len(seeds) + 1))
        for v in names:
            print(f"| {v} | " + " | ".join(f"{x:.3f}" for x in rmse[v]) + f" | {statistics.mean(rmse[v]):.3f} |")
        preset = rmse["preset"]
        best_per = [min(rmse[v][i] for v in names) for i in range(len(seeds))]
        best_by = [min(names, key=lambda v: rmse[v][i]) for i in range(len(seeds))]
        single = min(names, key=lambda v: statistics.mean(rmse[v]))
        ratio_per = [p / b for p, b in zip(preset, best_per)]
        ratio_single = statistics.mean(preset) / statistics.mean(rmse[single])
        ok_per, ok_single = max(ratio_per) <= BOUND, ratio_single <= BOUND
        print(f"\n- best per flight: {', '.join(f'{b:.3f} ({v})' for b, v in zip(best_per, best_by))}; preset / best "
              f"{', '.join(f'{r:.2f}' for r in ratio_per)} -> within {BOUND:g}x on every seed: "
              f"{'MET' if ok_per else 'MISSED'}")
        print(f"- best single tuning: {single} (mean {statistics.mean(rmse[single]):.3f}); preset mean "
              f"{statistics.mean(preset):.3f}, ratio {ratio_single:.2f} -> {'MET' if ok_single else 'MISSED'}\n")
        report[m] = {"preset": preset, "best_per_flight": best_per, "best_per_flight_variant": best_by,
                     "ratio_per_flight": ratio_per, "best_single_variant": single,
                     "best_single_mean": statistics.mean(rmse[single]), "ratio_single": ratio_single,
                     "met_per_flight": ok_per, "met_single": ok_single, "baselines": base}
    return report
