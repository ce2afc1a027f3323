"""Direct collocation on one interval (seed eq. 26-29): Legendre roots and Lagrange bases.

On the normalised interval tau in [0, 1] the points are tau_0 = 0 and the d roots of the
shifted Legendre polynomial (eq. 28). The state is the Lagrange polynomial through
theta_0 .. theta_d (eq. 29). ``C[r, i]`` is the derivative of basis r at tau_i (the
gradient condition, eq. 26, reads sum_r C[r, i] theta_r = dT * rhs(theta_i) for i >= 1),
and ``D[r]`` its value at tau = 1 (the continuity condition, eq. 27:
x_{j+1} = sum_r D[r] theta_r; with Legendre roots tau_d < 1, so x_{j+1} is not theta_d).
"""
from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np


@dataclasses.dataclass(frozen=True)
class Collocation:
    tau: np.ndarray  # (d+1,)
    C: np.ndarray  # (d+1, d+1): C[r, i] = dGamma_r/dtau at tau_i
    D: np.ndarray  # (d+1,): Gamma_r(1)

    @property
    def degree(self) -> int:
        return len(self.tau) - 1


def legendre_collocation(d: int) -> Collocation:
    tau = np.append(0.0, ca.collocation_points(d, "legendre"))
    C = np.zeros((d + 1, d + 1))
    D = np.zeros(d + 1)
    for r in range(d + 1):
        basis = np.poly1d([1.0])
        for m in range(d + 1):
            if m != r:
                basis *= np.poly1d([1.0, -tau[m]]) / (tau[r] - tau[m])
        D[r] = basis(1.0)
        deriv = np.polyder(basis)
        C[r, :] = deriv(tau)
    return Collocation(tau, C, D)


def linear_transition(d: int) -> ca.Function:
    """(phi, psi)(lam): the collocation step of the LINEAR scalar ODE dx/dtau = lam x + n
    (n constant over the interval), solved exactly for the collocation states:
    x(1) = phi(lam) x(0) + psi(lam) n.

    The turbulence model (eq. 19-20) is linear in the state with coefficients constant over
    an interval (V_a-bar, L, the noise), so the d collocation states of eq. 26 can be
    eliminated exactly instead of being NLP variables. Collocation at the Legendre roots is
    the d-stage Gauss-Legendre Runge-Kutta method, whose stability function is the (d, d)
    Pade approximant of exp (Hairer & Wanner, Solving ODEs II, IV.3):
        phi(lam) = P(lam) / P(-lam),  P(lam) = sum_k (2d-k)! d! / ((2d)! k! (d-k)!) lam^k.
    The constant forcing shifts the fixed point (sum_r C[r, i] = 0), so
    psi(lam) = (phi(lam) - 1) / lam = 2 (odd part of P)(lam) / (lam P(-lam)), written as a
    polynomial so that it has no cancellation at small lam. Tested against the explicit
    solve of eq. 26-27 with the matrices above."""
    from math import factorial

    coef = [factorial(2 * d - k) * factorial(d) / (factorial(2 * d) * factorial(k) * factorial(d - k))
            for k in range(d + 1)]
    lam = ca.SX.sym("lam")
    p_plus = sum(c * lam ** k for k, c in enumerate(coef))
    p_minus = sum(c * (-lam) ** k for k, c in enumerate(coef))
    odd_over_lam = sum(2.0 * c * lam ** (k - 1) for k, c in enumerate(coef) if k % 2)
    return ca.Function("linear_transition", [lam], [p_plus / p_minus, odd_over_lam / p_minus])
