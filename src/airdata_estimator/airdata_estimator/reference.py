"""An estimate against a real flight's reference wind (e.g. the autopilot's own estimate).

Real logs have no truth; what they may have is another estimator's wind: the importers put
it in the columns ``ref_wind_n ref_wind_e`` (NED, velocity of the air mass; ALFA: ArduPilot's).
Both are filters, so a difference is not an error of ours alone: the comparison reports
per-axis RMS differences and means after ``skip`` seconds, and the direction between the
mean winds.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .flightlog import FlightLogError, read_columns

REFERENCE = ("t", "ref_wind_n", "ref_wind_e")


@dataclasses.dataclass
class Comparison:
    skip_s: float
    n_ticks: int
    rms_diff: dict[str, float]  # wind_n_mps, wind_e_mps
    mean_estimate: dict[str, float]
    mean_reference: dict[str, float]
    direction_diff_deg: float
    series: dict[str, np.ndarray]

    def as_json(self) -> dict:
        return {"skip_s": self.skip_s, "ticks_compared": self.n_ticks, "rms_diff": self.rms_diff,
                "mean_estimate": self.mean_estimate, "mean_reference": self.mean_reference,
                "direction_diff_deg": self.direction_diff_deg}


def read_reference(path) -> dict[str, np.ndarray]:
    try:
        return read_columns(path, REFERENCE)[0]
    except FlightLogError as exc:
        raise FlightLogError(f"{exc} (--reference needs a flight log with a reference wind, e.g. from "
                             f"'airdata import alfa')") from None


def compare(est: dict[str, np.ndarray], ref: dict[str, np.ndarray], skip_s: float = 60.0) -> Comparison:
    """RMS difference of the estimate's total horizontal wind to the reference, after ``skip_s``."""
    ok = np.isfinite(ref["ref_wind_n"]) & np.isfinite(ref["ref_wind_e"])
    if ok.sum() < 2:
        raise FlightLogError("the reference wind columns have fewer than two values")
    t_ref = ref["t"][ok]
    t = est["t"]
    inside = (t >= t_ref[0]) & (t <= t_ref[-1])
    rn = np.interp(t, t_ref, ref["ref_wind_n"][ok])
    re = np.interp(t, t_ref, ref["ref_wind_e"][ok])
    keep = inside & (t >= skip_s) & np.isfinite(est["wind_n"]) & np.isfinite(est["wind_e"])
    if not keep.any():
        raise FlightLogError(f"no estimate inside the reference's time span after {skip_s:g} s")
    dn, de = (est["wind_n"] - rn)[keep], (est["wind_e"] - re)[keep]
    me = {"wind_n_mps": float(est["wind_n"][keep].mean()), "wind_e_mps": float(est["wind_e"][keep].mean())}
    mr = {"wind_n_mps": float(rn[keep].mean()), "wind_e_mps": float(re[keep].mean())}
    angle = math.degrees(math.atan2(me["wind_e_mps"], me["wind_n_mps"])
                         - math.atan2(mr["wind_e_mps"], mr["wind_n_mps"]))
    angle = (angle + 180.0) % 360.0 - 180.0
    series = {"t": t, "wind_n": est["wind_n"], "wind_e": est["wind_e"], "ref_n": np.where(inside, rn, np.nan),
              "ref_e": np.where(inside, re, np.nan), "alpha_aero": est["alpha_aero"], "alpha_wind": est["alpha_wind"]}
    return Comparison(skip_s, int(keep.sum()), {"wind_n_mps": float(np.sqrt(np.mean(dn ** 2))),
                                                 "wind_e_mps": float(np.sqrt(np.mean(de ** 2)))},
                      me, mr, angle, series)


def format_comparison(c: Comparison) -> str:
    return "\n".join([
        f"wind against the reference after {c.skip_s:g} s ({c.n_ticks} ticks)",
        f"RMS difference: north {c.rms_diff['wind_n_mps']:.2f} m/s, east {c.rms_diff['wind_e_mps']:.2f} m/s",
        f"mean wind (velocity of the air): ours N {c.mean_estimate['wind_n_mps']:+.2f} E "
        f"{c.mean_estimate['wind_e_mps']:+.2f} m/s; reference N {c.mean_reference['wind_n_mps']:+.2f} E "
        f"{c.mean_reference['wind_e_mps']:+.2f} m/s; directions {c.direction_diff_deg:+.0f} deg apart",
        "(the reference is another filter, not the truth)"])


def plot_comparison(c: Comparison, out) -> list:
    """wind_vs_reference.png (north, east beside the reference) and alpha.png (both alphas)."""
    import pathlib

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    s = c.series
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for ax, key, ref, name in ((axes[0], "wind_n", "ref_n", "north"), (axes[1], "wind_e", "ref_e", "east")):
        ax.plot(s["t"], s[key], label=f"ours (RMS difference {c.rms_diff[key + '_mps']:.2f} m/s)")
        ax.plot(s["t"], s[ref], label="reference")
        ax.axvline(c.skip_s, color="k", lw=0.5, ls=":")
        ax.set_ylabel(f"wind {name} (m/s)")
        ax.legend(fontsize=7)
    axes[0].set_title("wind (velocity of the air) beside the reference")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    paths = [out / "wind_vs_reference.png"]
    fig.savefig(paths[0], dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(s["t"], np.degrees(s["alpha_aero"]), lw=0.8, label="alpha from the aerodynamic model (eq. 1)")
    ax.plot(s["t"], np.degrees(s["alpha_wind"]), lw=0.8, label="alpha from the wind triangle (eq. 2)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("deg")
    ax.set_title("angle of attack over the flight")
    ax.legend(fontsize=7)
    fig.tight_layout()
    paths.append(out / "alpha.png")
    fig.savefig(paths[1], dpi=110)
    plt.close(fig)
    return paths
