"""Accuracy of an estimate against a simulated flight's truth, beside the trivial baselines.

Every figure stands beside the RMSE of doing nothing for the same quantity, computed from
the same log's sensor columns: sideslip = 0; airspeed = the pitot reading; alpha = pitch
minus the GNSS flight-path angle (no wind); wind = 0. The paper's figures (seed V, Fig. 8-10)
are shown for reference. The first ``skip`` seconds are left out, as the paper does.
"""
from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np

from .flightlog import FlightLogError, read_columns
from .samples import COLUMNS, rotation_nb

TRUTH = ("t", "true_wind_n", "true_wind_e", "true_wind_d", "true_airspeed", "true_alpha", "true_beta",
         "roll", "pitch", "yaw", "vn", "ve", "vd", "pitot")
METRICS = ("alpha_aero_deg", "alpha_wind_deg", "beta_deg", "airspeed_mps", "wind_n_mps", "wind_e_mps", "wind_d_mps")
PAPER_MHE = {"alpha_aero_deg": 0.25, "alpha_wind_deg": 0.93, "beta_deg": 1.06, "airspeed_mps": 0.08}
PAPER_EKF = {"alpha_aero_deg": 1.16, "beta_deg": 9.34, "airspeed_mps": 0.18}


def read_estimate(path) -> dict[str, np.ndarray]:
    cols, _ = read_columns(path, COLUMNS)
    return cols


def read_truth(path) -> dict[str, np.ndarray]:
    try:
        cols, _ = read_columns(path, TRUTH)
    except FlightLogError as exc:
        raise FlightLogError(f"{exc} (--truth needs a simulated flight log with its true_* columns)") from None
    return cols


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

    def as_json(self) -> dict:
        return {"skip_s": self.skip_s, "rmse": self.rmse, "baselines": self.baselines,
                "coefficients": self.coefficients, "ticks_evaluated": self.n_ticks}


def evaluate(est: dict[str, np.ndarray], truth: dict[str, np.ndarray], skip_s: float = 100.0,
             reference: dict[str, float] | None = None) -> Evaluation:
    """RMSE of ``est`` against ``truth`` (aligned on the estimate's times), after ``skip_s``."""
    t_est, t_tr = est["t"], truth["t"]
    if t_est.size == 0:
        raise FlightLogError("the estimate has no rows")
    inside = (t_est >= t_tr[0] - 1e-9) & (t_est <= t_tr[-1] + 1e-9)
    est = {k: v[inside] for k, v in est.items()}
    t = est["t"]

    def at(name):
        series = np.unwrap(truth[name]) if name == "yaw" else truth[name]
        return np.interp(t, t_tr, series)

    tr = {name: at(name) for name in TRUTH if name != "t"}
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
    rmse = {k: _rmse(v[keep]) for k, v in err.items()}
    baselines = {k: _rmse(v[keep]) for k, v in base.items()}
    coefficients = {"kcl0_final": float(est["kcl0"][-1]), "kclalpha_final": float(est["kclalpha"][-1]),
                    "gamma_final": float(est["gamma"][-1])}
    if reference:
        coefficients.update(reference)
    # wind error in body axes (Fig. 7)
    wind_err = np.column_stack([err["wind_n_mps"], err["wind_e_mps"], err["wind_d_mps"]])
    body_err = np.array([rotation_nb(r, p, y) @ e for r, p, y, e in zip(tr["roll"], tr["pitch"], tr["yaw"], wind_err)])
    series = {"t": t, **{f"err_{k}": v for k, v in err.items()}, "wind_err_body": body_err.reshape(-1, 3),
              **{k: est[k] for k in ("kcl0", "kclalpha", "gamma", "kcl0_std", "kclalpha_std", "gamma_std")}}
    return Evaluation(skip_s, rmse, baselines, coefficients, int(keep.sum()), series)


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
    c = ev.coefficients
    if "kclalpha_reference" in c:
        lines.append(f"K*C_L0 final {c['kcl0_final']:.5f} (airframe {c['kcl0_reference']:.5f}); "
                     f"K*C_Lalpha final {c['kclalpha_final']:.4f} (airframe {c['kclalpha_reference']:.4f}); "
                     f"gamma final {c['gamma_final']:.4f}")
    return "\n".join(lines)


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
