"""A flight log's frames and signs checked against each other, with no wind or aerodynamics.

Two relations hold in every log, whatever the aircraft and the air:

1. over each window the GNSS velocity (NED) changes by the integral of R_b^n f^b + (0, 0, g)
   (the specific force in FRD turned by the attitude: ``gnss_latency``'s equation);
2. the altitude changes by minus the integral of the down velocity.

Per relation and axis, the regression slope of the measured change on the predicted one is
about 1 when the log's frames and signs are right. A convention read wrong shows as a slope
near -1 or 0: a quaternion taken in the wrong order, a yaw of another convention or ENU
taken for NED scramble or flip the horizontal axes; a vertical velocity read as up, or an
altitude read as depth, flips the last two. The slowly varying part of each axis's
mismatch (accelerometer bias, the AHRS attitude's slow error) is taken out first, as in
``gnss_latency``, and each velocity axis is compared at the shift (``LATENCY_S``) that fits
it best, so a late GNSS receiver is no error. An axis whose predicted changes hardly vary (a straight, level, calm
flight's along-track axis, its vertical) holds only the sensors' noise, whose slope means
nothing; it is reported as untested (``MIN_SPREAD``, ``MAX_STD``), not passed.

Measured (2026-12-22) on 20 simulated flights (paper, sysid, straight; X8, Aerosonde; paper
and realistic sensors; wind 0-12 m/s; GNSS latency 0-0.3 s) and the real ALFA flight: every
tested axis 0.86-1.07, no problem reported. With a convention broken on purpose (the down velocity read as up, ENU
taken for NED, the specific force in FLU, the yaw negated, the altitude as depth) each is
reported on every flight with turns; on straight flights in light wind most are not: one
horizontal axis at most has motion enough to test. Tests: ``test_log_check.py``.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .gnss_latency import _running_mean, kinematic_acceleration

WINDOW_S = 2.0  # s, the velocities': long against a GNSS latency of 0.1-0.3 s, which then costs little
DETREND_S = 30.0  # s
# the altitude's (a barometer's or GNSS's metre of noise hides 2-s changes; climbs show over 10 s)
ALTITUDE_WINDOW_S, ALTITUDE_DETREND_S = 10.0, 120.0
# s: the GNSS velocity may be this late (or early): each velocity axis takes its best shift in
# this range, in whole samples. A receiver 0.25 s late took the simulated vertical's slope from
# 0.9 to 0.43 unshifted; a sign read wrong stays negative and a swap of axes near 0 whatever
# the shift (half a second cannot put a 60-s circle's north in phase with its east).
LATENCY_S = (-0.1, 0.5)
# An axis is tested where both its measured and its predicted changes vary by at least
# MIN_SPREAD (m/s, or m for the altitude; over 2-s windows, detrended) and the slope is known
# to MAX_STD. Below that the changes are the sensors' noise: on simulated straight flights with
# realistic sensors 0.12-0.32 m/s, where the slope means nothing (0.0-0.8 with the log right).
# Circles and climbs give 0.5-2 m/s (ALFA 1.8-5), where a right log's slopes are 0.79-1.03.
MIN_SPREAD = 0.4
MAX_STD = 0.15
SLOPE_OK = (0.5, 1.5)
AXES = ("north velocity", "east velocity", "down velocity", "altitude")


@dataclasses.dataclass(frozen=True)
class AxisCheck:
    name: str
    slope: float  # of the measured change on the predicted one (1: consistent)
    std: float  # its standard error (windows taken as independent)
    spread: float  # the smaller of the measured and the predicted changes' standard deviations

    @property
    def tested(self) -> bool:
        return bool(np.isfinite(self.slope) and self.std <= MAX_STD and self.spread >= MIN_SPREAD)

    @property
    def ok(self) -> bool:
        return not self.tested or SLOPE_OK[0] <= self.slope <= SLOPE_OK[1]


@dataclasses.dataclass(frozen=True)
class LogCheck:
    axes: tuple[AxisCheck, ...]

    def problems(self) -> list[str]:
        out = []
        for a in self.axes:
            if a.ok:
                continue
            what = "runs against" if a.slope < -0.5 else "does not follow" if a.slope < SLOPE_OK[0] else "is larger than"
            basis = "the IMU and the attitude predict" if a.name != "altitude" else "the down velocity predicts"
            out.append(f"the {a.name} {what} what {basis} (slope {a.slope:+.2f}, 1 expected): check the log's "
                       "frames, signs and units")
        return out

    def summary(self) -> str:
        parts = [f"{a.name} {a.slope:+.2f}" if a.tested else f"{a.name} untested (too little motion)"
                 for a in self.axes]
        return "log check (slope of each change on what the other sensors predict, 1 expected): " + ", ".join(parts)


def _slope(measured: np.ndarray, predicted: np.ndarray, detrend: int) -> tuple[float, float, float]:
    """(slope of measured on predicted after both are detrended, its standard error, the smaller
    of their standard deviations); ``detrend``: windows in the running mean taken out."""
    m = measured - _running_mean(measured[:, None], detrend)[:, 0]
    p = predicted - _running_mean(predicted[:, None], detrend)[:, 0]
    pp = float(np.dot(p, p))
    spread = float(min(np.std(m), np.std(p)))
    if not pp > 0.0:
        return float("nan"), float("inf"), spread
    slope = float(np.dot(m, p) / pp)
    residual = m - slope * p
    return slope, float(np.sqrt(np.dot(residual, residual) / max(1, m.size - 1) / pp)), spread


def _windows(t: np.ndarray, dt: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Row indices (start, end) of consecutive windows of ``length`` s that span no gap of over 1 s."""
    starts = np.searchsorted(t, np.arange(t[0], t[-1] - length, length)) if t.size else np.zeros(0, int)
    ends = np.minimum(np.searchsorted(t, t[starts] + length - 1e-9), t.size - 1)
    gap = np.array([np.max(dt[a:b], initial=0.0) > 1.0 for a, b in zip(starts, ends)], bool)
    keep = (ends > starts) & ~gap
    return starts[keep], ends[keep]


def _shiftable(t: np.ndarray, s: np.ndarray, e: np.ndarray, m: int, step: float) -> np.ndarray:
    """The windows (s, e) whose rows m later exist and lie m steps later in time (no gap crossed)."""
    ok = (s + m >= 0) & (e + m < t.size)
    si, ei = np.clip(s + m, 0, t.size - 1), np.clip(e + m, 0, t.size - 1)
    return ok & (np.abs(t[si] - t[s] - m * step) < 0.5 * step) & (np.abs(t[ei] - t[e] - m * step) < 0.5 * step)


def check_log(t, f_b, euler, v_ned, h) -> LogCheck:
    """``t`` (N,; s, increasing), ``f_b`` (N, 3; FRD, m/s^2), ``euler`` (N, 3; roll, pitch, yaw,
    rad), ``v_ned`` (N, 3; m/s), ``h`` (N,; m up). Windows are taken by time, not by row, and
    none spans a gap of more than a second."""
    t = np.asarray(t, float)
    f_b, euler, v_ned = (np.asarray(x, float) for x in (f_b, euler, v_ned))
    h = np.asarray(h, float)
    untested = lambda name: AxisCheck(name, float("nan"), float("inf"), 0.0)  # noqa: E731
    if t.size < 3:
        return LogCheck(tuple(untested(name) for name in AXES))
    dt = np.diff(t)
    a = kinematic_acceleration(f_b, euler)
    a_int = np.vstack([np.zeros((1, 3)), np.cumsum(0.5 * (a[1:] + a[:-1]) * dt[:, None], axis=0)])  # trapezoids
    vd_int = np.concatenate([[0.0], np.cumsum(0.5 * (v_ned[1:, 2] + v_ned[:-1, 2]) * dt)])
    s, e = _windows(t, dt, WINDOW_S)
    n = max(1, int(round(DETREND_S / WINDOW_S)))
    step = float(np.median(dt))
    shifts = range(int(round(LATENCY_S[0] / step)), int(round(LATENCY_S[1] / step)) + 1)
    checks = []
    for i in range(3):  # the velocity read up to LATENCY_S later (a late receiver): its best shift
        fits = [_slope(v_ned[e[ok] + m, i] - v_ned[s[ok] + m, i], a_int[e[ok], i] - a_int[s[ok], i], n)
                for m in shifts for ok in [_shiftable(t, s, e, m, step)] if ok.sum() >= 5]
        checks.append(AxisCheck(AXES[i], *max(fits, key=lambda f: f[0] if np.isfinite(f[0]) else -np.inf))
                      if fits else untested(AXES[i]))
    s, e = _windows(t, dt, ALTITUDE_WINDOW_S)
    n = max(1, int(round(ALTITUDE_DETREND_S / ALTITUDE_WINDOW_S)))
    checks.append(AxisCheck(AXES[3], *_slope(h[e] - h[s], -(vd_int[e] - vd_int[s]), n)) if s.size >= 5
                  else untested(AXES[3]))
    return LogCheck(tuple(checks))
