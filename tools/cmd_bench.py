"""``airdata bench``: time and accuracy of every estimator mode on one recorded flight.

One simulated flight of the ``paper`` scenario (seed 0, wind 6 m/s from 90 deg, W6 6;
the first ``--duration`` seconds) is recorded once and replayed through each mode and
window L, in one process, so that the ratios are fair: in turns of 50 ticks (``BLOCK``),
each replay keeping its own state, so that every mode sees the machine's slow and fast
spells alike (on the CI machine of 2026-12-17 the same solve took 1.0-1.6 ms a tick from
one minute-long run to the next; run one after another, the modes' ratios moved with that).
Per row: the solve time of each tick (the NLP solver call alone: median, p90, p99, max), the
whole tick (``step``: the window, the arrival-cost update, the solve, the outputs),
iterations, failed solves, and the RMSE of alpha_aero, beta and airspeed after ``--skip``
seconds beside the trivial baselines.
The paper's figure (0.0520 s per MHE iteration at L = 20, 2.5 GHz Core i7, MATLAB + CasADi
+ IPOPT) is printed beside the table. A benchmark, not a test: nothing here fails on a
slow machine.

Modes: ``ipopt``, ``fast``, ``rti`` (mhe_nlp.py says what each is), ``rti2`` (``rti`` with
two Gauss-Newton steps per tick, ``rti_iterations: 2``: the shipped configs' solver),
``rti-adaptive`` (one step, and a second on the ticks where the first moved a parameter by
more than 0.03 of its standard deviation: ``rti_extra_step_sigma``, settings.py) and
``ekf`` (no window: one row), and ``node``: the estimator node live on the simulator's
topics (``bench_node.py``): its end-to-end latency at 1x real time (10 Hz inputs) and at 10x
(100 Hz), skipped ticks, and the RMSE of its live estimates (the latency rows reuse the
solve-time keys: ``median_ms`` ... ``max_ms`` are the latency's). ``do-mpc``: the same problem
through do-mpc's MHE class (``bench_dompc.py`` says where it differs).
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import sys
import time

MODES = ("ipopt", "fast", "rti", "rti2", "rti-adaptive", "do-mpc", "ekf", "node")
# mode -> settings changes on the default config; rti2: two Gauss-Newton SQP steps per tick
SOLVER_OF = {"ipopt": {"solver": "ipopt"}, "fast": {"solver": "fast"}, "rti": {"solver": "rti", "rti_iterations": 1},
             "rti2": {"solver": "rti", "rti_iterations": 2},
             "rti-adaptive": {"solver": "rti", "rti_iterations": 1, "rti_extra_step_sigma": 0.03}}
PAPER_MS = 52.0  # seed section V: 0.0520 s per MHE iteration at L = 20


class BenchError(Exception):
    user_error = True


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true",
                        help="a small subset in seconds (90 s of flight, L = 20; what CI runs)")
    parser.add_argument("--json", metavar="OUT.json", help="write the rows as a JSON list")
    parser.add_argument("--modes", default=",".join(MODES), help=f"comma-separated (default {','.join(MODES)})")
    parser.add_argument("--windows", default="10,20,50,100", help="comma-separated L (default 10,20,50,100)")
    parser.add_argument("--duration", type=float, default=400.0, help="seconds of flight (default 400)")
    parser.add_argument("--skip", type=float, default=100.0, help="seconds left out of the RMSE (default 100)")


def machine() -> str:
    model = platform.processor() or "unknown CPU"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, Python {platform.python_version()}"


def _parse(args) -> tuple[list[str], list[int], float, float]:
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    bad = [m for m in modes if m not in MODES]
    if bad:
        raise BenchError(f"--modes: unknown mode {bad[0]!r} (modes: {', '.join(MODES)})")
    try:
        windows = [int(w) for w in args.windows.split(",") if w.strip()]
    except ValueError:
        raise BenchError(f"--windows: not a list of integers: {args.windows!r}") from None
    if not windows or min(windows) < 1:
        raise BenchError("--windows: each L must be at least 1")
    duration, skip = args.duration, args.skip
    if args.quick:
        windows, duration, skip = [20], min(duration, 90.0), min(skip, 30.0)
    if not duration > skip >= 0.0:
        raise BenchError("need --duration > --skip >= 0")
    return modes, windows, duration, skip


def _percentiles(values_ms):
    import numpy as np

    v = np.asarray(values_ms)
    return {"median_ms": float(np.median(v)), "p90_ms": float(np.percentile(v, 90)),
            "p99_ms": float(np.percentile(v, 99)), "max_ms": float(v.max())}


class Replay:
    """One mode and window L on the benchmark's samples, one ``step`` per sample."""

    def __init__(self, mode: str, window: int | None):
        from airdata_estimator.estimators import make_estimator
        from airdata_estimator.settings import load_settings

        self.mode, self.window = mode, window
        if mode == "ekf":
            self.estimator = make_estimator("ekf", load_settings("default"))
        else:
            self.estimator = make_estimator("mhe", load_settings("default", window=window, **SOLVER_OF[mode]))
        self.rows, self.solve_ms, self.tick_ms, self.iterations, self.failed = [], [], [], [], 0

    def step(self, sample) -> None:
        t0 = time.perf_counter()
        est = self.estimator.step(sample)
        elapsed = time.perf_counter() - t0
        self.rows.append(est.row())
        if est.valid:
            self.solve_ms.append(1e3 * est.solver.solve_time)
            self.tick_ms.append(1e3 * elapsed)
            self.iterations.append(est.solver.iterations)
            self.failed += not est.solver.success

    def result(self):
        return self.rows, self.solve_ms, self.tick_ms, self.iterations, self.failed


BLOCK = 50  # ticks each replay runs before the next one's turn (module docstring)


def replay_interleaved(replays: list, inputs) -> None:
    """Step every replay through ``inputs`` in turns of BLOCK samples: each keeps its own
    state, and all of them share the machine's slow and fast spells."""
    from tqdm import tqdm

    with tqdm(total=len(inputs) * len(replays), desc="bench", unit="tick", file=sys.stderr, leave=False,
              mininterval=1.0) as bar:
        for start in range(0, len(inputs), BLOCK):
            block = inputs[start:start + BLOCK]
            for replay in replays:
                for sample in block:
                    replay.step(sample)
                bar.update(len(block))


def bench_row(mode: str, window: int | None, rows, solve_ms, tick_ms, iterations, failed: int, truth,
              skip: float) -> dict:
    """One row of the table from a replay: ``rows`` the estimates (``Estimate.row()``, every
    tick), the others per valid tick (ms; solve = the NLP solver call, tick = the whole step)."""
    import numpy as np

    from airdata_estimator.evaluation import evaluate
    from airdata_estimator.samples import COLUMNS

    table = np.array(rows)
    ev = evaluate({c: table[:, i] for i, c in enumerate(COLUMNS)}, truth, skip)
    return {"mode": mode, "window": window, **_percentiles(solve_ms),
            "rmse_alpha_aero_deg": ev.rmse["alpha_aero_deg"], "rmse_beta_deg": ev.rmse["beta_deg"],
            "rmse_airspeed_mps": ev.rmse["airspeed_mps"],
            "tick_median_ms": float(np.median(tick_ms)), "tick_p99_ms": float(np.percentile(tick_ms, 99)),
            "iterations_mean": float(np.mean(iterations)), "failed_solves": failed, "ticks": len(solve_ms),
            "baseline_alpha_deg": ev.baselines["alpha_aero_deg"], "baseline_beta_deg": ev.baselines["beta_deg"],
            "baseline_airspeed_mps": ev.baselines["airspeed_mps"]}


def format_rows(rows: list[dict]) -> str:
    ref = {r["window"]: r for r in rows if r["mode"] == "ipopt"}
    out = ["| mode | L | solve median ms | p90 | p99 | max | tick median ms | iterations | failed | "
           "alpha_aero deg | beta deg | airspeed m/s | RMSE vs ipopt (alpha, beta, airspeed) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        base = ref.get(r["window"])
        if base and r["mode"] != "ipopt":
            ratios = ", ".join(f"{100 * (r[k] / base[k] - 1):+.1f}%" for k in
                               ("rmse_alpha_aero_deg", "rmse_beta_deg", "rmse_airspeed_mps"))
        else:
            ratios = "-"
        out.append(f"| {r['mode']} | {r['window'] or '-'} | {r['median_ms']:.2f} | {r['p90_ms']:.2f} | "
                   f"{r['p99_ms']:.2f} | {r['max_ms']:.2f} | {r['tick_median_ms']:.2f} | {r['iterations_mean']:.1f} | "
                   f"{r['failed_solves']} | {r['rmse_alpha_aero_deg']:.3f} | {r['rmse_beta_deg']:.3f} | "
                   f"{r['rmse_airspeed_mps']:.4f} | {ratios} |")
    b = rows[0]
    out.append(f"| trivial baseline | | | | | | | | | {b['baseline_alpha_deg']:.3f} | {b['baseline_beta_deg']:.3f} | "
               f"{b['baseline_airspeed_mps']:.4f} | alpha = pitch - GNSS flight-path angle, beta = 0, airspeed = pitot |")
    return "\n".join(out)


def format_node_rows(rows: list[dict]) -> str:
    out = ["| estimator_node | input rate | latency median ms | p90 | p99 | max | solve median ms | input-driven "
           "ticks | ticks | skipped | missing | node CPU ms/tick | node cores | sim cores | alpha_aero deg | beta deg "
           "| airspeed m/s |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['real_time_factor']:g}x real time | {r['input_rate_hz']:g} Hz | {r['median_ms']:.2f} | "
                   f"{r['p90_ms']:.2f} | {r['p99_ms']:.2f} | {r['max_ms']:.2f} | {r['solve_median_ms']:.2f} | "
                   f"{100 * r['input_driven_share']:.0f} % | {r['ticks']} | {r['skipped_ticks']} | "
                   f"{r['missing_ticks']} | {r['node_cpu_ms_per_tick']:.2f} | {r['node_cpu_cores']:.2f} | "
                   f"{r['sim_cpu_cores']:.2f} | {r['rmse_alpha_aero_deg']:.3f} | {r['rmse_beta_deg']:.3f} | "
                   f"{r['rmse_airspeed_mps']:.4f} |")
    return "\n".join(out)


def goals(rows: list[dict]) -> list[str]:
    """The issue's goals at L = 20, each MET or MISSED with the measured number."""
    by = {(r["mode"], r["window"]): r for r in rows}
    lines = []
    ref = by.get(("ipopt", 20))

    def within(r):
        worst = max(r[k] / ref[k] - 1.0 for k in ("rmse_alpha_aero_deg", "rmse_beta_deg", "rmse_airspeed_mps"))
        return worst <= 0.05, worst

    for mode, limit in (("fast", 2.0), ("rti", 0.5), ("rti2", 2.0)):
        r = by.get((mode, 20))
        if r is None:
            continue
        ok_t = r["median_ms"] <= limit
        line = f"{mode} at L = 20: solve median {r['median_ms']:.2f} ms (goal <= {limit} ms: {'MET' if ok_t else 'MISSED'})"
        if ref:
            ok_a, worst = within(r)
            line += f"; worst RMSE change vs ipopt {100 * worst:+.1f}% (goal <= +5%: {'MET' if ok_a else 'MISSED'})"
        lines.append(line)
    r = by.get(("rti-adaptive", 20))
    if r is not None:  # not the rti (one step every tick): beside it, no verdict
        line = (f"rti-adaptive at L = 20 (not one step every tick: {r['iterations_mean']:.2f} a tick on average): "
                f"solve median {r['median_ms']:.2f} ms, p90 {r['p90_ms']:.2f} ms")
        if ref:
            line += f"; worst RMSE change vs ipopt {100 * within(r)[1]:+.1f}%"
        lines.append(line)
    for mode in ("ipopt", "fast", "rti", "rti2", "rti-adaptive", "do-mpc"):
        small, large = by.get((mode, 10)), by.get((mode, 100))
        if small and large:
            ratio = large["median_ms"] / small["median_ms"]
            lines.append(f"{mode}: solve median L = 100 / L = 10 = {ratio:.1f} (linear growth allows <= 10: "
                         f"{'MET' if ratio <= 10.0 else 'MISSED'})")
    dm = by.get(("do-mpc", 20))
    for mode in ("fast", "rti2"):
        r = by.get((mode, 20))
        if dm and r:
            ratio = dm["tick_median_ms"] / r["tick_median_ms"]  # whole ticks: do-mpc's make_step against our step
            lines.append(f"{mode} against do-mpc at L = 20, whole tick: {ratio:.1f}x faster (do-mpc make_step "
                         f"{dm['tick_median_ms']:.2f} ms, {mode} step {r['tick_median_ms']:.2f} ms; goal >= 10x: "
                         f"{'MET' if ratio >= 10.0 else 'MISSED'})")
    for r in rows:
        if r["mode"] != "node":
            continue
        if r["real_time_factor"] == 1.0:
            ok = r["median_ms"] <= 10.0
            lines.append(f"node at 10 Hz (1x real time): latency median {r['median_ms']:.2f} ms (goal <= 10 ms: "
                         f"{'MET' if ok else 'MISSED'})")
        if r["input_rate_hz"] >= 100.0:
            n = r["skipped_ticks"] + r["missing_ticks"]
            lines.append(f"node at {r['input_rate_hz']:g} Hz input ({r['real_time_factor']:g}x): {r['skipped_ticks']} "
                         f"skipped, {r['missing_ticks']} missing of {r['ticks'] + r['missing_ticks']} ticks (goal: "
                         f"none skipped: {'MET' if n == 0 else 'MISSED'})")
    return lines


def main(args: argparse.Namespace) -> int:
    modes, windows, duration, skip = _parse(args)
    if args.json:
        try:
            pathlib.Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BenchError(f"--json: cannot create the folder of {args.json}: {exc.strerror}") from None
    from uav_sim.airframe import load_airframe
    from uav_sim.scenarios import get_scenario
    from uav_sim.simulator import SimConfig, Simulator, WindConfig

    from sim_bridge import to_estimator_sample, truth_columns

    sys.stderr.write(f"bench: simulating {duration:g} s of the paper scenario ...\n")
    samples = Simulator(load_airframe("x8"), get_scenario("paper"),
                        SimConfig(wind=WindConfig(6.0, 90.0, 6.0), seed=0)).run(duration)
    truth = truth_columns(samples)
    inputs = [to_estimator_sample(s) for s in samples]
    replays = []
    for mode in [m for m in modes if m != "node"]:
        for window in ([None] if mode == "ekf" else windows):
            if mode == "do-mpc":
                import bench_dompc
                replays.append(bench_dompc.DoMpcReplay(window, inputs[0]))
            else:
                replays.append(Replay(mode, window))
    sys.stderr.write(f"bench: {len(replays)} replays of {len(inputs)} ticks, in turns of {BLOCK} ...\n")
    replay_interleaved(replays, inputs)
    rows = []
    for replay in replays:
        mode, window = replay.mode, replay.window
        rows.append(bench_row(mode, window, *replay.result(), truth, skip))
        r = rows[-1]
        sys.stderr.write(f"bench: {mode} L={window or '-'}: solve median {r['median_ms']:.2f} ms, "
                         f"alpha_aero {r['rmse_alpha_aero_deg']:.3f} deg\n")
    print(f"airdata bench, {time.strftime('%Y-%m-%d')}, {machine()}")
    print(f"flight: paper scenario, seed 0, wind 6 m/s from 90 deg, {duration:g} s, RMSE after {skip:g} s; "
          f"paper: {PAPER_MS} ms per MHE iteration at L = 20 (2.5 GHz Core i7, MATLAB + CasADi + IPOPT)\n")
    if any(r["mode"] != "node" for r in rows):
        print(format_rows([r for r in rows if r["mode"] != "node"]))
    if "node" in modes:
        import bench_node
        runs = [(10.0, 60.0)] if args.quick else [(1.0, 40.0), (10.0, 300.0)]
        for rtf, seconds in runs:
            rows.append(bench_node.measure(rtf, seconds, min(skip, seconds / 2)))
        print()
        print(format_node_rows([r for r in rows if r["mode"] == "node"]))
    print()
    for line in goals(rows):
        print(line)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0
