"""Typed estimator settings (dataclasses) and their YAML files.

``load_settings("paper")`` reads ``airdata_estimator/config/paper.yaml`` (the seed's
tuning, section IV-B/C); a path reads any file of the same shape. Unknown or missing keys
are a :class:`SettingsError` naming the key. Vectors are in the model's order:
x = (u_t, v_t, w_t); p = (u_s, v_s, w_s, K*C_L0, K*C_Lalpha, gamma); input noise on
(u^b, v^b, w^b, u_r^m); measurements (f_z, u^b).
"""
from __future__ import annotations

import dataclasses
import math
import pathlib
import typing

import yaml

CONFIG_DIR = pathlib.Path(__file__).resolve().parent / "config"


class SettingsError(ValueError):
    user_error = True


SOLVER_NAMES = ("ipopt", "fast", "rti")
W6_MODES = ("auto", "measured", "capped")  # Settings.turbulence_w6 other than a number


@dataclasses.dataclass(frozen=True)
class Settings:
    rate: float  # Hz, estimator rate (samples per second)
    window: int  # L: intervals in the horizon; L + 1 samples (seed eq. 25)
    collocation_degree: int  # d (seed IV-B: 5), Legendre roots
    arrival_weight: float  # c, the arrival-cost tuning factor (seed V-A: best c = L = 20)
    x0: tuple[float, ...]  # (3) initial turbulent wind (eq. 54)
    p0: tuple[float, ...]  # (6) initial parameters (eq. 54)
    P0: tuple[float, ...]  # (9) diagonal of the initial arrival covariance (eq. 55)
    Q: tuple[float, ...]  # (9) diagonal of the process noise covariance, times dT (eq. 56)
    R_normal: tuple[float, ...]  # (2) measurement covariance (eq. 57)
    R_maneuver: tuple[float, ...]  # (2) ... when |q| >= q_threshold in the window (eq. 58)
    q_threshold: float  # rad/s
    W: tuple[float, ...]  # (7) process noise (3) and input noise (4) weights (eq. 59)
    p_min: tuple[float, ...]  # (6) lower bounds (eq. 53; -inf for winds)
    p_max: tuple[float, ...]  # (6)
    kappa: float  # unscented transform (eq. 34; the paper: -21)
    # Excitation-scheduled c (ours; seed III: "c is an additional tuning factor used to
    # increase the weight on past data in periods of low excitation"): c moves
    # geometrically from arrival_weight (no excitation) to arrival_weight_excited (full
    # excitation). Excitation: the heading change over the window divided by
    # excitation_yaw_range, clipped to 0..1 (turns make the wind and the lift observable).
    # None: a constant c = arrival_weight, as the paper.
    arrival_weight_excited: float | None = None
    excitation_yaw_range: float = 0.1745  # rad (10 deg)
    # The lift line's own excitation (ours, 2026-12-19; 0: off): a turn excites the wind but
    # not the lift, and in calm air a steady turn holds alpha constant, so with the turn's
    # c = 1 K*C_L0 and K*C_Lalpha slid along the line of the mean lift, K*C_Lalpha toward 0.
    # Excitation: the window's f_z slow standard deviation (0.5-s means, its white noise
    # removed) over lift_excitation_fz, clipped to 0..1; the arrival weight along the
    # direction that keeps the mean lift (only that one) is arrival_weight_at of the smaller
    # of it and the heading's excitation (mhe.py, MHE._lift_weighting; real.yaml: why 0.5).
    lift_excitation_fz: float = 0.0  # m/s^2
    # W6, the wind speed 6 m above ground that sets the turbulence intensity (eq. 11-12):
    # a number (m/s), or "auto": the horizontal steady-wind speed of the current estimate,
    # floored at turbulence_w6_min (the paper used the simulator's value, 6 m/s), or
    # "measured": from the estimate's own vertical turbulence (turbulence_meter.MeasuredW6:
    # eq. 12 inverted, W6 = 10 RMS(w_t) over turbulence_w6_tau s), starting from "auto"'s value
    # at the first valid estimate, floored at turbulence_w6_min. An option, in no preset
    # (2026-12-19): on realistic flights in 10-11 m/s of wind with W6 2-5 the airspeed is
    # 0.12-0.19 m/s RMSE against auto's 0.35-0.61, on W6 = 6 flights it is no better, and on the
    # sysid scenario in W6 4-6.6 it gave false lift-check faults on 4 of 9 flights (auto: 1; 1 of 18
    # against 0 since the slow-flight scaling, pitot_fault_airspeed_power);
    # the notes, "A measured W6".
    # Or "capped" (shipped in `real` since 2026-12-22): "auto"'s value, but at most
    # turbulence_w6_margin times the measured one (W6 = 10 RMS(w_t), a plain mean over the first
    # turbulence_w6_tau s of valid estimates, first order over tau after; "auto" alone until
    # then). The measurement only lowers W6, where the air is clearly calmer than the wind says:
    # in a 10.5-m/s wind with W6 2.3 and realistic sensors, "auto" left gamma 3.5 % high and the
    # airspeed 0.63 m/s RMSE, the true W6 0.12 m/s. The margin keeps the measurement from
    # talking itself down: a W6 assumed too low shrinks the estimated w_t, which would lower it
    # again ("measured" from a start at the floor: seed 701, W6 7.9, measured 0.4-1.0, alpha
    # 5.3 deg RMSE against auto's 0.42). The notes, "Turbulence lighter than the wind".
    turbulence_w6: str = "auto"
    turbulence_w6_min: float = 1.0  # m/s
    turbulence_w6_tau: float = 60.0  # s
    turbulence_w6_margin: float = 1.5  # "capped": W6 at most this times the measured one
    arrival_mean: str = "predicted"  # "predicted" (eq. 39-40) or "updated" (standard UKF)
    # How the NLP of each tick is solved (mhe.py, SOLVERS): "ipopt" = the paper's
    # formulation (collocation states as variables, exact Hessian) solved by IPOPT to
    # convergence; "fast" = the same NLP with the collocation states eliminated exactly and
    # a Gauss-Newton Hessian, SQP with the HPIPM QP solver to convergence (the same solution);
    # "rti" = ``rti_iterations`` of those SQP steps per tick (1: real-time iteration).
    solver: str = "ipopt"
    # A known pitch-rate lift term in eq. 1 (ours; the seed's eq. 1 neglects it):
    # f_z = -K Va_bar^2 (C_L0 + C_Lalpha alpha) - k_q Va q with k_q = K C_Lq c / 2
    # (dimensionless), e.g. as ``airdata discrepancy --model estimator`` finds it. 0: eq. 1 as printed.
    lift_pitch_rate: float = 0.0
    # GNSS velocity latency, s: the receiver reports the velocity of this long ago (a datasheet
    # or autopilot parameter: ArduPilot GPS_DELAY_MS, PX4 EKF2_GPS_DELAY; or measured from a
    # logged flight, gnss_latency.py, which ``airdata estimate`` prints). The flight-log
    # reader and the node pair each sample with the velocity reported this much later.
    gnss_velocity_latency: float = 0.0
    # The vertical velocity's own latency, s, where it comes from another source than the
    # horizontal (ArduPilot through mavros: the raw GNSS message has no vertical velocity and
    # a log takes the autopilot's fused one; ALFA's kinematics put it at 0.00 s against the
    # horizontal's 0.14, README "GNSS latency"); None: gnss_velocity_latency for all three.
    gnss_vertical_velocity_latency: float | None = None
    # Divergence (air_data.py): the normalised squared residual of the newest sample, smoothed
    # over a window, above divergence_threshold for divergence_time (s) resets the estimator
    # to its prior. 0: off.
    divergence_threshold: float = 100.0
    divergence_time: float = 5.0
    # Robust f_z (ours; samples.fz_gate): residuals beyond fz_huber_k standard deviations of f_z
    # are weighted as by a Huber loss (0: off, plain least squares as the paper).
    fz_huber_k: float = 0.0
    # Zero-mean turbulence (ours; mhe.MHE._correct_from_turbulence_mean), s: a lasting mean of
    # the turbulence estimate along body x is moved into gamma with this time constant.
    # 0: off (the paper's estimator).
    turbulence_mean_tau: float = 0.0
    # The pitot's log-Jacobian (ours; mhe_nlp._pitot_jacobian), kappa in [0, 1]: -2 kappa log(gamma)
    # per pitot sample in the window's cost, the term eq. 25 leaves out with the reading an input;
    # without it a free gamma is biased low in turbulence. 0: off (the paper's cost).
    gamma_jacobian_weight: float = 0.0
    # ... or, if true, kappa per pitot sample from that formula (mhe_nlp._jacobian_fraction: the
    # window's altitude, airspeed and W6, R u^b, W u_r^m, the arrival gamma) in place of the
    # fixed gamma_jacobian_weight: stronger turbulence, larger kappa.
    gamma_jacobian_auto: bool = False
    # Outputs (air_data.py). The stall angle of the stall margin, rad: the default is the X8's
    # stall blending angle alpha0 = 0.267 rad (pyfly, ../shared/notes/x8-parameters.md).
    stall_alpha: float = 0.267
    # AHRS error standard deviations (roll and pitch, yaw), rad: not in the estimation model
    # (eq. 15 takes the attitude as exact); added to the outputs' standard deviations.
    attitude_std: tuple[float, ...] = (0.0, 0.0)
    # Relative standard deviation of the pitot scale that the estimate's covariance cannot
    # see (air_data.py): gamma trades with a pitot offset and with the mean body-x gust, which
    # the model does not have, so gamma's arrival variance (about 0.25 % on realistic flights)
    # falls far below its actual error (0.1-2.5 %). Added to the airspeed's (and so alpha_aero's)
    # standard deviation as Va * gamma_std_floor, and to gamma's as published (the estimate
    # CSV's gamma_std, AeroCoefficients.gamma_variance) as gamma * gamma_std_floor. 0: off.
    gamma_std_floor: float = 0.0
    # Standard deviation of alpha_aero that the covariance cannot see, rad (air_data.py): the
    # lift line's offset from the K*C_L0 / mean vertical gust trade (eq. 1 with f_z alone does
    # not separate them), which stays for a whole flight and differs from flight to flight.
    # Added in quadrature to alpha_aero's standard deviation (and the stall margin's). 0: off.
    alpha_aero_std_floor: float = 0.0
    # K*C_L0's standard deviation as published (the estimate CSV's kcl0_std, AeroCoefficients)
    # at least K*C_Lalpha times alpha_aero's (air_data.with_lift_line_floor: at a given f_z an
    # alpha error d is a K*C_L0 error K*C_Lalpha d). The arrival covariance alone held the lift
    # line each flight's f_z shows (evaluation.lift_line_fit) on 28 % of the ticks after 100 s
    # on realistic training flights. The estimate and the outputs unchanged.
    kcl0_std_from_alpha: bool = False
    # Relative standard deviation of K*C_Lalpha that the arrival covariance cannot see: its
    # per-flight error from the lift line the flight's own f_z shows (evaluation.lift_line_fit),
    # 8-25 % RMS on realistic 6 m/s flights, against the covariance's 2 %. Added to K*C_Lalpha's
    # variance as published (the estimate CSV's kclalpha_std, AeroCoefficients) as
    # (K*C_Lalpha kclalpha_std_floor)^2; the estimate and the outputs unchanged. 0: off.
    kclalpha_std_floor: float = 0.0
    # K*C_Lalpha's standard deviation from alpha's excitation (slope_excitation.py): where alpha
    # has varied over the flight by no more than its own stated error, the slope is not known.
    # Added to its variance as published: (S min(1, k r))^2, k this setting, r the rms of
    # alpha_wind's standard deviation over alpha_wind's standard deviation since the start, S
    # the larger of |K*C_Lalpha| and the slope of a line through the flight's operating point
    # with zero lift kclalpha_std_lift_angle (rad) below it. The estimate and the outputs
    # unchanged. 0: off.
    kclalpha_std_excitation: float = 0.0
    kclalpha_std_lift_angle: float = 0.05
    # Lasting gust (gust_mean.py), s: each output's standard deviation takes in quadrature the
    # mean over this time of what it owes to the estimated gust (the output minus the same with
    # the steady wind alone): a lasting gust, which the turbulence model does not have, is what
    # a wrong pitot scale (airspeed) or lift line (alpha) looks like inside a window. Also along
    # body x and z of the total wind's covariance, and in gamma's variance as published
    # (relative: the airspeed's offset over the airspeed; air_data.with_steady_wind_floor). The
    # estimate is unchanged (but see lift_drift_Q). 0: off.
    gust_mean_tau: float = 0.0
    # The lift line drifts where the lasting gust says it is off (gust_mean.lift_line_q): the
    # per-tick process noise of K*C_L0 and K*C_Lalpha (Q's 7th and 8th) moves from Q's toward
    # these as (d / lift_drift_alpha)^2, capped at 1, with d the lasting gust's alpha_aero
    # offset (rad). Needs gust_mean_tau > 0. (0, 0): off (Q's always).
    lift_drift_Q: tuple[float, ...] = (0.0, 0.0)
    lift_drift_alpha: float = 0.0349  # rad (2 deg, as alpha_valid_std)
    # Horizontal standard deviation of the steady wind that the covariance cannot see, m/s
    # (air_data.py): the long-period part of the gust and the mean AHRS heading error, which
    # the steady wind absorbs over the estimator's memory and which differ from flight to
    # flight. Added to the steady wind's north and east variances (the published
    # wind_steady covariance, the estimate CSV's wind_s_n_std and wind_s_e_std) and across the
    # flight path (body y) to the total wind's and beta's. 0: off.
    wind_s_std_floor: float = 0.0
    # Until the heading has swept this range since the start (or a reset), rad (0: off; ours,
    # 2026-12-19): flying one course, the pitot row of eq. 24 holds gamma times the reading
    # plus the steady wind along the course to the ground speed, and nothing tells the two
    # apart, so gamma and that wind are known no better than gamma's prior (P0's entry 9).
    # The covariance as used by every output (air_data.with_unswept_heading) takes gamma's
    # prior variance plus its distance from the prior squared along that ambiguity, times
    # 1 - the range swept / this, floored at 0.
    gamma_observable_heading: float = 0.0  # rad
    # ... and while it has not, the published estimate is moved along that ambiguity toward gamma
    # within this many of its prior standard deviations (P0) of its prior (p0), by the same
    # share (air_data.with_plausible_scale; 0: off). The estimator itself is not moved.
    gamma_plausible_sigmas: float = 0.0
    # ... and the steady wind across the course, seen by no row of eq. 24 on one course, is
    # known no better than this, m/s (a wind's prior; air_data.with_unswept_heading, by the
    # same share; 0: off).
    wind_unswept_std: float = 0.0
    # Cross-check of the steady wind (circle_fit.py, air_data.with_cross_check): a least-squares
    # wind-triangle fit over the last cross_check_span seconds (s; 0: off) once they hold a full
    # circle; where the estimate's steady wind is farther from it than cross_check_fit_error
    # (m/s, the fit's own horizontal error), the steady wind's covariance is widened by the
    # excess, and with it every output's standard deviation. The estimate itself is unchanged
    # (but see cross_check_pull_tau).
    cross_check_span: float = 0.0
    cross_check_fit_error: float = 1.0
    # ... and while it widens, the pitot monitor's fixed threshold (pitot_fault_threshold, not
    # the spread-based one) is this many times larger (pitot_monitor.py: the lift line was
    # learnt on a wrong airspeed), relaxing to 1 over pitot_bias_tau once it agrees. 1: off.
    cross_check_fault_factor: float = 1.0
    # ... with a hysteresis: the lift line becomes suspect where the steady wind is farther
    # from the fit than this many times cross_check_fit_error, and stays so until it is within
    # the fit's error (1: suspect exactly while the covariance widens). The pull moves only the
    # excess over the fit's error, so the distance settles just above it (1.09-1.12 m/s
    # against 1.0 on 6 m/s flights), where a suspicion meant for 1.7-4.4 m/s held the doubled
    # threshold for a fifth to a third of the flight and found pitot drifts 20 s late
    # (docs/realistic-sensors-notes.md, "Drifts found late ...").
    cross_check_suspect_factor: float = 1.0
    # ... and the estimate pulled toward the fit (circle_fit.pull_toward_fit), s (0: off, the
    # estimate unchanged): on each tick with a fit of the last second that is farther from the
    # estimate's steady wind than cross_check_fit_error, the estimator's steady wind moves
    # toward the fit's by dt / this of the excess, and gamma by the same fraction toward the
    # fit's scale (the two trade in straight flight: why the estimate is off).
    cross_check_pull_tau: float = 0.0
    beta_valid_std: float = 0.0349  # rad (2 deg): beta_valid falls above this standard deviation
    alpha_valid_std: float = 0.0349  # rad (2 deg): alpha_valid falls above alpha_aero's standard deviation
    # m/s: wind_valid falls when the total wind's horizontal standard deviation (its largest, in
    # any direction) exceeds this: mostly the lateral gust no sensor sees (air_data.py). 0.5 m/s
    # is the accuracy the realistic-sensors issue asks of the horizontal wind.
    wind_valid_std: float = 0.5
    # s: wind_valid also needs the horizontal total wind to beat "no wind" by its own statistics
    # (ours, 2026-12-25; above_noise.py, as wind_d_valid): |wind_h|'s mean square over this time
    # above twice its mean variance (the trace of its horizontal covariance), both over the ticks
    # whose standard deviation is within wind_valid_std, not before this much of them since the
    # start or a reset. In still air the estimate is noise around
    # zero and loses to "no wind" while its standard deviation is small. 0: that test off.
    wind_valid_tau: float = 60.0
    # m/s: airspeed_valid falls when the airspeed's standard deviation exceeds this (ours,
    # 2026-12-19): mostly where one course leaves gamma unknown (gamma_observable_heading).
    # 1.5 m/s is what the realistic-sensors issue asks of the airspeed during a pitot fault.
    airspeed_valid_std: float = 1.5
    # s: wind_d_valid (the vertical wind; ours, 2026-12-22) is up where the estimate is valid,
    # the pitot healthy, and the vertical wind's mean square over this time exceeds twice its
    # mean variance (above_noise.py: then it beats "no vertical wind"), not before this much of
    # healthy flight since the start or a reset. 0: that test off (valid and healthy only).
    wind_d_valid_tau: float = 60.0
    # Pitot monitor (pitot_monitor.py): e = Va_pitot / Va_lift - 1 smoothed over tau (s), minus its
    # long-term mean (over bias_tau, s; the running mean of the checks until it has bias_tau s of
    # them, held within +-threshold): above the threshold for fault_time (s) declares a fault,
    # below half of it for clear_time (s) clears it.
    # The monitor arms pitot_monitor_start (s) after the first valid estimate: the lift
    # coefficients it checks against must have been learnt first (their covariance alone is
    # too confident to tell when: the paper's Q lets them move very little).
    pitot_monitor_start: float = 120.0
    pitot_fault_threshold: float = 0.15
    pitot_fault_tau: float = 2.0
    pitot_bias_tau: float = 60.0
    pitot_fault_time: float = 1.0
    # The threshold is at least this many times the statistic's own RMS in healthy flight
    # (first order over bias_tau, fed only by values below the threshold, taken 30 s late),
    # so that where the lift check is noisier than on the flights that set 0.15 (10-12 m/s
    # wind: RMS 0.053-0.058 against 0.026-0.036) it is not a false alarm. 0: a fixed threshold.
    pitot_fault_sigmas: float = 4.0
    # Slower than usual (pitot_monitor.py): the statistic times min(1, V_a-bar / the mean V_a-bar
    # of the flight's healthy checks so far) to this power (0: off). In a gust the statistic is
    # about the gust along body x over the airspeed (eq. 24 lifts with V_a-bar), so it is
    # noisier in slow flight: RMS 0.044 at 12.9 m/s against 0.033 at 18.1 and 23.9 m/s on 49
    # realistic flights (a power of 0.84 between the first two). 0.5 (2026-12-20): the three known
    # false lift faults on healthy flights (sysid seed 232 at 337 s, straight seed 301 at 218 s,
    # 10 m/s seed 50 at 154 s) gone; drifts found 0-3.9 s later in slow flight (10 sysid flights;
    # 5.0 and 5.8 s on two never chosen on; the power 1: up to 25 s; 0.35: seed 301's fault back),
    # -0.2..+0.3 s on the paper scenario (seeds 20-29).
    pitot_fault_airspeed_power: float = 0.5
    # The lift check's alpha is only as good as the attitude (pitot_monitor.py, "An alpha error
    # of its own"): the threshold is at least the Va_lift error an alpha error of this many rad
    # makes with the lift line checked against, 0.5 K*C_Lalpha / K*C_L pitot_fault_alpha_error
    # (times the slow-flight scale). 0: off. real: 0.013 (0.75 deg, 1.5 times the AHRS pitch
    # error of its attitude_std).
    pitot_fault_alpha_error: float = 0.0
    pitot_clear_time: float = 10.0
    # Frozen reading (pitot_monitor.FrozenCheck: a blocked pitot passes the lift check): over the
    # last pitot_frozen_window s, the reading's slow standard deviation (1-s means, its white noise
    # taken out) per unit of the body-z acceleration's (pitot_monitor.body_z_acceleration: f_z
    # less what the attitude and the pitch rate explain), where that is at least
    # pitot_frozen_min_motion (m/s^2; calmer air cannot tell a frozen reading from a steady
    # airspeed); below pitot_frozen_ratio ((m/s) / (m/s^2); 0: off) for pitot_frozen_time s is a
    # fault, above 5 times it for pitot_clear_time s clears it. First chosen on realistic seeds
    # 20-25 and three at W6 = 1 (2026-12-17: f_z less the steady turn's load factor, 20 s, 0.03,
    # 3 s, 0.25). Re-chosen 2026-12-18 on training flights: seeds 20-29 blocked at 300 and at 450 s
    # (20 flights) for the detection, healthy seeds 20-29 and 80-87 (8-12 m/s wind) for the
    # margin, i.e. the lowest healthy ratio held over 2 s against the threshold. The 2026-12-17
    # check: found 18.8-67.8 s after the freeze (median 21.8), more than 5 s after the reading was
    # 1 m/s off on 4 of 20, margin 3.5; a 14-s window: 2 of 20 but margin 2.5, and on the flights
    # never chosen on (seeds 10-19, 30-39, 50-57) its lowest healthy ratio was 0.030, a false
    # fault's edge, where the autopilot levels off after the climb: the pull-up moved f_z, not
    # the air. With the pitch rate taken out of f_z (these values): 13.8-47.8 s (median 19.8),
    # 2 of 20 more than 5 s after (11.9, 8.0 s: gusts had put those readings 1 m/s off 4.9 and
    # 11.8 s after they froze), margin 3.3; 14 s: 3 of 20, margin 2.5; 20 s and 0.05: 3 of 20.
    # Then never chosen on: margin 2.35 (the 2026-12-17 check's 1.87), on ALFA 23 (132 s), no
    # false fault. 2026-12-25: a 12-s window and 2.5 s (the run must take in three of the
    # once-a-second ratios, not two). A sysid flight never chosen on (seed 936, 9.4 m/s of wind,
    # W6 3.1) had a false frozen fault of 17 s: its held airspeed's slow motion (0.065 m/s) is
    # the size of a frozen reading's noise floor over the window, and two successive ratios came
    # out at 0. Over 108 healthy flights (70 of the earlier checks, 38 new random ones): the
    # lowest healthy ratio held over the hold time 1.95 times the threshold (before:
    # 0.00 there and 1.05 on an Aerosonde sysid flight; 16 s with three ratios: 1.86). Blocked
    # pitots injected offline into them (from 150 s every 20 s, 1122 that showed within 120
    # s): found within 5 s of showing or before on 70 % (before 67 %; 16 s, 2.1 s: 65 %),
    # median 3.5 s before (2.6); by this check alone, 4 of those 1122 not within 120 s (before
    # none), three of them speed changes of calm sysid flights that the lift and innovation
    # checks find 2-3 s after they show. On 36 flights with the full estimator (one random
    # freeze each; 26 showed): within 5 s on 21 (20 before).
    pitot_frozen_ratio: float = 0.04
    pitot_frozen_window: float = 12.0
    pitot_frozen_min_motion: float = 0.2
    pitot_frozen_time: float = 2.5
    # ... and only where the reading does not explain the GNSS velocity along body x
    # (pitot_monitor.kinematic_misfit: the slow standard deviation of what a least-squares fit
    # of scale, offset and a steady horizontal wind over the same window leaves, m/s) by at
    # least pitot_frozen_min_misfit (0: no such condition). Added 2026-12-19: on the sysid
    # scenario in calm air the elevator doublets move the body-z acceleration 0.18-0.25 m/s^2
    # while the airspeed is held, and a healthy reading looked frozen on every flight (seeds
    # 222-227: 2-4 false detections, 870-1620 of 4800 ticks); there a healthy reading's misfit
    # is at most 0.049 m/s (0.097 over all the ticks), a blocked one's in W6 = 6 0.057-0.8
    # (seeds 20-29). 0.07 is between; 0.10 finds seed 21's blocked pitot 9 s later.
    pitot_frozen_min_misfit: float = 0.07
    # Inconsistent with the ground velocity (pitot_monitor.py, "the innovation check"): the
    # estimate's turbulence along body x, |x_bx|, over the larger of the Dryden sigma_u at the
    # altitude (the settings' W6) and the RMS of x_bx in healthy flight (from the first valid
    # estimate: a running mean, then first order over pitot_bias_tau; taken SPREAD_DELAY s
    # late), above pitot_innovation_sigmas (0: off) for pitot_fault_time s is a fault; the
    # reading's own discrepancy (below half of it for pitot_clear_time s) clears it. Added 2026-12-20 for the flights the lift check cannot see:
    # on a straight flight in calm air the lift line is not learnt (K*C_Lalpha stays near its
    # prior, 0, and the lift check never arms) and a drift there was found 42.7 s after it
    # showed, after 5 resets (seed 463, never chosen on); with this check 3.1 s, no reset.
    # The healthy maximum of the ratio, held 1 s, over 180 realistic flights (0-12 m/s of wind,
    # W6 0-12; paper, sysid and straight; ALFA): 4.52, a margin of 1.55. Offline, before it was
    # built: 6 would find ten faults 0.1-9.9 s sooner still (most by 1-2 s; margin 1.3), 8 seed
    # 75's 5.5 s later.
    pitot_innovation_sigmas: float = 7.0
    # IMU-to-airframe pitch offset, rad (samples.with_imu_pitch_offset): how far the IMU's x
    # axis points above the airframe's reference axis (a configured mounting angle; not
    # estimated: in the model it is the same as a constant alpha offset, which K*C_L0 absorbs).
    imu_pitch_offset: float = 0.0
    max_iter: int = 100  # NLP iterations per tick (ipopt, fast)
    tol: float = 1e-8  # IPOPT's tolerance (ipopt)
    # fast: the SQP's primal and dual KKT tolerances (inf-norms, absolute: the cost is in units
    # of its weights, so its gradient is large, 1e6 per (m/s)^2 with the paper's). 1e-4 (was
    # CasADi's default 1e-6 until 2026-12-18): outputs within 4e-8 m/s / 1e-8 rad of 1e-6's on
    # the paper flight at L = 10, 20, 100, 5e-7 m/s on a realistic one (`real`), 8e-6 rad
    # (alpha) on ALFA, i.e. the same minimiser to 4+ orders below the outputs' standard
    # deviations, in 3.5 steps a tick instead of 4.6 (ALFA 4.7 instead of 6.6) and 10-25 %
    # less time. 1e-3 moved ALFA's alpha 5e-5 rad (1 % of its standard deviation): not taken.
    sqp_tol: float = 1e-4
    # fast, rti: run the NLP's functions as compiled C (codegen.py: the machine's C compiler,
    # cached on disk; the first build of a window size takes a few seconds). Without a
    # compiler the interpreted functions are used (a warning says so): the same results.
    codegen: bool = True
    # Gauss-Newton SQP steps per tick of ``rti`` (1: real-time iteration as Diehl et al.; more
    # steps move it toward the converged solution of ``fast``, each costs one QP).
    rti_iterations: int = 1
    # rti: one step more on the ticks where the first rti_iterations moved a parameter by more
    # than this many of its standard deviations (the arrival covariance's; 0: never). All of
    # one-step rti's loss against ipopt is in p at the window start, which the arrival cost
    # carries on (mhe_nlp.py), and that remainder is large where p moves. Measured 2026-12-18
    # (paper scenario, L = 20, 300 s, `default`), share of ticks with a second step and worst
    # RMSE change against `fast`: 8 m/s from 300 deg, W6 8 (seed 2; one step: +17-19 % on
    # airspeed and beta): 0.03 59 % and +0.1 %, 0.05 40 % and +1 %; 4 m/s from 200 (seed 1;
    # one step already within 1 %): 0.03 56 %, +0.4 %; the bench flight (seed 0): 0.03 48 %
    # and +2.6 %, 0.05 22 % and +5.7 %. The bench's `rti-adaptive` is 0.03, chosen with the
    # bench flight in view (0.05 misses its 5 %).
    rti_extra_step_sigma: float = 0.0

    def __post_init__(self) -> None:
        lengths = {"x0": 3, "p0": 6, "P0": 9, "Q": 9, "R_normal": 2, "R_maneuver": 2, "W": 7,
                   "p_min": 6, "p_max": 6, "attitude_std": 2, "lift_drift_Q": 2}
        for name, n in lengths.items():
            if len(getattr(self, name)) != n:
                raise SettingsError(f"'{name}' must have {n} values, not {len(getattr(self, name))}")
        for name in ("P0", "Q", "R_normal", "R_maneuver", "W"):
            if any(not v > 0.0 for v in getattr(self, name)):
                raise SettingsError(f"'{name}' must be positive")
        if not 0.0 <= self.gamma_std_floor < 0.5:
            raise SettingsError("'gamma_std_floor' must be in [0, 0.5)")
        if not 0.0 <= self.kclalpha_std_floor < 1.0:
            raise SettingsError("'kclalpha_std_floor' must be in [0, 1)")
        if not 0.0 <= self.kclalpha_std_excitation <= 10.0:
            raise SettingsError("'kclalpha_std_excitation' must be in [0, 10]")
        if not 0.0 < self.kclalpha_std_lift_angle <= 0.5:
            raise SettingsError("'kclalpha_std_lift_angle' must be in (0, 0.5] rad")
        if not 0.0 <= self.alpha_aero_std_floor < 0.2:
            raise SettingsError("'alpha_aero_std_floor' must be in [0, 0.2) rad")
        if not (0.0 <= self.cross_check_span <= 3600.0 and self.cross_check_fit_error >= 0.0):
            raise SettingsError("'cross_check_span' must be in [0, 3600] s and 'cross_check_fit_error' non-negative")
        if not self.cross_check_suspect_factor >= 1.0:
            raise SettingsError("'cross_check_suspect_factor' must be at least 1")
        if not self.cross_check_fault_factor >= 1.0:
            raise SettingsError("'cross_check_fault_factor' must be at least 1")
        if not self.cross_check_pull_tau >= 0.0:
            raise SettingsError("'cross_check_pull_tau' must be non-negative (0: off)")
        if self.cross_check_pull_tau > 0.0 and self.cross_check_span <= 0.0:
            raise SettingsError("'cross_check_pull_tau' needs the cross-check: set 'cross_check_span' > 0")
        if not self.gust_mean_tau >= 0.0:
            raise SettingsError("'gust_mean_tau' must be non-negative (0: off)")
        if any(not v >= 0.0 for v in self.lift_drift_Q) or not self.lift_drift_alpha > 0.0:
            raise SettingsError("'lift_drift_Q' must be non-negative (0, 0: off), 'lift_drift_alpha' positive")
        if self.lift_drifts and self.gust_mean_tau <= 0.0:
            raise SettingsError("'lift_drift_Q' needs the lasting gust: set 'gust_mean_tau' > 0")
        if not 0.0 <= self.wind_s_std_floor < 10.0:
            raise SettingsError("'wind_s_std_floor' must be in [0, 10) m/s")
        if any(not v >= 0.0 for v in self.attitude_std):
            raise SettingsError("'attitude_std' must be non-negative")
        for name in ("beta_valid_std", "alpha_valid_std", "wind_valid_std", "airspeed_valid_std", "pitot_fault_threshold", "pitot_fault_tau", "pitot_bias_tau",
                     "pitot_clear_time", "pitot_frozen_window", "pitot_frozen_min_motion"):
            if not getattr(self, name) > 0.0:
                raise SettingsError(f"'{name}' must be positive")
        if not self.wind_valid_tau >= 0.0:
            raise SettingsError("'wind_valid_tau' must be non-negative (0: off)")
        if not self.wind_d_valid_tau >= 0.0:
            raise SettingsError("'wind_d_valid_tau' must be non-negative (0: off)")
        if not (self.divergence_threshold >= 0.0 and self.divergence_time > 0.0):
            raise SettingsError("'divergence_threshold' must be non-negative (0: off), 'divergence_time' positive")
        if not self.fz_huber_k >= 0.0:
            raise SettingsError("'fz_huber_k' must be non-negative (0: off)")
        if not self.gamma_observable_heading >= 0.0:
            raise SettingsError("'gamma_observable_heading' must be non-negative (0: off), rad")
        if not self.gamma_plausible_sigmas >= 0.0:
            raise SettingsError("'gamma_plausible_sigmas' must be non-negative (0: off)")
        if not self.wind_unswept_std >= 0.0:
            raise SettingsError("'wind_unswept_std' must be non-negative (0: off), m/s")
        if not self.lift_excitation_fz >= 0.0:
            raise SettingsError("'lift_excitation_fz' must be non-negative (0: off), m/s^2")
        if not self.turbulence_mean_tau >= 0.0:
            raise SettingsError("'turbulence_mean_tau' must be non-negative (0: off)")
        if not 0.0 <= self.gamma_jacobian_weight <= 1.0:
            raise SettingsError("'gamma_jacobian_weight' must be in [0, 1] (0: off)")
        if (self.gamma_jacobian_weight > 0.0 or self.gamma_jacobian_auto) and not self.p_min[5] > 0.0:
            name = "gamma_jacobian_auto" if self.gamma_jacobian_auto else "gamma_jacobian_weight"
            raise SettingsError(f"'{name}' needs a positive lower bound on gamma (p_min[5]): "
                                "its term is -2 kappa log(gamma)")
        if not abs(self.imu_pitch_offset) <= 0.35:
            raise SettingsError("'imu_pitch_offset' must be within +-0.35 rad (20 deg)")
        if not 0.0 <= self.gnss_velocity_latency <= 1.0:
            raise SettingsError("'gnss_velocity_latency' must be in [0, 1] s")
        if self.gnss_vertical_velocity_latency is not None and not 0.0 <= self.gnss_vertical_velocity_latency <= 1.0:
            raise SettingsError("'gnss_vertical_velocity_latency' must be in [0, 1] s (or null: as gnss_velocity_latency)")
        if not (self.pitot_fault_time >= 0.0 and self.pitot_monitor_start >= 0.0 and self.pitot_fault_sigmas >= 0.0
                and self.pitot_fault_airspeed_power >= 0.0 and self.pitot_innovation_sigmas >= 0.0):
            raise SettingsError("'pitot_fault_time', 'pitot_monitor_start', 'pitot_fault_sigmas', "
                                "'pitot_fault_airspeed_power' and 'pitot_innovation_sigmas' (0: off) must be non-negative")
        if not 0.0 <= self.pitot_fault_alpha_error <= 0.2:
            raise SettingsError("'pitot_fault_alpha_error' must be in [0, 0.2] rad (0: off)")
        if not (self.pitot_frozen_ratio >= 0.0 and self.pitot_frozen_time >= 0.0 and self.pitot_frozen_min_misfit >= 0.0):
            raise SettingsError("'pitot_frozen_ratio' (0: off), 'pitot_frozen_time' and 'pitot_frozen_min_misfit' (0: off) "
                                "must be non-negative")
        if self.rti_iterations < 1:
            raise SettingsError("'rti_iterations' must be at least 1")
        if not self.rti_extra_step_sigma >= 0.0:
            raise SettingsError("'rti_extra_step_sigma' must be non-negative")
        if not self.sqp_tol > 0.0:
            raise SettingsError("'sqp_tol' must be positive")
        if self.window < 1 or self.collocation_degree < 1:
            raise SettingsError("'window' and 'collocation_degree' must be at least 1")
        if self.turbulence_w6 not in W6_MODES:
            try:
                if not float(self.turbulence_w6) >= 0.0:
                    raise ValueError
            except ValueError:
                raise SettingsError("'turbulence_w6' must be auto, measured, capped or a non-negative number "
                                    "of m/s") from None
        if not self.turbulence_w6_tau > 0.0:
            raise SettingsError("'turbulence_w6_tau' must be positive")
        if not self.turbulence_w6_margin >= 1.0:
            raise SettingsError("'turbulence_w6_margin' must be at least 1")
        if self.solver not in SOLVER_NAMES:
            raise SettingsError(f"'solver' must be one of {', '.join(SOLVER_NAMES)}, not {self.solver!r}")
        if self.arrival_mean not in ("predicted", "updated"):
            raise SettingsError("'arrival_mean' must be predicted or updated")
        if any(lo > hi for lo, hi in zip(self.p_min, self.p_max)):
            raise SettingsError("'p_min' must not exceed 'p_max'")

    @property
    def dt(self) -> float:
        return 1.0 / self.rate

    @property
    def lift_drifts(self) -> bool:
        """lift_drift_Q is on (not (0, 0))."""
        return any(v > 0.0 for v in self.lift_drift_Q)

    def arrival_weight_at(self, excitation: float) -> float:
        """c for an excitation in 0..1 (see arrival_weight_excited)."""
        if self.arrival_weight_excited is None:
            return self.arrival_weight
        e = min(1.0, max(0.0, excitation))
        return self.arrival_weight ** (1.0 - e) * self.arrival_weight_excited ** e

    @property
    def gnss_latencies(self) -> tuple[float, float]:
        """(horizontal, vertical) GNSS velocity latency, s."""
        v = self.gnss_vertical_velocity_latency
        return self.gnss_velocity_latency, self.gnss_velocity_latency if v is None else v

    def w6(self, steady_wind_ned, measured: float | None = None) -> float:
        """W6 for the turbulence intensity, m/s (see turbulence_w6): with "measured", the
        ``measured`` value (MeasuredW6.value) floored at turbulence_w6_min; with "capped", "auto"'s
        value at most turbulence_w6_margin times ``measured`` (floored); either "auto"'s value
        while there is none (None)."""
        if self.turbulence_w6 not in W6_MODES:
            return float(self.turbulence_w6)
        auto = max(self.turbulence_w6_min, float((steady_wind_ned[0] ** 2 + steady_wind_ned[1] ** 2) ** 0.5))
        if measured is None or self.turbulence_w6 == "auto":
            return auto
        if self.turbulence_w6 == "measured":
            return max(self.turbulence_w6_min, float(measured))
        return max(self.turbulence_w6_min, min(auto, self.turbulence_w6_margin * float(measured)))  # capped

    def replace(self, **changes) -> "Settings":
        return dataclasses.replace(self, **changes)


def _value(name: str, hint, value, where: str):
    origin = typing.get_origin(hint)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise SettingsError(f"{where}: '{name}' must be a list of numbers")
        out = []
        for v in value:
            if isinstance(v, str) and v in ("inf", "-inf"):
                v = float(v)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v):
                raise SettingsError(f"{where}: '{name}' must be a list of numbers, found {v!r}")
            out.append(float(v))
        return tuple(out)
    if hint is bool:
        if not isinstance(value, bool):
            raise SettingsError(f"{where}: '{name}' must be true or false")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SettingsError(f"{where}: '{name}' must be an integer")
        return value
    if hint == (float | None):
        if value is None:
            return None
        hint = float
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SettingsError(f"{where}: '{name}' must be a finite number")
        return float(value)
    if hint is str and isinstance(value, (int, float)) and not isinstance(value, bool):
        return str(value)
    if hint is str and not isinstance(value, str):
        raise SettingsError(f"{where}: '{name}' must be a string")
    return value


def settings_from_dict(data: dict, where: str = "<settings>") -> Settings:
    if not isinstance(data, dict):
        raise SettingsError(f"{where}: must be a mapping of settings")
    hints = typing.get_type_hints(Settings)
    fields = {f.name: f for f in dataclasses.fields(Settings)}
    for key in data:
        if key not in fields:
            raise SettingsError(f"{where}: unknown key '{key}'")
    values = {}
    for name, field in fields.items():
        if name not in data:
            if field.default is dataclasses.MISSING:
                raise SettingsError(f"{where}: missing required key '{name}'")
            continue
        values[name] = _value(name, hints[name], data[name], where)
    try:
        return Settings(**values)
    except SettingsError as exc:
        raise SettingsError(f"{where}: {exc}") from None


def load_settings(name_or_path: str = "paper", **overrides) -> Settings:
    """Settings from a shipped preset (``paper``) or a YAML path, with keyword overrides."""
    path = pathlib.Path(name_or_path)
    if not (path.suffix in (".yaml", ".yml") or path.exists()):
        path = CONFIG_DIR / f"{name_or_path}.yaml"
        if not path.is_file():
            presets = ", ".join(sorted(p.stem for p in CONFIG_DIR.glob("*.yaml")))
            raise SettingsError(f"unknown estimator config '{name_or_path}' (presets: {presets}; or a .yaml path)")
    if not path.is_file():
        raise SettingsError(f"estimator config {path} not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError:
        raise SettingsError(f"{path}: not valid YAML") from None
    data = dict(data or {})
    data.update({k: v for k, v in overrides.items() if v is not None})
    return settings_from_dict(data, str(path))
