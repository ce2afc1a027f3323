"""``airdata reproduce-realistic``: the realistic-sensors results (README "Realistic sensors").

Three sets of flights of the ``paper`` scenario with ``--sensors realistic`` (wind 6 m/s
from 90 deg, W6 6 m/s, as the issue's; ``--wind-speed``, ``--wind-from``, ``--w6`` fly
others), each estimated with ``--config real`` exactly as the command line
does it (the flight is written as a canonical log, read back with the config's GNSS
latency, stepped through the pitot monitor and the MHE, evaluated against its truth):

- accuracy: ``--seeds`` fault-free 700 s flights from ``--first-seed`` (default 5 from seed
  3: seeds 1 and 2 chose the preset), first ``--skip`` seconds left out; RMSE beside the
  trivial baselines (the total wind's and the steady wind's, the steady wind also as a
  horizontal vector), the 2-sigma coverage of every output with a standard deviation (the
  lift coefficients' against the lift line of each flight's own f_z), gamma after 200 s
  against the true scale 1.15 and against the effective scale (u_r over the healthy
  reading: the pitot's 0.3 m/s offset makes it 1.128 at 18 m/s);
- faults: each of pitot_blocked, pitot_drift, pitot_dropout at ``--fault-at`` s on the
  first three seeds: detection delay after the fault became visible (evaluation.py; negative:
  found before it showed), false alarms before the fault's start, airspeed RMSE from it;
- false alarms: ``--free`` fault-free 600 s flights (seeds 10, 11, ...);
- the drift target's bound: drift_bound.py's oracle over all the fault-free flights (how soon
  a detector that knew the true steady wind and pitot scale could find a drift; ``--json``
  keeps it as the row of kind ``drift_bound``).

Prints the tables with each target of the issue and MET/MISSED; ``--json`` keeps every number.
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

OUTPUTS = ("alpha_aero_deg", "alpha_wind_deg", "beta_deg", "airspeed_mps", "wind_n_mps", "wind_e_mps",
           "wind_d_mps")  # wind: total
# the steady wind too, in the table: per axis against no wind, which is exact on an axis the
# simulated steady wind does not have (north here); the rule "beats doing nothing" takes it as
# a horizontal vector instead (printed below the table)
KEYS = OUTPUTS + ("wind_s_n_mps", "wind_s_e_mps")
FAULTS = ("pitot_blocked", "pitot_drift", "pitot_dropout")
GAMMA_TRUE = 1.15


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", default="real", help="estimator settings (default real)")
    parser.add_argument("--seeds", type=int, default=5, help="fault-free accuracy flights (default 5)")
    parser.add_argument("--first-seed", type=int, default=3, help="first accuracy seed (default 3)")
    parser.add_argument("--free", type=int, default=10, help="600 s fault-free flights for false alarms (default 10)")
    parser.add_argument("--fault-at", type=float, default=300.0, help="fault start, s (default 300)")
    parser.add_argument("--skip", type=float, default=100.0)
    parser.add_argument("--wind-speed", type=float, default=6.0, help="steady wind, m/s (default 6)")
    parser.add_argument("--wind-from", type=float, default=90.0, help="where it comes from, deg (default 90)")
    parser.add_argument("--w6", type=float, default=6.0, help="turbulence W6, m/s (default 6)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    parser.add_argument("--json", help="write all numbers as JSON")


class ReproduceError(Exception):
    user_error = True


WIND = (6.0, 90.0, 6.0)  # the flights: steady wind m/s, from deg, W6 m/s


def simulate_flight(path, seed: int, duration: float, fault: str | None = None, wind=WIND) -> None:
    """Fly the ``paper`` scenario with realistic sensors (``wind``: speed m/s, from deg, W6 m/s) into ``path``."""
    from uav_sim.airframe import load_airframe
    from uav_sim.flightlog import write_flight_log
    from uav_sim.scenarios import get_scenario
    from uav_sim.sensors import parse_fault, sensor_config
    from uav_sim.simulator import SimConfig, Simulator, WindConfig

    faults = () if fault is None else (parse_fault(fault),)
    cfg = SimConfig(wind=WindConfig(*wind), sensors=sensor_config("realistic"), seed=seed, faults=faults)
    write_flight_log(path, Simulator(load_airframe("x8"), get_scenario("paper"), cfg).run(duration))


def estimate_and_score(path, settings, skip: float, fault_at: float | None = None) -> dict:
    """Estimate a logged flight as ``./airdata estimate`` does (pitot monitor + MHE) and score it
    (``fault_at``: the start of the flight's pitot fault, as ``evaluate --fault-at``)."""
    from airdata_estimator.air_data import ALL_COLUMNS, VALIDITY_FLAGS, AirDataEstimator
    from airdata_estimator.evaluation import evaluate, read_truth
    from airdata_estimator.flightlog import read_flight_log
    import numpy as np

    samples, _ = read_flight_log(path, rate=settings.rate, gnss_latency=settings.gnss_latencies)
    truth = read_truth(path)
    est = AirDataEstimator("mhe", settings)
    rows = np.array([est.step(s).full_row() for s in samples])
    cols = {c: rows[:, i] for i, c in enumerate(ALL_COLUMNS)}
    ev = evaluate(cols, truth, skip, fault_at=fault_at)
    late = cols["t"] >= 200.0
    return {"rmse": ev.rmse, "baselines": ev.baselines, "coverage": ev.coverage,
            **{flag: getattr(ev, flag) for flag in VALIDITY_FLAGS}, "pitot_fault": ev.pitot_fault,
            "coefficients": ev.coefficients,
            "gamma_after_200s": float(np.median(cols["gamma"][late])) if late.any() else None}


def _earns_its_place(r: dict, key: str) -> bool:
    """``key`` beats its baseline on flight ``r``, or it has a validity flag (evaluation.FLAGGED) and beats the
    baseline on the ticks it flags valid (or flags none), with a 2-sigma coverage >= 90 %."""
    from airdata_estimator.evaluation import FLAGGED

    if r["rmse"][key] < r["baselines"][key]:
        return True
    if key not in FLAGGED or not r.get(FLAGGED[key][0]):
        return False
    flag, suffix = r[FLAGGED[key][0]], FLAGGED[key][1]
    valid_ok = flag["share_valid"] == 0.0 or flag[f"rmse_valid_{suffix}"] < flag[f"baseline_valid_{suffix}"]
    return valid_ok and (r["coverage"].get(key) or 0.0) >= 0.9


def _run(job):
    kind, seed, duration, fault, config, skip, wind = job
    from airdata_estimator.settings import load_settings
    from uav_sim.sensors import parse_fault

    with tempfile.TemporaryDirectory() as tmp:
        flight = pathlib.Path(tmp) / "flight.csv"
        simulate_flight(flight, seed, duration, fault, wind)
        fault_at = None if fault is None else parse_fault(fault).t
        scores = estimate_and_score(flight, load_settings(config), skip, fault_at)
        if fault is None:  # a healthy flight: the drift oracle's too (drift_bound.py)
            from airdata_estimator.drift_bound import oracle_flight
            from airdata_estimator.evaluation import read_truth
            scores["oracle"] = oracle_flight(read_truth(flight), skip)
    return {"kind": kind, "seed": seed, "fault": fault, **scores}


def _mean_sd(values) -> str:
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:.3f}"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f}"


def _verdict(ok: bool) -> str:
    return "MET" if ok else "MISSED"


def main(args: argparse.Namespace) -> int:
    from airdata_estimator.air_data import VALIDITY_FLAGS

    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    wind = (args.wind_speed, args.wind_from, args.w6)
    if not (wind[0] >= 0.0 and wind[2] >= 0.0):
        raise ReproduceError(f"--wind-speed and --w6 must be non-negative, not {wind[0]:g} and {wind[2]:g}")
    jobs = [("accuracy", s, 700.0, None, args.config, args.skip, wind) for s in seeds]
    jobs += [("fault", s, 700.0, f"{f}@{args.fault_at:g}", args.config, args.skip, wind) for f in FAULTS for s in seeds[:3]]
    jobs += [("free", 10 + i, 600.0, None, args.config, args.skip, wind) for i in range(args.free)]
    t0 = time.monotonic()
    results = []
    with multiprocessing.get_context("spawn").Pool(max(1, args.jobs)) as pool:
        for i, res in enumerate(pool.imap_unordered(_run, jobs), 1):
            results.append(res)
            sys.stderr.write(f"reproduce-realistic: {i}/{len(jobs)} {res['kind']} seed {res['seed']}"
                             f"{' ' + res['fault'] if res['fault'] else ''} ({time.monotonic() - t0:.0f} s)\n")
    acc = sorted((r for r in results if r["kind"] == "accuracy"), key=lambda r: r["seed"])
    print(f"Realistic sensors, wind {wind[0]:g} m/s from {wind[1]:g} deg, W6 {wind[2]:g} m/s, config {args.config}, "
          f"seeds {seeds[0]}-{seeds[-1]}, RMSE after {args.skip:g} s "
          "(mean ± standard deviation over seeds)\n")
    print("| quantity | MHE | trivial baseline | 2-sigma coverage | verdict |")
    print("|---|---|---|---|---|")
    for k in KEYS:
        ours, base = [r["rmse"][k] for r in acc], [r["baselines"][k] for r in acc]
        cov = [r["coverage"].get(k) for r in acc]
        beats = sum(o < b for o, b in zip(ours, base))
        print(f"| {k} | {_mean_sd(ours)} | {_mean_sd(base)} | {_mean_sd(cov)} | beats doing nothing on {beats}/{len(acc)} |")
    hor = lambda d: (d["wind_s_n_mps"] ** 2 + d["wind_s_e_mps"] ** 2) ** 0.5  # noqa: E731  RMS of the vector error
    steady, no_wind = [hor(r["rmse"]) for r in acc], [hor(r["baselines"]) for r in acc]
    steady_beats = sum(o < b for o, b in zip(steady, no_wind))
    lacks = [a for a in ("north", "east") if all(r["baselines"][f"wind_s_{a[0]}_mps"] < 1e-6 for r in acc)]
    print(f"\nsteady wind as a horizontal vector: {_mean_sd(steady)} m/s RMS against no wind's {_mean_sd(no_wind)} "
          f"(beats doing nothing on {steady_beats}/{len(acc)}"
          + (f"; the simulated steady wind has no {' or '.join(lacks)} component, so per axis no wind is exact there)"
             if lacks else ")"))
    print()
    for flag in VALIDITY_FLAGS:
        shares = [100 * r[flag]["share_valid"] for r in acc if r.get(flag)]
        if shares:
            print(f"{flag} on {_mean_sd(shares)} % of the ticks")
    for name, label in (("kcl0", "K*C_L0"), ("kclalpha", "K*C_Lalpha")):  # against eq. 1 fitted to the flight
        cov = [r["coverage"].get(name) for r in acc]
        if cov and None not in cov:
            print(f"{label}: 2-sigma coverage {_mean_sd(cov)} against the lift line of the flight's own f_z "
                  f"(evaluation.lift_line_fit; per seed {', '.join(f'{c:.2f}' for c in cov)})")
    gam = [r["gamma_after_200s"] for r in acc]
    eff = [r["coefficients"].get("gamma_effective_truth") for r in acc]
    va, raw = [r["rmse"]["airspeed_mps"] for r in acc], [r["baselines"]["airspeed_mps"] for r in acc]
    print("\nTargets (issue: realistic sensors):")
    print(f"- airspeed RMSE <= raw pitot / 5 and <= 0.3 m/s: worst {max(va):.3f} m/s, raw pitot best {min(raw):.3f} "
          f"-> {_verdict(all(v <= 0.3 and v <= b / 5 for v, b in zip(va, raw)))}")
    al = [r["rmse"]["alpha_aero_deg"] for r in acc]
    print(f"- alpha_aero <= 0.5 deg: worst {max(al):.3f} -> {_verdict(max(al) <= 0.5)}")
    wind = [max(r["rmse"]["wind_n_mps"], r["rmse"]["wind_e_mps"]) for r in acc]
    print(f"- horizontal wind <= 0.5 m/s per axis: worst {max(wind):.3f} -> {_verdict(max(wind) <= 0.5)}")
    worst_steady = max(max(r["rmse"]["wind_s_n_mps"], r["rmse"]["wind_s_e_mps"]) for r in acc)
    print(f"  (the total wind, steady + gust; the steady wind alone, for reference: worst {worst_steady:.3f} m/s per axis)")
    err = [abs(g / GAMMA_TRUE - 1) for g in gam]
    print(f"- gamma within 2 % of {GAMMA_TRUE} after 200 s: {', '.join(f'{g:.4f}' for g in gam)} (worst "
          f"{100 * max(err):.1f} %; effective scale {_mean_sd(eff)}) -> {_verdict(max(err) <= 0.02)}")
    lost = [f"{k} (seed {r['seed']})" for r in acc for k in OUTPUTS if not _earns_its_place(r, k)]
    lost += [f"steady wind (seed {r['seed']})" for r, o, b in zip(acc, steady, no_wind) if not o < b]
    print(f"- every output beats doing nothing, or is flagged invalid where it does not with a 2-sigma "
          f"coverage >= 90 %: {_verdict(not lost)}" + (f" ({', '.join(lost)})" if lost else ""))
    faults = [r for r in results if r["kind"] == "fault"]
    print("\n| fault | seed | visible from s | detected at s | delay s | false alarms before | airspeed RMSE during m/s | raw pitot m/s |")
    print("|---|---|---|---|---|---|---|---|")
    ok_delay, ok_rmse = True, True
    for r in sorted(faults, key=lambda r: (r["fault"], r["seed"])):
        f = r["pitot_fault"]
        delay = f.get("delay_s")  # None with a detection: before it ever showed
        ok_delay &= f.get("detected_at_s") is not None and (delay is None or delay <= 5.0)
        ok_rmse &= (f.get("airspeed_rmse_during_fault_mps") or 99) <= 1.5
        fmt = lambda v: "-" if v is None else f"{v:.1f}" if isinstance(v, float) else str(v)  # noqa: E731
        print(f"| {r['fault'].split('@')[0]} | {r['seed']} | {fmt(f.get('visible_from_s'))} | {fmt(f.get('detected_at_s'))} "
              f"| {fmt(delay)} | {f.get('false_alarms')} | {f.get('airspeed_rmse_during_fault_mps', float('nan')):.3f} "
              f"| {f.get('airspeed_rmse_raw_pitot_during_fault_mps', float('nan')):.3f} |")
    free = [r for r in results if r["kind"] == "free"]
    alarms = sum(r["pitot_fault"].get("false_alarms", 0) for r in free)
    print(f"\n- each fault detected within 5 s of becoming visible (or before): {_verdict(ok_delay)}")
    bound = _drift_bound(results, args.skip, seeds[:3], args.fault_at)
    if bound:
        same = ", ".join(f"{d:.1f}" for d in bound["delays_on_the_drift_flights_s"])
        print(f"  (what any detector comparing the pitot with GNSS could do, drift_bound.py: an oracle that knows the "
              f"true steady wind and pitot scale, its threshold the largest value on these {bound['flights']} healthy "
              f"flights, finds {bound['drifts']} drifts injected into them {bound['delay_median_s']:.1f} s after they "
              f"show (median; 10-90 % {bound['delay_p10_s']:.1f}-{bound['delay_p90_s']:.1f} s), "
              f"{100 * bound['share_within_5s']:.0f} % within 5 s; the drifts of the table above, the same flights, "
              f"{same} s)")
    print(f"- airspeed RMSE during the fault <= 1.5 m/s: {_verdict(ok_rmse)}")
    print(f"- false detections over {len(free)} fault-free 600 s flights: {alarms} -> {_verdict(alarms == 0)}")
    if args.json:
        rows = [{k: v for k, v in r.items() if k != "oracle"} for r in results]
        if bound:
            rows.append({"kind": "drift_bound", **bound})
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0


def _drift_bound(results: list[dict], skip: float, drift_seeds: list[int], fault_at: float) -> dict | None:
    """drift_bound.drift_detection_bound over the healthy flights (accuracy and free), summarised,
    with the oracle's delay on the drift flights (``drift_seeds``' accuracy flights, the same
    flights without the fault: the fault changes only the reading); None without any."""
    from airdata_estimator.drift_bound import drift_detection_bound

    healthy = sorted((r for r in results if "oracle" in r), key=lambda r: (r["kind"], r["seed"]))
    if not healthy:
        return None
    bound = drift_detection_bound([r["oracle"] for r in healthy], skip)
    same = [bound.test.delay(r["oracle"], fault_at)[0] for r in healthy
            if r["kind"] == "accuracy" and r["seed"] in drift_seeds]
    return {"flights": len(healthy), **bound.summary(), "delays_on_the_drift_flights_s": same}
