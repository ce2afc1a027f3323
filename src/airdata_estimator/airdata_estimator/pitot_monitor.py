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
per cent off on average is not a fault, a change is. The mean starts as the running mean of
the checked samples (weight 1/n over the first ``pitot_bias_tau`` seconds of them, then
first order), held within +-``pitot_fault_threshold`` while it does: a lift line up to that
far off when the monitor arms is the model's offset, a pitot farther off is a fault from
the start. (Before 2026-12-18 the mean started at 0 and reached the offset over
``pitot_bias_tau``: a lift line 16 % off at arming was a fault at once, for 13.5 s from 123 s
on the healthy realistic training flight seed 28.) The pitot is declared faulty when the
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

Slower than usual, the check is noisier: the estimator lifts with V_a-bar (eq. 22 and 24, the
steady wind only), so its alpha and lift line fit f_z with the gust-free airspeed, Va_lift is
about V_a-bar, and in a gust e is about the gust along body x over the airspeed (the statistic
and the estimate's (Va - V_a-bar) / V_a-bar, smoothed alike, correlate 0.79-0.93 on the
paper-scenario training flights): the same gust is a larger e at a lower airspeed. On 49
realistic flights (sysid, paper and straight, W6 up to 8; 2026-12-20) the statistic's RMS in
healthy flight was 0.044 below 14 m/s (mean 12.9), 0.033 at 17-20 m/s (18.1) and 0.033 above
23 m/s (23.9). So the statistic is multiplied by
min(1, V_a-bar / the flight's usual V_a-bar) ** ``pitot_fault_airspeed_power``, the usual
V_a-bar being the mean over the healthy checked samples so far. V_a-bar is the GNSS velocity
less the steady wind: not the pitot, which a drift takes down with it, and not Va_lift, which
the estimate's alpha moves as the drifting pitot pulls it (with Va_lift and the power 1,
paper-scenario drifts were found up to 5.9 s later). Never more than 1: faster flight is no
quieter. The power is 0.5, not the 0.84 the two RMS give: with 1, drifts in slow flight were
found up to 25 s later (seed 242: 11.9 -> 37.4 s). Until 2026-12-20 the statistic was not
scaled, and a healthy pitot was declared faulty in the sysid scenario's 12 m/s phase (seed
232: +0.185 against 0.164 at 337 s, 26 s) and on a straight flight into 8 m/s of wind (seed
301: from 218 s, 28 s; there the steady wind, not observable on one course, is 3-4 m/s off,
and V_a-bar with it) and in 10 m/s from 45 deg in W6 10 (seed 50: from 154 s, 57 s): all three
are gone, and 0 false ticks on the other 71 flights tried (the rest of the 49, 24 with random
winds, seeds 400-423). Cost: drifts in the sysid scenario's 12-13 m/s phases
are found 0-3.9 s later (10 flights, mean 1.7 s: 10.7-26.9 s after the start, now
13.0-28.7 s; the airspeed RMSE from the fault's start 1.045 -> 1.129 m/s on average), on the
paper scenario -0.2..+0.3 s (seeds 20-29); blocked pitots (20 flights) are found at the same
ticks. On 16 flights never chosen on (seeds 430-445, random winds, 8 with a drift): no false
lift fault with or without it; two slow-flight drifts found 5.8 and 5.0 s later (seeds 439,
445: airspeed 1.23 -> 1.56 and 1.54 -> 1.88 m/s RMSE during the fault), the other six 0-0.2 s.

The threshold is set by what e does in healthy flight: an alpha error of 0.5 deg moves
K C_L by about 15 % at cruise and Va_lift by 8 %; on realistic-sensor flights (seeds 1-4)
the statistic stayed within 0.12 of zero, hence 0.15.

An alpha error of its own (``pitot_fault_alpha_error``; 2026-12-25, in ``real``): that 8 % is
at the paper flights' lift line. Va_lift moves by 0.5 K C_Lalpha / K C_L per rad of alpha
error, and where the line is steep against the lift it carries (a flying wing at cruise, a
low K C_L; a slope learnt too high in turbulence) the same alpha error is a larger e. The
alpha is the steady-wind one, from the AHRS attitude and the steady wind: a slow pitch error
of the AHRS (realistic sensors: 0.5 deg, Gauss-Markov over 30 s) or, in a bank, a steady
crosswind error projected into body z moves it for tens of seconds, longer than the smoothing
and too fast for the long-term mean. So the threshold is at least that sensitivity (at the
checked samples' K C_L smoothed over ``pitot_fault_tau``, times the slow-flight scale) times
``pitot_fault_alpha_error``. The survey scenario's strong-wind flights showed it: seed 7
(9 m/s across the legs; K C_Lalpha 1.17 against 0.5) raised e to -0.19 in a turn, where the
sensitivity was 24 per rad; seed 9 (10 m/s, W6 8) to -0.165 on a leg, and flown again without
the AHRS pitch and roll errors (same seed, same turbulence) it raised none (seed 7 still did:
there it is the crosswind error in the turn). With 0.5 deg (the AHRS error's standard
deviation) seed 9's floor was 0.143 there and the fault stayed; ``real`` takes 0.75 deg (0.013
rad), 1.5 of those standard deviations. On the paper scenario's flights the sensitivity is
9-12 per rad, the floor 0.09-0.18 at 0.75 deg (5th-95th percentile), mostly below the fixed
0.15: their drifts and blocked pitots are found on the same ticks as before, as on 12 flights
never chosen on (config/real.yaml); one survey drift in 9 m/s is found later (19.4 -> 24.8 s).

Where the lift line itself is suspect, the check is too: while the estimator's steady wind is
farther from the circle fit than the fit's own error (air_data.py's cross-check; in 8-12 m/s
of wind the MHE's is 1.7-3.7 m/s off when the monitor arms), the lift coefficients were learnt
on a wrong airspeed, and the statistic reached 0.17-0.25 on healthy pitots (seeds 57, 61, 62,
false faults of 23-365 s, the threshold at its fixed 0.15). The fixed threshold
``pitot_fault_threshold`` is then ``cross_check_fault_factor`` times larger
(``lift_suspect``; in ``real`` "farther" from 1.5 times the fit's error on until within it,
``cross_check_suspect_factor``, and also while the lift line drifts in full within
``pitot_bias_tau`` of the pull toward the circle fit moving the estimate, air_data.py: the
pull makes the steady wind agree before the lift line is learnt again), and once the
suspicion ends the factor relaxes to 1 over
``pitot_bias_tau`` (first order): the lift line learnt on the wrong airspeed is learnt again
only as fast as the check's long-term mean follows it. (Until 2026-12-18 it fell to 1 at once,
and on 10-12 m/s flights of W6 = the wind speed a healthy pitot was declared faulty 1-68 s
after the suspicion ended: seed 57 at 164 and 213 s (-0.17 against 0.15; 675 ticks in all),
seeds 94 and 97, never chosen on, at 193 and 233 s (+0.26 against 0.23, +0.30 against 0.20;
324 and 119 ticks); none since. Seed 50, suspect throughout, still is, from 154 s: +0.38
against 0.30. Cost: drifts found 0.6 s later on the training flights on average, up to 3.5 s
where the suspicion ended shortly before.) The spread-based threshold is not scaled: where the
check is already noisy it is large already, and doubling it as well hid a drift in 10 m/s of
wind completely (seed 73: not detected, the airspeed followed the reading down to 4 m/s and
the estimator diverged, 26 resets).

The check needs learnt lift coefficients: it runs only from ``pitot_monitor_start`` seconds
after the first valid estimate on, while the estimate is valid,
K C_Lalpha is positive with a relative standard deviation below 25 %, and the wing carries
at least 0.2 g (-f_z > 2 m/s^2); otherwise it keeps its last decision ("not checkable").
While the pitot is declared faulty, the estimator runs without it, so the previous estimate's
lift coefficients and alpha stay those learnt with a healthy pitot.

A blocked pitot passes the lift check: it freezes near the airspeed of the moment, and the
estimator's alpha takes up the difference until the airspeed has moved well away (on the
realistic flights it never failed the check). What gives it away is that the reading stops
moving with the air: :class:`FrozenCheck` compares, over the last ``pitot_frozen_window``
seconds, the slow variation of the reading (its 1-s means' standard deviation, less the
part its own white noise explains) with that of the body-z acceleration
(:func:`body_z_acceleration`: f_z less what the attitude and the pitch rate explain), which
gusts move whatever the pitot does. (Until 2026-12-18 f_z less only the steady turn's load
factor: pull-ups and the start of turns moved it too, with the airspeed held, and a healthy
reading looked frozen against them: the lowest healthy ratio on 28 flights never chosen on
was 0.056 with the 20-s window, 0.030 with 14 s, at 42-61 s into the flight, where the
autopilot levels off; with the pitch rate taken out, 0.094 with 16 s.) Where it
moves (that slow standard deviation at least ``pitot_frozen_min_motion``) and the reading
does not (the ratio below ``pitot_frozen_ratio`` for ``pitot_frozen_time`` seconds), the
pitot is declared faulty ("frozen"), unless the reading explains the GNSS velocity along
body x (:func:`kinematic_misfit` below ``pitot_frozen_min_misfit``: with some scale, offset and
steady wind fitted over the same window, what the reading leaves of it moves less than that).
Manoeuvres flown at a held airspeed move the body-z acceleration too: the sysid scenario's
elevator doublets by 0.18-0.25 m/s^2 in calm air, where a healthy reading looked frozen on
every flight until 2026-12-19 (seeds 222-227, 2-4 false detections each); there the reading
explains the ground velocity to 0.049 m/s or better, and a frozen one cannot once the
airspeed moves (in W6 = 6 the blocked readings of seeds 20-29 left 0.057-0.8 m/s). A frozen
reading that explains it in calm air is right: the airspeed has not moved. Once the ratio is back above
CLEAR_FACTOR (5) times ``pitot_frozen_ratio`` while the air moves, for ``pitot_clear_time``
seconds, the pitot is healthy again. In calm air nothing moves the aircraft and the check keeps
its last decision: a frozen reading cannot be told from a steady airspeed there. It uses no
estimate, so it runs from the first full window on.

Inconsistent with the ground velocity (:class:`InnovationCheck`, ``pitot_innovation_sigmas``;
2026-12-20): the lift check needs a learnt lift line, and on a straight flight in calm air
there is none: nothing moves alpha, K C_Lalpha stays near its prior (0) and the check never
arms. A reading that drifts there is taken up by the estimator as turbulence along body x (in
the pitot row of eq. 24 a falling reading with an unchanged ground velocity is a gust), many
times the turbulence the Dryden model allows: on seed 463 (straight, 1 m/s of wind, W6 0.5,
never chosen on) 16 sigma_u within 10 s, until the divergence check reset the estimator, five
times, and the drift was found 42.7 s after it showed. The check is the test ratio of an
innovation check (as PX4's airspeed validator does with its EKF's airspeed innovation): the
previous estimate's turbulence along body x, |x_bx|, over the larger of the Dryden sigma_u
at the altitude and the RMS of x_bx in healthy flight (as of SPREAD_DELAY s before, like the
lift check's spread; learnt from the first valid estimate on, a running mean over the first
``pitot_bias_tau`` s of it and first order after: turbulence stronger than the settings' W6
says, as on ALFA, where x_bx is 0.83 m/s RMS against a sigma_u of 0.29, is not a fault).
Above ``pitot_innovation_sigmas`` for ``pitot_fault_time`` s the pitot is declared faulty.
Withheld, the estimate no longer sees the reading, so the ratio is then taken of the
reading's own discrepancy, D = gamma u_r^m - (u^b - x_b . v_s) (the turbulence along body x the
reading implies, with the estimate's gamma and steady wind; smoothed over ``pitot_fault_tau``),
and below half the threshold for ``pitot_clear_time`` s the pitot is healthy again. It runs
where the lift check does (armed ``pitot_monitor_start`` s after the first valid estimate,
while the estimate is valid). In turbulence it is the weaker check (a drift of 2 m/s in W6 = 6
is 2 sigma_u): it is for calm air, where the lift check may not arm.
"""
from __future__ import annotations

import collections
import math

import numpy as np

from .samples import Estimate, Sample, rotation_nb, slow_std
from .settings import Settings

MIN_LOAD = 2.0  # m/s^2: below this |f_z| the lift says little about the airspeed
SPREAD_DELAY = 30.0  # s: the threshold follows the statistic's spread of this long ago
G = 9.81  # m/s^2
# FrozenCheck clears where its ratio is this many times pitot_frozen_ratio: a frozen reading's
# ratio is its white noise's sampling error, up to 0.09-0.15 at the 99th percentile on the
# training flights (at 3 times, seed 20's blocked pitot was cleared once for 52 s), a healthy
# one's 0.5 at the median
CLEAR_FACTOR = 5.0


def body_z_acceleration(sample: Sample, u_body: float | None = None) -> float:
    """f_z + g cos(theta) cos(phi) + q u^b, m/s^2: the body-z acceleration w-dot - p v (FRD:
    w-dot = f_z + g cos(theta) cos(phi) + q u - p v), i.e. the specific force less what the
    attitude and the pitch rate explain. A steady turn (q u = g sin(phi) tan(phi)) or a pull-up
    leaves it near zero, the air's push (a gust changing alpha and the lift) does not. u^b is
    the GNSS velocity along body x (the ground's, not the air's: the wind changes the small
    q u term by a third at most here; the pitot, whose health is in question, is not used);
    ``u_body`` (m/s), if the caller has it already, else computed from the sample."""
    roll, pitch, yaw = sample.euler
    if u_body is None:
        u_body = float(rotation_nb(roll, pitch, yaw)[0] @ np.asarray(sample.v_ned, float))
    return sample.fz + G * math.cos(pitch) * math.cos(roll) + sample.q * u_body


def kinematic_misfit(pitot: np.ndarray, axis: np.ndarray, n_mean: int) -> float:
    """How much of the ground velocity along body x the reading leaves unexplained, m/s: the
    slow standard deviation (``slow_std``) of the least-squares residual of
    u^b = a u_r^m + b + w_n x_n + w_e x_e over the window, i.e. with any scale and offset of
    the reading and any steady horizontal wind (x_n, x_e: body x's north and east components).
    ``pitot`` (n,) readings, m/s; ``axis`` (n, 3) rows (u^b over ground m/s, x_n, x_e)."""
    design = np.column_stack([pitot, np.ones(len(pitot)), axis[:, 1], axis[:, 2]])
    coef, *_ = np.linalg.lstsq(design, axis[:, 0], rcond=None)
    return slow_std(axis[:, 0] - design @ coef, n_mean)


class Hold:
    """A yes/no decision with hold times (each check's "declared faulty after ... for T1 s,
    healthy again after ... for T2 s"): ``update`` flips ``on`` once the condition for the
    change (``declare`` while off, ``clear`` while on) has held on every tick for its time.
    The two conditions of each check exclude each other (a level above the threshold, below
    half of it), so one run does for both: at a flip the other condition's run is empty."""

    def __init__(self, dt: float):
        self.dt = dt
        self.on = False
        self._run = 0.0  # s the condition for the change has held

    def update(self, declare: bool, clear: bool, declare_time: float, clear_time: float) -> bool:
        """One tick; returns the decision."""
        change, hold = (clear, clear_time) if self.on else (declare, declare_time)
        self._run = self._run + self.dt if change else 0.0
        if self._run >= hold - 1e-9:
            self.on, self._run = not self.on, 0.0
        return self.on

    def set(self, on: bool) -> None:
        """The decision made at once (no data, or data back that cannot be checked)."""
        self.on, self._run = on, 0.0

    def break_run(self) -> None:
        """A tick that cannot be judged: the decision stays, the run starts again."""
        self._run = 0.0


class FrozenCheck:
    """Does the pitot reading still move with the air (module docstring)? ``add`` per sample;
    ``ratio`` (the reading's slow standard deviation over the body-z acceleration's, m/s per
    m/s^2), ``moving`` (the air moves the aircraft enough to judge), ``misfit``
    (:func:`kinematic_misfit`, m/s) and ``explained`` (it is below ``pitot_frozen_min_misfit``)
    are recomputed once a second from a full window."""

    def __init__(self, settings: Settings):
        n = max(2, int(round(settings.pitot_frozen_window * settings.rate)))
        self.n_mean = max(1, int(round(settings.rate)))
        self.min_motion = settings.pitot_frozen_min_motion
        self.min_misfit = settings.pitot_frozen_min_misfit
        self._pitot: collections.deque = collections.deque(maxlen=n)
        self._accel: collections.deque = collections.deque(maxlen=n)  # body_z_acceleration, m/s^2
        self._axis: collections.deque = collections.deque(maxlen=n)  # (u^b over ground, x_n, x_e)
        self._since = 0  # samples since the last computation
        self.ratio = math.nan
        self.moving = False
        self.misfit = math.nan  # kinematic_misfit of the window, m/s
        self.explained = False  # the reading explains the ground velocity (misfit below min_misfit)

    def add(self, sample: Sample) -> None:
        """One sample (a missing reading, or one without a finite acceleration, is not added:
        the window bridges it)."""
        x_body = rotation_nb(*sample.euler)[0]  # body x in NED
        u_body = float(x_body @ np.asarray(sample.v_ned, float))  # GNSS velocity along it, m/s
        accel = body_z_acceleration(sample, u_body)
        if not (math.isfinite(sample.pitot) and math.isfinite(accel)):
            return
        self._pitot.append(sample.pitot)
        self._accel.append(accel)
        self._axis.append((u_body, x_body[0], x_body[1]))
        self._since += 1
        if len(self._pitot) == self._pitot.maxlen and self._since >= self.n_mean:
            self._since = 0
            motion = slow_std(np.array(self._accel), self.n_mean)
            self.moving = motion >= self.min_motion
            pitot = np.array(self._pitot)
            self.ratio = slow_std(pitot, self.n_mean) / max(motion, 1e-9)
            self.misfit = kinematic_misfit(pitot, np.array(self._axis), self.n_mean)
            self.explained = self.misfit < self.min_misfit


class InnovationCheck:
    """Does the reading agree with the ground velocity (module docstring, "Inconsistent with
    the ground velocity")? ``update`` once per tick; ``ratio`` is the newest test ratio (|x_bx|
    while the estimate used the reading, |D| while it was withheld, over sigma_eff; NaN where
    not checked), ``fault`` the decision."""

    def __init__(self, settings: Settings):
        self.s = settings
        self._hold = Hold(settings.dt)
        self.ratio = math.nan
        self._discrepancy = math.nan  # D smoothed over pitot_fault_tau, m/s
        self._ms = 0.0  # mean square of x_bx in healthy flight (a running mean, then first order), (m/s)^2
        self._n_ms = 0  # samples in it
        delay = max(1, int(round(SPREAD_DELAY * settings.rate)))
        self._ms_past: collections.deque = collections.deque([0.0], maxlen=delay)  # ... SPREAD_DELAY s ago

    @property
    def fault(self) -> bool:
        """The decision."""
        return self._hold.on

    def update(self, sample: Sample, last: Estimate, sigma_u: float, withheld: bool, armed: bool) -> bool:
        """One tick: ``last`` the previous tick's (valid) estimate, ``sigma_u`` (m/s) the Dryden
        intensity along body x it was made with, ``withheld`` whether it ran without the
        reading, ``armed`` whether to decide yet (before, the RMS is learnt and the decision
        stays). Returns the decision."""
        s, dt = self.s, self.s.dt
        x_body = rotation_nb(*sample.euler)[0]
        x_bx = float(x_body @ np.asarray(last.x, float))  # the estimate's turbulence along body x, m/s
        u_body = float(x_body @ np.asarray(sample.v_ned, float))
        d = float(last.p[5]) * sample.pitot - (u_body - float(x_body @ np.asarray(last.p[0:3], float)))
        a = dt / max(s.pitot_fault_tau, dt)
        self._discrepancy = d if not math.isfinite(self._discrepancy) else self._discrepancy + a * (d - self._discrepancy)
        sigma = max(sigma_u, math.sqrt(self._ms_past[0]))
        threshold = s.pitot_innovation_sigmas
        value = abs(self._discrepancy if withheld else x_bx)
        self.ratio = value / sigma if sigma > 0.0 else (math.inf if value > 0.0 else 0.0)
        if not withheld and (self.ratio < threshold or not armed):  # its own spread in healthy flight
            self._n_ms += 1
            self._ms += (x_bx ** 2 - self._ms) * max(1.0 / self._n_ms, dt / max(s.pitot_bias_tau, dt))
        self._ms_past.append(self._ms)
        if not armed:
            self.skip()
            return self.fault
        return self._hold.update(self.ratio > threshold, self.ratio < 0.5 * threshold,
                                 s.pitot_fault_time, s.pitot_clear_time)

    def skip(self) -> None:
        """A tick that cannot be checked: the decision stays, its run breaks."""
        self.ratio = math.nan
        self._hold.break_run()


class PitotMonitor:
    def __init__(self, settings: Settings):
        self.s = settings
        self.fault = False  # the pitot must not be used: no data, inconsistent with the lift, or frozen
        self.status = "ok"
        self._frozen = Hold(settings.dt)  # FrozenCheck's decision
        self._frozen_check = FrozenCheck(settings) if settings.pitot_frozen_ratio > 0.0 else None
        self._innovation = InnovationCheck(settings) if settings.pitot_innovation_sigmas > 0.0 else None
        self._lift = Hold(settings.dt)  # the lift check's (and no data's) decision
        self._lift_status = "ok"
        self.statistic = math.nan  # smoothed e minus its long-term mean, NaN while not checkable
        self._smooth = math.nan  # smoothed e
        self._mean = 0.0  # its long-term mean (0 until a healthy sample is checked)
        self._n_mean = 0  # healthy checked samples in it
        self._va_bar = math.nan  # m/s, V_a-bar (eq. 22) of the newest checked sample
        self._va_usual = 0.0  # m/s, the mean V_a-bar of the healthy checked samples
        self._cl = math.nan  # K*C_L of the newest checked sample (the line at its alpha_wind)
        self._cl_smooth = math.nan  # ... smoothed over pitot_fault_tau, as e is
        self._kclalpha = 0.0  # K*C_Lalpha of the newest checked sample
        self._fz: collections.deque = collections.deque(maxlen=max(1, int(round(settings.rate))))
        self._spread2 = 0.0  # mean square of the statistic while healthy (over pitot_bias_tau)
        # ... as it was SPREAD_DELAY s ago: what sets the threshold (a fault's own growth must not)
        delay = max(1, int(round(SPREAD_DELAY * settings.rate)))
        self._spread2_past: collections.deque = collections.deque([0.0], maxlen=delay)
        self.detections = 0
        self._t_valid: float | None = None  # time of the first valid estimate
        # set by AirDataEstimator while its cross-check finds the steady wind off (air_data.py):
        # the lift line was then learnt on a wrong airspeed, and the threshold is
        # cross_check_fault_factor times larger, relaxing to 1 over pitot_bias_tau afterwards
        self.lift_suspect = False
        self._suspect_factor = 1.0

    @property
    def frozen(self) -> bool:
        """FrozenCheck's decision (module docstring)."""
        return self._frozen.on

    @property
    def frozen_ratio(self) -> float:
        """FrozenCheck's ratio, (m/s) per (m/s^2); NaN while off or before its first full window."""
        return math.nan if self._frozen_check is None else self._frozen_check.ratio

    @property
    def threshold(self) -> float:
        """pitot_fault_threshold, or pitot_fault_sigmas times the statistic's RMS in healthy
        flight, or ``alpha_error_floor``, whichever is largest; while ``lift_suspect`` the first
        is cross_check_fault_factor times larger, and relaxes back over pitot_bias_tau after it
        (the second is the check's measured noise and stays)."""
        factor = self.s.cross_check_fault_factor if self.lift_suspect else self._suspect_factor
        spread = self.s.pitot_fault_sigmas * math.sqrt(self._spread2_past[0])
        return max(self.s.pitot_fault_threshold * factor, spread, self.alpha_error_floor)

    @property
    def alpha_error_floor(self) -> float:
        """What an alpha error of pitot_fault_alpha_error (rad) makes of the statistic with the
        lift line checked against: 0.5 K*C_Lalpha / K*C_L (per rad; K*C_L at the smoothed
        operating point of the checked samples) times it, times the slow-flight scale (module
        docstring, "An alpha error of its own"); 0 while off or before the first check."""
        if not (self.s.pitot_fault_alpha_error > 0.0 and math.isfinite(self._cl_smooth)):
            return 0.0
        return 0.5 * self._kclalpha / self._cl_smooth * self.s.pitot_fault_alpha_error * self.slow_flight_scale

    def _relax_suspect_factor(self) -> None:
        """One tick of the suspect factor: cross_check_fault_factor while ``lift_suspect``,
        then 1 + (factor - 1) exp(-t / pitot_bias_tau) t seconds after it (module docstring)."""
        s = self.s
        if self.lift_suspect:
            self._suspect_factor = s.cross_check_fault_factor
        else:
            self._suspect_factor = 1.0 + (self._suspect_factor - 1.0) * math.exp(-s.dt / max(s.pitot_bias_tau, s.dt))

    def consistency(self, sample: Sample, last: Estimate | None) -> float:
        """e = Va_pitot / Va_lift - 1 at this sample, or NaN where it cannot be checked."""
        if not (self._armed(last) and math.isfinite(sample.pitot)):
            return math.nan
        k0, ka, gamma = (float(v) for v in last.p[3:6])
        ka_std = float(last.p_std[4])
        fz = float(np.mean(self._fz))
        cl = k0 + ka * last.alpha_wind
        if not (ka > 0.0 and ka_std < 0.25 * ka and cl > 1e-3 and -fz > MIN_LOAD):
            return math.nan
        self._cl, self._kclalpha = cl, ka  # the operating point, for alpha_error_floor
        va_pitot = gamma * sample.pitot / max(math.cos(last.alpha_wind) * math.cos(last.beta), 0.5)
        va_lift = math.sqrt(-fz / cl)
        # eq. 22's V_a-bar: GNSS less the steady wind, the airspeed without the gust or the pitot
        self._va_bar = float(np.linalg.norm(np.asarray(sample.v_ned, float) - np.asarray(last.p[0:3], float)))
        return va_pitot / va_lift - 1.0

    def _armed(self, last: Estimate | None) -> bool:
        """The estimate is valid, and it has been for pitot_monitor_start s since the first valid one."""
        if last is None or not last.valid:
            return False
        if self._t_valid is None:
            self._t_valid = last.t
        return last.t >= self._t_valid + self.s.pitot_monitor_start - 1e-9

    @property
    def innovation_ratio(self) -> float:
        """InnovationCheck's test ratio at the newest tick; NaN while off or not checked."""
        return math.nan if self._innovation is None else self._innovation.ratio

    @property
    def slow_flight_scale(self) -> float:
        """min(1, V_a-bar / the flight's usual V_a-bar) ** pitot_fault_airspeed_power at the newest
        checked sample: what the statistic is multiplied by (module docstring, "Slower than
        usual"); 1 before the first healthy check."""
        if not self._va_usual > 0.0:
            return 1.0
        return min(1.0, self._va_bar / self._va_usual) ** self.s.pitot_fault_airspeed_power

    def _update_frozen(self, sample: Sample) -> None:
        """FrozenCheck's decision, with its hold times (module docstring)."""
        check, s = self._frozen_check, self.s
        if check is None:
            return
        check.add(sample)
        if not check.moving:  # calm air (or no full window yet): the decision stays
            self._frozen.break_run()
            return
        self._frozen.update(check.ratio < s.pitot_frozen_ratio and not check.explained,  # frozen-looking
                            check.ratio >= CLEAR_FACTOR * s.pitot_frozen_ratio,  # moving with the air again
                            s.pitot_frozen_time, s.pitot_clear_time)

    def update(self, sample: Sample, last: Estimate | None, sigma_u: float = math.nan) -> bool:
        """True if the pitot reading of ``sample`` must not be used. ``sigma_u`` (m/s): the
        Dryden intensity along body x ``last`` was made with (model.turbulence_intensity with
        the settings' W6), for the innovation check (NaN: not checked)."""
        was = self.fault
        self._relax_suspect_factor()
        self._update_frozen(sample)
        lift = self._update_lift(sample, last)
        innovation = self._update_innovation(sample, last, sigma_u, withheld=was)
        self.fault = lift or self.frozen or innovation
        if lift:
            self.status = self._lift_status
        elif self.frozen:
            self.status = f"frozen (no response to the air: {self.frozen_ratio:.3f} m/s per m/s^2)"
        elif innovation:
            self.status = f"inconsistent with the ground velocity ({self.innovation_ratio:.1f} sigma)"
        else:
            self.status = self._lift_status
        self.detections += self.fault and not was
        return self.fault

    def _update_innovation(self, sample: Sample, last: Estimate | None, sigma_u: float, withheld: bool) -> bool:
        """InnovationCheck's decision; False while off (module docstring)."""
        check = self._innovation
        if check is None:
            return False
        if not (last is not None and last.valid and math.isfinite(sample.pitot) and math.isfinite(sigma_u)):
            check.skip()
            return check.fault
        return check.update(sample, last, sigma_u, withheld, self._armed(last))

    def _update_lift(self, sample: Sample, last: Estimate | None) -> bool:
        """The lift check's and no data's decision (module docstring)."""
        s, dt = self.s, self.s.dt
        self._fz.append(sample.fz)
        if not math.isfinite(sample.pitot):
            self._lift.set(True)
            self._lift_status, self.statistic = "no data", math.nan
            return True
        e = self.consistency(sample, last)
        if not math.isfinite(e):
            if self._lift_status == "no data":  # data is back and cannot be checked: use it
                self._lift.set(False)
                self._lift_status = "ok"
            self.statistic = math.nan
            self._lift.break_run()  # an unchecked sample breaks a run; the smoothing holds
            return self._lift.on
        a = dt / max(s.pitot_fault_tau, dt)
        self._smooth = e if not math.isfinite(self._smooth) else self._smooth + a * (e - self._smooth)
        # the operating point of alpha_error_floor, smoothed alike
        self._cl_smooth = (self._cl if not math.isfinite(self._cl_smooth)
                           else self._cl_smooth + a * (self._cl - self._cl_smooth))
        if not self.fault:  # the long-term mean: a running mean first, then first order (docstring)
            self._n_mean += 1
            self._mean += (e - self._mean) * max(1.0 / self._n_mean, dt / max(s.pitot_bias_tau, dt))
            if self._n_mean * dt < s.pitot_bias_tau:  # still the running mean: held within the threshold
                self._mean = float(np.clip(self._mean, -s.pitot_fault_threshold, s.pitot_fault_threshold))
            self._va_usual += (self._va_bar - self._va_usual) / self._n_mean  # the mean V_a-bar of the same
        self.statistic = (self._smooth - self._mean) * self.slow_flight_scale
        level = abs(self.statistic)
        threshold = self.threshold
        if not self.fault and level < threshold:  # its own spread in healthy flight
            self._spread2 += dt / max(s.pitot_bias_tau, dt) * (self.statistic ** 2 - self._spread2)
        self._spread2_past.append(self._spread2)
        was = self._lift.on
        fault = self._lift.update(level > threshold, level < 0.5 * threshold, s.pitot_fault_time, s.pitot_clear_time)
        if fault and (not was or self._lift_status == "no data"):
            self._lift_status = f"inconsistent with the lift ({100 * self.statistic:+.0f} %)"
        elif was and not fault:
            self._lift_status = "ok"
        return fault
