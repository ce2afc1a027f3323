"""The lasting part of what the outputs owe to the estimated gust (``Settings.gust_mean_tau``).

Turbulence has zero mean (eq. 11-12: a Gauss-Markov process driven by white noise), so what
the estimate attributes to the gust should average out over a minute or so. Where it does
not, the window cannot tell a lasting gust from an error it has no term for:

- along the flight path, from an error of the pitot scale: gamma u_r^m trades freely with
  the body-x gust inside a window (eq. 24 row 2), and the arrival covariance of gamma
  shrinks long before gamma is right;
- along body z, from an offset of the lift line: eq. 1 with f_z alone gives K*C_L0 and a
  mean vertical gust the same lift (README "What limits each miss").

Both happen in strong turbulence (W6 = 10-12 m/s), where the strong-wind start teaches the
estimator a wrong gamma and lift line, while the covariance says they are known to 0.4 %
(docs/realistic-sensors-notes.md, "In W6 = 10-12 the standard deviations do not cover").
So each output's standard deviation takes, in quadrature, the lasting mean of its
difference from the same output with the gust set to zero (the wind triangle, eq. 2-4, with
the steady wind alone):

    d_Va         = Va(v_t, v_s) - Va(0, v_s)                      m/s
    d_alpha_aero = alpha_aero - alpha_wind(0, v_s)                rad
    d_alpha_wind = alpha_wind(v_t, v_s) - alpha_wind(0, v_s)      rad

each averaged to first order over ``tau`` (the running mean until ``tau`` seconds of valid
estimates, then an exponential mean): the output could be off by that much, and nothing the
estimator sees says which. The estimate itself is unchanged but for the lift line's process
noise, which follows d_alpha_aero where Settings.lift_drift_Q is set (lift_line_q, below;
pulling the lasting vertical gust into K*C_L0 instead was tried and left out: config/real.yaml). Where the gust does
average out (W6 = 6 m/s: 60-s means of 0.3-0.8 deg and 0.1-0.5 m/s) the standard deviations
grow a little; in W6 = 10-12 by the 2-5 deg and 1-2 m/s the outputs are really off.
"""
from __future__ import annotations

import numpy as np

from .model import evaluate
from .samples import Estimate, Sample, input_vector, model_sample


def gust_offsets(e: Estimate, sample: Sample, settings) -> np.ndarray:
    """(d_Va m/s, d_alpha_aero rad, d_alpha_wind rad) of the module docstring at ``sample``:
    the model's outputs (model.outputs) at the estimate (x, p) and at (0, p), from the same
    inputs (the sample as the estimators take it, samples.model_sample)."""
    sample, _ = model_sample(sample, settings, e.x, e.p)
    u = input_vector(sample)
    va, alpha_aero, alpha_wind, _ = evaluate("outputs", e.x, u, e.p, sample.fz)
    va0, _, alpha_wind0, _ = evaluate("outputs", np.zeros(3), u, e.p, sample.fz)
    return np.array([va - va0, alpha_aero - alpha_wind0, alpha_wind - alpha_wind0])


class GustMean:
    """First-order mean over ``tau`` seconds (ticks of ``dt`` s) of gust_offsets."""

    def __init__(self, tau: float, dt: float):
        if not (tau > 0.0 and dt > 0.0):
            raise ValueError("GustMean needs tau > 0 and dt > 0")
        self.tau, self.dt = tau, dt
        self.reset()

    def reset(self) -> None:
        """Forget the mean (a fresh estimator: its gust starts again from zero)."""
        self.n = 0
        self.mean = np.zeros(3)

    def update(self, offsets: np.ndarray) -> np.ndarray:
        """Add one tick's offsets (3,); -> the mean (3,), a copy."""
        self.n += 1
        a = max(self.dt / self.tau, 1.0 / self.n)
        self.mean = self.mean + a * (np.asarray(offsets, float) - self.mean)
        return self.mean.copy()


def lift_line_q(Q: np.ndarray, drift_q, d_alpha_aero: float, d_ref: float) -> np.ndarray:
    """Settings.lift_drift_Q: the process noise (9,) per tick with the lift line's two terms
    (K*C_L0, K*C_Lalpha: Q[6], Q[7]) moved from Q's toward ``drift_q`` (2,) by
    f = min(1, (d_alpha_aero / d_ref)^2), with d_alpha_aero (rad) the lasting gust's alpha_aero
    offset and d_ref (rad) where it is used in full.

    Why: a lasting vertical gust is what a wrong lift line looks like inside a window (module
    docstring), so where there is one the lift line should be free to move, and where there
    is none it should stay the constant of the paper's Q (its 1e-13 and 1e-21): a lift line
    that always drifts wanders with the K*C_L0 / mean vertical gust trade in light wind
    (config/real.yaml). The square: the gust's 60-s mean that turbulence alone leaves
    (0.3-0.8 deg in W6 = 6) frees the lift line less than in proportion (with `real`'s d_ref
    of 1 deg by 0.1-0.6 of the drift), the 2-5 deg of a wrong lift line in full."""
    q = np.array(Q, float).copy()
    q[6:8] = q[6:8] + lift_drift_fraction(d_alpha_aero, d_ref) * (np.asarray(drift_q, float) - q[6:8])
    return q


def lift_drift_fraction(d_alpha_aero: float, d_ref: float) -> float:
    """f of lift_line_q: min(1, (d_alpha_aero / d_ref)^2), 0..1."""
    return min(1.0, (float(d_alpha_aero) / d_ref) ** 2)
