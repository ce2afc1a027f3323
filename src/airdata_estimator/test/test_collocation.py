"""Direct collocation of the turbulence ODE (seed eq. 26-29) against its analytic solution."""
import math

import numpy as np
import pytest

from airdata_estimator.collocation import legendre_collocation, linear_transition


@pytest.mark.parametrize("d", [3, 5])
def test_collocation_matches_the_exact_solution(d):
    """dx/dt = -a x + w/dT on one interval, w constant: x(dT) = e^{-a dT} x0 + (1 - e^{-a dT}) w / (a dT).
    Solve the d gradient conditions (eq. 26) for theta_1..d, then x(1) by continuity (eq. 27)."""
    col = legendre_collocation(d)
    assert col.tau[0] == 0.0 and np.all(np.diff(col.tau) > 0) and col.tau[-1] < 1.0  # eq. 28
    dt = 0.1
    for a, x0, w in [(18.0 / 263.0, 0.7, 0.05), (18.0 / 20.0, -1.2, 0.3), (5.0, 2.0, -0.4)]:
        # sum_r C[r, i] theta_r = dT (-a theta_i) + w, i = 1..d  (linear in theta_1..d)
        A = col.C[1:, 1:].T + dt * a * np.eye(d)
        b = w - col.C[0, 1:] * x0
        theta = np.concatenate([[x0], np.linalg.solve(A, b)])
        x1 = col.D @ theta
        exact = math.exp(-a * dt) * x0 + (1 - math.exp(-a * dt)) * w / (a * dt)
        assert x1 == pytest.approx(exact, abs=1e-6 if d == 3 else 1e-12)


def test_lagrange_bases_are_a_partition_of_unity():
    col = legendre_collocation(5)
    assert col.D.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(col.C.sum(axis=0), 0.0, atol=1e-9)  # derivative of a constant


@pytest.mark.parametrize("d", [1, 2, 3, 5, 6])
def test_linear_transition_equals_the_explicit_collocation_solve(d):
    """The eliminated step (Pade form) is the same number as solving eq. 26-27 for theta."""
    col = legendre_collocation(d)
    step = linear_transition(d)
    for lam, x0, n in [(-0.004, 0.7, 0.05), (-0.09, -1.2, 0.3), (-0.5, 2.0, -0.4), (-3.0, 0.1, 1.0)]:
        A = col.C[1:, 1:].T - lam * np.eye(d)  # sum_r C[r, i] theta_r = lam theta_i + n
        theta = np.concatenate([[x0], np.linalg.solve(A, n - col.C[0, 1:] * x0)])
        phi, psi = (float(v) for v in step(lam))
        assert phi * x0 + psi * n == pytest.approx(col.D @ theta, rel=1e-12, abs=1e-14)
    phi, psi = (float(v) for v in step(-1e-9))  # no cancellation near lam = 0: psi -> 1
    assert phi == pytest.approx(1.0 - 1e-9, abs=1e-15) and psi == pytest.approx(1.0, abs=1e-9)
