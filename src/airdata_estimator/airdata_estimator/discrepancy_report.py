"""The discrepancy workflow's report: ``report.json``, ``report.md`` and its figures.

``report.json`` keys (a public contract): ``named_effects`` (identifiers in the order
found; empty if none), ``parameters`` (identifier -> fitted value), ``gap_before`` and
``gap_after`` (channel -> RMS of the 1-s smoothed residual on held-out blocks, physical
units), ``ranking`` (identifier -> first-round score: the relative held-out reduction of
the scaled sum of squares). Extra keys: ``rounds`` (every candidate's statistics per
round), ``rms_before``/``rms_after`` (unsmoothed), ``skipped`` (effect -> reason),
``locate`` (worst segments and condition bins per channel), ``units``, ``inputs``.
"""
from __future__ import annotations

import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .discrepancy import Result, _smooth  # noqa: E402


def report_json(result: Result, units: dict[str, str], inputs: dict) -> dict:
    return {
        "named_effects": list(result.named),
        "parameters": {k: float(v) for k, v in result.parameters.items()},
        "gap_before": result.gap_before,
        "gap_after": result.gap_after,
        "ranking": result.ranking,
        "rms_before": result.rms_before,
        "rms_after": result.rms_after,
        "rounds": [{"base": r.base, "named": r.named, "candidates": {c.id: c.as_json() for c in r.candidates}}
                   for r in result.rounds],
        "skipped": result.skipped,
        "locate": result.locate,
        "units": units,
        "inputs": inputs,
    }


def _fmt(x: float, digits: int = 4) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.{digits}g}"


def write_report(out: pathlib.Path, result: Result, t: np.ndarray, units: dict[str, str], inputs: dict,
                 descriptions: dict[str, str], smooth_n: int) -> list[pathlib.Path]:
    """Write report.json, report.md and the PNG figures into ``out``; returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    data = report_json(result, units, inputs)
    (out / "report.json").write_text(json.dumps(data, indent=2, allow_nan=True) + "\n")
    paths.append(out / "report.json")
    paths += _figures(out, result, t, units, smooth_n)

    lines = [f"# Discrepancy report: {inputs.get('flight', '')}", ""]
    lines += [f"Model: airframe `{inputs.get('airframe')}`; airflow from the GNSS velocity, the attitude and "
              f"the steady wind (the {inputs.get('estimator')} estimator's, corrected as a nuisance fit); "
              f"{inputs.get('samples')} samples from t = {_fmt(inputs.get('t_start'))} s to "
              f"{_fmt(inputs.get('t_end'))} s, {result.n_blocks} blocks of {inputs.get('block_s')} s in "
              f"{inputs.get('folds')} cross-validation folds.", ""]
    if result.named:
        lines.append("**Named effects** (in the order found):")
        lines.append("")
        for k in result.named:
            lines.append(f"- `{k}` = {_fmt(result.parameters[k])}: {descriptions.get(k, '')}")
    else:
        lines.append("**No missing effect found**: no candidate explained a significant part of the held-out "
                     "disagreement.")
    lines += ["", "## Gap per channel (held-out blocks)", "",
              "RMS of the residual smoothed over 1 s (the systematic disagreement) and unsmoothed, before "
              "(nominal model) and after (named effects added, fitted without the held-out block).", "",
              "| channel | unit | gap before | gap after | change | raw RMS before | raw RMS after |",
              "|---|---|---|---|---|---|---|"]
    for c in result.gap_before:
        b, a = result.gap_before[c], result.gap_after[c]
        change = f"{100.0 * (a - b) / b:+.0f} %" if b and math.isfinite(b) and math.isfinite(a) else "n/a"
        lines.append(f"| {c} | {units.get(c, '')} | {_fmt(b)} | {_fmt(a)} | {change} | "
                     f"{_fmt(result.rms_before[c])} | {_fmt(result.rms_after[c])} |")
    lines += ["", "![residuals](residuals.png)", "", "## Ranking", ""]
    for i, r in enumerate(result.rounds):
        base = ", ".join(f"{k} = {_fmt(v)}" for k, v in r.base.items()) or "nominal model"
        lines += [f"Round {i + 1} (model: {base}); named: {r.named or 'none'}", "",
                  "| effect | value | score | t | delta BIC | folds improved | gap reduction | significant |",
                  "|---|---|---|---|---|---|---|---|"]
        for cand in r.candidates:
            lines.append(f"| `{cand.id}` | {_fmt(cand.value)} | {cand.score:.4f} | {cand.t_stat:.1f} | "
                         f"{cand.delta_bic:.0f} | {cand.folds_improved} | {cand.gap_reduction:.2f} | "
                         f"{'yes' if cand.significant else 'no'} |")
        lines.append("")
    lines += ["![ranking](ranking.png)", "", "## Where the nominal model disagrees", ""]
    for c, loc in result.locate.items():
        segs = "; ".join(f"{s['t_start']:.0f}-{s['t_end']:.0f} s ({_fmt(s['rms'], 3)})" for s in loc["worst_segments"])
        spread = sorted(loc["by_condition"].items(), key=lambda kv: -kv[1]["max_over_min_rms"])
        cond = ", ".join(f"{k} (x{v['max_over_min_rms']:.1f})" for k, v in spread[:3])
        lines.append(f"- **{c}** (gap {_fmt(loc['rms'], 3)} {units.get(c, '')}): worst segments {segs}; "
                     f"conditions where the gap varies most (max/min bin RMS): {cond or 'n/a'}")
    lines += ["", "The bins are quintiles of each condition (alpha, pitch rate, elevator, airspeed, bank, "
              "altitude); their means and RMS are in report.json under `locate`.", ""]
    if result.skipped:
        lines += ["## Effects skipped", ""] + [f"- `{k}`: {v}" for k, v in result.skipped.items()] + [""]
    (out / "report.md").write_text("\n".join(lines))
    paths.append(out / "report.md")
    return paths


def _figures(out: pathlib.Path, result: Result, t: np.ndarray, units: dict[str, str], n: int) -> list[pathlib.Path]:
    channels = list(result.gap_before)
    fig, axes = plt.subplots(len(channels), 1, figsize=(10, 1.7 * len(channels)), sharex=True)
    for ax, c in zip(np.atleast_1d(axes), channels):
        ax.plot(t, _smooth(result.residual_before[c], n), lw=0.8, label="before (nominal)")
        ax.plot(t, _smooth(result.residual_after[c], n), lw=0.8, label="after (named effects)")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel(f"{c}\n({units.get(c, '')})", fontsize=8)
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="upper right")
    np.atleast_1d(axes)[0].set_title("held-out residuals (measured - predicted), 1 s moving average")
    np.atleast_1d(axes)[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out / "residuals.png", dpi=100)
    plt.close(fig)

    rounds = result.rounds
    fig, axes = plt.subplots(1, max(1, len(rounds)), figsize=(5 * max(1, len(rounds)), 4), squeeze=False)
    for ax, (i, r) in zip(axes[0], enumerate(rounds)):
        ids = [c.id for c in r.candidates][::-1]
        scores = [c.score for c in r.candidates][::-1]
        colors = ["tab:green" if c.significant else "tab:gray" for c in r.candidates][::-1]
        ax.barh(ids, scores, color=colors)
        ax.set_title(f"round {i + 1}: named {r.named or 'none'}", fontsize=9)
        ax.set_xlabel("held-out score (green: significant)")
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(out / "ranking.png", dpi=100)
    plt.close(fig)
    return [out / "residuals.png", out / "ranking.png"]
