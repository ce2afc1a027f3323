"""The same estimation problem through do-mpc's MHE class, for ``airdata bench``.

What a user would otherwise pick: do-mpc (CasADi-based; ``do_mpc.estimator.MHE``) with
our model equations (``airdata_estimator.model``: eq. 19 for the turbulence, eq. 24 for
the measurements), our window L, the data of the benchmark flight and our weights, as far
as its API allows. Where it differs from our MHE (mhe.py), because do-mpc's MHE has no
place for it:

- the arrival cost is do-mpc's: fixed weights c P0^-1 around the previous window's
  estimate, no unscented update of the arrival covariance (eq. 31-46), no excitation-
  scheduled c (the default config's straight-flight c = 20 is used throughout);
- the input noise: do-mpc estimates the inputs as variables and weighs their measured
  values as measurements, so eta_u (eq. 16-18) is do-mpc's measurement noise on "measured
  inputs"; attitude and altitude are measured inputs with a very large weight (the paper
  takes them as exact);
- the process noise is additive on the ODE (do-mpc's ``process_noise``) with one constant
  weight per axis: eq. 20's scale sigma sqrt(2 dT Va/L) is evaluated at the flight's first
  sample (altitude, cruise airspeed 18 m/s, W6 = 6 m/s), not per sample;
- no R switch in manoeuvres (eq. 57-58: R_normal throughout), no per-sample weights;
- Radau collocation (the only kind do-mpc offers), degree 5, against our Legendre degree 5;
- the window: do-mpc's n_horizon = L intervals with a measurement at the end of each (L
  measurements; ours has L + 1 samples).

The solve time is IPOPT's own (``t_wall_total``), as for our modes; the whole tick is
do-mpc's ``make_step`` (IPOPT plus do-mpc's bookkeeping), what its user gets.
"""
from __future__ import annotations

import time
import warnings


def _import_do_mpc():
    import importlib.util  # noqa: F401  (do-mpc uses importlib.util without importing it)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # its optional PyTorch feature warns at import
        import do_mpc
    return do_mpc


class DoMpcReplay:
    """The benchmark's samples through do-mpc's MHE, one ``step`` per sample; ``result()``:
    (estimate rows of every tick, and per valid tick the IPOPT time (ms), the make_step time
    (ms) and the iterations, and the number of failed solves), as ``cmd_bench.bench_row``
    takes them."""

    mode = "do-mpc"

    def __init__(self, window: int, first_sample):
        import numpy as np

        from airdata_estimator import model as m
        from airdata_estimator.samples import input_vector
        from airdata_estimator.settings import load_settings

        do_mpc = _import_do_mpc()
        self.window = window
        s = load_settings("default", window=window)
        dt = s.dt
        mdl = do_mpc.model.Model("continuous", "SX")
        x = mdl.set_variable("_x", "xt", (m.NX, 1))
        u = mdl.set_variable("_u", "u", (m.NU, 1))
        p = mdl.set_variable("_p", "p", (m.NP, 1))
        mdl.set_rhs("xt", m.turbulence_rate(x, u, p), process_noise=True)
        mdl.set_meas("z", m.measurement(x, u, p), meas_noise=True)
        mdl.set_meas("u_meas", u, meas_noise=True)
        mdl.setup()

        mhe = do_mpc.estimator.MHE(mdl, ["p"])
        mhe.settings.n_horizon = window
        mhe.settings.t_step = dt
        mhe.settings.meas_from_data = True
        mhe.settings.collocation_deg = s.collocation_degree
        mhe.settings.store_lagr_multiplier = False
        mhe.settings.store_solver_stats = ["success", "t_wall_total", "iter_count"]
        mhe.settings.supress_ipopt_output()
        mhe.settings.nlpsol_opts.update({"ipopt.max_iter": s.max_iter, "ipopt.tol": s.tol, "record_time": True})

        first = input_vector(first_sample)
        h0 = float(first[7])
        sigma = np.asarray(m.turbulence_intensity(h0, 6.0)).ravel()
        scale = sigma * np.sqrt(2.0 * dt * 18.0 / np.asarray(m.length_scales(h0)).ravel())  # eq. 20, m/s per unit noise
        # dx/dt = f + w_c held over dT adds dT w_c to x: eta = dT w_c / scale, weight 1/W_q
        P_w = np.diag((dt / scale) ** 2 / np.asarray(s.W[:3]))
        P_v = np.diag([1.0 / s.R_normal[0], 1.0 / s.R_normal[1], *(1.0 / np.asarray(s.W[3:7])), 1e8, 1e8, 1e8, 1e8])
        P0 = np.asarray(s.P0)
        mhe.set_default_objective(P_x=np.diag(s.arrival_weight / P0[:3]), P_v=P_v,
                                  P_p=np.diag(s.arrival_weight / P0[3:]), P_w=P_w)
        big = 1e3  # do-mpc takes finite bounds best; the steady wind is unbounded in ours
        mhe.bounds["lower", "_p_est", "p"] = np.maximum(np.asarray(s.p_min), -big)
        mhe.bounds["upper", "_p_est", "p"] = np.minimum(np.asarray(s.p_max), big)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)  # CasADi 3.8 on do-mpc's numpy calls (legacy result types)
            mhe.setup()
        mhe.x0 = np.asarray(s.x0)
        mhe.p_est0 = np.asarray(s.p0)
        mhe.u0 = first
        mhe.set_initial_guess()
        self.mhe = mhe
        self.k = 0
        self.rows, self.step_ms, self.ipopt_ms, self.iterations, self.failed = [], [], [], [], 0

    def step(self, sample) -> None:
        import numpy as np

        from airdata_estimator.samples import SolverInfo, input_vector, make_estimate

        mhe = self.mhe
        ut = input_vector(sample)
        y = np.concatenate([[sample.fz, ut[0]], ut])
        t0 = time.perf_counter()
        xt = np.asarray(mhe.make_step(y)).ravel()
        elapsed = time.perf_counter() - t0
        pe = np.asarray(mhe.p_est0.cat).ravel()  # the newest estimate (data._p holds the previous one)
        stats = mhe.solver_stats
        ok = bool(stats.get("success", False))
        valid = self.k >= self.window
        self.k += 1
        info = SolverInfo("do-mpc", ok, str(stats.get("return_status", "")), int(stats.get("iter_count", 0)),
                          elapsed, float("nan"))
        u_est = np.asarray(mhe.data._u[-1]).ravel()
        self.rows.append(make_estimate(sample.t, xt, pe, np.zeros((9, 9)), u_est, sample.fz, valid, info).row())
        if valid:
            self.step_ms.append(1e3 * elapsed)
            self.ipopt_ms.append(1e3 * float(stats.get("t_wall_total", np.nan)))
            self.iterations.append(info.iterations)
            self.failed += not ok

    def result(self):
        return self.rows, self.ipopt_ms, self.step_ms, self.iterations, self.failed
