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
