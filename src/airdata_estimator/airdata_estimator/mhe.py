"""The moving-horizon estimator of the seed paper (section III, eq. 25-46).

Each tick: the window of the last L + 1 samples; R switches to eq. 58 when |q| >= q_threshold
anywhere in the window; the arrival cost comes from the unscented update (ukf.py) of the
previous solution's first state and its parameters; the NLP of eq. 25 (mhe_nlp.py, built
once, the window's data passed as parameters) is solved from the previous solution
shifted by one sample. ``Settings.solver`` picks the formulation and solver (mhe_nlp.py).
Standard deviations of p: the square roots of the diagonal of the arrival covariance
P_hat of the current window (the UKF's, eq. 46).

Until L + 1 samples have arrived, ``step`` returns the prior (x0, p0) with ``valid`` False.

A sample without a pitot reading (``pitot`` NaN: no sample, or declared faulty by the
pitot monitor) is filled with the reading the current estimate predicts and its input-noise
variance set to ``NO_INFORMATION`` (m/s)^2, in the NLP and in the arrival update: that
sample's u^b row (eq. 24) is then met by the input noise at no cost and says nothing about
the wind; the wind and airspeed follow from the f_z row (eq. 1 with the lift coefficients
learnt while the pitot was healthy), GNSS and the turbulence model.
"""
from __future__ import annotations

import collections
import functools
import time

import casadi as ca
import numpy as np

from . import codegen, model
from .buffered import BufferedCall
from .mhe_nlp import make_window_nlp, parameters
from .samples import (Estimate, Sample, SolverInfo, fz_gate, heading_range, input_vector, make_estimate,
                      measurement_vector, model_sample, rotation_nb, slow_std)
from .settings import Settings
from .ukf import unscented_update

NX, NP, NU, NE, NZ = model.NX, model.NP, model.NU, model.NETA_U, model.NZ
NO_INFORMATION = 1.0e6  # (m/s)^2: the input-noise variance of a missing pitot reading


@functools.lru_cache(maxsize=8)
def _built(settings: Settings):
    """(window NLP, sigma-point map) for ``settings``, built once per process: a reset to the
    prior (divergence, the node's clock jump) then costs no rebuild (about 0.5 s with the
    compiled functions' C generation and hashing). Both keep no state between calls (the warm
    start is passed in) but their call buffers (buffered.py), so one MHE steps at a time (the
    node has one worker)."""
    return make_window_nlp(settings), _ukf_map(settings)


def _ukf_map(s: Settings) -> BufferedCall:
    """Eq. 35-37 for one sigma point, mapped over all 2 n_a + 1 of them."""
    a = ca.SX.sym("a", NX + NP + NX + NP + NZ + NE)  # (x, p, q_x, q_p, r, eta_u)
    u_prev = ca.SX.sym("u_prev", NU)
    u_now = ca.SX.sym("u_now", NU)
    w6 = ca.SX.sym("w6")
    x, p = a[0:3], a[3:9]
    qx, qp = a[9:12], a[12:18]
    r, eu = a[18:20], a[20:24]
    u1 = model.corrected_input(u_prev, eu)
    x_next = x + s.dt * model.turbulence_rate(x, u1, p) + model.turbulence_noise(u1, p, qx, s.dt, w6)
    p_next = p + qp
    z = model.measurement(x_next, model.corrected_input(u_now, eu), p_next) + r
    n_sigma = 2 * a.shape[0] + 1
    f = ca.Function("ukf_point", [a, u_prev, u_now, w6], [ca.vertcat(x_next, p_next), z]).map(n_sigma)
    if s.codegen:  # compiled like the NLP (codegen.py): the same numbers, ~8x faster
        compiled, where = codegen.compiled_function(f)
        if compiled is None:
            codegen.LOG.warning("%s; the arrival-cost update runs interpreted", where)
        else:
            f = compiled
    return BufferedCall(f)


def hold_lift_line(P_inv: np.ndarray, factor: float, alpha: float) -> np.ndarray:
    """The inverse arrival covariance (NX + NP, NX + NP) with its weight along the lift line's
    unexcited direction multiplied by ``factor``: eq. 1's f_z = -Va^2 (K*C_L0 + K*C_Lalpha
    alpha) tells the mean lift K*C_L0 + K*C_Lalpha alpha, and only a window whose alpha moves
    tells the two apart. In a steady turn in calm air nothing moves alpha, and with the turn's
    arrival weight c = 1 the noise slid them along the mean lift's line, K*C_Lalpha toward 0.
    The unit direction d along (-alpha, 1) in (K*C_L0, K*C_Lalpha) keeps the mean lift at
    ``alpha`` (rad, the newest estimate's), so the data still moves the mean lift freely (a
    glide, a new trim): P_inv + (factor - 1) (d' P_inv d) d d'."""
    d = np.zeros(NX + NP)
    d[NX + 3:NX + 5] = (-alpha, 1.0)
    d /= np.linalg.norm(d)
    return P_inv + (factor - 1.0) * float(d @ P_inv @ d) * np.outer(d, d)


class MHE:
    """``step(sample) -> Estimate``, one NLP solve per tick."""

    name = "mhe"

    def __init__(self, settings: Settings):
        self.s = settings
        self.L = settings.window
        self.dt = settings.dt
        self.nlp, self._ukf_map = _built(settings)
        self.window: collections.deque = collections.deque(maxlen=self.L + 1)
        self.x_hat = np.array(settings.x0, float)
        self.p_hat = np.array(settings.p0, float)
        self.P_hat = np.diag(settings.P0).astype(float)
        self.Q = np.diag(settings.Q).astype(float)  # (9, 9) per tick, eq. 56; the wrapper may change it (air_data.py)
        self.w6_measured: float | None = None  # m/s, Settings.w6's measured W6; the wrapper sets it (air_data.py)
        self._prev_w: np.ndarray | None = None  # previous solution
        self._prev_first: tuple | None = None  # (x, p, u_tilde, ...) of the previous window start
        self._last = (self.x_hat.copy(), self.p_hat.copy())  # newest estimate (x, p)
        self._turb_mean: float | None = None  # mean body-x turbulence (turbulence_mean_tau)
        self._ur_mean = 0.0
        self.failures = 0
        self._last_cost = 0.0  # the previous tick's window cost (0: none yet)

    def shift(self, delta_p: np.ndarray) -> None:
        """Move the parameter estimate by ``delta_p`` (6,) from the next tick on: the previous
        window start's p, from which the next arrival cost is propagated (the arrival mean
        before the first full window), clipped to the bounds (air_data.py: the cross-check's
        pull)."""
        delta_p = np.asarray(delta_p, float)
        if self._prev_first is None:
            self.p_hat = np.clip(self.p_hat + delta_p, self.s.p_min, self.s.p_max)
            return
        x, p, *rest = self._prev_first
        self._prev_first = (x, np.clip(np.asarray(p, float) + delta_p, self.s.p_min, self.s.p_max), *rest)

    # --- one tick ------------------------------------------------------------------------
    def excitation(self) -> float:
        """0..1: the heading change over the window / excitation_yaw_range (see Settings)."""
        return min(1.0, heading_range([item[0][6] for item in self.window]) / self.s.excitation_yaw_range)

    def lift_excitation(self) -> float:
        """0..1: the window's f_z slow standard deviation / lift_excitation_fz (see Settings)."""
        fz = np.array([item[1][0] for item in self.window])
        return min(1.0, slow_std(fz, max(1, int(round(0.5 * self.s.rate)))) / self.s.lift_excitation_fz)

    def _lift_weighting(self, P_inv: np.ndarray, c: float, heading: float, u_tilde: np.ndarray,
                        fz: float) -> np.ndarray:
        """P_inv with the lift line held where the window does not excite it
        (Settings.lift_excitation_fz): its unexcited direction's weight raised from ``c`` (of the
        heading's excitation ``heading``) to arrival_weight_at(min(heading's, lift's
        excitation)) (hold_lift_line), about alpha from the wind triangle (eq. 2) of the newest
        estimate with this sample's input ``u_tilde`` and ``fz``."""
        if self.s.lift_excitation_fz <= 0.0:
            return P_inv
        c_lift = self.s.arrival_weight_at(min(heading, self.lift_excitation()))
        if c_lift <= c:
            return P_inv
        x, p = self._last
        alpha = float(model.evaluate("outputs", x, u_tilde, p, fz)[2])
        return hold_lift_line(P_inv, c_lift / c, alpha)

    def _R(self) -> np.ndarray:
        q_max = max(abs(item[3]) for item in self.window)
        return np.array(self.s.R_maneuver if q_max >= self.s.q_threshold else self.s.R_normal)

    def _update_arrival(self, R: np.ndarray) -> None:
        """Arrival cost of the new window start v from the previous solution at v-1 (eq. 31-46)."""
        x_prev, p_prev, u_prev = self._prev_first
        u_now, z_now = self.window[0][0], self.window[0][1]
        s = self.s
        aug_mean = np.concatenate([x_prev, p_prev, np.zeros(NX + NP + NZ + NE)])
        aug_cov = np.zeros((24, 24))
        aug_cov[:9, :9] = self.P_hat
        aug_cov[9:18, 9:18] = self.Q
        aug_cov[18:20, 18:20] = np.diag(R * self.window[0][5])
        aug_cov[20:24, 20:24] = np.diag(self.window[0][4])
        w6 = s.w6(p_prev[0:3], self.w6_measured)

        def transform(points):  # eq. 35-37 for all sigma points at once
            chi, gam = self._ukf_map(points.T, u_prev, u_now, w6)
            return chi.T, gam.T

        res = unscented_update(aug_mean, aug_cov, s.kappa, transform)
        mean = res.mean if s.arrival_mean == "predicted" else res.updated_mean(z_now)
        self.x_hat, self.p_hat = mean[:3], mean[3:]
        self.P_hat = res.P_upd

    def _correct_from_turbulence_mean(self) -> None:
        """Settings.turbulence_mean_tau: turbulence has zero mean, so a lasting mean of the
        estimated turbulence along body x (the pitot's axis) is a pitot-scale error the window
        cannot see: within a window gamma u_r^m trades freely with the body-x gust, and the
        arrival covariance of gamma shrinks long before gamma is right. Each tick a fraction
        a = dt / tau of that mean (first order over tau) moves out of the turbulence's arrival
        mean into gamma: gamma += a m_x / u_r^m-bar, x -= a m_x e_x (body x in NED).
        (The same for the vertical gust and K*C_L0, which trade the same way, was tried and
        left out: alpha_aero better on realistic seeds 1-2, worse on 3-7: config/real.yaml.)"""
        tau = self.s.turbulence_mean_tau
        if tau <= 0.0 or self._turb_mean is None:
            return
        a = self.dt / tau
        u0 = self.window[0][0]
        ex = rotation_nb(u0[4], u0[5], u0[6])[0]  # body x in NED
        step = a * self._turb_mean
        p = self.p_hat.copy()
        p[5] += step / max(self._ur_mean, 1.0)
        self.p_hat = np.clip(p, self.s.p_min, self.s.p_max)
        self.x_hat = self.x_hat - step * ex
        self._turb_mean -= step

    def _track_turbulence(self, x_k: np.ndarray, u_tilde: np.ndarray, pitot_used: bool) -> None:
        """The first-order mean over turbulence_mean_tau of the body-x turbulence."""
        tau = self.s.turbulence_mean_tau
        if tau <= 0.0 or not pitot_used:
            return
        now = float(rotation_nb(u_tilde[4], u_tilde[5], u_tilde[6])[0] @ x_k)
        a = self.dt / tau
        if self._turb_mean is None:
            self._turb_mean, self._ur_mean = 0.0, float(u_tilde[3])
        self._turb_mean += a * (now - self._turb_mean)
        self._ur_mean += a * (float(u_tilde[3]) - self._ur_mean)

    def _extra_step(self, w0: np.ndarray, w: np.ndarray, cost: float, par: np.ndarray):
        """Settings.rti_extra_step_sigma: one SQP step more from ``w`` where the tick's steps
        moved a parameter by more than that many standard deviations; -> (w, iterations, cost),
        or None to keep ``w``. A step that more than doubles the cost is a failed one and
        dropped (seen once in 3000 ticks, seed 2 of rti_extra_step_sigma's flights: the cost
        went from 45 to 4e15 and the estimate diverged; a fresh solver call takes a failed
        line search's step)."""
        moved = np.abs(self.nlp.first(w)[1] - self.nlp.first(w0)[1])
        if not np.max(moved / np.sqrt(np.diag(self.P_hat)[NX:])) > self.s.rti_extra_step_sigma:
            return None
        w2, ok, _, iterations, cost2 = self.nlp.solve(w, par)
        if not (ok and cost2 <= 2.0 * cost):
            return None
        return w2, iterations, cost2

    def step(self, sample: Sample) -> Estimate:
        sample, has_pitot = model_sample(sample, self.s, *self._last)
        wu = np.array(self.s.W[3:], float)
        if not has_pitot:
            wu[3] = NO_INFORMATION
        u_tilde = input_vector(sample)
        z = measurement_vector(sample, u_tilde)
        gate = np.ones(NZ)  # factors on this sample's measurement variances
        if self.s.fz_huber_k > 0.0:
            x_last, p_last = self._last
            gate[0] = fz_gate(self.s, z[0] - float(model.evaluate("h", x_last, u_tilde, p_last)[0]))
        self.window.append((u_tilde, z, sample.t, sample.q, wu, gate))
        if len(self.window) < self.L + 1:
            info = SolverInfo(self.nlp.name, True, "filling window", 0, 0.0, float("nan"))
            return make_estimate(sample.t, self.x_hat, self.p_hat, self.P_hat, u_tilde, sample.fz, False, info)
        R = self._R()
        if self._prev_first is not None:
            self._update_arrival(R)
            self._correct_from_turbulence_mean()
        U = np.array([item[0] for item in self.window]).T
        Z = np.array([item[1] for item in self.window]).T
        P_inv = np.linalg.inv(self.P_hat)
        P_inv = 0.5 * (P_inv + P_inv.T)
        heading = self.excitation()
        c = self.s.arrival_weight_at(heading)
        P_inv = self._lift_weighting(P_inv, c, heading, u_tilde, sample.fz)
        R_inv = (1.0 / R)[:, None] / np.array([item[5] for item in self.window]).T
        Wu_inv = 1.0 / np.array([item[4] for item in self.window]).T
        par = parameters(U, Z, self.x_hat, self.p_hat, P_inv, R_inv, Wu_inv, c, self.s.w6(self.p_hat[0:3], self.w6_measured))
        w0 = self.nlp.initial_guess(self.x_hat, self.p_hat) if self._prev_w is None else self.nlp.shift(self._prev_w)
        t0 = time.perf_counter()
        w_opt, ok, status, iterations, cost = self.nlp.solve(w0, par)
        if ok and self.s.solver == "rti" and not cost <= 2.0 * self._last_cost:
            # a step that more than doubles the cost is a failed one, as in _extra_step: keep the
            # shifted previous solution. Until 2026-12-20 it was taken: on a straight Aerosonde
            # flight (seed 507) one tick's two steps went from 33.5 to 3.1e6 and left gamma 1.73
            # and a 10-m/s headwind (the truth 1.10 and a 4.1-m/s tailwind) for the rest of the
            # flight, airspeed 14.1 m/s RMSE against the raw pitot's 2.2. The start's cost (an
            # objective evaluation, 0.05 ms) is computed only where the cost also more than
            # doubled from the previous tick's (the failures seen ended at 3.5 to 121 000 times the
            # start's cost)
            start_cost = self.nlp.cost(w0, par)
            if not cost <= 2.0 * start_cost:
                ok, status = False, f"step rejected (cost {start_cost:.3g} -> {cost:.3g})"
                w_opt, cost = w0, start_cost
        if ok and self.s.solver == "rti" and self.s.rti_extra_step_sigma > 0.0:
            extra = self._extra_step(w0, w_opt, cost, par)
            if extra is not None:
                w_opt, extra_iterations, cost = extra
                iterations += extra_iterations
        elapsed = time.perf_counter() - t0
        if not ok:
            self.failures += 1
            if not np.all(np.isfinite(w_opt)):
                w_opt = w0  # keep the shifted previous solution
        self._prev_w, self._last_cost = w_opt, cost
        x_first, p_first = self.nlp.first(w_opt)
        self._prev_first = (x_first, p_first, self.window[0][0])
        x_k, eu_k, p = self.nlp.last(w_opt)
        self._last = (x_k, p)
        self._track_turbulence(x_k, u_tilde, has_pitot)
        u_k = np.concatenate([u_tilde[0:4] - eu_k, u_tilde[4:]])
        info = SolverInfo(self.nlp.name, ok, status, iterations, elapsed, cost)
        return make_estimate(sample.t, x_k, p, self.P_hat, u_k, sample.fz, True, info)
