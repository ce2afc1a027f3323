"""``airdata discrepancy FLIGHT.csv [--airframe NAME|PATH] --out DIR``: where a simulator
model and a measured flight disagree, which catalogue effect is missing, and how much
adding it closes the gap on held-out data.

The simulator (uav_sim: the airframe's force model, the effect catalogue) and the
estimator (airdata_estimator: the steady wind, the workflow core and the report) meet
here. Steps: (1) the estimator runs over the log for the steady wind; (2) the airframe's
equation error per channel (uav_sim.equation_error) with that wind as the starting point
of a wind-correction nuisance fit; (3) forward selection of catalogue effects with
cross-validation on time blocks (airdata_estimator.discrepancy); (4) the updated airframe
file and the report. Truth columns are never read.

Writes into DIR: ``report.json``, ``report.md``, ``residuals.png``, ``ranking.png`` and
(``--model airframe``) ``airframe.yaml`` (the airframe with the named effects, loadable by
``simulate --airframe DIR/airframe.yaml``); ``estimator.yaml`` when a named effect belongs
to the estimator's measurement model (pitot_scale: the initial pitot scale gamma; with
``--model estimator``, pitch_rate_lift: Settings.lift_pitch_rate).

``--model estimator`` checks the estimator's own measurement model (seed eq. 1: f_z =
-K Va^2 (C_L0 + C_Lalpha alpha), no pitch-rate term) with its estimated coefficients,
instead of an airframe's full force model.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import pathlib
import sys
import time

import numpy as np


class DiscrepancyError(ValueError):
    user_error = True


def _positive(kind: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{kind} must be a number, not '{text}'") from None
        if not (value > 0.0 and math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"{kind} must be a positive number, not '{text}'")
        return value
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("flight", help="canonical flight log (CSV); truth columns are never read")
    parser.add_argument("--airframe", default="x8", help="the model: x8 (default), aerosonde, or an airframe .yaml")
    parser.add_argument("--model", choices=("airframe", "estimator"), default="airframe",
                        help="airframe (default): the airframe's full force model; estimator: the estimator's own "
                             "measurement model (seed eq. 1, f_z only) with its estimated K*C_L0, K*C_Lalpha, gamma")
    parser.add_argument("--out", required=True, help="folder for the report and the updated airframe")
    parser.add_argument("--estimator", choices=("mhe", "ekf"), default="mhe",
                        help="estimator for the steady wind (default mhe)")
    parser.add_argument("--config", default="default", help="estimator settings: preset or YAML (default default)")
    parser.add_argument("--skip", type=float, default=60.0,
                        help="seconds at the start of the log left out (estimator convergence; default 60)")
    parser.add_argument("--max-effects", type=int, default=3, help="effects to name at most (default 3)")
    parser.add_argument("--block", type=_positive("--block"), default=30.0,
                        help="cross-validation block length, s (default 30)")
    parser.add_argument("--folds", type=int, default=5, help="cross-validation folds (default 5)")
    parser.add_argument("--wind-knot", type=_positive("--wind-knot"), default=60.0,
                        help="spacing of the wind-correction knots, s (default 60)")


def _log_columns(path: pathlib.Path) -> list[str]:
    from airdata_estimator.flightlog import import_hint

    try:
        with open(path, newline="") as fh:
            return [h.strip() for h in next(csv.reader(fh), [])]
    except UnicodeDecodeError:
        raise DiscrepancyError(f"{path}: not a CSV flight log (binary data).{import_hint(path)}") from None
    except OSError as exc:
        raise DiscrepancyError(f"cannot read {path}: {exc.strerror}.{import_hint(path)}") from None


@dataclasses.dataclass
class Run:
    cols: dict  # the analysed rows (after the skip)
    model: object  # uav_sim.equation_error.AirframeModel
    workflow: object  # airdata_estimator.discrepancy.Workflow
    result: object  # airdata_estimator.discrepancy.Result
    wind0: np.ndarray  # the estimator's steady wind (N, E), m/s: the nuisance fit's start


def analyse(cols: dict, samples: list, airframe, settings, estimator_name: str, skip: float, ws, wind_knot: float,
            where: str = "flight", verbose: bool = False, model_kind: str = "airframe") -> Run:
    """The whole analysis of one flight: ``cols`` are canonical flight-log columns (never
    truth), ``samples`` the same flight as estimator samples."""
    from airdata_estimator.discrepancy import Workflow
    from airdata_estimator.estimators import make_estimator
    from uav_sim.equation_error import AirframeModel, Flight, LiftOnlyModel

    # 1. the estimator's steady wind
    estimator = make_estimator(estimator_name, settings)
    bar = None
    if verbose and sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=len(samples), unit="tick", desc=f"discrepancy: {estimator_name} wind", file=sys.stderr)
    elif verbose:
        print(f"discrepancy: running the {estimator_name} over {len(samples)} ticks for the steady wind", flush=True)
    est_t, est_p = [], []
    for s in samples:
        e = estimator.step(s)
        if e.valid:
            est_t.append(s.t)
            est_p.append(e.p)
        if bar:
            bar.update(1)
    if bar:
        bar.close()
    t0 = cols["t"][0]
    keep = cols["t"] >= t0 + skip
    cols = {k: v[keep] for k, v in cols.items()}
    est_t, est_p = np.array(est_t), np.array(est_p).reshape(-1, 6)
    late = est_t >= t0 + skip
    if cols["t"].size < 2 or not late.any():
        raise DiscrepancyError(f"{where}: no usable samples and estimates after the first {skip:g} s")
    span = cols["t"][-1] - cols["t"][0]
    if span < ws.block_s * ws.folds:
        raise DiscrepancyError(f"{where}: {span:.0f} s of flight after --skip is too short for "
                               f"{ws.folds} folds of {ws.block_s:g} s blocks (need {ws.block_s * ws.folds:g} s)")
    # The steady wind enters as one constant (the median of the estimate): its time variation
    # is the nuisance fit's (knots every wind_knot s); the estimate's short-term wander is noise
    # that would otherwise go straight into alpha and beta.
    p_med = np.median(est_p[late], axis=0)
    wind0 = p_med[0:2]
    wind = np.tile([wind0[0], wind0[1], 0.0], (cols["t"].size, 1))

    # 2.-3. equation error and the search
    if model_kind == "estimator":  # eq. 1 with the estimator's coefficients (medians after the skip)
        model = LiftOnlyModel(airframe, Flight.from_columns(cols), wind, kcl0=float(p_med[3]),
                              kclalpha=float(p_med[4]), gamma=float(p_med[5]), wind_knot_s=wind_knot)
    else:
        model = AirframeModel(airframe, Flight.from_columns(cols), wind, wind_knot_s=wind_knot)
    if verbose:
        print(f"discrepancy: {cols['t'].size} samples, channels {', '.join(model.channels)}; "
              f"{len(model.candidates())} candidate effects" +
              (f" ({len(model.skipped)} skipped: {', '.join(model.skipped)})" if model.skipped else ""), flush=True)
    workflow = Workflow(model, cols["t"], ws)
    last = [""]

    def progress(text: str) -> None:
        head = text.split(":")[0]
        if head != last[0]:
            print(f"discrepancy: {head} ...", flush=True)
            last[0] = head
    result = workflow.run(progress if verbose else None)
    return Run(cols, model, workflow, result, wind0)


def main(args: argparse.Namespace) -> int:
    from airdata_estimator.discrepancy import WorkflowSettings
    from airdata_estimator.discrepancy_report import write_report
    from airdata_estimator.flightlog import REQUIRED, read_columns, read_flight_log
    from airdata_estimator.settings import load_settings
    from uav_sim.airframe import load_airframe, write_airframe
    from uav_sim.effects import CATALOGUE
    from uav_sim.equation_error import CONTROLS, UNITS

    t_start = time.monotonic()
    flight_path, out = pathlib.Path(args.flight), pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        raise DiscrepancyError(f"--out {out}: exists and is not a folder")
    if args.folds < 2:
        raise DiscrepancyError(f"--folds must be at least 2, not {args.folds}")
    if args.max_effects < 0:
        raise DiscrepancyError(f"--max-effects must be at least 0, not {args.max_effects}")
    airframe = load_airframe(args.airframe)
    settings = load_settings(args.config)
    header = _log_columns(flight_path)
    present = [c for c in CONTROLS if c in header]
    wanted = tuple(REQUIRED) + (tuple(CONTROLS) if len(present) == len(CONTROLS) else ())
    cols, n_rows = read_columns(flight_path, wanted)  # never a true_* column
    good = np.all([np.isfinite(cols[c]) for c in wanted], axis=0)
    t = cols["t"]
    good &= np.concatenate([[True], np.diff(t) > 0.0]) if t.size else good
    cols = {k: v[good] for k, v in cols.items()}
    dropped = int(n_rows - good.sum())

    samples, log_report = read_flight_log(flight_path, rate=settings.rate)
    t0 = cols["t"][0] if cols["t"].size else 0.0
    keep = cols["t"] >= t0 + args.skip
    if not keep.any():
        raise DiscrepancyError(f"{flight_path}: no usable samples after the first {args.skip:g} s "
                               f"({n_rows} rows, {dropped} with bad values)")
    run = analyse(cols, samples, airframe, settings, args.estimator, args.skip,
                  WorkflowSettings(block_s=args.block, folds=args.folds, max_effects=args.max_effects),
                  args.wind_knot, where=str(flight_path), verbose=True, model_kind=args.model)
    model, workflow, result, wind0 = run.model, run.workflow, run.result, run.wind0
    cols = run.cols

    # 4. the updated model and the report
    out.mkdir(parents=True, exist_ok=True)
    named_text = ", ".join(f"{k} = {result.parameters[k]:.6g}" for k in result.named) or "none"
    written = []
    if args.model == "airframe":
        write_airframe(model.with_effects(result.parameters), out / "airframe.yaml",
                       header=f"{airframe.name} with the effects named by airdata discrepancy on {flight_path.name}: "
                              f"{named_text}")
        written.append("airframe.yaml")
    changes, notes = {}, []
    if "pitot_scale" in result.parameters:
        gamma = model.with_effects(result.parameters).pitot_scale
        changes["p0"] = tuple(settings.p0[:5]) + (gamma,)
        notes.append(f"initial pitot scale gamma = {gamma:.6g} (u_r = gamma * pitot, seed eq. 24)")
    if "pitch_rate_lift" in result.parameters and args.model == "estimator":
        k_q = model.pitch_rate_term(result.parameters["pitch_rate_lift"])
        changes["lift_pitch_rate"] = settings.lift_pitch_rate + k_q
        notes.append(f"pitch-rate lift k_q = K C_Lq c / 2 = {changes['lift_pitch_rate']:.6g} "
                     f"(C_Lq = {result.parameters['pitch_rate_lift']:.4g})")
    if changes:
        (out / "estimator.yaml").write_text(
            f"# {args.config} estimator settings with what airdata discrepancy found on {flight_path.name}:\n"
            + "".join(f"#   {n}\n" for n in notes)
            + f"# Use: airdata estimate --config {out / 'estimator.yaml'}\n" + _settings_yaml(settings, **changes))
        written.append("estimator.yaml")
    wind_fit = model.wind_ned(workflow.nuisance)
    inputs = {"flight": str(flight_path), "airframe": args.airframe, "estimator": args.estimator,
              "config": args.config, "samples": int(cols["t"].size), "rows_dropped": dropped,
              "t_start": float(cols["t"][0]), "t_end": float(cols["t"][-1]), "block_s": args.block,
              "folds": args.folds, "skip_s": args.skip, "wind_knot_s": args.wind_knot,
              "estimator_wind_ne": [float(v) for v in wind0],
              "fitted_wind_ne_mean": [float(v) for v in wind_fit[:, :2].mean(axis=0)],
              "channel_scale": result.sigma, "log": log_report.summary()}
    paths = write_report(out, result, cols["t"], UNITS, inputs, {k: e.description for k, e in CATALOGUE.items()},
                         workflow.smooth_n)
    print(f"discrepancy: named {named_text}")
    for c in model.channels:
        print(f"  {c:7s} gap {result.gap_before[c]:.4g} -> {result.gap_after[c]:.4g} {UNITS[c]}")
    print(f"discrepancy: wrote {', '.join(written + [p.name for p in paths])} in {out} "
          f"({time.monotonic() - t_start:.0f} s)")
    return 0


def _settings_yaml(settings, **changes) -> str:
    import yaml

    data = dataclasses.asdict(settings.replace(**changes))
    data = {k: (list(v) if isinstance(v, tuple) else v) for k, v in data.items()}
    return yaml.safe_dump(data, sort_keys=False)
