"""PNG equivalents of the seed's figures 5-10 from evaluations (matplotlib, Agg backend)."""
from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .evaluation import Evaluation  # noqa: E402


def _save(fig, out: pathlib.Path, name: str) -> pathlib.Path:
    path = out / name
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _coefficient(ax, evs, key, ref_key, title):
    for label, ev in evs.items():
        s = ev.series
        line, = ax.plot(s["t"], s[key], label=label)
        std = s[f"{key}_std"]
        ax.fill_between(s["t"], s[key] - 3 * std, s[key] + 3 * std, color=line.get_color(), alpha=0.15,
                        label=f"{label} 3-sigma")
    coefficients = next(iter(evs.values())).coefficients
    ref = coefficients.get(ref_key)
    if ref is not None:
        ax.axhline(ref, color="k", ls="--", lw=1, label="airframe")
    fit = coefficients.get(f"{key}_fit_truth")  # what the flight's own f_z shows (evaluation.lift_line_fit)
    if fit is not None:
        ax.axhline(fit, color="k", ls=":", lw=1.2, label="eq. 1 fitted to the true airspeed and alpha")
    ax.set_title(title)
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=7)


def write_plots(evs: dict[str, Evaluation], out: pathlib.Path) -> list[pathlib.Path]:
    """Figures 5-10 for one or more labelled evaluations (e.g. MHE beside EKF)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    fig, ax = plt.subplots(figsize=(7, 3.5))
    _coefficient(ax, evs, "kclalpha", "kclalpha_reference", "Fig. 5: K*C_Lalpha estimate")
    paths.append(_save(fig, out, "fig5_kclalpha.png"))

    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    _coefficient(axes[0], evs, "kcl0", "kcl0_reference", "Fig. 6: K*C_L0 with 3-sigma")
    _coefficient(axes[1], evs, "kclalpha", "kclalpha_reference", "K*C_Lalpha with 3-sigma")
    paths.append(_save(fig, out, "fig6_lift_coefficients.png"))

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for i, axis in enumerate("xyz"):
        for label, ev in evs.items():
            axes[i].plot(ev.series["t"], ev.series["wind_err_body"][:, i], lw=0.8, label=label)
        axes[i].set_ylabel(f"{axis}_b error (m/s)")
        axes[i].axhline(0, color="k", lw=0.5)
    axes[0].set_title("Fig. 7: wind estimation error in body axes")
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("t (s)")
    paths.append(_save(fig, out, "fig7_wind_error_body.png"))

    for fname, key, unit, title in [
        ("fig8_airspeed_error.png", "airspeed_mps", "m/s", "Fig. 8: airspeed error"),
        ("fig10_sideslip_error.png", "beta_deg", "deg", "Fig. 10: sideslip error"),
    ]:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        for label, ev in evs.items():
            ax.plot(ev.series["t"], ev.series[f"err_{key}"], lw=0.8,
                    label=f"{label} (RMSE {ev.rmse[key]:.3g} {unit}; baseline {ev.baselines[key]:.3g})")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_title(title)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(unit)
        ax.legend(fontsize=7)
        paths.append(_save(fig, out, fname))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for label, ev in evs.items():
        ax.plot(ev.series["t"], ev.series["err_alpha_aero_deg"], lw=0.8,
                label=f"{label} aerodynamic model (RMSE {ev.rmse['alpha_aero_deg']:.3g} deg)")
        ax.plot(ev.series["t"], ev.series["err_alpha_wind_deg"], lw=0.8,
                label=f"{label} wind triangle (RMSE {ev.rmse['alpha_wind_deg']:.3g} deg)")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_title("Fig. 9: angle-of-attack error, both methods")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("deg")
    ax.legend(fontsize=7)
    paths.append(_save(fig, out, "fig9_alpha_error.png"))
    return paths
