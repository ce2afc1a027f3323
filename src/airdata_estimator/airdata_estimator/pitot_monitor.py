"""Pitot fault detection: is the new reading consistent with the lift the aircraft is flying on?

A load-factor consistency check in the spirit of PX4's airspeed validator (its "load factor"
check compares the lift the measured airspeed could give with the measured load factor): here
with the lift coefficients the estimator has learnt. Each tick, from the previous tick's
estimate (K C_L0, K C_Lalpha, gamma, alpha_wind, beta) and the new sample:

    Va_pitot = gamma u_r^m / (cos alpha cos beta)          (the pitot's airspeed, eq. 24 row 2)
    Va_lift  = sqrt(-f_z_mean / (K C_L0 + K C_Lalpha alpha))  (eq. 1 solved for the airspeed)
    e        = Va_pitot / Va_lift - 1

f_z_mean is the mean specific force over the last second (vibration noise). Turbulence moves
both airspeeds together (the pitot and the wing feel the same air), so e stays near zero in
gusts; a blocked, icing or leaking pitot moves only Va_pitot. The test statistic is e
smoothed over ``pitot_fault_tau`` seconds minus its own long-term mean (first order over
``pitot_bias_tau`` seconds, updated while the pitot is healthy): a lift model that is a few
per cent off on average is not a fault, a change is. The pitot is declared faulty when the
statistic's magnitude stays above ``pitot_fault_threshold`` for ``pitot_fault_time``
seconds, and healthy again when it stays below half the threshold for ``pitot_clear_time``
seconds. The threshold is the larger of ``pitot_fault_threshold`` and ``pitot_fault_sigmas``
times the statistic's RMS in healthy flight (first order over ``pitot_bias_tau``, fed by the
values below the threshold) as it was SPREAD_DELAY = 30 s (of checked samples) before: where
the check is noisier than on the flights that set 0.15 (10-12 m/s wind: RMS 0.053-0.058
against 0.026-0.036) it is not a false alarm, and a fault that grows over less than 30 s
cannot raise its own threshold (without the delay the drifts of the realistic seeds 3-5 were
never found). A sample that cannot be checked (below) keeps the smoothed e and breaks both
runs: the smoothing does not restart from one raw reading (before 2026-12-13 it did, so a
single reading 30 % off right after an unchecked sample was declared a fault: seen in 10 m/s
wind). A missing reading (NaN) is a fault at once ("no data").

The threshold is set by what e does in healthy flight: an alpha error of 0.5 deg moves
K C_L by about 15 % at cruise and Va_lift by 8 %; on realistic-sensor flights (seeds 1-4)
the statistic stayed within 0.12 of zero, hence 0.15.

Where the lift line itself is suspect, the check is too: while the estimator's steady wind is
farther from the circle fit than the fit's own error (air_data.py's cross-check; in 8-12 m/s
of wind the MHE's is 1.7-3.7 m/s off when the monitor arms), the lift coefficients were learnt
on a wrong airspeed, and the statistic reached 0.17-0.25 on healthy pitots (seeds 57, 61, 62,
false faults of 23-365 s, the threshold at its fixed 0.15). The fixed threshold
``pitot_fault_threshold`` is then ``cross_check_fault_factor`` times larger (``lift_suspect``);
the spread-based one is not scaled: where the check is already noisy it is large already,
and doubling it as well hid a drift in 10 m/s of wind completely (seed 73: not detected, the
airspeed followed the reading down to 4 m/s and the estimator diverged, 26 resets).

The check needs learnt lift coefficients: it runs only from ``pitot_monitor_start`` seconds
after the first valid estimate on, while the estimate is valid,
K C_Lalpha is positive with a relative standard deviation below 25 %, and the wing carries
at least 0.2 g (-f_z > 2 m/s^2); otherwise it keeps its last decision ("not checkable").
While the pitot is declared faulty, the estimator runs without it, so the previous estimate's
lift coefficients and alpha stay those learnt with a healthy pitot.
"""
from __future__ import annotations

import collections
import math

import numpy as np

from .samples import Estimate, Sample
from .settings import Settings

MIN_LOAD = 2.0  # m/s^2: below this |f_z| the lift says little about the airspeed
SPREAD_DELAY = 30.0  # s: the threshold follows the statistic's spread of this long ago


class PitotMonitor:
    def __init__(self, settings: Settings):
        self.s = settings
        self.fault = False
        self.status = "ok"
        self.statistic = math.nan  # smoothed e minus its long-term mean, NaN while not checkable
        self._smooth = math.nan  # smoothed e
        self._mean = math.nan  # its long-term mean
        self._fz: collections.deque = collections.deque(maxlen=max(1, int(round(settings.rate))))
        self._over = 0.0  # s with |e| above the threshold
        self._under = 0.0  # s with |e| below half of it
        self._spread2 = 0.0  # mean square of the statistic while healthy (over pitot_bias_tau)
        # ... as it was SPREAD_DELAY s ago: what sets the threshold (a fault's own growth must not)
        delay = max(1, int(round(SPREAD_DELAY * settings.rate)))
        self._spread2_past: collections.deque = collections.deque([0.0], maxlen=delay)
        self.detections = 0
        self._t_valid: float | None = None  # time of the first valid estimate
        # set by AirDataEstimator while its cross-check finds the steady wind off (air_data.py):
        # the lift line was then learnt on a wrong airspeed, and the threshold is
        # cross_check_fault_factor times larger
        self.lift_suspect = False

    @property
    def threshold(self) -> float:
        """pitot_fault_threshold, or pitot_fault_sigmas times the statistic's RMS in healthy
        flight where that is larger; while ``lift_suspect`` the first is cross_check_fault_factor
        times larger (the second is the check's measured noise and stays)."""
        floor = self.s.pitot_fault_threshold * (self.s.cross_check_fault_factor if self.lift_suspect else 1.0)
        return max(floor, self.s.pitot_fault_sigmas * math.sqrt(self._spread2_past[0]))

    def consistency(self, sample: Sample, last: Estimate | None) -> float:
        """e = Va_pitot / Va_lift - 1 at this sample, or NaN where it cannot be checked."""
        if last is None or not last.valid or not math.isfinite(sample.pitot):
            return math.nan
        if self._t_valid is None:
            self._t_valid = last.t
        if last.t < self._t_valid + self.s.pitot_monitor_start - 1e-9:
            return math.nan
        k0, ka, gamma = (float(v) for v in last.p[3:6])
        ka_std = float(last.p_std[4])
        fz = float(np.mean(self._fz))
        cl = k0 + ka * last.alpha_wind
        if not (ka > 0.0 and ka_std < 0.25 * ka and cl > 1e-3 and -fz > MIN_LOAD):
            return math.nan
        va_pitot = gamma * sample.pitot / max(math.cos(last.alpha_wind) * math.cos(last.beta), 0.5)
        va_lift = math.sqrt(-fz / cl)
        return va_pitot / va_lift - 1.0

    def update(self, sample: Sample, last: Estimate | None) -> bool:
        """True if the pitot reading of ``sample`` must not be used."""
        s, dt = self.s, self.s.dt
        self._fz.append(sample.fz)
        if not math.isfinite(sample.pitot):
            self.detections += not self.fault
            self.fault, self.status, self.statistic = True, "no data", math.nan
            self._over = self._under = 0.0
            return True
        e = self.consistency(sample, last)
        if not math.isfinite(e):
            if self.status == "no data":  # data is back and cannot be checked: use it
                self.fault, self.status = False, "ok"
            self.statistic = math.nan
            self._over = self._under = 0.0  # an unchecked sample breaks a run; the smoothing holds
            return self.fault
        a = dt / max(s.pitot_fault_tau, dt)
        self._smooth = e if not math.isfinite(self._smooth) else self._smooth + a * (e - self._smooth)
        if not math.isfinite(self._mean):
            self._mean = 0.0
        elif not self.fault:
            self._mean += dt / max(s.pitot_bias_tau, dt) * (e - self._mean)
        self.statistic = self._smooth - self._mean
        level = abs(self.statistic)
        threshold = self.threshold
        if not self.fault and level < threshold:  # its own spread in healthy flight
            self._spread2 += dt / max(s.pitot_bias_tau, dt) * (self.statistic ** 2 - self._spread2)
        self._spread2_past.append(self._spread2)
        self._over = self._over + dt if level > threshold else 0.0
        self._under = self._under + dt if level < 0.5 * threshold else 0.0
        if not self.fault and self._over >= s.pitot_fault_time - 1e-9:
            self.fault, self.status = True, f"inconsistent with the lift ({100 * self.statistic:+.0f} %)"
            self.detections += 1
        elif self.fault and self._under >= s.pitot_clear_time - 1e-9:
            self.fault, self.status = False, "ok"
        elif self.fault and self.status == "no data":
            self.status = f"inconsistent with the lift ({100 * self.statistic:+.0f} %)"
        return self.fault
