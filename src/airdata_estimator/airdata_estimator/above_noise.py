"""Does an estimate say more than zero does? The vertical wind's validity (``wind_d_valid``).

Doing nothing for the vertical wind is "no vertical wind", and on most flights it is close:
the steady wind has no vertical part and the vertical gust is sigma_w = 0.1 W6 (eq. 11-12). On
16 realistic flights never chosen on (seeds 700-715, `real`, after 100 s) the estimate's
vertical wind lost to zero on 7, all in calm or light air (0.12-0.33 m/s RMSE against zero's
0.01-0.25), while its standard deviation covered its error (2-sigma coverage 0.98-1.00) and
nothing said so: ``wind_valid`` is about the horizontal wind.

The rule has no number chosen on flights. Write the estimate as the truth plus an error of
the variance the estimate states, independent of the truth: the mean of the estimate squared
is then the truth's plus that variance, and the estimate beats zero (its error variance below
the truth's mean square) exactly where

    mean(estimate^2) > 2 mean(std^2).

Where the error is rather independent of the estimate (an optimal estimator's shrinkage), the
truth's mean square is the estimate's plus the variance, and the same test asks it to be three
variances: stricter, never looser. On those 16 flights the flag was down throughout on six of
the seven that lose (on seed 713 up on 4 % of the ticks, and losing there: an error its
standard deviation does not state), and up on 0.60-1.00 of the healthy ticks of the six in
W6 5-9, where the estimate beats zero by a factor 1.2-4 (docs/realistic-sensors-notes.md,
"The vertical wind's own flag").

``AboveNoise`` keeps the two means over ``tau`` seconds: a plain mean over the first ``tau``
seconds, first order over ``tau`` after, and says nothing (``up`` False) until those first
``tau`` seconds are in: before that it does not know the noise level of this flight.
"""
from __future__ import annotations

import math

FACTOR = 2.0  # mean(estimate^2) / mean(std^2) above which the estimate beats zero (docstring)


class AboveNoise:
    """Whether a scalar estimate's mean square exceeds ``FACTOR`` times its mean variance, over
    ``tau`` s (module docstring); ``dt`` s per update."""

    def __init__(self, tau: float, dt: float):
        if not (tau > 0.0 and dt > 0.0):
            raise ValueError("tau and dt must be positive")
        self.alpha = min(1.0, dt / tau)  # first-order weight per update after the warm-up
        self._warmup = max(1, int(math.ceil(tau / dt - 1e-9)))  # updates of the plain mean
        self.reset()

    def reset(self) -> None:
        """Forget everything (a fresh estimator: its noise level is not the old one's)."""
        self._n = 0
        self._mean_square = 0.0  # of the estimate, its unit squared
        self._mean_variance = 0.0

    def update(self, value: float, std: float) -> None:
        """One estimate and its standard deviation (the same unit); non-finite ones are skipped."""
        if not (math.isfinite(value) and math.isfinite(std)):
            return
        self._n += 1
        a = max(self.alpha, 1.0 / self._n)  # the plain mean until the warm-up is in
        self._mean_square += a * (value * value - self._mean_square)
        self._mean_variance += a * (std * std - self._mean_variance)

    @property
    def ratio(self) -> float:
        """mean(estimate^2) / mean(std^2); NaN before the first update, inf with a zero variance."""
        if self._n == 0:
            return math.nan
        return self._mean_square / self._mean_variance if self._mean_variance > 0.0 else math.inf

    @property
    def up(self) -> bool:
        """The estimate beats zero, once ``tau`` seconds of updates are in."""
        return self._n >= self._warmup and self.ratio > FACTOR
