"""Air data as users consume it: the estimator wrapped with a pitot monitor, and each output
with a standard deviation, a validity flag and the stall margin.

``AirDataEstimator.step(sample) -> AirData`` per tick:

0. where ``Settings.lift_drift_Q`` is set (``real``), the estimator's process noise of the
   lift line follows the lasting gust as of the previous tick (gust_mean.lift_line_q): the
   paper's constant lift line where the gust averages out, free to drift where alpha_aero
   owes a lasting offset to it; while it drifts in full within ``pitot_bias_tau`` of the
   pull of 3. moving the estimator, the pitot monitor holds the lift line suspect
   (``lift_suspect``, as in 3.);
1. the :class:`~airdata_estimator.pitot_monitor.PitotMonitor` checks the new pitot reading
   against the previous tick's estimate (never the future); a reading it declares faulty
   (or a missing one) is withheld from the estimator, which then runs on f_z, GNSS and its
   turbulence model (mhe.py, ekf.py: "a sample without a pitot reading");
2. the estimator (MHE or EKF) steps;
3. the cross-check (``Settings.cross_check_span``; on in ``default`` and ``real``): the
   :class:`~airdata_estimator.circle_fit.CircleFit` over the last full circle gives a second
   steady wind from the wind triangle alone, and where the estimate's is farther from it
   than the fit's own error (``cross_check_fit_error``), the estimate's steady-wind
   covariance is widened by the excess, along the difference (``with_cross_check``). The
   estimate is unchanged (the monitor and the next tick see the estimator's own); the
   standard deviations below take the widened covariance. Why: in strong wind the MHE's
   steady wind can settle metres per second off while its covariance says centimetres.
   With ``Settings.cross_check_pull_tau`` (``real``) the estimator is also pulled toward a
   fresh fit from the next tick on: its steady wind by dt / tau of the excess, gamma by the
   same fraction (circle_fit.pull_toward_fit);
3b. one course (``Settings.gamma_observable_heading``; ``real``): until the heading has swept
   that range since the start or a reset, the covariance takes gamma's variance about its
   prior along the ambiguity of gamma and the steady wind along the course
   (``with_unswept_heading``); the estimate is unchanged, but for one move: with
   ``Settings.gamma_plausible_sigmas`` (``real``: 2.5) the published estimate is moved, by the
   same share, along that ambiguity (with the lift line scaled so that eq. 1 still fits f_z)
   until gamma is within that many of its prior standard deviations of its prior
   (``with_plausible_scale``): on one course the data do not place gamma at all, the steady
   wind's tight prior (0.003 m/s in ``real``, against gamma's 0.1) does, and in a 10 m/s
   tailwind it put gamma at 1.82 (true 1.13) and the airspeed 10 m/s high. 2.5 sigma of 0.1:
   gamma 0.75-1.25, which holds a pitot reading up to 20 % low or high (gamma 1.25, 0.83), as
   real installations read (the realistic-sensors issue). The estimator, the pitot monitor and
   the lasting gust see the estimate as the estimator made it;
4. the standard deviations are propagated to first order from the estimate's covariance of
   (x, p) and the sensor noise; the AHRS error is not in the estimation model, so its
   standard deviation (``Settings.attitude_std``) is added where it acts:

   - airspeed ``Va = ||v^n - w^n||`` (eq. 4 written in NED: a rotation does not change a
     norm, so attitude errors do not enter): var = g^T (C_w + sigma_gnss^2 I) g, g = v_r / Va
     in NED, C_w the covariance of the total wind v_s + v_t; plus (Va gamma_std_floor)^2, the
     pitot scale's error that C_w does not see (``Settings.gamma_std_floor``; real: 1.5 %);
   - sideslip ``beta = asin(v_r,y / Va)`` (eq. 3): the same wind and GNSS terms through
     d beta / d v_r, plus the yaw error turning the air-relative velocity v^n - w^n into body
     axes (u_r sigma_yaw / Va, i.e. beta moves by about the yaw error itself) and the roll
     error (w_r sigma_roll / Va). The wind estimate does not turn with a yaw error: it is in
     NED, and the pitot row pins it along the (wrong) body x axis on every heading, so to
     first order it stays the true wind. (Before 2026-12-13 this term had the ground
     velocity's u^b in place of u_r: 30 % too small flying into a wind of a third of the
     airspeed.) The body-y turbulence is seen by no sensor of the model
     (the pitot sees body x, f_z body z), so its error is its prior: the variance along body y
     is at least the Dryden sigma_v^2 at the altitude (model.turbulence_intensity with the
     settings' W6), however small the arrival covariance has become; plus
     ``Settings.wind_s_std_floor`` squared, the steady wind's unseen error (below), across the
     flight path;
   - alpha from the wind triangle (eq. 2): wind and GNSS terms, plus the pitch error
     (u^b sigma_pitch / Va);
   - alpha from the aerodynamic model (eq. 1 inverted): f_z (variance R_normal[0], the
     tuning's f_z error), Va, K C_L0 and K C_Lalpha with their covariance; plus
     ``Settings.alpha_aero_std_floor`` squared, the lift line's per-flight offset that this
     covariance does not see (real: 0.43 deg);
   - the total wind (``AirData.wind_cov``: the node's ``airdata/wind`` covariance, the
     CSV's ``wind_*_std``): C_w plus, in body axes, the same unseen errors: at least sigma_v^2
     along body y (the lateral gust) plus wind_s_std_floor^2, (Va gamma_std_floor)^2 along x,
     (Va alpha_aero_std_floor)^2 along z (C_w alone, the arrival covariance's, gave 0.1-0.2 m/s
     against 0.4-0.75 m/s errors on realistic flights);
   - the steady wind as published (``AirData.estimate.cov``: the CSV's ``wind_s_*_std``, the
     node's ``wind_steady_covariance``): the estimator's covariance plus
     ``Settings.wind_s_std_floor`` squared on north and east (``with_steady_wind_floor``): the
     long-period gust and the mean AHRS heading error, which the steady wind absorbs and the
     arrival covariance does not hold (real: 0.31 m/s against a median 0.05 m/s of its own).
     The outputs above take the estimator's covariance and add the floor across the flight
     path only: along it the same error is the pitot scale's (gamma_std_floor), not twice;
   - the lift coefficients as published (the CSV's ``kcl0_std kclalpha_std``,
     ``AeroCoefficients``): the estimator's covariance with their per-flight errors
     (``with_lift_line_floor``): K C_L0's standard deviation at least K C_Lalpha times
     alpha_aero's (``Settings.kcl0_std_from_alpha``), ``Settings.kclalpha_std_floor``
     (relative) on K C_Lalpha and, where alpha has varied over the flight by no more than its
     own stated error, the slope's width from that (``Settings.kclalpha_std_excitation``,
     slope_excitation.py);
   - the lasting gust (``Settings.gust_mean_tau``, gust_mean.py): airspeed, alpha_aero and
     alpha_wind each take in quadrature the mean over that time of their difference from the
     same output with the gust set to zero; the total wind takes the airspeed's along body x
     and Va times alpha_aero's along body z. A gust that does not average out is what a wrong
     pitot scale or lift line looks like inside a window (strong turbulence: the module);
   - stall margin = alpha_s - stall_alpha (rad; negative below the stall angle), alpha_s the
     two alphas weighted by their inverse variances (:func:`stall_alpha_estimate`), with its
     standard deviation; ``stall_warning`` when alpha_s's 2-sigma upper bound passes the stall
     angle. Not gated by ``alpha_valid``, by choice: where alpha is uncertain its band is wide
     and the warning comes at a lower alpha, which is what an uncertain margin should do; a
     flag that silenced it there would hide the warning exactly when the estimate cannot rule
     a stall out. Until 2026-12-20 alpha_s was alpha_aero alone, and where the lift line is
     not learnt yet alpha_aero is unknown while alpha_wind is not: on the real ALFA flight
     (`real`) K C_Lalpha was 0-0.05 for the first 12 s after 60 s, alpha_aero's standard
     deviation up to 38 rad, and the warning was up on 80 % of those ticks while alpha_wind
     said 0.1-2 deg +- 0.7 deg. Near the stall the inverted lift line also reads low (a real
     C_L bends below the line eq. 1 fits), where the wind triangle does not;

``beta_valid``: the estimate is valid and beta's standard deviation is at most
``Settings.beta_valid_std``: in straight flight the lateral wind is not observable, its
uncertainty grows and the flag falls. ``wind_valid`` likewise for the total wind: the estimate
is valid and the total wind's largest horizontal standard deviation (``horizontal_std``) is at
most ``Settings.wind_valid_std`` (0.5 m/s). The same unseen lateral gust (at least sigma_v
along body y; sigma_v = 0.138 W6 at 100 m) keeps it down in turbulence above about W6 = 3.5
m/s: there the gust part of the total wind is not known to 0.5 m/s, and along the wings not
better than doing nothing. And (``Settings.wind_valid_tau``, 60 s; since 2026-12-25) the
horizontal wind beats "no wind" by the estimate's own statistics, as ``wind_d_valid`` below:
its magnitude's mean square over 60 s above twice the mean trace of its horizontal covariance,
both over the ticks whose standard deviation is within the bound (the start's wide covariance
held the flag down for the first minutes of the real ALFA flight otherwise), not before 60 s of
such ticks. In still air the estimate is noise around zero and lost to "no
wind" with the flag up (seeds 467 and 487, 0.1 m/s of wind: 0.11-0.22 m/s RMSE per axis
against 0.04-0.09). The steady wind is not flagged by it. ``alpha_valid``: the estimate is valid and alpha_aero's
standard deviation is at most ``Settings.alpha_valid_std`` (2 deg). ``airspeed_valid``: the
estimate is valid and the airspeed's standard deviation is at most
``Settings.airspeed_valid_std`` (1.5 m/s): with 3b, not before the heading has swept.
``wind_d_valid``: the vertical (total) wind beats "no vertical wind" by the estimate's own
statistics (above_noise.py: its mean square over ``Settings.wind_d_valid_tau``, 60 s, above
twice its mean variance, not before 60 s of such ticks since the start or a reset), the
estimate is valid and the pitot healthy. In calm or light air the estimate is noise and zero
is better; while the pitot is withheld the airspeed comes from the same lift line as alpha,
and on two sysid flights in strong wind (seeds 456 and 469, offline) the vertical wind of those
ticks lost to zero where the healthy ticks' beat it; the statistic takes in healthy ticks only.

Divergence: the estimator never publishes a non-finite estimate, and it starts again from its
prior (a fresh estimator, ``resets`` counted, ``reset_reason`` said) when its estimate is not
finite, or when it no longer explains the measurements with a plausible wind: the larger of
the normalised squared residual ((f_z - h_fz)^2 / R_fz + (u^b - h_ub)^2 / R_ub) / 2 of the
newest sample (eq. 24 at the estimate, the raw inputs; without a pitot the f_z term only)
and the squared turbulence in units of its own intensity, max_i (x_i / sigma_i)^2 (eq. 11-12
at the altitude and the settings' W6: an estimator explaining nonsense by a gale), smoothed
over one window, stays above ``divergence_threshold`` for ``divergence_time`` seconds
(defaults 100, i.e. 10 standard deviations, for 5 s: a filter that has run away, not a gust
or a spike).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .above_noise import AboveNoise
from .circle_fit import CircleFit, disagreement_covariance, pull_toward_fit
from .estimators import make_estimator
from .gust_mean import GustMean, gust_offsets, lift_drift_fraction, lift_line_q
from .model import NP, NX, evaluate
from .pitot_monitor import PitotMonitor
from .samples import (COLUMNS, Estimate, Sample, input_vector, measurement_vector, model_sample, rotation_nb,
                      with_imu_pitch_offset, wrap_angle)
from .settings import Settings
from .slope_excitation import AlphaExcitation, slope_std
from .turbulence_meter import MeasuredW6

WIND_STD_COLUMNS = ("wind_n_std", "wind_e_std", "wind_d_std")  # the total wind's (NED, m/s)
# the outputs' columns in the order they were added (older estimate CSVs end after a group)
OUTPUT_COLUMN_GROUPS = (("airspeed_std", "alpha_aero_std", "alpha_wind_std", "beta_std", "pitot_fault", "beta_valid",
                         "stall_margin", "stall_margin_std", "stall_warning"), WIND_STD_COLUMNS, ("wind_valid",),
                        ("alpha_valid",), ("airspeed_valid",), ("wind_d_valid",))
OUTPUT_COLUMNS = sum(OUTPUT_COLUMN_GROUPS, ())
# AirData's validity flags (each also an OUTPUT_COLUMNS column and an Evaluation score)
VALIDITY_FLAGS = ("airspeed_valid", "alpha_valid", "beta_valid", "wind_valid", "wind_d_valid")
ALL_COLUMNS = COLUMNS + OUTPUT_COLUMNS  # an estimate row then its outputs (AirData.full_row)


@dataclasses.dataclass(frozen=True)
class AirData:
    estimate: Estimate
    airspeed_std: float  # m/s
    alpha_aero_std: float  # rad
    alpha_wind_std: float  # rad
    beta_std: float  # rad
    wind_cov: np.ndarray  # (3, 3) covariance of the total wind, NED, (m/s)^2 (output_uncertainty)
    pitot_fault: bool
    pitot_status: str  # the monitor's word: ok, no data, inconsistent, ...
    beta_valid: bool
    stall_margin: float  # rad, alpha_s - stall_alpha (stall_alpha_estimate)
    stall_margin_std: float  # rad
    stall_warning: bool
    wind_valid: bool  # the total wind: valid and its horizontal standard deviation <= wind_valid_std
    alpha_valid: bool  # valid and alpha_aero's standard deviation <= alpha_valid_std
    airspeed_valid: bool  # valid and the airspeed's standard deviation <= airspeed_valid_std
    wind_d_valid: bool  # the vertical wind beats zero (above_noise.py), valid, the pitot healthy

    def row(self) -> list[float]:
        """The values of OUTPUT_COLUMNS."""
        return [self.airspeed_std, self.alpha_aero_std, self.alpha_wind_std, self.beta_std,
                float(self.pitot_fault), float(self.beta_valid), self.stall_margin, self.stall_margin_std,
                float(self.stall_warning), *np.sqrt(np.diag(self.wind_cov)), float(self.wind_valid),
                float(self.alpha_valid), float(self.airspeed_valid), float(self.wind_d_valid)]

    def full_row(self) -> list[float]:
        """The values of ALL_COLUMNS."""
        return self.estimate.row() + self.row()


def wind_covariance(cov: np.ndarray) -> np.ndarray:
    """Covariance of the total wind v_s + v_t (NED) from that of (x, p) = (v_t, v_s, ...)."""
    A = np.hstack([np.eye(3), np.eye(3), np.zeros((3, 3))])
    return A @ cov @ A.T


def with_steady_wind_floor(e: Estimate, floor: float, gamma_floor: float = 0.0, gamma_lasting: float = 0.0) -> Estimate:
    """``e`` with floor^2 (m/s)^2 added to the steady wind's north and east variances
    (``Settings.wind_s_std_floor``) and (gamma gamma_floor)^2 + (gamma gamma_lasting)^2 to
    gamma's (``Settings.gamma_std_floor``, relative; ``gamma_lasting``, relative: the lasting
    gust along the airspeed over the airspeed, d_Va / Va of gust_mean.py, the pitot scale's
    error that the airspeed's standard deviation already holds): the covariance as published. The outputs'
    (output_uncertainty) take the estimator's own covariance and add the floors where they act:
    the wind's across the flight path only (along it the same error is the pitot scale's), the
    pitot scale's on the airspeed. (Until 2026-12-20 gamma was published with the estimator's
    variance alone: a median 0.22 % against errors of 0.8 % median and 3.5 % at the 90th
    percentile from the effective scale, on 177 replayed flights, so its 2-sigma band held it
    on 35 % of the ticks after 200 s; with the floor 93 %. Until 2026-12-22 without
    gamma_lasting: on 23 random flights never chosen on, gamma 2.7-4.7 % RMS off the effective
    scale on eight in 6-12 m/s of wind, its band holding it on 0.12-0.82 of their ticks while
    the airspeed's, which holds d_Va, held the airspeed on 0.84-1.00; docs/realistic-sensors-
    notes.md, "Gamma's band and the lasting gust".)"""
    if floor <= 0.0 and gamma_floor <= 0.0 and gamma_lasting == 0.0:
        return e
    cov = np.array(e.cov, float)
    cov[3, 3] += floor ** 2
    cov[4, 4] += floor ** 2
    cov[NX + 5, NX + 5] += float(e.p[5]) ** 2 * (gamma_floor ** 2 + gamma_lasting ** 2)
    return dataclasses.replace(e, cov=cov)


def with_lift_line_floor(e: Estimate, kcl0_std_min: float, slope_floor: float,
                         slope_excitation_std: float = 0.0) -> Estimate:
    """``e`` with the lift line's per-flight error in its published covariance: K*C_L0's
    variance at least kcl0_std_min^2 (1/m; the estimator passes K*C_Lalpha times alpha_aero's
    standard deviation, ``Settings.kcl0_std_from_alpha``: at a given f_z and airspeed an alpha
    error d is a K*C_L0 error K*C_Lalpha d, eq. 1, so K*C_L0 is known no better than alpha_aero
    is; that standard deviation holds K*C_L0's own arrival variance, its floor, the lasting gust,
    the airspeed's error and K*C_Lalpha's along the line of constant lift), and (K*C_Lalpha
    slope_floor)^2 + slope_excitation_std^2 added to K*C_Lalpha's (``Settings.kclalpha_std_floor``,
    relative; slope_excitation.slope_std, 1/(m rad)). The estimate and the rest of the covariance
    unchanged. (Until 2026-12-22 the arrival covariance alone: its
    2-sigma bands held the lift line fitted to the flight's f_z on 0-92 % (K*C_L0) and 2-33 %
    (K*C_Lalpha) of the ticks after 100 s on ten realistic training flights.)"""
    kcl0_var = kcl0_std_min ** 2 if math.isfinite(kcl0_std_min) else 0.0
    if kcl0_var <= e.cov[NX + 3, NX + 3] and slope_floor <= 0.0 and slope_excitation_std <= 0.0:
        return e
    cov = np.array(e.cov, float)
    cov[NX + 3, NX + 3] = max(cov[NX + 3, NX + 3], kcl0_var)
    cov[NX + 4, NX + 4] += (float(e.p[4]) * slope_floor) ** 2 + slope_excitation_std ** 2
    return dataclasses.replace(e, cov=cov)


def with_cross_check(e: Estimate, fit_wind_ne: np.ndarray | None, fit_error: float) -> Estimate:
    """``e`` with the steady wind's north-east covariance widened by how far it is from the
    circle fit's (circle_fit.disagreement_covariance; ``Settings.cross_check_fit_error``):
    unchanged without a fit, or where the two agree within the fit's own error."""
    if fit_wind_ne is None or not e.valid:
        return e
    extra = disagreement_covariance(np.asarray(fit_wind_ne, float) - np.asarray(e.p[0:2], float), fit_error)
    if not extra.any():
        return e
    cov = np.array(e.cov, float)
    cov[3:5, 3:5] += extra
    return dataclasses.replace(e, cov=cov)


def course_ambiguity(ms: Sample) -> np.ndarray:
    """(2,) m/s: the change of the steady wind (north, east) per unit change of gamma that eq.
    24's pitot row does not see on one course, -m x_h / |x_h|^2, at ``ms``, the sample as the
    estimator takes it (``samples.model_sample``: m the reading, predicted where there is none
    or the monitor withholds it; x_h the horizontal part of body x, t cos(theta), t the
    heading): u_r changes by x_b . (-dv_s) = m dgamma, as gamma m does, and u^b = u_r + x_b . v_s
    not at all."""
    x_b = rotation_nb(*ms.euler)[0]
    return -ms.pitot * x_b[0:2] / max(float(x_b[0:2] @ x_b[0:2]), 0.25)


def with_unswept_heading(e: Estimate, sample: Sample, s: Settings, share: float) -> Estimate:
    """``e`` with gamma's variance about its prior added along the ambiguity of one course
    (Settings.gamma_observable_heading), times ``share`` (0..1: how far the heading is from
    having swept that range). Eq. 24's pitot row holds u_r = gamma m (m the reading), and the
    steady-wind change :func:`course_ambiguity` per unit of gamma, about -m t along the heading
    t, leaves it, so nothing but the priors places the estimate along a = (that, 1) on (v_s,n,
    v_s,e, gamma): the rank-one term share s^2 a a' widens the airspeed, the steady and total
    wind along the course and gamma together, with their correlation. s^2 = P0's gamma
    variance + (gamma - p0's gamma)^2: gamma's prior variance, and as far as the estimate has
    moved from its prior, that distance too, since on one course it moved there on the steady
    wind's tight prior, not on information (in a 10 m/s tailwind gamma 1.82 of 1.13). The
    steady wind across the course (n = (-sin psi, cos psi)) is seen by no row of eq. 24 on one
    course either (the pitot sees body x, f_z body z; the circles that show it have not been
    flown), so it is known no better than a wind's prior: Settings.wind_unswept_std (m/s; 0:
    none) adds share wind_unswept_std^2 n n' (before 2026-12-20 beta's 2-sigma band covered its
    error on 0.64-0.88 of the ticks of three straight flights, its standard deviation holding
    only the steady wind's floor there). (Until 2026-12-20 the direction was -m t, without the
    1 / cos(theta) and with the raw reading where the monitor withheld it.)"""
    if share <= 0.0 or not e.valid:
        return e
    a = np.zeros(NX + NP)
    a[NX + 0:NX + 2], a[NX + 5] = course_ambiguity(model_sample(sample, s, e.x, e.p)[0]), 1.0
    yaw = sample.euler[2]
    n = np.zeros(NX + NP)
    n[NX + 0], n[NX + 1] = -math.sin(yaw), math.cos(yaw)
    var = s.P0[NX + 5] + (float(e.p[5]) - s.p0[5]) ** 2
    extra = var * np.outer(a, a) + s.wind_unswept_std ** 2 * np.outer(n, n)
    return dataclasses.replace(e, cov=np.array(e.cov, float) + share * extra)


def with_plausible_scale(e: Estimate, sample: Sample, s: Settings, share: float) -> Estimate:
    """``e`` moved along one course's ambiguity (``with_unswept_heading``) by ``share`` (0..1) of
    the way to gamma within ``s.gamma_plausible_sigmas`` prior standard deviations (P0) of its
    prior (p0) (module docstring, 3b; 0: off, or gamma already there: ``e`` itself). The move
    keeps what the measurements see: gamma by dg and the steady wind by
    :func:`course_ambiguity` dg leave eq. 24's pitot row and u^b as they were, and K C_L0,
    K C_Lalpha times (V-bar_a / V-bar_a')^2 leave eq. 1's f_z (exactly where the air-relative
    velocity is level, as alpha then does not change; to first order otherwise); the outputs take the change of eq. 2-4 and 1 inverted
    at the moved parameters (to first order alpha_aero stays, the airspeed moves by about
    m dg). The covariance is not moved."""
    sigmas = s.gamma_plausible_sigmas
    if sigmas <= 0.0 or share <= 0.0 or not e.valid:
        return e
    prior, prior_std = s.p0[5], math.sqrt(s.P0[NX + 5])
    gamma = float(e.p[5])
    dg = share * (min(max(gamma, prior - sigmas * prior_std), prior + sigmas * prior_std) - gamma)
    if dg == 0.0:
        return e
    ms, _ = model_sample(sample, s, e.x, e.p)  # as the estimator takes it (a missing reading predicted)
    p = np.array(e.p, float)
    p[0:2] += course_ambiguity(ms) * dg
    p[5] += dg
    u = input_vector(ms)
    p[3:5] *= (float(evaluate("vbar", u, e.p)[0]) / max(float(evaluate("vbar", u, p)[0]), 1.0)) ** 2
    d = evaluate("outputs", e.x, u, p, ms.fz) - evaluate("outputs", e.x, u, e.p, ms.fz)
    return dataclasses.replace(e, p=p, airspeed=e.airspeed + float(d[0]), alpha_aero=e.alpha_aero + float(d[1]),
                               alpha_wind=e.alpha_wind + float(d[2]), beta=e.beta + float(d[3]))


def stall_alpha_estimate(alpha_aero: float, std_aero: float, alpha_wind: float, std_wind: float) -> tuple[float, float]:
    """The alpha of the stall margin, rad, and its standard deviation, rad: alpha_aero and
    alpha_wind (eq. 1 and eq. 2) weighted by their inverse variances, w = std_wind^2 /
    (std_aero^2 + std_wind^2) on alpha_aero. The two share the estimate's Va and wind, so
    their errors are correlated by an unknown amount; the standard deviation is w std_aero +
    (1 - w) std_wind, the weighted mean's for fully correlated errors and an upper bound for
    any correlation (with independent errors it would be smaller). A non-finite or zero
    standard deviation: the other alpha alone if that one's is finite and positive, else
    alpha_aero with its own."""
    ok_a = math.isfinite(std_aero) and std_aero > 0.0 and math.isfinite(alpha_aero)
    ok_w = math.isfinite(std_wind) and std_wind > 0.0 and math.isfinite(alpha_wind)
    if not (ok_a and ok_w):
        return (alpha_wind, std_wind) if ok_w else (alpha_aero, std_aero)
    w = std_wind ** 2 / (std_aero ** 2 + std_wind ** 2)
    return w * alpha_aero + (1.0 - w) * alpha_wind, w * std_aero + (1.0 - w) * std_wind


def horizontal_std(cov: np.ndarray) -> float:
    """The largest standard deviation of a (3, 3) NED covariance's horizontal part, in any
    direction (m/s): the root of the north-east block's largest eigenvalue."""
    return math.sqrt(max(float(np.linalg.eigvalsh(np.asarray(cov, float)[:2, :2])[-1]), 0.0))


def output_uncertainty(e: Estimate, sample: Sample, s: Settings, lasting: np.ndarray | None = None,
                       w6: float | None = None) -> dict[str, float]:
    """First-order standard deviations of airspeed, both alphas and beta (module docstring);
    ``lasting``: the lasting gust offsets (d_Va m/s, d_alpha_aero rad, d_alpha_wind rad) of
    gust_mean.py, added in quadrature (None: none); ``w6``: the measured W6 (Settings.w6)."""
    d_va, d_alpha_aero, d_alpha_wind = (0.0, 0.0, 0.0) if lasting is None else (float(v) for v in lasting)
    sample = with_imu_pitch_offset(sample, s.imu_pitch_offset)  # the airframe's attitude
    C_w = wind_covariance(e.cov)
    sd_gnss2 = float(np.mean(s.W[3:6]))  # the tuning's GNSS velocity variance (input noise, eq. 59)
    v_ned = np.asarray(sample.v_ned, float)
    vr_n = v_ned - e.wind
    Va = max(float(np.linalg.norm(vr_n)), 1.0)
    R = rotation_nb(*sample.euler)
    vr_b = R @ vr_n
    ub = (R @ v_ned)[0]
    C_wb = R @ C_w @ R.T  # the total wind's covariance in body axes
    C_b = C_wb + sd_gnss2 * np.eye(3)  # covariance of v_r in body axes (the GNSS noise is isotropic)
    sigma_v = float(evaluate("sigma", sample.h, s.w6(e.p[0:3], w6))[1])
    C_beta = C_b.copy()
    lateral = s.wind_s_std_floor ** 2  # the steady wind's unseen error across the flight path
    C_beta[1, 1] = max(C_beta[1, 1], sigma_v ** 2 + sd_gnss2) + lateral  # + the unobserved lateral gust
    g_va = vr_b / Va
    var_va = float(g_va @ C_b @ g_va) + (Va * s.gamma_std_floor) ** 2  # + the pitot scale's unseen error
    var_va_aero = var_va  # alpha_aero's Va term: without d_va, which d_alpha_aero already holds
    var_va += d_va ** 2
    # beta = asin(v_y / Va): d beta = (e_y - sin(beta) g_va) / (Va cos(beta)) . d v_r
    sb = max(-0.99, min(0.99, vr_b[1] / Va))
    g_b = (np.array([0.0, 1.0, 0.0]) - sb * g_va) / (Va * math.sqrt(1.0 - sb * sb))
    roll_sd, yaw_sd = s.attitude_std
    var_beta = float(g_b @ C_beta @ g_b) + (vr_b[0] * yaw_sd / Va) ** 2 + (vr_b[2] * roll_sd / Va) ** 2
    # alpha = atan2(w, u): d alpha = (u dw - w du) / (u^2 + w^2)
    uw2 = max(vr_b[0] ** 2 + vr_b[2] ** 2, 1.0)
    g_a = np.array([-vr_b[2], 0.0, vr_b[0]]) / uw2
    var_alpha_wind = float(g_a @ C_b @ g_a) + (ub * roll_sd / Va) ** 2 + d_alpha_wind ** 2
    # alpha_aero = (-f_z / Va^2 - K C_L0) / K C_Lalpha
    k0, ka = float(e.p[3]), max(float(e.p[4]), 1e-4)
    Vm = max(e.airspeed, 1.0)
    d_fz = -1.0 / (Vm ** 2 * ka)
    dalpha_dva = 2.0 * sample.fz / (Vm ** 3 * ka)
    d_k = np.array([-1.0 / ka, -(-sample.fz / Vm ** 2 - k0) / ka])
    C_k = e.cov[6:8, 6:8]
    var_alpha_aero = (d_fz ** 2 * s.R_normal[0] + dalpha_dva ** 2 * var_va_aero + float(d_k @ C_k @ d_k)
                      + s.alpha_aero_std_floor ** 2 + d_alpha_aero ** 2)  # + the lift line's unseen offset
    # the total wind as published: C_w with, in body axes, what no covariance of the model holds
    # (as for the outputs above): the unobserved lateral gust (at least sigma_v^2 along body y),
    # the pitot scale's error along body x (Va gamma_std_floor) and the lift line's offset along
    # body z (Va alpha_aero_std_floor: an alpha offset is a vertical-gust offset); and the
    # lasting gust's offsets along the same axes
    C_wb = C_wb.copy()
    C_wb[0, 0] += (Va * s.gamma_std_floor) ** 2 + d_va ** 2
    C_wb[1, 1] = max(C_wb[1, 1], sigma_v ** 2) + lateral
    C_wb[2, 2] += (Va * s.alpha_aero_std_floor) ** 2 + (Va * d_alpha_aero) ** 2
    wind_cov = R.T @ C_wb @ R
    return {"airspeed": math.sqrt(var_va), "beta": math.sqrt(var_beta), "alpha_wind": math.sqrt(var_alpha_wind),
            "alpha_aero": math.sqrt(var_alpha_aero), "wind_cov": 0.5 * (wind_cov + wind_cov.T)}


CROSS_CHECK_EVERY = 1.0  # s between circle fits (each a least-squares solve over the span)


def off_fit(was: bool, distance: float, fit_error: float, factor: float) -> bool:
    """Is the steady wind off the circle fit, for the pitot monitor's suspicion of the lift line
    (Settings.cross_check_suspect_factor)? A hysteresis: from ``was`` (the previous tick's
    answer), on where ``distance`` (m/s, steady wind to fit) exceeds ``factor`` times
    ``fit_error`` (m/s), off again once it is within ``fit_error``; NaN (no fit): off."""
    return bool(distance > (fit_error if was else factor * fit_error))


class AirDataEstimator:
    """The estimator named ``name`` (mhe, ekf) with the pitot monitor and the outputs' statistics."""

    def __init__(self, name: str, settings: Settings):
        self.s = settings
        self._name = name
        self.core = make_estimator(name, settings)
        self.monitor = PitotMonitor(settings)
        self.last: Estimate | None = None
        self.resets = 0
        self.reset_reason = ""
        self._misfit = math.nan  # smoothed normalised squared residual
        self._misfit_time = 0.0  # s above the threshold
        self.circle = CircleFit(settings.cross_check_span, settings.dt) if settings.cross_check_span > 0.0 else None
        self.circle_fit = None  # the newest CircleFitResult (fitted every CROSS_CHECK_EVERY s)
        self.cross_check_distance = math.nan  # m/s, |fit - estimate| of the steady wind (NaN: no fit)
        # the newest tick (s) the pull toward the fit moved the estimator (Settings.cross_check_pull_tau):
        # for cross_check_span after it the steady wind is known to the fit's error, not its
        # covariance's; for pitot_bias_tau, the lift line to the pitot monitor is suspect
        self.last_pull_t = -math.inf
        # the steady wind off the circle fit for the pitot monitor (Settings.cross_check_suspect_factor)
        self._off_fit = False
        self.gust_mean = GustMean(settings.gust_mean_tau, settings.dt) if settings.gust_mean_tau > 0.0 else None
        self._yaw = math.nan  # rad, the newest heading, unwrapped since the start or a reset
        self._yaw_low = self._yaw_high = math.nan  # its range since then (gamma_observable_heading)
        # turbulence_w6 measured or capped: W6 from the estimate's vertical turbulence (kept across resets)
        self.turbulence = (MeasuredW6(settings.turbulence_w6_tau, settings.dt, settings.turbulence_w6 == "capped")
                           if settings.turbulence_w6 in ("measured", "capped") else None)
        # wind_d_valid's statistic (above_noise.py), of the published vertical wind and its std
        self.vertical = AboveNoise(settings.wind_d_valid_tau, settings.dt) if settings.wind_d_valid_tau > 0.0 else None
        # wind_valid's statistic of the published horizontal wind and its std (wind_valid_tau)
        self.horizontal = AboveNoise(settings.wind_valid_tau, settings.dt) if settings.wind_valid_tau > 0.0 else None
        # alpha's excitation since the start, for K*C_Lalpha's published std (slope_excitation.py)
        self.excitation = AlphaExcitation()

    @property
    def w6_measured(self) -> float | None:
        """The measured W6, m/s (turbulence_meter.MeasuredW6); None unless turbulence_w6 is measured or capped
        and there has been a valid estimate."""
        return None if self.turbulence is None else self.turbulence.value

    def misfit(self, e: Estimate, sample: Sample) -> float:
        """d of the module docstring at the newest sample."""
        sample, pitot_ok = model_sample(sample, self.s, e.x, e.p)  # what the estimator saw
        u = input_vector(sample)
        r = measurement_vector(sample, u) - evaluate("h", e.x, u, e.p)
        terms = r ** 2 / np.asarray(self.s.R_normal)
        sigma = np.maximum(evaluate("sigma", sample.h, self.s.w6(e.p[0:3], self.w6_measured)), 0.05)
        return max(float(terms.mean() if pitot_ok else terms[0]), float(np.max((e.x / sigma) ** 2)))

    def _sigma_u(self, sample: Sample) -> float:
        """The Dryden sigma_u (m/s) the previous tick's estimate was made with, at this sample's
        altitude, for the pitot monitor's innovation check; NaN before the first estimate."""
        if self.last is None:
            return math.nan
        return float(evaluate("sigma", sample.h, self.s.w6(self.last.p[0:3], self.w6_measured))[0])

    def _reset(self, why: str) -> None:
        self.core = make_estimator(self._name, self.s)
        self.last = None
        self.resets += 1
        self.reset_reason = why
        self._misfit, self._misfit_time = math.nan, 0.0
        self.last_pull_t = -math.inf
        if self.gust_mean is not None:
            self.gust_mean.reset()
        for above in (self.vertical, self.horizontal):
            if above is not None:
                above.reset()
        self.excitation.reset()
        self._yaw = self._yaw_low = self._yaw_high = math.nan

    def _diverged(self, e: Estimate, sample: Sample) -> str:
        """Why the estimator must start again, or ''."""
        if not e.is_finite():
            return f"non-finite estimate at t = {e.t:.1f} s"
        if not e.valid or self.s.divergence_threshold <= 0.0:
            return ""
        d = self.misfit(e, sample)
        a = min(1.0, 1.0 / (self.s.window + 1))
        self._misfit = d if not math.isfinite(self._misfit) else self._misfit + a * (d - self._misfit)
        self._misfit_time = self._misfit_time + self.s.dt if self._misfit > self.s.divergence_threshold else 0.0
        if self._misfit_time >= self.s.divergence_time - 1e-9:
            return (f"diverged at t = {e.t:.1f} s: measurements or turbulence {self._misfit ** 0.5:.0f} standard "
                    f"deviations off for {self._misfit_time:.0f} s")
        return ""

    def _cross_checked(self, e: Estimate, sample: Sample, fault: bool) -> Estimate:
        """Feed the circle fit with the healthy sample, refit every CROSS_CHECK_EVERY s, and
        widen ``e``'s steady-wind covariance by the disagreement (with_cross_check)."""
        if self.circle is None:
            return e
        added = not fault and self.circle.add(sample)  # refit only on new data (not while withheld)
        if added and (self.circle_fit is None or sample.t >= self.circle_fit.t + CROSS_CHECK_EVERY - 1e-9):
            self.circle_fit = self.circle.fit() or self.circle_fit  # the last one holds between circles
        if self.circle_fit is None or not e.valid:
            self.cross_check_distance = math.nan
            return e
        self.cross_check_distance = float(np.linalg.norm(self.circle_fit.wind_ne - np.asarray(e.p[0:2], float)))
        if self.s.cross_check_pull_tau > 0.0 and self.circle_fit.t >= sample.t - CROSS_CHECK_EVERY - 1e-9:
            # a fit of the last second (not one held since the last circle): pull toward it
            step = pull_toward_fit(e.p, self.circle_fit, self.s.cross_check_fit_error,
                                   self.s.dt / self.s.cross_check_pull_tau)
            if step.any():
                self.core.shift(step)
                self.last_pull_t = sample.t
        return with_cross_check(e, self.circle_fit.wind_ne, self.s.cross_check_fit_error)

    def heading_swept(self, yaw: float) -> float:
        """The heading range since the start or the last reset, rad, with ``yaw`` (rad) the newest."""
        if math.isnan(self._yaw):
            self._yaw = self._yaw_low = self._yaw_high = yaw
        else:
            self._yaw += wrap_angle(yaw - self._yaw)
            self._yaw_low, self._yaw_high = min(self._yaw_low, self._yaw), max(self._yaw_high, self._yaw)
        return float(self._yaw_high - self._yaw_low)

    def cross_check_status(self) -> tuple[bool, str]:
        """(widening, message) for diagnostics: is the steady wind's covariance being widened
        at the newest tick, and a line saying why."""
        if self.circle is None:
            return False, "off"
        if not math.isfinite(self.cross_check_distance):
            return False, "no full circle yet" if self.circle_fit is None else "no valid estimate"
        d = self.cross_check_distance
        if self.cross_check_widening:
            return True, (f"steady wind {d:.1f} m/s from the circle fit (its error "
                          f"{self.s.cross_check_fit_error:g} m/s): standard deviations widened")
        return False, f"agrees with the circle fit ({d:.1f} m/s)"

    @property
    def cross_check_widening(self) -> bool:
        """The steady wind is farther from the circle fit than the fit's error at the newest
        tick (with_cross_check widens its covariance); False without a fit."""
        return bool(self.cross_check_distance > self.s.cross_check_fit_error)

    @property
    def lasting(self) -> np.ndarray:
        """The lasting gust offsets (gust_mean.py) as of the newest tick; zeros when off or none yet."""
        return np.zeros(3) if self.gust_mean is None else self.gust_mean.mean.copy()

    @property
    def lift_drift(self) -> float:
        """How far the lift line's process noise is toward Settings.lift_drift_Q for the next
        tick (gust_mean.lift_drift_fraction), 0..1; 0 when off."""
        if not self.s.lift_drifts:
            return 0.0
        return lift_drift_fraction(self.lasting[1], self.s.lift_drift_alpha)

    def lasting_gust_status(self) -> tuple[bool, str]:
        """(warn, message) for diagnostics: warn while alpha_aero's lasting offset frees the lift
        line in full (Settings.lift_drift_Q: the lift line is being learnt again) or, with no
        drift set, exceeds alpha_valid_std."""
        if self.gust_mean is None:
            return False, "off"
        d_va, d_alpha, _ = self.lasting
        line = f"airspeed {d_va:+.2f} m/s, alpha_aero {math.degrees(d_alpha):+.2f} deg owed to a lasting gust"
        if self.s.lift_drifts:
            f = self.lift_drift
            return f >= 1.0, line + (f"; lift line drifting ({100 * f:.0f} % of lift_drift_Q)" if f > 0.0 else "")
        return abs(d_alpha) > self.s.alpha_valid_std, line

    @property
    def name(self) -> str:
        return self.core.name

    def step(self, sample: Sample) -> AirData:
        s = self.s
        fault = self.monitor.update(sample, self.last, self._sigma_u(sample))
        if self.s.lift_drifts:  # from the lasting gust as of the last tick
            self.core.Q = np.diag(lift_line_q(np.asarray(s.Q), s.lift_drift_Q, self.lasting[1], s.lift_drift_alpha))
        core_sample = dataclasses.replace(sample, pitot=math.nan) if fault else sample
        self.core.w6_measured = self.w6_measured
        e = self.core.step(core_sample)
        why = self._diverged(e, core_sample)
        if why:
            self._reset(why)
            self.core.w6_measured = self.w6_measured
            e = self.core.step(core_sample)  # the fresh prior's first (invalid) estimate: finite
        self.last = e
        if self.turbulence is not None:
            self.turbulence.update(e, s.w6(e.p[0:3]))
        e = self._cross_checked(e, sample, fault)
        if self.gust_mean is not None and e.valid:  # the estimator's estimate, not the published one
            self.gust_mean.update(gust_offsets(e, sample, s))
        if s.gamma_observable_heading > 0.0:  # one course: gamma known no better than its prior
            unswept = max(0.0, 1.0 - self.heading_swept(sample.euler[2]) / s.gamma_observable_heading)
            e = with_unswept_heading(with_plausible_scale(e, core_sample, s, unswept), core_sample, s, unswept)
        # the pitot monitor's lift_suspect, from the next tick: the steady wind off the circle
        # fit (the lift line was learnt on a wrong airspeed; NaN without a fit: no; on beyond
        # cross_check_suspect_factor times the fit's error, off within it), or, within
        # pitot_bias_tau of the pull moving that wind, the lift line drifting in full (still
        # being learnt again: the pull ends the first before the lift line is learnt)
        recently_pulled = sample.t - self.last_pull_t <= s.pitot_bias_tau
        self._off_fit = off_fit(self._off_fit, self.cross_check_distance, s.cross_check_fit_error,
                               s.cross_check_suspect_factor)
        self.monitor.lift_suspect = self._off_fit or (
            recently_pulled and s.lift_drifts and self.lift_drift >= 1.0)
        sd = output_uncertainty(e, sample, s, self.lasting, self.w6_measured)
        # as published (after the outputs: no double count); within cross_check_span of the pull
        # moving the estimator, at least the fit's error (the estimate is then the fit's)
        pulled_lately = sample.t - self.last_pull_t <= s.cross_check_span
        floor = max(s.wind_s_std_floor, s.cross_check_fit_error) if pulled_lately else s.wind_s_std_floor
        # gamma's error that the airspeed's standard deviation holds as the lasting gust along it
        # (gust_mean.py: d_Va, what a wrong pitot scale looks like inside a window), relative
        gamma_lasting = float(self.lasting[0]) / e.airspeed if e.airspeed > 0.0 else 0.0
        e = with_steady_wind_floor(e, floor, s.gamma_std_floor, gamma_lasting)
        kcl0_std_min = abs(float(e.p[4])) * sd["alpha_aero"] if s.kcl0_std_from_alpha else 0.0
        if e.valid:
            self.excitation.update(e.alpha_wind, sd["alpha_wind"])
        slope_sd = slope_std(float(e.p[3]), float(e.p[4]), self.excitation.mean, self.excitation.ratio,
                             s.kclalpha_std_excitation, s.kclalpha_std_lift_angle)
        e = with_lift_line_floor(e, kcl0_std_min, s.kclalpha_std_floor, slope_sd)
        alpha_s, alpha_s_std = stall_alpha_estimate(e.alpha_aero, sd["alpha_aero"], e.alpha_wind, sd["alpha_wind"])
        margin = alpha_s - s.stall_alpha
        if self.vertical is not None and e.valid and not fault:
            self.vertical.update(float(e.wind[2]), math.sqrt(max(float(sd["wind_cov"][2, 2]), 0.0)))
        known = e.valid and horizontal_std(sd["wind_cov"]) <= s.wind_valid_std
        if self.horizontal is not None and known:  # the start's wide covariance would hold it down for minutes
            cov_h = sd["wind_cov"]
            self.horizontal.update(float(np.hypot(e.wind[0], e.wind[1])),
                                   math.sqrt(max(float(cov_h[0, 0] + cov_h[1, 1]), 0.0)))
        return AirData(
            estimate=e, airspeed_std=sd["airspeed"], alpha_aero_std=sd["alpha_aero"], alpha_wind_std=sd["alpha_wind"],
            beta_std=sd["beta"], wind_cov=sd["wind_cov"], pitot_fault=fault, pitot_status=self.monitor.status,
            beta_valid=bool(e.valid and sd["beta"] <= s.beta_valid_std),
            stall_margin=margin, stall_margin_std=alpha_s_std,
            stall_warning=bool(e.valid and margin + 2.0 * alpha_s_std > 0.0),
            wind_valid=bool(known and (self.horizontal is None or self.horizontal.up)),
            alpha_valid=bool(e.valid and sd["alpha_aero"] <= s.alpha_valid_std),
            airspeed_valid=bool(e.valid and sd["airspeed"] <= s.airspeed_valid_std),
            wind_d_valid=bool(e.valid and not fault and (self.vertical is None or self.vertical.up)))
