"""The turbulence intensity measured from the estimate (Settings.turbulence_w6: measured).

The seed's turbulence model takes its intensity from W6, the wind speed 6 m above ground
(eq. 11-12: sigma_w = 0.1 W6). On a real flight nobody gives it, and the ``auto`` rule (W6 =
the estimated steady wind at altitude) is the simulator's convention, not the air's: where
the turbulence is lighter than the wind says, the estimator believed in gusts that were not
there, and its gamma came out 2-4 % high (airspeed 0.35-0.61 m/s RMSE on four realistic
flights in 10-11 m/s of wind with W6 2-5, against 0.12-0.21 given the true W6; 2026-12-19).

What the estimate itself says: the vertical turbulence w_t (the f_z row sees it through the
angle of attack at high bandwidth, eq. 24) has an RMS that follows the true one. On
realistic flights (after 100 s) it was 0.52-0.68 m/s where the truth was 0.53-0.67 (W6 = 6,
assumed right), and 0.44 against 0.22 where "auto" assumed W6 = 10.7 for a true 2.2: the
assumed intensity inflates it only a little (about 0.03 m/s per m/s of W6 assumed too high),
so W6 = 10 RMS(w_t), fed back, contracts toward the truth. In calm air the RMS is 0.08-0.14
(noise taken for gusts): W6 about 1, the floor. ``MeasuredW6`` keeps that RMS as a first-order
mean of w_t^2 over ``turbulence_w6_tau`` seconds of valid estimates, started from the value
"auto" gives at the first valid estimate. It lives in the wrapper and survives the
estimator's resets: the air has not changed.

An option (``turbulence_w6: measured``), in no preset: it helps where the wind is strong and
the turbulence light (those four flights: 0.12-0.19 m/s), but on the sysid scenario in
W6 4-6.6 the lift check called a healthy pitot faulty on 4 of 9 flights (``auto``: 1; since the
slow-flight scaling of 2026-12-20, 1 of 18 against 0), and
where ``auto`` is right it is no better (docs/realistic-sensors-notes.md, "A measured W6").
Nor is the feedback safe from below: started at the floor (the steady wind is still near zero
at the first valid estimate), an intensity assumed too low keeps the estimated w_t small, and
the measurement stays low (a straight flight in W6 7.9, seed 701: 0.4-1.0 all flight).

``turbulence_w6: capped`` (in ``real`` since 2026-12-22) uses the measurement only to take
"auto"'s value down, to ``turbulence_w6_margin`` (1.5) times it, never up; its meter
(``from_data``) starts from the estimates of the first ``turbulence_w6_tau`` seconds, made
under "auto", not from a guess (docs/realistic-sensors-notes.md, "Turbulence lighter than the
wind").
"""
from __future__ import annotations

import math

from .samples import Estimate

# Each tick's w_t^2 counts up to CLIP^2 times the mean square so far: Gaussian gusts beyond 3
# sigma lower the mean square by 0.5 %, and a diverging solve raises it by 1.3 % a tick at most
# (W6 0.7 %). (Until 2026-12-20 unclipped: on a realistic sysid flight, seed 416, one solve's
# vertical turbulence of hundreds of m/s, 5 s before the divergence check reset the estimator,
# took W6 from 6.2 to 397 m/s at 267 s; kept across resets, it let the estimator believe in
# 40-m/s gusts and it never recovered: three more resets, airspeeds of 2-3400 m/s to the end.)
CLIP = 3.0


class MeasuredW6:
    """W6 = 10 sqrt(mean of w_t^2), m/s (eq. 12 inverted; module docstring); ``value`` is None
    until the first valid estimate.

    ``from_data`` (Settings.turbulence_w6 "capped"): the mean starts from the estimates
    themselves, not from ``start_w6``: a plain mean over the first ``tau`` seconds of valid
    estimates, first order over ``tau`` after, and ``value`` is None until those ``tau`` seconds
    are in. (At the first valid estimate the steady wind is still near its prior of zero, so
    "auto"'s start would be the floor, and an intensity started too low keeps the estimated w_t
    small: on a straight flight in W6 7.9, seed 701, "measured" read 0.4-1.0 all flight.)"""

    def __init__(self, tau: float, dt: float, from_data: bool = False):
        self.alpha = min(1.0, dt / tau)  # first-order weight per tick
        self.from_data = from_data
        self._warmup = max(1, int(math.ceil(tau / dt - 1e-9)))  # ticks of the plain mean (from_data)
        self._n = 0  # valid estimates taken in
        self._mean_square: float | None = None  # (m/s)^2

    def update(self, e: Estimate, start_w6: float) -> None:
        """One tick: ``e``'s vertical turbulence (NED down, m/s) into the mean; ``start_w6``
        (m/s) sets the mean at the first valid estimate (not with ``from_data``). Invalid
        estimates are skipped."""
        if not e.valid:
            return
        w_t = float(e.x[2])
        self._n += 1
        if self._mean_square is None:  # from_data: the first tick's weight is 1 (the plain mean)
            self._mean_square = 0.0 if self.from_data else (0.1 * start_w6) ** 2
        w_t2 = w_t * w_t
        if not (self.from_data and self._n <= self._warmup):  # (the plain mean: no mean to clip against yet)
            w_t2 = min(w_t2, CLIP ** 2 * self._mean_square)  # a diverging solve's w_t: at most CLIP sigma
        a = max(self.alpha, 1.0 / self._n) if self.from_data else self.alpha
        self._mean_square += a * (w_t2 - self._mean_square)

    @property
    def value(self) -> float | None:
        if self._mean_square is None or (self.from_data and self._n < self._warmup):
            return None
        return 10.0 * math.sqrt(self._mean_square)
