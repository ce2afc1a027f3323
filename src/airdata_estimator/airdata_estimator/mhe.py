"""The moving-horizon estimator of the seed paper (section III, eq. 25-46).

The nonlinear program (eq. 25), built ONCE with CasADi and re-solved every tick with the
window's data passed as NLP parameters:

    min  c ||(x_{k-L} - x_hat, p - p_hat)||^2_{P_hat^-1}
         + sum_{j=k-L}^{k} ||z_j - h(x_j, u-tilde_j - eta_u,j, p)||^2_{R^-1}
         + sum_{j=k-L}^{k-1} ||eta_vt,j||^2_{W_q^-1} + sum_{j=k-L}^{k} ||eta_u,j||^2_{W_u^-1}
    s.t. direct collocation of the turbulence ODE on each interval (eq. 26-29),
         p_min <= p <= p_max (eq. 53).

Decision variables: p (6); per sample j = 0..L: x_j (3), eta_u,j (4); per interval
j = 0..L-1: the collocation states theta_{j,1..d} (3d) and the process noise eta_vt,j (3).
The input noise is also a variable at the newest sample (where eq. 25 sums it over the
intervals only), so that every measurement is predicted from a corrected input.

Per tick: the window's inputs u-tilde_j (with zero-order hold over each interval) and
measurements z_j; R switches to eq. 58 when |q| >= q_threshold anywhere in the window;
the arrival cost comes from the unscented update (ukf.py) of the previous solution's
first state and its parameters; IPOPT warm-starts from the previous solution shifted by
one sample. Standard deviations of p: the square roots of the diagonal of the arrival
covariance P_hat of the current window (the UKF's, eq. 46).

Until L + 1 samples have arrived, ``step`` returns the prior (x0, p0) with ``valid`` False.
"""
from __future__ import annotations

import collections
import time

import casadi as ca
import numpy as np

from . import model
from .collocation import legendre_collocation
from .samples import Estimate, Sample, SolverInfo, input_vector, make_estimate, measurement_vector
from .settings import Settings
from .ukf import unscented_update

NX, NP, NU, NE, NZ = model.NX, model.NP, model.NU, model.NETA_U, model.NZ


class MHE:
    """``step(sample) -> Estimate``, one NLP solve per tick."""

    name = "mhe"

    def __init__(self, settings: Settings):
        self.s = settings
        self.L = settings.window
        self.dt = settings.dt
        self.colloc = legendre_collocation(settings.collocation_degree)
        self._build_nlp()
        self._build_ukf_functions()
        self.window: collections.deque = collections.deque(maxlen=self.L + 1)
        self.x_hat = np.array(settings.x0, float)
        self.p_hat = np.array(settings.p0, float)
        self.P_hat = np.diag(settings.P0).astype(float)
        self._prev_w: np.ndarray | None = None  # previous solution
        self._prev_first: tuple | None = None  # (x, p, u_tilde, ...) of the previous window start
        self.failures = 0

    # --- the NLP, built once -------------------------------------------------------------
    def _layout(self):
        L, d = self.L, self.colloc.degree
        idx, n = {}, 0

        def take(name, size):
            nonlocal n
            idx[name] = slice(n, n + size)
            n += size

        take("p", NP)
        for j in range(L + 1):
            take(f"x{j}", NX)
            take(f"eu{j}", NE)
        for j in range(L):
            take(f"th{j}", NX * d)
            take(f"ev{j}", NX)
        return idx, n

    def _build_nlp(self):
        s, L, dt = self.s, self.L, self.dt
        d, C, D = self.colloc.degree, self.colloc.C, self.colloc.D
        self.idx, nw = self._layout()
        w = ca.SX.sym("w", nw)
        U = ca.SX.sym("U", NU, L + 1)
        Z = ca.SX.sym("Z", NZ, L + 1)
        x_hat = ca.SX.sym("x_hat", NX)
        p_hat = ca.SX.sym("p_hat", NP)
        P_inv = ca.SX.sym("P_inv", NX + NP, NX + NP)
        R_inv = ca.SX.sym("R_inv", NZ)
        c = ca.SX.sym("c")
        w6 = ca.SX.sym("w6")
        par = ca.vertcat(ca.vec(U), ca.vec(Z), x_hat, p_hat, ca.vec(P_inv), R_inv, c, w6)

        W = np.array(s.W)
        Wq_inv, Wu_inv = 1.0 / W[:3], 1.0 / W[3:]
        p = w[self.idx["p"]]
        X = [w[self.idx[f"x{j}"]] for j in range(L + 1)]
        EU = [w[self.idx[f"eu{j}"]] for j in range(L + 1)]

        e0 = ca.vertcat(X[0] - x_hat, p - p_hat)
        J = c * ca.mtimes([e0.T, P_inv, e0])
        g = []
        for j in range(L + 1):
            u = model.corrected_input(U[:, j], EU[j])
            r = Z[:, j] - model.measurement(X[j], u, p)
            J += ca.sum1(R_inv * r ** 2) + ca.sum1(Wu_inv * EU[j] ** 2)
        for j in range(L):
            u = model.corrected_input(U[:, j], EU[j])
            th = ca.reshape(w[self.idx[f"th{j}"]], NX, d)
            ev = w[self.idx[f"ev{j}"]]
            J += ca.sum1(Wq_inv * ev ** 2)
            noise = model.turbulence_noise(u, p, ev, dt, w6)  # integrates to w over one interval
            thetas = [X[j]] + [th[:, i] for i in range(d)]
            for i in range(1, d + 1):  # eq. 26 on tau in [0, 1]
                slope = sum(C[r, i] * thetas[r] for r in range(d + 1))
                g.append(slope - (dt * model.turbulence_rate(thetas[i], u, p) + noise))
            g.append(X[j + 1] - sum(D[r] * thetas[r] for r in range(d + 1)))  # eq. 27
        g = ca.vertcat(*g)
        self._ng = g.shape[0]
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                "ipopt.max_iter": s.max_iter, "ipopt.tol": s.tol}
        self.solver = ca.nlpsol("mhe", "ipopt", {"x": w, "p": par, "f": J, "g": g}, opts)
        lbw = -np.inf * np.ones(nw)
        ubw = np.inf * np.ones(nw)
        lbw[self.idx["p"]] = s.p_min
        ubw[self.idx["p"]] = s.p_max
        self.lbw, self.ubw = lbw, ubw
        self.nw = nw

    def _build_ukf_functions(self):
        """Eq. 35-37 for one sigma point, mapped over all 2 n_a + 1 of them."""
        a = ca.SX.sym("a", NX + NP + NX + NP + NZ + NE)  # (x, p, q_x, q_p, r, eta_u)
        u_prev = ca.SX.sym("u_prev", NU)
        u_now = ca.SX.sym("u_now", NU)
        w6 = ca.SX.sym("w6")
        x, p = a[0:3], a[3:9]
        qx, qp = a[9:12], a[12:18]
        r, eu = a[18:20], a[20:24]
        u1 = model.corrected_input(u_prev, eu)
        x_next = x + self.dt * model.turbulence_rate(x, u1, p) + model.turbulence_noise(u1, p, qx, self.dt, w6)
        p_next = p + qp
        z = model.measurement(x_next, model.corrected_input(u_now, eu), p_next) + r
        n_sigma = 2 * a.shape[0] + 1
        f = ca.Function("ukf_point", [a, u_prev, u_now, w6], [ca.vertcat(x_next, p_next), z])
        self._ukf_map = f.map(n_sigma)

    # --- one tick ------------------------------------------------------------------------
    def excitation(self) -> float:
        """0..1: the heading change over the window / excitation_yaw_range (see Settings)."""
        yaw = np.unwrap([item[0][6] for item in self.window])
        return float(min(1.0, (yaw.max() - yaw.min()) / self.s.excitation_yaw_range))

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
        aug_cov[9:18, 9:18] = np.diag(s.Q)
        aug_cov[18:20, 18:20] = np.diag(R)
        aug_cov[20:24, 20:24] = np.diag(s.W[3:])
        w6 = s.w6(p_prev[0:3])

        def transform(points):  # eq. 35-37 for all sigma points at once
            chi, gam = self._ukf_map(points.T, u_prev, u_now, w6)
            return np.asarray(chi).T, np.asarray(gam).T

        res = unscented_update(aug_mean, aug_cov, s.kappa, transform)
        mean = res.mean if s.arrival_mean == "predicted" else res.updated_mean(z_now)
        self.x_hat, self.p_hat = mean[:3], mean[3:]
        self.P_hat = res.P_upd

    def _initial_guess(self) -> np.ndarray:
        w0 = np.zeros(self.nw)
        if self._prev_w is None:
            w0[self.idx["p"]] = self.p_hat
            for j in range(self.L + 1):
                w0[self.idx[f"x{j}"]] = self.x_hat
            for j in range(self.L):
                w0[self.idx[f"th{j}"]] = np.tile(self.x_hat, self.colloc.degree)
            return w0
        prev, idx = self._prev_w, self.idx
        w0[idx["p"]] = prev[idx["p"]]
        for j in range(self.L + 1):  # shift by one sample; repeat the last
            src = min(j + 1, self.L)
            w0[idx[f"x{j}"]] = prev[idx[f"x{src}"]]
            w0[idx[f"eu{j}"]] = prev[idx[f"eu{src}"]]
        for j in range(self.L):
            src = min(j + 1, self.L - 1)
            w0[idx[f"th{j}"]] = prev[idx[f"th{src}"]]
            w0[idx[f"ev{j}"]] = prev[idx[f"ev{src}"]]
        return np.clip(w0, self.lbw, self.ubw)

    def step(self, sample: Sample) -> Estimate:
        u_tilde = input_vector(sample)
        z = measurement_vector(sample, u_tilde)
        self.window.append((u_tilde, z, sample.t, sample.q))
        if len(self.window) < self.L + 1:
            info = SolverInfo("ipopt", True, "filling window", 0, 0.0, float("nan"))
            return make_estimate(sample.t, self.x_hat, self.p_hat, np.sqrt(np.diag(self.P_hat))[3:], u_tilde,
                                 sample.fz, False, info)
        R = self._R()
        if self._prev_first is not None:
            self._update_arrival(R)
        U = np.column_stack([item[0] for item in self.window])
        Z = np.column_stack([item[1] for item in self.window])
        P_inv = np.linalg.inv(self.P_hat)
        P_inv = 0.5 * (P_inv + P_inv.T)
        par = np.concatenate([U.ravel(order="F"), Z.ravel(order="F"), self.x_hat, self.p_hat,
                              P_inv.ravel(order="F"), 1.0 / R,
                              [self.s.arrival_weight_at(self.excitation()), self.s.w6(self.p_hat[0:3])]])
        w0 = self._initial_guess()
        t0 = time.perf_counter()
        sol = self.solver(x0=w0, p=par, lbx=self.lbw, ubx=self.ubw, lbg=0.0, ubg=0.0)
        elapsed = time.perf_counter() - t0
        stats = self.solver.stats()
        w_opt = np.asarray(sol["x"]).ravel()
        ok = bool(stats["success"]) and np.all(np.isfinite(w_opt))
        if not ok:
            self.failures += 1
            if not np.all(np.isfinite(w_opt)):
                w_opt = w0  # keep the shifted previous solution
        self._prev_w = w_opt
        idx = self.idx
        p = w_opt[idx["p"]]
        self._prev_first = (w_opt[idx["x0"]], p, self.window[0][0])
        x_k = w_opt[idx[f"x{self.L}"]]
        u_k = np.concatenate([u_tilde[0:4] - w_opt[idx[f"eu{self.L}"]], u_tilde[4:]])
        info = SolverInfo("ipopt", ok, stats["return_status"], int(stats["iter_count"]), elapsed,
                          float(sol["f"]))
        p_std = np.sqrt(np.clip(np.diag(self.P_hat)[3:], 0.0, None))
        return make_estimate(sample.t, x_k, p, p_std, u_k, sample.fz, True, info)
