"""How well has the flight taught the lift slope? K*C_Lalpha's standard deviation from alpha's
excitation (``Settings.kclalpha_std_excitation``).

Eq. 1's slope is learnt from how the lift changes with alpha. The MHE sees alpha through the
wind triangle (eq. 2), with an error whose standard deviation the outputs state
(``alpha_wind_std``: the gusts, the AHRS, the wind). Where alpha has varied over the flight by
no more than that error, the slope is not known, whatever the arrival covariance says: its
variance comes from a model that takes the estimated alpha as exact. On 58 realistic flights
(2026-12-25; paper, survey, system identification and straight missions; winds 0-12 m/s)
K*C_Lalpha was 40-75 % off the lift line each flight's f_z shows on surveys in light air,
95-135 % on one course and 140-250 % in strong turbulence, while its published standard
deviation said 15 %: the 2-sigma band held it on 0.9 of the ticks or more on 21 of the 58. The
error grows with

    r = rms(alpha_wind_std) / std(alpha_wind),

both over the flight since the start (the line is held, so what was learnt once stays known):
0.3-0.9 on the system-identification flights (slope 1-9 % off), 0.9-2.4 on the paper mission
(10-59 %), 2.1-3.3 on the strong-wind survey (180-250 %). With k 0.4 and a0 0.05 rad (`real`)
the band holds it on 53 of those 58 and on all of 20 flights never chosen on (12 X8, 8
Aerosonde), at a width of 30-60 % of the slope where it is known to 3-13 % (system
identification): r does not tell a slow alpha error, which leaves a manoeuvre's slope alone,
from a fast one (docs/realistic-sensors-notes.md, "K*C_Lalpha's width from alpha's
excitation").

K*C_Lalpha's published variance takes in quadrature the square of

    std_excitation = S min(1, k r),   S = max(|K*C_Lalpha|, |K*C_L0 + K*C_Lalpha alpha-bar| / a0),

k = ``kclalpha_std_excitation``, alpha-bar the flight's mean alpha_wind and a0 =
``kclalpha_std_lift_angle``: S is the larger of the estimated slope and the slope of a line
through the flight's operating point with its zero lift a0 below it (a slope that has collapsed
toward zero, as on surveys in light air where alpha hardly varies, is then still given a
width), and the term never exceeds S: beyond that the slope is simply not known. The estimate
and the outputs are unchanged.
"""
from __future__ import annotations

import math


class AlphaExcitation:
    """The flight's alpha and the error the outputs state for it, since the start or a reset:
    ``ratio`` is r of the module docstring."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Forget the flight (a fresh estimator has learnt nothing)."""
        self._n = 0
        self._mean = 0.0  # rad, alpha's running mean (Welford)
        self._m2 = 0.0  # rad^2, the sum of squared deviations from it
        self._mean_variance = 0.0  # rad^2, the stated error's mean variance

    def update(self, alpha: float, alpha_std: float) -> None:
        """One valid tick's alpha_wind and its standard deviation, rad; non-finite ones skipped."""
        if not (math.isfinite(alpha) and math.isfinite(alpha_std)):
            return
        self._n += 1
        d = alpha - self._mean
        self._mean += d / self._n
        self._m2 += d * (alpha - self._mean)
        self._mean_variance += (alpha_std * alpha_std - self._mean_variance) / self._n

    @property
    def mean(self) -> float:
        """alpha-bar, rad; NaN before the first update."""
        return self._mean if self._n else math.nan

    @property
    def ratio(self) -> float:
        """r: the rms stated error over alpha's standard deviation; inf where alpha has not
        varied (fewer than two updates, or a constant alpha); NaN before the first update."""
        if self._n == 0:
            return math.nan
        spread = math.sqrt(self._m2 / self._n)
        if not spread > 0.0:
            return math.inf
        return math.sqrt(self._mean_variance) / spread


def slope_std(kcl0: float, kclalpha: float, alpha_mean: float, ratio: float, k: float, lift_angle: float) -> float:
    """std_excitation of the module docstring, 1/(m rad) as K*C_Lalpha: 0 where ``k`` is 0 or
    nothing is known yet (a NaN ``ratio`` or ``alpha_mean``); ``lift_angle`` rad."""
    if k <= 0.0 or math.isnan(alpha_mean) or math.isnan(ratio):
        return 0.0
    scale = max(abs(kclalpha), abs(kcl0 + kclalpha * alpha_mean) / lift_angle)
    return scale * min(1.0, k * ratio)
