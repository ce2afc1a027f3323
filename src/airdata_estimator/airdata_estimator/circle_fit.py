"""A second opinion on the steady wind: a least-squares fit over the last full circle.

The MHE learns the steady wind slowly (eq. 54-56 give it a tight prior and a small process
noise), and in a strong wind or strong turbulence it can settle metres per second off while
its covariance says a few centimetres: then every output built on the wind is wrong and
sure of it (docs/readme-long-form.md, "Other winds": 8 m/s wind, airspeed 2-sigma coverage
0.16). This module gives an independent estimate to compare against. It uses no lift model,
only the wind triangle, which a full circle makes observable (the seed's section on observability: the
wind is seen in turns):

    R_n^b(k) v^n(k) = [gamma u_r^m(k), 0, c u_r^m(k)]^T + R_n^b(k) [w_n, w_e, 0]^T

per sample k (eq. 4 and 24 row 2 with the air-relative velocity's direction held fixed in
body axes: beta = 0 and w_r = c u_r, a mean alpha), three rows per sample, linear in the
four unknowns (gamma, c, w_n, w_e). The turbulence over the span is left in the residual,
so the fit's own error is the gust's mean over the span (0.5-1.0 m/s in W6 = 6-8 on the
training flights): it is a coarse check, not an estimator. Where the estimate is farther from
it than that error, only the excess is acted on: the covariance widened by it
(``disagreement_covariance``) and, with ``Settings.cross_check_pull_tau``, the estimator
pulled toward the fit by it (``pull_toward_fit``).

``CircleFit.add(sample)`` buffers healthy samples (a reading the pitot monitor withheld is
not added); ``fit()`` solves over the last ``span`` seconds once the heading has turned a
full circle within them and at least 90 % of the span has readings, else returns None.
Pure NumPy; units SI, frames NED / FRD.
"""
from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np

from .samples import Sample, heading_range, rotation_nb

MIN_SHARE = 0.9  # share of the span's ticks that must hold a healthy reading


@dataclasses.dataclass(frozen=True)
class CircleFitResult:
    t: float  # s, the newest sample's time
    gamma: float  # pitot scale
    c: float  # w_r / u_r, the mean tangent of alpha over the span
    wind_ne: np.ndarray  # (2,) steady wind north, east, m/s (the air's velocity, NED)
    rms: float  # m/s, RMS of the residual (the turbulence and the noise)


class CircleFit:
    def __init__(self, span: float, dt: float):
        """span: s of samples fitted; dt: s per tick."""
        self.span, self.dt = float(span), float(dt)
        self._n = max(1, int(round(span / dt)))
        self._buf: collections.deque = collections.deque()

    def add(self, sample: Sample) -> bool:
        """Keep the sample if its pitot reading, GNSS velocity and attitude are finite; True if kept."""
        v = np.asarray(sample.v_ned, float)
        if not (math.isfinite(sample.pitot) and np.all(np.isfinite(v)) and all(map(math.isfinite, sample.euler))):
            return False
        self._buf.append((sample.t, rotation_nb(*sample.euler), v, float(sample.pitot), float(sample.euler[2])))
        while self._buf and self._buf[0][0] < sample.t - self.span + 0.5 * self.dt:
            self._buf.popleft()
        return True

    def fit(self) -> CircleFitResult | None:
        """The fit over the buffered span, or None where it is not a full circle."""
        if len(self._buf) < MIN_SHARE * self._n:
            return None
        if heading_range([b[4] for b in self._buf]) < 2.0 * math.pi:
            return None
        R = np.array([b[1] for b in self._buf])  # (m, 3, 3) NED -> body
        r = np.array([b[3] for b in self._buf])
        y = np.einsum("kij,kj->ki", R, np.array([b[2] for b in self._buf])).reshape(-1)  # body ground velocity
        A = np.zeros((3 * r.size, 4))
        A[0::3, 0] = r
        A[2::3, 1] = r
        A[:, 2:] = R[:, :, :2].reshape(-1, 2)  # rows x, y, z of R_n^b times (w_n, w_e)
        theta, *_ = np.linalg.lstsq(A, y, rcond=None)
        rms = float(np.sqrt(np.mean((y - A @ theta) ** 2)))
        return CircleFitResult(self._buf[-1][0], float(theta[0]), float(theta[1]), theta[2:4].copy(), rms)


def disagreement_covariance(d: np.ndarray, fit_error: float) -> np.ndarray:
    """(2, 2) covariance, (m/s)^2, to add to the steady wind's north-east block when the
    estimate and the fit differ by ``d`` (m/s, NED north-east): the part of |d|^2 that the
    fit's own error (``fit_error``, m/s RMS, horizontal) does not explain, along d:
    max(0, |d|^2 - fit_error^2) d d^T / |d|^2. Zero where |d| <= fit_error."""
    d = np.asarray(d, float)
    n2 = float(d @ d)
    excess = n2 - fit_error ** 2
    if excess <= 0.0 or n2 <= 0.0:
        return np.zeros((2, 2))
    return excess / n2 * np.outer(d, d)


def pull_toward_fit(p: np.ndarray, fit: CircleFitResult, fit_error: float, a: float) -> np.ndarray:
    """Settings.cross_check_pull_tau: the step (6,) of the parameters p = (u_s, v_s, w_s,
    K*C_L0, K*C_Lalpha, gamma) toward the fit, a = dt / tau per tick. With d the fit's steady
    wind less p's (north-east, m/s) and f = a (1 - fit_error / |d|): the wind moves by f d, i.e.
    a times the part of |d| the fit's own error does not explain, and gamma by f (fit gamma -
    gamma); nothing else, and nothing where |d| <= fit_error.

    Why gamma too: in straight flight the along-track wind and the pitot scale trade (eq. 24
    row 2 cannot tell a tailwind from a pitot reading low), which is how the estimate got off;
    moving the wind alone leaves the scale that matched it (training flight seed 57, 12 m/s:
    airspeed 1.63 -> 1.56 m/s RMS with the wind alone, 1.13 with both)."""
    p = np.asarray(p, float)
    d = np.asarray(fit.wind_ne, float) - p[0:2]
    n = float(np.linalg.norm(d))
    step = np.zeros(6)
    if n <= fit_error or n <= 0.0:
        return step
    f = a * (1.0 - fit_error / n)
    step[0:2] = f * d
    step[5] = f * (fit.gamma - p[5])
    return step
