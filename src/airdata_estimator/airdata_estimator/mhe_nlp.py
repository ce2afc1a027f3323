"""The nonlinear program of one MHE window (seed eq. 25-29) and how it is solved.

Both formulations take the same parameter vector (``parameters``) and have the same
minimiser; they differ in the variables and in the solver:

- :class:`CollocationNLP` (solver ``ipopt``): the paper's formulation. Variables p (6); per
  sample j = 0..L: x_j (3), eta_u,j (4); per interval: the d collocation states (3d) and
  the process noise eta_vt,j (3); the collocation conditions (eq. 26-27) as equality
  constraints; IPOPT with the exact Hessian of the Lagrangian.
- :class:`EliminatedNLP` (solvers ``fast`` and ``rti``): the turbulence ODE is linear in the
  state with coefficients constant over an interval, so the collocation states are
  eliminated exactly (collocation.linear_transition): x_{j+1} = phi x_j + psi w_j per axis.
  The variables are ordered by stage for structure-exploiting solvers (stage j: state
  (x_j, p_j), controls (eta_u,j, eta_vt,j); p is copied from stage to stage by p_{j+1} = p_j,
  and the newest sample's eta_u is carried into the last stage's state, because the HPIPM
  interface allows no controls there). The Hessian is the Gauss-Newton one (the cost is a
  sum of squares: 2 J^T W J, plus the exact quadratic arrival term), which changes the
  path to the minimiser, never the minimiser. Both are CasADi's sqpmethod from the shifted
  previous solution with each QP solved by HPIPM (Riccati-based interior point, Frison &
  Diehl 2020): ``fast`` iterates to convergence (KKT tolerances ``sqp_tol``: the same
  minimiser as ``ipopt``, 3.5-4 steps per tick); ``rti`` takes ``rti_iterations`` steps
  per tick (1: the real-time iteration of Diehl et al. 2005, here with sqpmethod's line
  search kept). With ``codegen`` (the default) the NLP's functions run as compiled C
  (codegen.py; the same results, 3-6x faster per call).

Why one step per tick is not enough here (measured on the paper flight, L = 20, 300 s): one
step from the shifted solution lands within 3 mm/s (median 0.1 mm/s) of that window's
converged turbulence, and within 3e-5 m/s of its steady wind, but that remainder has the
same sign tick after tick, and the arrival cost carries p on from window to window: the
steady wind drifts 0.1-0.15 m/s and K*C_Lalpha 0.07 from the converged trajectory, hence
RMSEs 6-14 % off on beta and airspeed. A 100x weaker f_z row removes most of the drift (the
curvature of the lift in alpha and V_a-bar, which the Gauss-Newton Hessian leaves out);
these did not help: the exact Hessian of the f_z rows (drift 2x larger), the turbulence
noise as a residual of (x_j, x_{j+1}) instead of a constrained variable (unchanged, and
``fast`` slower), the newest stage's variables warm-started at their converged values
(larger), HPIPM tolerances 1e-10 (unchanged). A second step shrinks the remainder about 100x
(``rti_iterations: 2``, the shipped configs). Where the loss sits, measured 2026-12-18 (same
flight): one step per tick, but the next arrival cost taken from that window's converged
solution (``fast`` on the same data, an experiment), gives ``fast``'s RMSEs to 1e-4; with
the converged p alone and the one-step x_0, within 0.3 % on beta and airspeed (alpha_aero
2.6 % lower); with the converged x_0 alone, one step's. So all of it is p at the window
start, which the arrival cost then holds; the newest estimate itself is close after one
step. Hence ``rti_extra_step_sigma`` (settings.py, the bench's ``rti-adaptive``): a second
step only where the first moved p. Measured 2026-12-19 (same flight, 200 s, one step from the
same start as a converged solve): the remainder in p is second order in the step (a quadratic
fit in the step's components explains 78-90 % of it, a linear one 5-7 %), half of it from the
window start's turbulence x_0, which moves 0.04-0.06 m/s a tick between the shifted solution
and the arrival mean x_hat (the converged x_0 sits at 0.57 of the way to x_hat at c = 1, 0.85
at c = 4). Warm-starting x_0 part of the way there moves one step's loss through zero rather
than removing it (alpha_aero, beta, airspeed against ``fast``): 0.4 of the way -6.8/+0.4/+0.6
%, 0.5 +4.0/-0.6/-1.5, 0.6 +14.7/-1.6/-3.5, all the way +53/-4.7/-9.2; c / (c + 1) of it
+15.4/-1.8/-3.9; x_0 and eta_vt,0 minimised with the rest held (a block Newton step) +12.3/
-1.5/-3.4; the whole trajectory moved with x_0 worse (+48 % alpha at half). Half of the way
was within 5 % on two more flights (seed 2, 8 m/s W6 8: -4.2/+0.6/-0.9 against one step's
+0.9/+19.1/+17.7), but the band that passes on the bench flight is 0.4-0.5 wide at most and
was found on it: not shipped. The feedback itself is the paper's arrival cost (eq. 31-46
propagate the window's solution at its start): with the arrival taken instead from the
previous arrival mean and the dropped sample (a filtering update, as in Kuehn et al.'s
real-time MHE, an experiment), one step gives the converged solution of that estimator to
1e-4 (alpha_aero 1.7185 against 1.7182 deg), but that estimator is far worse: alpha_aero 1.72
against 0.22 deg, airspeed +22 %. What makes the paper's MHE accurate is what carries one
step's remainder from window to window.

The input noise is also a variable at the newest sample (where eq. 25 sums it over the
intervals only), so that every measurement is predicted from a corrected input.

Both costs may carry one term eq. 25 does not: the pitot's log-Jacobian (``_pitot_jacobian``,
``Settings.gamma_jacobian_weight``, on in ``real``), without which a free gamma is biased low
in turbulence.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from . import codegen, model
from .buffered import BufferedCall
from .collocation import legendre_collocation, linear_transition
from .settings import Settings

NX, NP, NU, NE, NZ = model.NX, model.NP, model.NU, model.NETA_U, model.NZ

# HPIPM's initial barrier parameter (its "speed" mode: 10). CasADi's HPIPM interface gives
# every variable a box, the infinite ones at +-``inf`` (1e4 here), so the interior point
# starts with the complementarity at mu0 and spends its iterations bringing it down to the
# tolerance, although only p's bounds can ever bind. Measured 2026-12-18 (paper flight, 120
# s, L = 20, one step a tick, interleaved in one process): the QP 0.44 -> 0.29 ms a tick with
# 1e-4 (1e-2: 0.42, 1e-6 and 1e-8: 0.29), every output within 2e-10 of mu0 = 10; on 8
# realistic `real` flights of 600 s (faults among them) within 1e-8, the CSV's precision.
# 1e-10 is too small: the multipliers start so near zero that the step to the boundary
# collapses and the estimate diverged (airspeed 6.5 m/s off). Where a bound on p is close
# (gamma's upper bound set at 1.06 on an 8-12 m/s flight, an experiment), every HPIPM
# setting tried (mu0 10, 1e-3, 1e-4, the "robust" mode) gives a different trajectory
# (airspeed RMSE 1.09, 1.10, 1.26, 19 m/s): that problem is ill-posed, not this choice.
HPIPM_MU0 = 1e-4


def _parameters(L: int):
    """The symbols of one window's data and weights (the NLP parameter vector, in order)."""
    sym = {
        "U": ca.SX.sym("U", NU, L + 1),  # inputs u-tilde_j, columns j = 0..L
        "Z": ca.SX.sym("Z", NZ, L + 1),  # measurements z_j
        "x_hat": ca.SX.sym("x_hat", NX),  # arrival mean
        "p_hat": ca.SX.sym("p_hat", NP),
        "P_inv": ca.SX.sym("P_inv", NX + NP, NX + NP),  # inverse arrival covariance
        "R_inv": ca.SX.sym("R_inv", NZ, L + 1),  # inverse measurement variances per sample (eq. 57/58)
        "Wu_inv": ca.SX.sym("Wu_inv", NE, L + 1),  # inverse input-noise variances per sample (eq. 59)
        "c": ca.SX.sym("c"),  # arrival weight
        "w6": ca.SX.sym("w6"),  # wind speed 6 m above ground (turbulence intensity), m/s
    }
    vec = ca.vertcat(*(ca.vec(v) for v in sym.values()))
    return sym, vec


def parameters(U, Z, x_hat, p_hat, P_inv, R_inv, Wu_inv, c, w6) -> np.ndarray:
    """The numeric NLP parameter vector, in the order of ``_parameters``. ``R_inv`` (NZ, L + 1)
    and ``Wu_inv`` (NE, L + 1) are per-sample weights (a sample without a pitot reading gets a
    near-zero weight on the pitot's input noise, so that reading carries no information)."""
    return np.concatenate([np.asarray(U).ravel(order="F"), np.asarray(Z).ravel(order="F"), x_hat, p_hat,
                           np.asarray(P_inv).ravel(order="F"), np.asarray(R_inv).ravel(order="F"),
                           np.asarray(Wu_inv).ravel(order="F"), [c, w6]])


def _least_squares(P, X, PS, EU, EV, W_process):
    """The cost of eq. 25 as (arrival term, residual vector r, weights w_r): the cost is
    arrival + sum(w_r * r^2). ``PS`` is p at each sample (the same symbol L + 1 times when
    p is one variable); the per-sample rows are (z_j - h (2), eta_u,j (4), eta_vt,j (3))."""
    res, weights = [], []
    for j in range(len(X)):
        u = model.corrected_input(P["U"][:, j], EU[j])
        res += [P["Z"][:, j] - model.measurement(X[j], u, PS[j]), EU[j]]
        weights += [P["R_inv"][:, j], P["Wu_inv"][:, j]]
        if j < len(EV):
            res.append(EV[j])
            weights.append(ca.DM(1.0 / W_process))
    e0 = ca.vertcat(X[0] - P["x_hat"], PS[0] - P["p_hat"])
    arrival = P["c"] * ca.mtimes([e0.T, P["P_inv"], e0])
    return arrival, ca.vertcat(*res), ca.vertcat(*weights)


def _pitot_jacobian(P, PS, s: Settings):
    """-2 kappa log(gamma) for each pitot sample of the window but the first (``Settings.
    gamma_jacobian_weight`` = kappa; 0: the paper's cost): the log-density term that eq. 25's
    least squares leaves out when the pitot is an input while the turbulence moves it.

    Why: with the reading an input, the body-x gust the window implies is v^b_x - gamma u_r^m
    - (R v_s)_x; its increments scale with gamma where the pitot carries the gust (the reading
    is u_r / gamma, and u_r moves with every gust while the GNSS velocity barely does), so the
    Gauss-Markov prior on those increments prefers a smaller gamma: the estimate is biased low
    (with the paper's sensors and gamma free in W6 = 6 m/s turbulence, 5-12 % low: docs/
    realistic-sensors-notes.md). Read as a measurement, the reading's density has the factor
    1 / gamma of the change of variables from the gust, -2 log(gamma) per sample in this
    cost's units (-2 log p), where the pitot dominates the gust's one-step uncertainty; with
    noisy sensors, to first order (the gust's variance given its neighbours, q / 2, against the
    sensors'), the fraction kappa = (q / 2 + R_ub) / (q / 2 + R_ub + gamma^2 W_ur) of it
    (q: the turbulence's increment variance per sample, R_ub the GNSS u^b variance, W_ur the
    pitot's input-noise variance): 1 for perfect sensors, 0.16 for ``real``'s values at cruise
    (0.0047, 0.0064, 1.27 x 0.045). A sample without a reading (input-noise variance
    NO_INFORMATION) has none: the weight per sample is W_ur times its inverse input-noise
    variance (1 for a reading, W_ur / 1e6 without), so a dropout does not pull gamma up."""
    L = P["U"].shape[1] - 1
    if s.gamma_jacobian_auto:
        return sum(-2.0 * _jacobian_fraction(P, j, s) * ca.log(PS[j][5]) for j in range(1, L + 1))
    kappa = s.gamma_jacobian_weight
    if kappa <= 0.0:
        return ca.DM(0.0)
    return sum(-2.0 * kappa * s.W[6] * P["Wu_inv"][3, j] * ca.log(PS[j][5]) for j in range(1, L + 1))


def _jacobian_fraction(P, j: int, s: Settings):
    """kappa_j = (q / 2 + R_ub) / (q / 2 + R_ub + gamma^2 W_ur) for sample j of the window
    (``Settings.gamma_jacobian_auto``; _pitot_jacobian's docstring), from the window's data:
    q = W_t sigma_u^2 2 dt V_a-bar / L_u (model.turbulence_noise's scale, squared), the
    body-x turbulence's increment variance per sample at the sample's altitude and the W6 in
    use (eq. 8, 11, 20; V_a-bar with the arrival steady wind), R_ub and W_ur the sample's u^b
    measurement and u_r^m input-noise variances (NO_INFORMATION without a reading: kappa
    about 0), gamma the arrival mean's. All are data or the arrival mean, not decision
    variables: the term keeps its -2 kappa log(gamma) shape. With `real`'s values at cruise,
    0.14 at 200 m in W6 = 6 m/s, 0.24 in W6 = 12."""
    scale = model.turbulence_noise(P["U"][:, j], P["p_hat"], ca.DM.ones(NX), s.dt, P["w6"])[0]  # eq. 20, body x
    q = s.W[0] * scale ** 2
    r_ub = 1.0 / P["R_inv"][1, j]
    w_ur = 1.0 / P["Wu_inv"][3, j]
    return (0.5 * q + r_ub) / (0.5 * q + r_ub + P["p_hat"][5] ** 2 * w_ur)


class _Layout:
    """Named slices of the decision vector."""

    def __init__(self):
        self.idx: dict[str, slice] = {}
        self.n = 0
        self.symbols = []

    def take(self, name: str, size: int):
        self.idx[name] = slice(self.n, self.n + size)
        self.n += size
        v = ca.SX.sym(name, size)
        self.symbols.append(v)
        return v

    def vector(self):
        return ca.vertcat(*self.symbols)


class _WindowNLP:
    """Common part: bounds, the shifted warm start, reading a solution."""

    name = ""

    def __init__(self, settings: Settings):
        self.s = settings
        self.L = settings.window
        self.dt = settings.dt
        self.colloc = legendre_collocation(settings.collocation_degree)
        self._build()
        self._bounds()
        self._shift_idx = self._shift_index()
        self._buffers()

    # per-formulation: _build sets self.layout and self.solver; _p_slots lists the slices
    # holding p; _after_shift fixes what the plain stage shift cannot.

    def _bounds(self):
        lbw = -np.inf * np.ones(self.layout.n)
        ubw = np.inf * np.ones(self.layout.n)
        for sl in self._p_slots():
            lbw[sl], ubw[sl] = self.s.p_min, self.s.p_max
        self.lbw, self.ubw = lbw, ubw

    def _buffers(self):
        """The solver is called through buffered.BufferedCall (no DM conversion per call)."""
        self._call = BufferedCall(self.solver, outputs=("x", "f"))
        self._call.inputs["lbx"][:, 0], self._call.inputs["ubx"][:, 0] = self.lbw, self.ubw  # lbg = ubg = 0

    def initial_guess(self, x_hat: np.ndarray, p_hat: np.ndarray) -> np.ndarray:
        """The cold start: the arrival mean everywhere, zero noise."""
        idx, w0 = self.layout.idx, np.zeros(self.layout.n)
        for sl in self._p_slots():
            w0[sl] = p_hat
        for j in range(self.L + 1):
            w0[idx[f"x{j}"]] = x_hat
        for name, sl in idx.items():
            if name.startswith("th"):
                w0[sl] = np.tile(x_hat, self.colloc.degree)
        return np.clip(w0, self.lbw, self.ubw)

    def shift(self, prev: np.ndarray) -> np.ndarray:
        """The warm start: the previous solution shifted by one sample, the last repeated."""
        w0 = prev[self._shift_idx]
        self._after_shift(w0)
        return np.clip(w0, self.lbw, self.ubw)

    def _shift_index(self) -> np.ndarray:
        """w0 = prev[index]: each stage's variables taken from the next stage, the last repeated."""
        idx, L = self.layout.idx, self.L
        index = np.arange(self.layout.n)
        for name, sl in idx.items():
            kind, j = name.rstrip("0123456789"), name[len(name.rstrip("0123456789")):]
            if j:
                last = L if kind in ("x", "eu", "p") else L - 1
                index[sl] = np.arange(self.layout.n)[idx[f"{kind}{min(int(j) + 1, last)}"]]
        return index

    def _after_shift(self, w0: np.ndarray) -> None:
        pass

    def first(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_0, p) of a solution: the window start, for the next arrival cost."""
        return w[self.layout.idx["x0"]], w[self._p_slots()[0]]

    def last(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x_L, eta_u,L, p) of a solution: the estimate at the newest sample."""
        idx = self.layout.idx
        return w[idx[f"x{self.L}"]], w[idx[f"eu{self.L}"]], w[self._p_slots()[-1]]

    def solve(self, w0: np.ndarray, par: np.ndarray):
        """-> (w, ok, status, iterations, cost)."""
        w, f = self._call(x0=w0, p=par)
        w = w.ravel()
        stats = self._call.stats()
        status = str(stats["return_status"])
        ok = self._success(stats) and bool(np.all(np.isfinite(w)))
        return w, ok, status, int(stats["iter_count"]), float(f[0, 0])

    def _success(self, stats) -> bool:
        return bool(stats["success"])


def _ipopt_options(s: Settings) -> dict:
    return {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": s.max_iter, "ipopt.tol": s.tol}


class CollocationNLP(_WindowNLP):
    """The paper's formulation, solved by IPOPT (solver ``ipopt``)."""

    name = "ipopt"

    def _p_slots(self):
        return [self.layout.idx["p"]]

    def _build(self):
        s, L, dt = self.s, self.L, self.dt
        d, C, D = self.colloc.degree, self.colloc.C, self.colloc.D
        lay = self.layout = _Layout()
        P, par = _parameters(L)
        p = lay.take("p", NP)
        X, EU = [], []
        for j in range(L + 1):
            X.append(lay.take(f"x{j}", NX))
            EU.append(lay.take(f"eu{j}", NE))
        TH, EV = [], []
        for j in range(L):
            TH.append(lay.take(f"th{j}", NX * d))
            EV.append(lay.take(f"ev{j}", NX))
        arrival, res, wres = _least_squares(P, X, [p] * (L + 1), EU, EV, np.array(s.W[:3]))
        J = arrival + ca.sum1(wres * res ** 2) + _pitot_jacobian(P, [p] * (L + 1), s)
        g = []
        for j in range(L):
            u = model.corrected_input(P["U"][:, j], EU[j])
            th = ca.reshape(TH[j], NX, d)
            noise = model.turbulence_noise(u, p, EV[j], dt, P["w6"])  # integrates to w over one interval
            thetas = [X[j]] + [th[:, i] for i in range(d)]
            for i in range(1, d + 1):  # eq. 26 on tau in [0, 1]
                slope = sum(C[r, i] * thetas[r] for r in range(d + 1))
                g.append(slope - (dt * model.turbulence_rate(thetas[i], u, p) + noise))
            g.append(X[j + 1] - sum(D[r] * thetas[r] for r in range(d + 1)))  # eq. 27
        nlp = {"x": lay.vector(), "p": par, "f": J, "g": ca.vertcat(*g)}
        self.solver = ca.nlpsol("mhe_ipopt", "ipopt", nlp, _ipopt_options(s))


class EliminatedNLP(_WindowNLP):
    """Collocation states eliminated, stage-ordered, Gauss-Newton Hessian (``fast``, ``rti``)."""

    def __init__(self, settings: Settings, method: str):
        self.method = method
        self.name = method
        super().__init__(settings)

    def _p_slots(self):
        return [self.layout.idx[f"p{j}"] for j in range(self.L + 1)]

    def _after_shift(self, w0):
        idx = self.layout.idx
        w0[idx["eun"]] = w0[idx[f"eu{self.L}"]]

    def _build(self):
        s, L, dt = self.s, self.L, self.dt
        step = linear_transition(self.colloc.degree)
        lay = self.layout = _Layout()
        P, par = _parameters(L)
        X, PS, EU, EV = [], [], [], []
        nx, nu = [], []
        for j in range(L):
            X.append(lay.take(f"x{j}", NX))
            PS.append(lay.take(f"p{j}", NP))
            EU.append(lay.take(f"eu{j}", NE))
            EV.append(lay.take(f"ev{j}", NX))
            nx.append(NX + NP)
            nu.append(NE + NX)
        eun = lay.take("eun", NE)  # the newest eta_u, a control of stage L-1 ...
        nu[-1] += NE
        X.append(lay.take(f"x{L}", NX))
        PS.append(lay.take(f"p{L}", NP))
        EU.append(lay.take(f"eu{L}", NE))  # ... carried into the last stage's state
        nx.append(NX + NP + NE)
        nu.append(0)
        arrival, r, wr = _least_squares(P, X, PS, EU, EV, np.array(s.W[:3]))
        g = []
        for j in range(L):
            u = model.corrected_input(P["U"][:, j], EU[j])
            lam = -dt * model.vbar_a(u, PS[j]) / model.length_scales(u[7])  # eq. 19 over one interval
            phi, psi = step(lam)
            g += [X[j + 1] - (phi * X[j] + psi * model.turbulence_noise(u, PS[j], EV[j], dt, P["w6"])),
                  PS[j + 1] - PS[j]]
        g.append(EU[L] - eun)
        w = lay.vector()
        jac = _pitot_jacobian(P, PS, s)
        nlp = {"x": w, "p": par, "f": arrival + ca.sum1(wr * r ** 2) + jac, "g": ca.vertcat(*g)}
        self._objective = BufferedCall(ca.Function("mhe_objective", [w, par], [nlp["f"]]))
        Jr = ca.jacobian(r, w)
        # + the exact Hessian of the arrival term and of the pitot's log-Jacobian (2 kappa / gamma^2
        # per sample: convex)
        H = 2.0 * ca.mtimes(Jr.T, ca.mtimes(ca.diag(wr), Jr)) + ca.hessian(arrival, w)[0] + ca.hessian(jac, w)[0]
        lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", nlp["g"].shape[0])
        hess = ca.Function("nlp_hess_l", [w, par, lam_f, lam_g], [lam_f * H],
                           ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
        qp = {"N": L, "nx": nx, "nu": nu, "ng": [0] * (L + 1), "inf": 1e4, "error_on_fail": False,
              "hpipm": {"iter_max": 50, "warm_start": 0, "mode": "speed", "mu0": HPIPM_MU0}}
        options = {"qpsol": "hpipm", "qpsol_options": qp, "print_header": False, "print_iteration": False,
                   "print_status": False, "print_time": False, "error_on_fail": False, "calc_lam_p": False}
        # Both keep sqpmethod's line search. Without it (full steps, as Diehl et al.'s RTI) the
        # paper flight gave the same RMSEs 0.04 ms faster, but the live ALFA replay
        # (test_alfa_replay, irregular real inputs) put the mean wind 14-46 deg off ArduPilot's
        # in 4 runs, against 1-14 deg with it.
        if self.method == "fast":  # to convergence (KKT tolerances: primal, dual)
            options.update(max_iter=s.max_iter, tol_pr=s.sqp_tol, tol_du=s.sqp_tol)
        else:
            options.update(max_iter=s.rti_iterations)
        solver = ca.nlpsol(f"mhe_{self.method}", "sqpmethod", nlp, {**options, "hess_lag": hess})
        self.compiled = ""
        if s.codegen:
            compiled, where = codegen.compiled_nlpsol(solver, "sqpmethod", options)
            if compiled is None:
                codegen.LOG.warning("%s; the MHE's NLP runs interpreted (the same results, slower)", where)
            else:
                solver, self.compiled = compiled, where
        self.solver = solver

    def cost(self, w: np.ndarray, par: np.ndarray) -> float:
        """The window's objective at ``w`` (what ``solve`` returns as its cost)."""
        return float(self._objective(w, par)[0][0, 0])

    def _success(self, stats) -> bool:
        if self.method == "rti":  # a fixed number of steps by design: "maximum iterations" is the normal end
            return stats["return_status"] in ("Maximum_Iterations_Exceeded", "Solve_Succeeded")
        # fast: converged, or no step left that changes the iterate (a Gauss-Newton SQP ends there
        # when the dual tolerance sits below the cost's rounding)
        return stats["return_status"] in ("Solve_Succeeded", "Search_Direction_Becomes_Too_Small")


def make_window_nlp(settings: Settings) -> _WindowNLP:
    if settings.solver == "ipopt":
        return CollocationNLP(settings)
    return EliminatedNLP(settings, settings.solver)
