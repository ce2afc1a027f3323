"""The GNSS velocity's latency, measured from the flight log itself.

The MHE pairs each GNSS velocity with the attitude and the specific force of the same
instant (``Settings.gnss_velocity_latency``; ``flightlog`` shifts the velocity columns).
A latency set wrong by 0.1 s triples alpha_aero's error on the paper's mission with the
realistic sensors (0.32 -> 0.97 deg; README "GNSS latency"), and receivers differ: the
datasheet or the autopilot's GPS_DELAY_MS / EKF2_GPS_DELAY is a guess at best.

The velocity's rate of change is known without any wind or aerodynamics: in NED,

    dv/dt = R_b^n f^b + (0, 0, g)

with f^b the specific force (FRD) and R_b^n from the AHRS attitude. So over each window
[t_k, t_k + T] the change of the GNSS velocity read tau later,

    dV_k(tau) = v(t_k + T + tau) - v(t_k + tau),

must equal A_k = the integral of R_b^n f^b + g over the window. The latency is the tau that
makes the residuals e_k(tau) = dV_k(tau) - A_k smallest (least squares over the three axes).
A slowly varying error of A (accelerometer bias, the AHRS attitude's slow error tilting
gravity into the horizontal) is taken out first: each axis's residuals less their running
mean over ``detrend_s``.

The standard deviation is the block sandwich's (:func:`_block_sandwich_std`: the
residuals may be correlated within ``BLOCK_WINDOWS`` windows), and ``RESOLUTION`` in
quadrature. Not the least-squares formula sigma_e / sqrt(sum |de/dtau|^2), which takes the
residuals as white and the accelerometer's noisy jerk as exact: that said 0.012 s on a
gentle Aerosonde flight whose fit was 0.05 s off (and moved by 0.045 s with its first
300 s left out); nor a jackknife, which fails for a minimiser (0.015 s on a flight with no
signal at all); nor batch means of per-block minimisers, which a block without a clear
minimum throws to the search's edge (0.07-0.10 s on calm flights fitted within 0.006 s).
A log whose acceleration never changes (straight, calm, level) carries no latency
information: the std is then large and :func:`fit_gnss_latency` says so.
"""
from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np


G = 9.80665  # m/s^2, standard gravity (a constant error of it is taken out with the detrending)
# The parabola through three whole-sample shifts misplaces its vertex by up to this share
# of a sample (the residual is not exactly quadratic in the shift): on 24 simulated flights
# with latencies 0 to 0.32 s at 10 Hz the fit was within 0.007 s on 23 (0.022 s off on the
# 24th, where the noise part was 0.017 s). Added to the noise part in quadrature.
RESOLUTION = 0.1
BLOCK_WINDOWS = 30  # windows per block of the std's sandwich (30 s with 1-s windows)
SANDWICH_HALF = 3  # shifts each side of the best in the sandwich's parabolas
# s: a latency this far (and 3 std) from the measured is warned about; 0.05 s off made
# alpha_aero's error 0.59 deg instead of 0.32 on the paper's mission (README "GNSS latency")
CONTRADICTS_S = 0.02


class LatencyError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class LatencyFit:
    """latency_s, std_s: s; residual_rms: m/s, per axis and window, at the best whole-sample
    shift; windows: how many; taus, rms: the searched latencies (s) and the residual RMS at
    each (m/s), for a plot."""
    latency_s: float
    std_s: float
    residual_rms: float
    windows: int
    taus: np.ndarray
    rms: np.ndarray

    def summary(self) -> str:
        return (f"GNSS velocity latency {self.latency_s:.3f} +- {self.std_s:.3f} s "
                f"(from {self.windows} windows of the log's own kinematics; residual {self.residual_rms:.3f} m/s)")



def _running_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Centred running mean of each column over n rows (shorter at the ends), shape of x."""
    if n <= 1 or x.shape[0] < 2:
        return x.copy()
    c = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0)])
    i = np.arange(x.shape[0])
    lo, hi = np.clip(i - n // 2, 0, x.shape[0]), np.clip(i - n // 2 + n, 0, x.shape[0])
    return (c[hi] - c[lo]) / (hi - lo)[:, None]


def kinematic_acceleration(f_b: np.ndarray, euler: np.ndarray) -> np.ndarray:
    """R_b^n f^b + (0, 0, g): the inertial acceleration in NED, m/s^2, shape (N, 3), of the
    specific force f_b (N, 3; FRD, m/s^2) and the attitude euler (N, 3; roll, pitch, yaw, rad;
    ZYX, R_b^n the transpose of ``samples.rotation_nb``)."""
    cf, sf = np.cos(euler[:, 0]), np.sin(euler[:, 0])
    ct, st = np.cos(euler[:, 1]), np.sin(euler[:, 1])
    cp, sp = np.cos(euler[:, 2]), np.sin(euler[:, 2])
    fx, fy, fz = f_b[:, 0], f_b[:, 1], f_b[:, 2]
    return np.column_stack([
        ct * cp * fx + (sf * st * cp - cf * sp) * fy + (cf * st * cp + sf * sp) * fz,
        ct * sp * fx + (sf * st * sp + cf * cp) * fy + (cf * st * sp - sf * cp) * fz,
        -st * fx + sf * ct * fy + cf * ct * fz + G,
    ])


def _block_sandwich_std(taus: np.ndarray, sq: np.ndarray, tau: float, blocks: int) -> float:
    """The standard deviation (s) of the least-squares latency ``tau`` by the block
    (cluster-robust) sandwich. The windows are cut into ``blocks`` contiguous blocks b; each
    block's MSE is fitted, by least squares over the ``2 SANDWICH_HALF + 1`` shifts round
    the best, with a parabola in (tau_i - tau): slope s_b, curvature c_b, weight w_b (its
    share of the windows). Its score is G_b = w_b s_b less its share of the whole's, the
    whole's curvature H = sum 2 w_b c_b, and var = B / (B - 1) sum G_b^2 / H^2. The
    residuals may be correlated within a block (the AHRS's slow error), not across. Wider
    than three shifts on purpose: the MSE of pure noise has a local minimum somewhere, with
    a curvature of its own at three shifts but none over seven. inf where H <= 0."""
    best = int(np.argmin(sq.mean(axis=1)))
    idx = np.arange(max(0, best - SANDWICH_HALF), min(taus.size, best + SANDWICH_HALF + 1))
    d = taus[idx] - tau
    design = np.column_stack([np.ones_like(d), d, d * d])
    parts = np.array_split(np.arange(sq.shape[1]), blocks)
    weights = np.array([p.size for p in parts]) / sq.shape[1]
    coef = np.linalg.lstsq(design, np.column_stack([sq[idx][:, p].mean(axis=1) for p in parts]), rcond=None)[0]
    scores = weights * coef[1]
    scores -= weights * scores.sum()
    curvature = float(np.sum(2.0 * weights * coef[2]))
    if curvature <= 0.0:
        return math.inf
    return math.sqrt(blocks / (blocks - 1) * float(np.sum(scores ** 2))) / curvature


def _vertex(taus: np.ndarray, mse: np.ndarray, search_s) -> float:
    """The latency (s) at the vertex of the parabola through the smallest ``mse`` and its
    two neighbours (``taus`` evenly spaced); LatencyError at the search's edge."""
    k = int(np.argmin(mse))
    if k < 1 or k > taus.size - 2:
        raise LatencyError(f"the GNSS latency is outside the searched {search_s[0]:g} to {search_s[1]:g} s "
                           f"(smallest residual at {taus[k]:g} s)")
    h = taus[1] - taus[0]
    y0, y1, y2 = mse[k - 1:k + 2]
    curv = y0 - 2.0 * y1 + y2
    return float(taus[k] + (0.5 * h * (y0 - y2) / curv if curv > 0.0 else 0.0))


def _shift_residuals(t, f_b, euler, v_ned, window_s: float, detrend_s: float,
                     search_s: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, float]:
    """The searched latencies (M,; s), the squared detrended residual of each shift, window
    and NED axis (M, K, 3; (m/s)^2) and the log's step (s): what every axis group's fit
    (:func:`fit_gnss_latency`) takes. LatencyError where the log is too short."""
    t = np.asarray(t, float)
    f_b, euler, v_ned = (np.asarray(x, float) for x in (f_b, euler, v_ned))
    span = t[-1] - t[0] if t.size else 0.0
    if t.size < 3 or span < 20.0 * window_s + search_s[1] - search_s[0]:
        raise LatencyError(f"the log is too short to measure the GNSS latency ({span:.0f} s)")
    dt = float(np.median(np.diff(t)))
    if not np.allclose(np.diff(t), dt, atol=1e-6 * dt):
        grid = t[0] + dt * np.arange(int(math.floor(span / dt + 1e-9)) + 1)
        euler = np.column_stack([euler[:, :2], np.unwrap(euler[:, 2])])
        f_b, euler, v_ned = (np.column_stack([np.interp(grid, t, x[:, i]) for i in range(3)])
                             for x in (f_b, euler, v_ned))
        t = grid
    a = kinematic_acceleration(f_b, euler)
    # the integral of a by trapezoids, so the window integrals are differences of it
    a_int = np.vstack([np.zeros((1, 3)), np.cumsum(0.5 * (a[1:] + a[:-1]) * dt, axis=0)])
    n = max(1, int(round(window_s / dt)))
    shifts = np.arange(int(math.ceil(search_s[0] / dt - 1e-9)), int(math.floor(search_s[1] / dt + 1e-9)) + 1)
    first = max(0, -shifts[0])
    start = np.arange(first, t.size - n - max(0, shifts[-1]), n)  # sample index of each window's start
    acc_change = a_int[start + n] - a_int[start]
    n_detrend = max(1, int(round(detrend_s / (n * dt))))

    def squared(m: int) -> np.ndarray:
        e = (v_ned[start + n + m] - v_ned[start + m]) - acc_change
        return (e - _running_mean(e, n_detrend)) ** 2

    return shifts * dt, np.array([squared(int(m)) for m in shifts]), dt


def _fit(taus: np.ndarray, sq_axes: np.ndarray, dt: float, axes: tuple[int, ...], search_s,
         max_std_s: float) -> LatencyFit:
    """The fit of ``axes`` from :func:`_shift_residuals`' squared residuals."""
    sq = sq_axes[:, :, list(axes)].sum(axis=2)  # (shifts, windows): any set of windows' MSE is a mean
    mse = sq.mean(axis=1)
    tau = _vertex(taus, mse, search_s)
    windows = sq.shape[1]
    std = math.hypot(_block_sandwich_std(taus, sq, tau, max(2, windows // BLOCK_WINDOWS)), RESOLUTION * dt)
    sigma2 = float(np.min(mse)) / len(axes)  # per axis
    fit = LatencyFit(tau, std, math.sqrt(sigma2), int(windows), taus, np.sqrt(mse / len(axes)))
    if std > max_std_s:
        raise LatencyError(f"the log's accelerations change too little to measure the GNSS latency: "
                           f"{tau:.3f} +- {std:.3f} s from {windows} windows, a standard deviation above "
                           f"{max_std_s:g} s; fly turns or pitch changes, or set gnss_velocity_latency from "
                           f"the receiver's datasheet")
    return fit


def fit_gnss_latency(t: np.ndarray, f_b: np.ndarray, euler: np.ndarray, v_ned: np.ndarray,
                     window_s: float = 1.0, detrend_s: float = 30.0,
                     search_s: tuple[float, float] = (-0.3, 1.0), max_std_s: float = 0.04,
                     axes: tuple[int, ...] = (0, 1, 2)) -> LatencyFit:
    """The latency (s) by which the GNSS velocity v_ned (N, 3; NED, m/s) lags the specific
    force f_b (N, 3; FRD) and attitude euler (N, 3; rad), all on the times t (N,; s,
    increasing; an irregular log is first resampled onto its median step).

    The velocity is shifted by whole samples m over ``search_s`` (the residual RMS at each
    is ``LatencyFit.rms``), and the parabola through the best and its two neighbours gives
    the fraction. Whole samples, not an interpolated velocity: the noise of
    a velocity interpolated a fraction f between samples has (1 - f)^2 + f^2 of a sample's
    variance, which pulls the smallest residual toward half-sample latencies (by 0.03 s at
    10 Hz with 0.08 m/s GNSS noise). Raises LatencyError when the log is too short, when its
    accelerations change too little to tell (std above ``max_std_s``) or when the best
    shift is at the edge of the search. ``axes``: the NED axes of the velocity fitted
    (``fit_gnss_latencies``: horizontal and vertical apart). ``max_std_s`` 0.04 s: a 1 Hz
    receiver interpolated into a 10 Hz log was fitted 0.095 s off with a std of 0.044 s
    (accepted at 0.05); every 10, 5 and 2 Hz flight tried had at most 0.036 s (a horizontal
    alone; all three axes at most 0.033 s, the simulator's first 130 s with its start-up
    transient, whose residual is not quadratic in the shift: 0.03 refused it).

    A receiver slower than the log: interpolated between its samples, the fit is its latency
    (5 and 2 Hz within 0.013 s on four flights); held (zero-order), its latency plus about
    half its period less half a log step, the held velocity's mean lag (5 Hz: +0.03 to
    +0.09 s), which is what the estimator then pairs with; at 2 Hz held, refused."""
    taus, sq_axes, dt = _shift_residuals(t, f_b, euler, v_ned, window_s, detrend_s, search_s)
    return _fit(taus, sq_axes, dt, axes, search_s, max_std_s)


@dataclasses.dataclass(frozen=True)
class LatencyFits:
    """The latency of the whole velocity and of its horizontal and vertical parts apart
    (each None where the log cannot tell; ``reason`` says why for the whole)."""
    all: LatencyFit | None
    horizontal: LatencyFit | None
    vertical: LatencyFit | None
    reason: str = ""

    @property
    def split(self) -> bool:
        """Whether the horizontal and the vertical velocity contradict each other (more than
        ``CONTRADICTS_S`` and 3 standard deviations of their difference apart): a log whose
        vertical velocity comes from another source (ALFA: the autopilot's fused one beside
        the raw GNSS message's horizontal, 0.00 against 0.14 s)."""
        h, v = self.horizontal, self.vertical
        return bool(h and v and abs(h.latency_s - v.latency_s) > max(CONTRADICTS_S, 3.0 * math.hypot(h.std_s, v.std_s)))

    def per_axis(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """((horizontal, vertical) latency, their standard deviations), s: apart where they
        ``split``, the whole's for both otherwise; None where the whole cannot be told."""
        h, v, a = self.horizontal, self.vertical, self.all
        if self.split:
            return (h.latency_s, v.latency_s), (h.std_s, v.std_s)
        return None if a is None else ((a.latency_s,) * 2, (a.std_s,) * 2)

    def latencies(self, offset: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float] | None:
        """(horizontal, vertical) latency, s, each ``offset`` + the fit's (the node's samples
        are already read the configured latency later) and at least 0; None untold."""
        p = self.per_axis()
        return None if p is None else tuple(max(o + x, 0.0) for o, x in zip(offset, p[0]))

    def contradiction(self, given: tuple[float, float], offset: tuple[float, float] = (0.0, 0.0)) -> float:
        """The largest amount (s) by which the ``given`` (horizontal, vertical) latencies are
        off the measured ones (:meth:`latencies` with ``offset``) beyond ``CONTRADICTS_S`` and
        3 standard deviations: what ``estimate`` and the node warn about; 0 where none is."""
        measured = self.latencies(offset)
        if measured is None:
            return 0.0
        offs = [abs(g - m) for g, m, sd in zip(given, measured, self.per_axis()[1])
                if abs(g - m) > max(CONTRADICTS_S, 3.0 * sd)]
        return max(offs, default=0.0)

    def summary(self) -> str:
        if self.all is None:
            return f"GNSS velocity latency not measured: {self.reason}"
        text = self.all.summary()
        if self.split:
            text += (f"; the horizontal and the vertical velocity disagree: {self.horizontal.latency_s:.3f} +- "
                     f"{self.horizontal.std_s:.3f} and {self.vertical.latency_s:.3f} +- {self.vertical.std_s:.3f} s")
        return text


def fit_gnss_latencies(t, f_b, euler, v_ned, window_s: float = 1.0, detrend_s: float = 30.0,
                       search_s: tuple[float, float] = (-0.3, 1.0), max_std_s: float = 0.04) -> LatencyFits:
    """:func:`fit_gnss_latency` of all three axes, of north and east, and of down, from one
    pass over the log (the windows' residuals are the same; only the axes summed differ)."""
    try:
        prepared = _shift_residuals(t, f_b, euler, v_ned, window_s, detrend_s, search_s)
    except LatencyError as exc:
        return LatencyFits(None, None, None, reason=str(exc))
    fits, reason = [], ""
    for axes in ((0, 1, 2), (0, 1), (2,)):
        try:
            fits.append(_fit(*prepared, axes, search_s, max_std_s))
        except LatencyError as exc:
            fits.append(None)
            reason = reason or str(exc)
    return LatencyFits(*fits, reason=reason if fits[0] is None else "")


def latency_text(values: tuple[float, float], fmt: str = ".3f") -> str:
    """'a' where the two are the same, 'a,b' otherwise."""
    h, v = (format(x, fmt) for x in values)
    return h if h == v else f"{h},{v}"


class LatencyMonitor:
    """The live node's check of its configured latencies (``/diagnostics``): the samples it
    forms, whose GNSS velocity is already read the configured (horizontal, vertical) latency
    later, over the last ``span_s``, refitted every ``every_s`` once ``min_span_s`` are in.
    What it measures there is what the configured latency leaves; ``measured`` is the total
    (configured + that). A gap of more than ``max_gap_s`` between samples (a reset, a
    dropout) starts afresh."""

    def __init__(self, configured_s: float | tuple[float, float], span_s: float = 600.0, every_s: float = 30.0,
                 min_span_s: float = 120.0, max_gap_s: float = 1.0):
        self.configured = (configured_s,) * 2 if np.isscalar(configured_s) else tuple(configured_s)
        self.span_s, self.every_s, self.min_span_s, self.max_gap_s = span_s, every_s, min_span_s, max_gap_s
        self._rows: collections.deque = collections.deque()  # (t, f_b (3), euler (3), v_ned (3))
        self._fitted_at = -math.inf
        self.fits: LatencyFits | None = None  # of what the configured latency leaves
        self.reason = f"not measured yet (needs {min_span_s:g} s of flight)"

    def add(self, t: float, f_b, euler, v_ned) -> None:
        """One sample: t (s), specific force (FRD), attitude (rad), GNSS velocity (NED) as paired."""
        if self._rows and t - self._rows[-1][0] > self.max_gap_s:
            self._rows.clear()
        self._rows.append((t, *f_b, *euler, *v_ned))
        while self._rows and self._rows[0][0] < t - self.span_s:
            self._rows.popleft()

    def update(self) -> None:
        """Refit when due (``every_s`` since the last, ``min_span_s`` of samples in)."""
        if not self._rows:
            return
        t_end = self._rows[-1][0]
        if t_end - self._rows[0][0] < self.min_span_s or t_end - self._fitted_at < self.every_s:
            return
        self._fitted_at = t_end
        rows = np.array(self._rows)
        fits = fit_gnss_latencies(rows[:, 0], rows[:, 1:4], rows[:, 4:7], rows[:, 7:10])
        self.fits, self.reason = (None, fits.reason) if fits.all is None else (fits, "")

    @property
    def measured(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """((horizontal, vertical) latency, their standard deviations), s; None until fitted."""
        if self.fits is None:
            return None
        left, stds = self.fits.per_axis()
        return tuple(c + x for c, x in zip(self.configured, left)), stds

    def status(self) -> tuple[bool, str]:
        """(warn, message): warn where the measured latencies contradict the configured ones
        (``LatencyFits.contradiction``)."""
        if self.fits is None:
            return False, self.reason
        (total, stds), conf = self.measured, self.configured
        text = (f"GNSS velocity latency {latency_text(total)} +- {latency_text(stds)} s (from {self.fits.all.windows} windows "
                f"of the samples' own kinematics)")
        if self.fits.contradiction(conf, offset=conf):
            h, v = self.fits.latencies(offset=conf)
            fix = f"set gnss_velocity_latency to {h:.2f}" + (
                f" and gnss_vertical_velocity_latency to {v:.2f}" if f"{h:.2f}" != f"{v:.2f}" else "")
            return True, f"{text}; configured {latency_text(conf)} s: {fix}"
        return False, f"{text}; configured {latency_text(conf)} s agrees"
