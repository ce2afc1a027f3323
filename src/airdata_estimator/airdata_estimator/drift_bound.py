"""How soon could any detector find a drifting pitot? An oracle bound from simulated flights.

Issue 8 asks for a pitot drift (the reading falling linearly to zero over 60 s, as with icing)
to be detected within 5 s of becoming visible (evaluation.fault_visible: its 1-s mean 1 m/s off
the healthy reading), with no false alarm in healthy flight. The pitot is compared with the
GNSS ground velocity through the wind triangle, and there a drift looks like a gust along
the pitot's axis. (The lift, f_z, tells the two apart only where the vertical gust is known:
at the X8's cruise C_L of about 0.22, a vertical gust moves f_z 18 / V per m/s and a gust
along the airspeed 2 / V, so the vertical gust, which no sensor here measures, hides it.)

This module measures what the best case of that comparison allows. The oracle knows what no
estimator can: the simulator's steady wind w_s and the pitot's effective scale (the median of
the true airspeed over the healthy reading after ``skip``). Its innovation, per 1-s mean,

    r = gamma_oracle * pitot - |v_gnss - w_s|   (m/s; in healthy flight the gust along the airspeed)

is what the estimator's innovation check would see with a perfect steady wind and gamma. The
detector flags a falling reading (one-sided, as the oracle knows a drift reads low) in the first
second whose -(r - mean) / sd exceeds the largest value it takes on the healthy flights after
``skip`` (mean and sd pooled over them): the lowest threshold with no false alarm on those
very flights, so the bound is optimistic twice over. The drift is injected into the same
healthy flights at onsets every ``onset_step_s`` seconds, exactly as the simulator's
``pitot_drift`` makes it (uav_sim's autopilot holds the true airspeed, so a drifting reading
does not change the flight), and its delay is counted from when it becomes visible, as
evaluation.py counts it.

Tried and not kept (2026-12-23, on 15 flights of the ``paper`` scenario in W6 = 6): a CUSUM of
the innovations whitened by a first-order model (mean shift 0.5 sigma) and a generalised
likelihood ratio for a ramp of unknown start and slope, each with its own healthy maximum as
the threshold: 58 % and 24 % of the drifts found within 5 s against the level test's 64 %.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .evaluation import fault_visible

DRIFT_S = 60.0  # s: the simulator's pitot_drift, from the full reading to zero (uav_sim.sensors.DRIFT_DURATION)
TARGET_S = 5.0  # s: issue 8's detection delay after the fault becomes visible


@dataclasses.dataclass
class OracleFlight:
    """One healthy simulated flight as the oracle sees it: arrays of one shape (the log's ticks)."""
    t: np.ndarray           # s
    pitot: np.ndarray       # the logged reading, m/s
    true_pitot: np.ndarray  # what a healthy pitot reads, m/s (no noise)
    va_bar: np.ndarray      # |v_gnss - w_s|, m/s: the airspeed with the true steady wind, no gust
    gamma: float            # the true airspeed over the healthy reading, median after skip


@dataclasses.dataclass
class LevelTest:
    """The oracle's detector: a falling reading flagged in the first second whose
    -(r - mean_mps) / sd_mps exceeds threshold_sd (module docstring)."""
    mean_mps: float      # the healthy innovation's mean, m/s
    sd_mps: float        # its standard deviation, m/s
    threshold_sd: float  # the healthy flights' largest -(r - mean) / sd

    @classmethod
    def from_healthy(cls, flights: list[OracleFlight], skip_s: float) -> "LevelTest":
        """Mean and sd pooled over the healthy ``flights`` after ``skip_s``, the threshold their largest value."""
        if not flights:
            raise ValueError("the oracle needs at least one healthy flight")
        healthy = [_second_means(f.t, f.gamma * f.pitot - f.va_bar)[int(round(skip_s - f.t[0])):] for f in flights]
        pooled = np.concatenate(healthy)
        mean, sd = float(np.mean(pooled)), float(np.std(pooled))
        return cls(mean, sd, max(float(np.max(-(r - mean) / sd)) for r in healthy))

    def delay(self, f: OracleFlight, onset_s: float, drift_s: float = DRIFT_S) -> tuple[float, float]:
        """(detection delay after visible, s, inf if never; visible after the onset, s) of a drift
        injected into healthy flight ``f`` at ``onset_s``."""
        ramp = f.true_pitot * np.clip((f.t - onset_s) / drift_s, 0.0, 1.0)  # how much lower it reads, m/s
        visible = fault_visible(f.t, f.pitot - ramp, f.true_pitot) & (f.t >= onset_s - 1e-9)
        t_visible = float(f.t[np.argmax(visible)])
        level = -(_second_means(f.t, f.gamma * (f.pitot - ramp) - f.va_bar) - self.mean_mps) / self.sd_mps
        k0 = int(np.floor(onset_s - f.t[0]))
        above = np.flatnonzero(level[k0:] > self.threshold_sd)
        t_detect = f.t[0] + k0 + above[0] + 1.0 if above.size else np.inf  # second k's mean is known at its end
        return float(t_detect - t_visible), t_visible - onset_s


@dataclasses.dataclass
class DriftBound:
    test: LevelTest
    delays_s: np.ndarray    # detection delay after visible per injected drift, s (inf: never)
    visible_after_s: float  # mean time from the drift's start to visible, s

    @property
    def share_within_target(self) -> float:
        return float(np.mean(self.delays_s <= TARGET_S))

    def summary(self) -> dict[str, float]:
        d = self.delays_s
        return {"threshold_sd": self.test.threshold_sd, "sd_mps": self.test.sd_mps, "drifts": int(d.size),
                "delay_median_s": float(np.median(d)), "delay_p10_s": float(np.percentile(d, 10)),
                "delay_p90_s": float(np.percentile(d, 90)), "share_within_5s": self.share_within_target,
                "visible_after_s": self.visible_after_s}


def oracle_flight(truth: dict[str, np.ndarray], skip_s: float) -> OracleFlight:
    """The oracle's view of a simulated flight (evaluation.read_truth's columns with the steady
    wind and ``true_pitot``)."""
    missing = [c for c in ("true_wind_s_n", "true_wind_s_e", "true_wind_s_d", "true_pitot") if c not in truth]
    if missing:
        raise ValueError(f"the oracle needs a simulated log with {', '.join(missing)}")
    v = np.column_stack([truth["vn"] - truth["true_wind_s_n"], truth["ve"] - truth["true_wind_s_e"],
                         truth["vd"] - truth["true_wind_s_d"]])
    keep = truth["t"] >= skip_s - 1e-9
    gamma = float(np.median(truth["true_airspeed"][keep] / truth["true_pitot"][keep]))
    return OracleFlight(truth["t"], truth["pitot"], truth["true_pitot"], np.linalg.norm(v, axis=1), gamma)


def _second_means(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Means over whole seconds from t[0] (the last partial second dropped)."""
    n = max(1, int(round(1.0 / np.median(np.diff(t)))))
    m = x.size // n
    return x[:m * n].reshape(m, n).mean(axis=1)


def drift_detection_bound(flights: list[OracleFlight], skip_s: float = 100.0, onset_step_s: float = 10.0,
                          drift_s: float = DRIFT_S) -> DriftBound:
    """The level test's threshold from the healthy ``flights`` and its delays on drifts injected
    into them at onsets from ``skip_s`` + 50 s every ``onset_step_s`` s, each at least
    ``drift_s`` before the flight's end (module docstring)."""
    test = LevelTest.from_healthy(flights, skip_s)
    trials = [test.delay(f, onset, drift_s) for f in flights
              for onset in np.arange(skip_s + 50.0, f.t[-1] - drift_s + 1e-9, onset_step_s)]
    return DriftBound(test, np.array([d for d, _ in trials]), float(np.mean([v for _, v in trials])))
