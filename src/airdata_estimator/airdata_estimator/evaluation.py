"""Accuracy of an estimate against a simulated flight's truth, beside the trivial baselines.

Every figure stands beside the RMSE of doing nothing for the same quantity, computed from
the same log's sensor columns: sideslip = 0; airspeed = the pitot reading; alpha = pitch
minus the GNSS flight-path angle (no wind); wind = 0. The paper's figures (seed V, Fig. 8-10)
are shown for reference. The first ``skip`` seconds are left out, as the paper does.
Where the log has the simulator's steady wind (``true_wind_s_*``), the estimate's steady wind
is scored too (``wind_s_*_mps``, beside no wind), in the results only: the table is the total's.

Where the estimate has standard deviations (air_data.OUTPUT_COLUMNS, the steady wind's),
the coverage of the 2-sigma band is the share of evaluated ticks whose error is within
2 standard deviations (about 95 % if the standard deviation is right). Sideslip is also
scored on the ticks flagged ``beta_valid`` only, against the baseline on the same ticks, both
alphas on the ticks flagged ``alpha_valid``, the total wind's north and east components on
the ticks flagged ``wind_valid``, its vertical component on the ticks flagged ``wind_d_valid``,
and the airspeed on the ticks flagged ``airspeed_valid``.
With a ``pitot_fault`` column and the log's ``true_pitot`` (what a healthy pitot would read),
pitot faults are scored: a fault is visible from the first second in which the reading
(mean over 1 s) is off the healthy reading by more than ``VISIBLE_MPS`` or missing; detection
delay from then; alarms before it are false; the airspeed RMSE while the fault is visible.
Where the fault's start is known (``fault_at``: the simulator's ``--fault KIND@T``), alarms from
then on are not false (a blocked pitot can be found before its reading is 1 m/s off, which
may take minutes), the detection is the first alarm from then (its delay after the fault
became visible negative when it came first), and the airspeed RMSE counts from the start.
gamma's 2-sigma coverage (``coverage["gamma"]``) is against the effective scale u_r over the
healthy reading (``gamma_effective_truth``, its median after ``skip``), on the ticks whose
reading was healthy and used. With the estimate's stall angle (the estimator's ``stall_alpha``; ``evaluate --stall-alpha``,
default the settings' default), the stall margin is scored as the alpha it holds, margin +
stall angle, against the true alpha (``stall_margin_deg``, beside the alpha baseline, with its
coverage), and the share of ticks with ``stall_warning`` is given beside the largest true
alpha (``stall``).
The lift coefficients' bands (``coverage["kcl0"]``, ``coverage["kclalpha"]``) are against the lift
line of eq. 1 that best fits the flight's own f_z at its true airspeed and alpha after ``skip``
(``lift_line_fit``, ``kcl0_fit_truth``, ``kclalpha_fit_truth``): the airframe's coefficients are not
what eq. 1 can hold (its pitch-rate and elevator lift and the drag along body z are folded into
the line a flight shows), so the fit is the truth within the model.
"""
from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np

from .flightlog import FlightLogError, read_columns
from .air_data import OUTPUT_COLUMN_GROUPS
from .samples import COLUMNS, rotation_nb

TRUTH = ("t", "true_wind_n", "true_wind_e", "true_wind_d", "true_airspeed", "true_alpha", "true_beta",
         "roll", "pitch", "yaw", "vn", "ve", "vd", "pitot")
METRICS = ("alpha_aero_deg", "alpha_wind_deg", "beta_deg", "airspeed_mps", "wind_n_mps", "wind_e_mps", "wind_d_mps")
PAPER_MHE = {"alpha_aero_deg": 0.25, "alpha_wind_deg": 0.93, "beta_deg": 1.06, "airspeed_mps": 0.08}
PAPER_EKF = {"alpha_aero_deg": 1.16, "beta_deg": 9.34, "airspeed_mps": 0.18}
COVERED = {"airspeed_mps": "airspeed_std", "alpha_aero_deg": "alpha_aero_std", "alpha_wind_deg": "alpha_wind_std",
           "beta_deg": "beta_std", "wind_n_mps": "wind_n_std", "wind_e_mps": "wind_e_std", "wind_d_mps": "wind_d_std",
           "wind_s_n_mps": "wind_s_n_std", "wind_s_e_mps": "wind_s_e_std", "wind_s_d_mps": "wind_s_d_std",
           "stall_margin_deg": "stall_margin_std"}
# metric -> (its validity flag, the key suffix of its scores on the flagged ticks, _on_flagged)
FLAGGED = {"beta_deg": ("beta_valid", "deg"), "wind_n_mps": ("wind_valid", "n_mps"), "wind_e_mps": ("wind_valid", "e_mps"),
           "alpha_aero_deg": ("alpha_valid", "aero_deg"), "alpha_wind_deg": ("alpha_valid", "wind_deg"),
           "airspeed_mps": ("airspeed_valid", "mps"), "wind_d_mps": ("wind_d_valid", "mps")}
VISIBLE_MPS = 1.0  # m/s: a pitot fault is visible once the reading is this far off the healthy one


def read_estimate(path) -> dict[str, np.ndarray]:
    """The estimate's columns; the outputs' columns (air_data.OUTPUT_COLUMNS) when present."""
    cols, _ = read_columns(path, COLUMNS)
    for group in OUTPUT_COLUMN_GROUPS:  # a group missing: written before it existed
        cols.update(_optional_columns(path, group))
    return cols


def _optional_columns(path, names) -> dict[str, np.ndarray]:
    try:
        return read_columns(path, names)[0]
    except FlightLogError:
        return {}


def read_truth(path) -> dict[str, np.ndarray]:
    try:
        cols, _ = read_columns(path, TRUTH)
    except FlightLogError as exc:
        raise FlightLogError(f"{exc} (--truth needs a simulated flight log with its true_* columns)") from None
    cols.update(_optional_columns(path, ("true_wind_s_n", "true_wind_s_e", "true_wind_s_d")))
    cols.update(_optional_columns(path, ("true_pitot",)))
    cols.update(_optional_columns(path, ("fz",)))
    return cols


def lift_line_fit(fz: np.ndarray, airspeed: np.ndarray, alpha: np.ndarray) -> tuple[float, float]:
    """(K*C_L0, K*C_Lalpha), 1/m and 1/(m rad): the least-squares fit of eq. 1, f_z = -K V^2
    (C_L0 + C_Lalpha alpha), to f_z (m/s^2) at the airspeed V (m/s) and alpha (rad), arrays of one
    shape (non-finite entries left out); the residual is f_z's, as in the estimator's eq. 24."""
    ok = np.isfinite(fz) & np.isfinite(airspeed) & np.isfinite(alpha)
    v2 = airspeed[ok] ** 2
    design = np.column_stack([v2, v2 * alpha[ok]])
    (kcl0, kclalpha), *_ = np.linalg.lstsq(design, -fz[ok], rcond=None)
    return float(kcl0), float(kclalpha)


def _coverage(err: np.ndarray, std: np.ndarray) -> float:
    """The share of ticks with |err| <= 2 std, over those where both are finite; NaN if none."""
    ok = np.isfinite(err) & np.isfinite(std)
    return float(np.mean(np.abs(err[ok]) <= 2.0 * std[ok])) if ok.any() else float("nan")


def _rmse(err: np.ndarray) -> float:
    err = err[np.isfinite(err)]
    return float(np.sqrt(np.mean(err ** 2))) if err.size else float("nan")


@dataclasses.dataclass
class Evaluation:
    skip_s: float
    rmse: dict[str, float]
    baselines: dict[str, float]
    coefficients: dict[str, float]  # final estimates and references
    n_ticks: int
    series: dict[str, np.ndarray]  # aligned time series for plots
    coverage: dict[str, float] = dataclasses.field(default_factory=dict)  # share within 2 sigma
    beta_valid: dict[str, float] = dataclasses.field(default_factory=dict)
    pitot_fault: dict[str, float | None] = dataclasses.field(default_factory=dict)
    wind_valid: dict[str, float] = dataclasses.field(default_factory=dict)
    alpha_valid: dict[str, float] = dataclasses.field(default_factory=dict)
    airspeed_valid: dict[str, float] = dataclasses.field(default_factory=dict)
    wind_d_valid: dict[str, float] = dataclasses.field(default_factory=dict)
    stall: dict[str, float | None] = dataclasses.field(default_factory=dict)  # the stall margin's warnings

    def as_json(self) -> dict:
        return {"skip_s": self.skip_s, "rmse": self.rmse, "baselines": self.baselines,
                "coefficients": self.coefficients, "ticks_evaluated": self.n_ticks,
                "coverage_2sigma": self.coverage, "beta_valid": self.beta_valid, "pitot_fault": self.pitot_fault,
                "wind_valid": self.wind_valid, "alpha_valid": self.alpha_valid,
                "airspeed_valid": self.airspeed_valid, "wind_d_valid": self.wind_d_valid, "stall": self.stall}


def _on_flagged(flag: np.ndarray, keep: np.ndarray, err: dict, base: dict, names: dict[str, str]) -> dict[str, float]:
    """share_valid, and per quantity (``names``: metric -> key suffix) the RMSE on the flagged
    ticks (``rmse_valid_<suffix>``) beside the baseline's on the same ticks (``baseline_valid_<suffix>``)."""
    on = keep & (flag > 0.5)
    out = {"share_valid": float(on.sum() / max(keep.sum(), 1))}
    for metric, suffix in names.items():
        out[f"rmse_valid_{suffix}"] = _rmse(err[metric][on])
        out[f"baseline_valid_{suffix}"] = _rmse(base[metric][on])
    return out


def evaluate(est: dict[str, np.ndarray], truth: dict[str, np.ndarray], skip_s: float = 100.0,
             reference: dict[str, float] | None = None, fault_at: float | None = None,
             stall_alpha: float | None = None) -> Evaluation:
    """RMSE of ``est`` against ``truth`` (aligned on the estimate's times), after ``skip_s``;
    ``fault_at``: a pitot fault's start, s, where it is known (module docstring);
    ``stall_alpha``: the estimate's stall angle, rad (the estimator's setting), to score its
    ``stall_margin`` (module docstring; None: not scored)."""
    t_est, t_tr = est["t"], truth["t"]
    if t_est.size == 0:
        raise FlightLogError("the estimate has no rows")
    inside = (t_est >= t_tr[0] - 1e-9) & (t_est <= t_tr[-1] + 1e-9)
    est = {k: v[inside] for k, v in est.items()}
    t = est["t"]

    def at(name):
        series = np.unwrap(truth[name]) if name == "yaw" else truth[name]
        return np.interp(t, t_tr, series)

    tr = {name: at(name) for name in truth if name != "t"}
    keep = t >= skip_s - 1e-9
    deg = math.degrees(1.0)
    err = {
        "alpha_aero_deg": (est["alpha_aero"] - tr["true_alpha"]) * deg,
        "alpha_wind_deg": (est["alpha_wind"] - tr["true_alpha"]) * deg,
        "beta_deg": (est["beta"] - tr["true_beta"]) * deg,
        "airspeed_mps": est["airspeed"] - tr["true_airspeed"],
        "wind_n_mps": est["wind_n"] - tr["true_wind_n"],
        "wind_e_mps": est["wind_e"] - tr["true_wind_e"],
        "wind_d_mps": est["wind_d"] - tr["true_wind_d"],
    }
    gamma_gnss = np.arctan2(-tr["vd"], np.hypot(tr["vn"], tr["ve"]))
    alpha_trivial = (tr["pitch"] - gamma_gnss - tr["true_alpha"]) * deg
    base = {
        "alpha_aero_deg": alpha_trivial,
        "alpha_wind_deg": alpha_trivial,
        "beta_deg": -tr["true_beta"] * deg,
        "airspeed_mps": tr["pitot"] - tr["true_airspeed"],
        "wind_n_mps": -tr["true_wind_n"],
        "wind_e_mps": -tr["true_wind_e"],
        "wind_d_mps": -tr["true_wind_d"],
    }
    stall: dict[str, float | None] = {}
    if stall_alpha is not None and "stall_margin" in est:  # its error is its alpha's (module docstring)
        err["stall_margin_deg"] = (est["stall_margin"] + stall_alpha - tr["true_alpha"]) * deg
        base["stall_margin_deg"] = alpha_trivial
        warned = keep & (est["stall_warning"] > 0.5)
        stall = {"stall_alpha_deg": stall_alpha * deg, "warning_share": float(warned.sum() / max(keep.sum(), 1)),
                 "true_alpha_max_deg": float(np.max(tr["true_alpha"][keep]) * deg) if keep.any() else None,
                 "true_alpha_max_warned_deg": float(np.max(tr["true_alpha"][warned]) * deg) if warned.any()
                 else None}
    rmse = {k: _rmse(v[keep]) for k, v in err.items()}
    baselines = {k: _rmse(v[keep]) for k, v in base.items()}
    coefficients = {"kcl0_final": float(est["kcl0"][-1]), "kclalpha_final": float(est["kclalpha"][-1]),
                    "gamma_final": float(est["gamma"][-1])}
    if reference:
        coefficients.update(reference)
    coverage: dict[str, float] = {}
    if "true_wind_s_n" in tr:  # the steady wind against the simulator's, beside "no wind"
        for axis in "ned":
            k = f"wind_s_{axis}_mps"
            err[k] = est[f"wind_s_{axis}"] - tr[f"true_wind_s_{axis}"]
            rmse[k], baselines[k] = _rmse(err[k][keep]), _rmse(tr[f"true_wind_s_{axis}"][keep])
    for k, std_name in COVERED.items():
        if std_name in est and k in err:
            scale = deg if k.endswith("_deg") else 1.0
            coverage[k] = _coverage(err[k][keep], est[std_name][keep] * scale)
    flagged = {flag: _on_flagged(est[flag], keep, err, base,
                                 {metric: suffix for metric, (f, suffix) in FLAGGED.items() if f == flag})
               if flag in est else {} for flag in dict.fromkeys(f for f, _ in FLAGGED.values())}
    if "true_pitot" in tr:
        ur = tr["true_airspeed"] * np.cos(tr["true_alpha"]) * np.cos(tr["true_beta"])
        healthy = keep & (np.abs(tr["pitot"] - tr["true_pitot"]) < VISIBLE_MPS)
        if healthy.any():
            g_eff = float(np.median(ur[healthy] / tr["true_pitot"][healthy]))
            coefficients["gamma_effective_truth"] = g_eff
            # gamma's band against that, on the ticks the estimate used a healthy reading
            used = healthy & (est["pitot_fault"] < 0.5) if "pitot_fault" in est else healthy
            ok = used & np.isfinite(est["gamma_std"])
            if ok.any():
                coverage["gamma"] = float(np.mean(np.abs(est["gamma"][ok] - g_eff) <= 2.0 * est["gamma_std"][ok]))
    if "fz" in tr and keep.sum() >= 2:  # the lift line against the one the flight shows (module docstring)
        fit = lift_line_fit(tr["fz"][keep], tr["true_airspeed"][keep], tr["true_alpha"][keep])
        for name, value in zip(("kcl0", "kclalpha"), fit):
            coefficients[f"{name}_fit_truth"] = value
            covered = _coverage(est[name][keep] - value, est[f"{name}_std"][keep])
            if not math.isnan(covered):
                coverage[name] = covered
    scored = "pitot_fault" in est and "true_pitot" in tr
    pitot_fault = _pitot_fault_scores(t, est, tr, err, fault_at) if scored else {}
    # wind error in body axes (Fig. 7)
    wind_err = np.column_stack([err["wind_n_mps"], err["wind_e_mps"], err["wind_d_mps"]])
    body_err = np.array([rotation_nb(r, p, y) @ e for r, p, y, e in zip(tr["roll"], tr["pitch"], tr["yaw"], wind_err)])
    series = {"t": t, **{f"err_{k}": v for k, v in err.items()}, "wind_err_body": body_err.reshape(-1, 3),
              **{k: est[k] for k in ("kcl0", "kclalpha", "gamma", "kcl0_std", "kclalpha_std", "gamma_std")}}
    return Evaluation(skip_s, rmse, baselines, coefficients, int(keep.sum()), series, coverage, flagged["beta_valid"],
                      pitot_fault, flagged["wind_valid"], flagged["alpha_valid"], flagged["airspeed_valid"],
                      flagged["wind_d_valid"], stall)


def fault_visible(t: np.ndarray, pitot: np.ndarray, true_pitot: np.ndarray) -> np.ndarray:
    """Per tick: is a pitot fault visible, the reading's mean over the last second more than
    VISIBLE_MPS off the healthy reading, or missing? Arrays of one shape, m/s."""
    n = max(1, int(round(1.0 / np.median(np.diff(t))))) if t.size > 1 else 1
    dev = np.nan_to_num(np.abs(pitot - true_pitot), nan=np.inf)
    mean_dev = np.convolve(dev, np.ones(n) / n, mode="full")[:dev.size]  # last second
    return (mean_dev > VISIBLE_MPS) | ~np.isfinite(pitot)


def _pitot_fault_scores(t, est, tr, err, fault_at: float | None = None) -> dict[str, float | None]:
    """When a pitot fault became visible, when it was detected, false alarms, airspeed RMSE during
    it (from ``fault_at`` where it is known, else from when it became visible)."""
    visible = fault_visible(t, tr["pitot"], tr["true_pitot"])
    flagged = est["pitot_fault"] > 0.5
    t_visible = float(t[np.argmax(visible)]) if visible.any() else None
    start = fault_at if fault_at is not None else t_visible
    after = t >= (start if start is not None else np.inf) - 1e-9
    detected = flagged & after
    t_detect = float(t[np.argmax(detected)]) if detected.any() else None
    false_ticks = flagged & ~after
    starts = np.flatnonzero(np.diff(np.concatenate([[0], false_ticks.astype(int)])) == 1)
    return {"visible_from_s": t_visible, "detected_at_s": t_detect,
            "delay_s": None if t_detect is None or t_visible is None else t_detect - t_visible,
            "false_alarms": int(starts.size), "false_alarm_ticks": int(false_ticks.sum()),
            "rmse_from_s": start,
            "airspeed_rmse_during_fault_mps": _rmse(err["airspeed_mps"][after]) if after.any() else None,
            "airspeed_rmse_raw_pitot_during_fault_mps": _rmse((tr["pitot"] - tr["true_airspeed"])[after]) if after.any()
            else None}


def format_table(ev: Evaluation, label: str = "estimate") -> str:
    """The RMSE table beside the baselines and the paper, saying where doing nothing wins."""
    lines = [f"RMSE after the first {ev.skip_s:g} s ({ev.n_ticks} ticks)",
             f"{'quantity':16s} {label:>10s} {'baseline':>10s} {'paper MHE':>10s} {'paper EKF':>10s}  verdict"]
    for k in METRICS:
        r, b = ev.rmse[k], ev.baselines[k]
        pm = PAPER_MHE.get(k)
        pe = PAPER_EKF.get(k)
        verdict = "beats doing nothing" if r < b else "LOSES to doing nothing"
        if pm is not None:
            verdict += ", meets the paper" if r <= pm else f", misses the paper by {r - pm:.3g}"
        lines.append(f"{k:16s} {r:10.4f} {b:10.4f} {pm if pm is not None else '-':>10} "
                     f"{pe if pe is not None else '-':>10}  {verdict}")
    baseline_text = ("baselines: sideslip = 0; airspeed = pitot reading; alpha = pitch - GNSS flight-path "
                     "angle; wind = 0")
    lines.append(baseline_text)
    if "wind_s_n_mps" in ev.rmse:
        lines.append("steady wind against the simulator's: " + ", ".join(
            f"{a} {ev.rmse[f'wind_s_{a}_mps']:.3f} m/s (no wind {ev.baselines[f'wind_s_{a}_mps']:.3f})" for a in "ned"))
    if ev.stall:
        st = ev.stall
        lines.append(f"stall margin (stall angle {st['stall_alpha_deg']:.1f} deg): RMSE "
                     f"{ev.rmse['stall_margin_deg']:.3f} deg (baseline {ev.baselines['stall_margin_deg']:.3f}); "
                     f"stall warning on {100 * st['warning_share']:.1f} % of the ticks"
                     + ("" if st["true_alpha_max_deg"] is None else f"; true alpha at most {st['true_alpha_max_deg']:.1f} deg"))
    if ev.coverage:
        lines.append("coverage of the 2-sigma band (share of ticks within 2 std; ~0.95 if the std is right): "
                     + ", ".join(f"{k} {v:.2f}" for k, v in ev.coverage.items()))
    for flag, scores, what, parts in (("beta_valid", ev.beta_valid, "beta", (("", "deg", "deg"),)),
                                      ("alpha_valid", ev.alpha_valid, "alpha",
                                       (("alpha_aero ", "aero_deg", "deg"), ("alpha_wind ", "wind_deg", "deg"))),
                                      ("wind_valid", ev.wind_valid, "the total wind",
                                       (("n ", "n_mps", "m/s"), ("e ", "e_mps", "m/s"))),
                                      ("airspeed_valid", ev.airspeed_valid, "airspeed", (("", "mps", "m/s"),)),
                                      ("wind_d_valid", ev.wind_d_valid, "the vertical wind", (("", "mps", "m/s"),))):
        if scores:
            lines.append(_flagged_line(flag, scores, what, parts))
    if ev.pitot_fault:
        f = ev.pitot_fault
        rmse = f["airspeed_rmse_during_fault_mps"]
        if f["visible_from_s"] is None and f["detected_at_s"] is not None:  # a known start, never 1 m/s off
            lines.append(f"pitot fault never visible, detected at {f['detected_at_s']:.1f} s; airspeed RMSE from "
                         f"{f['rmse_from_s']:.1f} s {rmse:.3f} m/s; {f['false_alarms']} false alarm(s) before")
        elif f["visible_from_s"] is None:
            lines.append(f"pitot: no fault visible; {f['false_alarms']} false alarm(s) "
                         f"({f['false_alarm_ticks']} ticks)")
        else:
            det = "NOT detected" if f["detected_at_s"] is None else \
                f"detected at {f['detected_at_s']:.1f} s ({_delay_words(f['delay_s'])})"
            lines.append(f"pitot fault visible from {f['visible_from_s']:.1f} s, {det}; airspeed RMSE from "
                         f"{f['rmse_from_s']:.1f} s {rmse:.3f} m/s (raw pitot "
                         f"{f['airspeed_rmse_raw_pitot_during_fault_mps']:.3f}); {f['false_alarms']} false alarm(s) before")
    c = ev.coefficients
    if "kclalpha_reference" in c or "kclalpha_fit_truth" in c:
        def truth(name, digits):
            said = [f"airframe {c[name + '_reference']:.{digits}f}"] if name + "_reference" in c else []
            if name + "_fit_truth" in c:
                said.append(f"eq. 1 fitted to the true airspeed and alpha {c[name + '_fit_truth']:.{digits}f}")
            return "; ".join(said)
        lines.append(f"K*C_L0 final {c['kcl0_final']:.5f} ({truth('kcl0', 5)}); "
                     f"K*C_Lalpha final {c['kclalpha_final']:.4f} ({truth('kclalpha', 4)}); "
                     f"gamma final {c['gamma_final']:.4f}"
                     + (f" (effective truth u_r / healthy reading {c['gamma_effective_truth']:.4f})"
                        if "gamma_effective_truth" in c else ""))
    return "\n".join(lines)


def _flagged_line(flag: str, scores: dict[str, float], what: str, parts) -> str:
    """'<flag> on N % of the ticks; there <what> RMSE <label>r <unit> against the baseline's b
    (beats / LOSES to doing nothing), ...' from _on_flagged's scores; ``parts``: (label, key
    suffix, unit) per quantity."""
    head = f"{flag} on {100 * scores['share_valid']:.0f} % of the ticks; "
    if not scores["share_valid"] > 0.0:
        return head + "no tick to score"
    items = []
    for label, suffix, unit in parts:
        r, b = scores[f"rmse_valid_{suffix}"], scores[f"baseline_valid_{suffix}"]
        items.append(f"{label}{r:.3f} {unit} against the baseline's {b:.3f} "
                     f"({'beats' if r < b else 'LOSES to'} doing nothing)")
    return head + f"there {what} RMSE " + ", ".join(items)


def _delay_words(delay: float) -> str:
    return f"{delay:.1f} s after" if delay >= 0.0 else f"{-delay:.1f} s before it became visible"


def airframe_reference(path: pathlib.Path) -> dict[str, float]:
    """K*C_L0 and K*C_Lalpha of a uav_sim airframe file (read as data: rho, S, mass, lift)."""
    import yaml

    try:
        data = yaml.safe_load(pathlib.Path(path).read_text())
        rho = data.get("environment", {}).get("rho", 1.225)
        K = rho * data["geometry"]["S"] / (2.0 * data["mass"])
        return {"kcl0_reference": K * data["lift"]["C_L0"], "kclalpha_reference": K * data["lift"]["C_Lalpha"]}
    except (OSError, KeyError, TypeError, yaml.YAMLError) as exc:
        raise FlightLogError(f"cannot read the lift coefficients of airframe file {path} ({exc})") from None
