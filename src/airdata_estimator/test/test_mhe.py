"""What the MHE computes besides its NLP (the estimator itself is tested on simulated flights, test/)."""
import math

import numpy as np
import pytest

from airdata_estimator.samples import heading_range, wrap_angle


def test_heading_range_is_that_of_the_unwrapped_headings():
    rng = np.random.default_rng(5)
    for _ in range(200):
        yaw = np.cumsum(rng.normal(0.0, 0.3, 21)) + rng.uniform(-10.0, 10.0)
        wrapped = list((yaw + math.pi) % (2.0 * math.pi) - math.pi)  # as an AHRS reports them
        u = np.unwrap(wrapped)
        assert heading_range(wrapped) == pytest.approx(u.max() - u.min(), abs=1e-12)


def test_heading_range_across_the_wrap_and_of_one_value():
    assert heading_range([math.pi - 0.05, -math.pi + 0.05]) == pytest.approx(0.1)  # through south, not round
    assert heading_range([0.3]) == 0.0


def test_wrap_angle_keeps_the_direction_in_minus_pi_to_pi():
    a = np.linspace(-20.0, 20.0, 401)
    w = wrap_angle(a)
    assert np.all((w >= -math.pi) & (w < math.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-12)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi) and wrap_angle(0.25) == pytest.approx(0.25)


def _pitot_jacobian_function(s, L):
    """(the window's parameter symbols, f(parameter vector, gamma per sample) -> the pitot's
    log-Jacobian term of mhe_nlp._pitot_jacobian with settings s), gamma free per sample."""
    import casadi as ca

    from airdata_estimator.mhe_nlp import _parameters, _pitot_jacobian

    P, par = _parameters(L)
    gamma = ca.SX.sym("gamma", L + 1)
    PS = [ca.vertcat(ca.SX.zeros(5), gamma[j]) for j in range(L + 1)]
    return P, ca.Function("pitot_jacobian", [par, gamma], [ca.SX(_pitot_jacobian(P, PS, s))])


@pytest.mark.parametrize("kappa", [0.0, 0.15, 1.0])
def test_the_pitot_jacobian_is_minus_two_kappa_log_gamma_per_pitot_sample(kappa):
    """mhe_nlp._pitot_jacobian (Settings.gamma_jacobian_weight, auto off): -2 kappa log(gamma) for each of
    samples 1..L that has a reading; a sample without one (input-noise variance NO_INFORMATION)
    adds W_ur / 1e6 of it, so a pitot dropout does not pull gamma up."""
    from airdata_estimator.mhe import NO_INFORMATION
    from airdata_estimator.mhe_nlp import parameters
    from airdata_estimator.settings import load_settings

    s = load_settings("real", gamma_jacobian_weight=kappa, gamma_jacobian_auto=False)
    L = 4
    P, f = _pitot_jacobian_function(s, L)
    wu_inv = np.tile(1.0 / np.array(s.W[3:])[:, None], (1, L + 1))
    wu_inv[3, 2] = 1.0 / NO_INFORMATION  # sample 2 without a reading
    zeros = np.zeros
    vec = parameters(zeros(P["U"].shape), zeros(P["Z"].shape), zeros(3), zeros(6), zeros(P["P_inv"].shape),
                     zeros(P["R_inv"].shape), wu_inv, 0.0, 0.0)
    g = np.full(L + 1, 1.13)
    expected = -2.0 * kappa * (L - 1 + s.W[6] / NO_INFORMATION) * math.log(1.13)
    assert float(f(vec, g)) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_the_auto_pitot_jacobian_takes_kappa_from_the_turbulence_and_the_sensors():
    """Settings.gamma_jacobian_auto (mhe_nlp._jacobian_fraction): kappa_j = (q/2 + R_ub) /
    (q/2 + R_ub + gamma^2 W_ur) per sample, q = sigma_u^2 2 dt V / L_u (eq. 8, 11, 20), here
    checked against the formula by hand at 200 m and 18 m/s in W6 = 6 and 12: 0.14 and 0.24
    with `real`'s R_ub 0.0064 and W_ur 0.045 at gamma 1.13; stronger turbulence, larger kappa;
    a sample without a reading has kappa about 0."""
    from airdata_estimator.mhe import NO_INFORMATION
    from airdata_estimator.mhe_nlp import parameters
    from airdata_estimator.settings import load_settings

    s = load_settings("real", gamma_jacobian_auto=True)
    L = 4
    P, f = _pitot_jacobian_function(s, L)
    U = np.zeros(P["U"].shape)
    U[0, :], U[3, :], U[7, :] = 18.0, 18.0 / 1.13, 200.0  # u^b 18 m/s level with no wind, attitude 0, h 200 m
    r_inv = np.tile(1.0 / np.array(s.R_normal)[:, None], (1, L + 1))
    wu_inv = np.tile(1.0 / np.array(s.W[3:])[:, None], (1, L + 1))
    wu_inv[3, 2] = 1.0 / NO_INFORMATION  # sample 2 without a reading
    p_hat = np.array([0.0, 0.0, 0.0, 0.01, 0.5, 1.13])
    g = np.full(L + 1, 1.13)
    kappas = []
    for w6 in (6.0, 12.0):
        vec = parameters(U, np.zeros(P["Z"].shape), np.zeros(3), p_hat, np.zeros(P["P_inv"].shape), r_inv, wu_inv,
                         0.0, w6)
        sigma_u = 0.1 * w6 / (0.177 + 0.0027 * 200.0) ** 0.4
        L_u = 200.0 / (0.177 + 0.0027 * 200.0) ** 1.2
        q = s.W[0] * sigma_u ** 2 * 2.0 * s.dt * 18.0 / L_u
        k = (q / 2 + s.R_normal[1]) / (q / 2 + s.R_normal[1] + 1.13 ** 2 * s.W[6])
        k_none = (q / 2 + s.R_normal[1]) / (q / 2 + s.R_normal[1] + 1.13 ** 2 * NO_INFORMATION)
        expected = -2.0 * (3 * k + k_none) * math.log(1.13)
        assert float(f(vec, g)) == pytest.approx(expected, rel=1e-9)
        kappas.append(k)
    assert kappas[0] == pytest.approx(0.14, abs=0.005) and kappas[1] == pytest.approx(0.24, abs=0.005)


@pytest.mark.parametrize("alpha", [0.0, 0.05, -0.1])
def test_holding_the_lift_line_weighs_only_the_direction_that_keeps_the_mean_lift(alpha):
    """hold_lift_line: along d = (-alpha, 1) in (K*C_L0, K*C_Lalpha) the weight is ``factor``
    times P_inv's; along the mean lift m = (1, alpha) and every other state and parameter
    nothing changes (m . d = 0); the result stays symmetric positive definite."""
    from airdata_estimator.mhe import NP, NX, hold_lift_line

    rng = np.random.default_rng(3)
    A = rng.normal(size=(NX + NP, NX + NP))
    P_inv = A @ A.T + 0.1 * np.eye(NX + NP)
    held = hold_lift_line(P_inv, 20.0, alpha)
    d, m = np.zeros(NX + NP), np.zeros(NX + NP)
    d[NX + 3:NX + 5], m[NX + 3:NX + 5] = (-alpha, 1.0), (1.0, alpha)
    assert d @ held @ d == pytest.approx(20.0 * (d @ P_inv @ d), rel=1e-12)
    assert m @ held @ m == pytest.approx(m @ P_inv @ m, rel=1e-12)
    others = [i for i in range(NX + NP) if i not in (NX + 3, NX + 4)]
    np.testing.assert_allclose(held[np.ix_(others, others)], P_inv[np.ix_(others, others)], rtol=1e-14)
    np.testing.assert_allclose(held, held.T, rtol=1e-14)
    assert np.all(np.linalg.eigvalsh(held) > 0.0)
    np.testing.assert_array_equal(hold_lift_line(P_inv, 1.0, alpha), P_inv)


def _level_samples(n):
    """Level flight north in still air at 18 m/s and alpha 0.03 rad, 10 Hz (eq. 1 with the
    X8's K C_L0 0.0118, K C_Lalpha 0.549; the pitot u_r / 1.1)."""
    from airdata_estimator.samples import Sample

    va, alpha = 18.0, 0.03
    fz = -va ** 2 * (0.0118 + 0.549 * alpha)
    return [Sample(0.1 * i, fz, 0.0, (va, 0.0, 0.0), (0.0, alpha, 0.0), va * math.cos(alpha) / 1.1, 100.0)
            for i in range(n)]


def test_the_cost_the_rti_solver_returns_is_the_windows_objective():
    """mhe_nlp.EliminatedNLP.cost (the guard below compares with it) at the solver's solution."""
    from airdata_estimator.mhe import MHE
    from airdata_estimator.settings import load_settings

    mhe = MHE(load_settings("real", codegen=False))
    seen = []
    solve = mhe.nlp.solve

    def spy(w0, par):
        out = solve(w0, par)
        seen.append((out[0], par, out[4]))
        return out

    mhe.nlp.solve = spy
    for sample in _level_samples(mhe.L + 3):
        mhe.step(sample)
    assert len(seen) == 3
    for w, par, cost in seen:
        assert mhe.nlp.cost(w, par) == pytest.approx(cost, rel=1e-9)


def test_an_rti_step_that_more_than_doubles_the_cost_is_rejected():
    """MHE.step: the tick's SQP steps end at more than twice the cost of the shifted previous
    solution they started from (seen on a straight Aerosonde flight: 33.5 -> 3.1e6, gamma 1.27
    -> 1.73 for the rest of the flight): the start is kept, and the tick counts as a failure.
    (Here the cost also went up 1000 times from the previous tick's, where the check looks.)"""
    from airdata_estimator.mhe import MHE
    from airdata_estimator.settings import load_settings

    mhe = MHE(load_settings("real", codegen=False))
    samples = _level_samples(mhe.L + 3)
    for sample in samples[:-1]:
        mhe.step(sample)
    solve, starts = mhe.nlp.solve, []

    def blown_up(w0, par):  # a step far away, at a huge cost
        w, ok, status, iterations, _ = solve(w0, par)
        starts.append(w0.copy())
        far = w.copy()
        for sl in mhe.nlp._p_slots():
            far[sl.start + 5] = 1.7  # gamma
        return far, ok, status, iterations, 1e3 * mhe.nlp.cost(w0, par)

    mhe.nlp.solve = blown_up
    e = mhe.step(samples[-1])
    assert mhe.failures == 1 and not e.solver.success and e.solver.status.startswith("step rejected")
    np.testing.assert_allclose(e.p, mhe.nlp.last(starts[0])[2])  # the start's newest parameters
    assert e.p[5] < 1.5  # not the blown-up step's 1.7
