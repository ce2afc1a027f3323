"""The EKF baseline (the seed's comparison, its reference [28]) on the same model and tuning.

State s = (x, p) (9): turbulent wind and parameters, as the MHE's. Per tick:

    predict   x <- x + dT f(x, u-tilde, p)          (eq. 21 without the noise), p <- p
              P <- F P F^T + G Q G^T,  F = d(predict)/ds,  G = d(noise)/d(q)  (q = (q_x, q_p), cov Q eq. 56)
              the turbulence noise enters shaped as in the MHE: w = sigma sqrt(2 dT V_a-bar / L) q_x
    update    z = (f_z, u^b), h of eq. 24 at the raw inputs (input noise is not modelled
              separately: the filter cannot, which is the paper's point), R of eq. 57/58
              (eq. 58 when |q| >= q_threshold over the last L + 1 samples, as the MHE);
              Joseph-form covariance update; p projected onto its bounds (eq. 53).

Standard deviations of p: the square roots of the diagonal of P.
A sample without a pitot reading (``pitot`` NaN) is updated with the f_z row only (the pitot
enters only the u^b row); its input is filled with the reading the estimate predicts.
"""
from __future__ import annotations

import collections
import time

import casadi as ca
import numpy as np

from . import model
from .buffered import BufferedCall
from .samples import (Estimate, Sample, SolverInfo, fz_gate, input_vector, make_estimate, measurement_vector,
                      model_sample)
from .settings import Settings


class EKF:
    name = "ekf"

    def __init__(self, settings: Settings):
        self.s = settings
        self.dt = settings.dt
        sx = ca.SX.sym("s", 9)
        u = ca.SX.sym("u", model.NU)
        q = ca.SX.sym("q", 9)
        w6 = ca.SX.sym("w6")
        x, p = sx[0:3], sx[3:9]
        nxt = ca.vertcat(x + self.dt * model.turbulence_rate(x, u, p) + model.turbulence_noise(u, p, q[0:3], self.dt, w6),
                         p + q[3:9])
        z = model.measurement(x, u, p)
        # called through buffered.BufferedCall (no DM conversion per call; one EKF steps at a time)
        self._predict = BufferedCall(ca.Function("ekf_predict", [sx, u, q, w6], [
            ca.substitute(nxt, q, ca.DM.zeros(9)), ca.densify(ca.jacobian(nxt, sx)), ca.densify(ca.jacobian(nxt, q))]))
        self._measure = BufferedCall(ca.Function("ekf_measure", [sx, u], [z, ca.densify(ca.jacobian(z, sx))]))
        self.state = np.concatenate([settings.x0, settings.p0]).astype(float)
        self.P = np.diag(settings.P0).astype(float)
        self.Q = np.diag(settings.Q).astype(float)  # (9, 9) per tick, eq. 56; the wrapper may change it (air_data.py)
        self.w6_measured: float | None = None  # m/s, Settings.w6's measured W6; the wrapper sets it (air_data.py)
        self.lo = np.concatenate([[-np.inf] * 3, settings.p_min])
        self.hi = np.concatenate([[np.inf] * 3, settings.p_max])
        self._q_recent: collections.deque = collections.deque(maxlen=settings.window + 1)
        self._u_prev: np.ndarray | None = None
        self.ticks = 0

    def shift(self, delta_p: np.ndarray) -> None:
        """Move the parameter estimate by ``delta_p`` (6,), clipped to the bounds (air_data.py:
        the cross-check's pull)."""
        self.state[3:9] = np.clip(self.state[3:9] + np.asarray(delta_p, float), self.lo[3:9], self.hi[3:9])

    def step(self, sample: Sample) -> Estimate:
        sample, has_pitot = model_sample(sample, self.s, self.state[0:3], self.state[3:9])
        rows = [0, 1] if has_pitot else [0]
        t0 = time.perf_counter()
        u = input_vector(sample)
        z = measurement_vector(sample, u)
        self._q_recent.append(abs(sample.q))
        if self._u_prev is not None:  # predict over the interval from the previous sample
            nxt, F, G = self._predict(self.state, self._u_prev, np.zeros(9), self.s.w6(self.state[3:6], self.w6_measured))
            self.state = nxt.ravel()
            self.P = F @ self.P @ F.T + G @ self.Q @ G.T
        R = np.diag(self.s.R_maneuver if max(self._q_recent) >= self.s.q_threshold else self.s.R_normal)
        z_hat, H = self._measure(self.state, u)
        R[0, 0] *= fz_gate(self.s, z[0] - z_hat.ravel()[0])  # Settings.fz_huber_k (1 when off)
        H, R, z, z_hat = H[rows], R[np.ix_(rows, rows)], z[rows], z_hat.ravel()[rows]
        S = H @ self.P @ H.T + R
        K = np.linalg.solve(S.T, (self.P @ H.T).T).T
        innovation = z - z_hat
        self.state = np.clip(self.state + K @ innovation, self.lo, self.hi)
        I_KH = np.eye(9) - K @ H
        self.P = I_KH @ self.P @ I_KH.T + K @ R @ K.T
        self._u_prev = u
        self.ticks += 1
        nis = float(innovation @ np.linalg.solve(S, innovation))
        info = SolverInfo("ekf", True, "ok", 1, time.perf_counter() - t0, nis)
        return make_estimate(sample.t, self.state[0:3], self.state[3:9], self.P, u, sample.fz,
                             self.ticks > self.s.window, info)
