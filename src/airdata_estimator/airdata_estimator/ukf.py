"""Unscented arrival-cost update (seed section III-A, eq. 31-46; Qu & Hahn 2009).

Augmented state a = (x, p, q_x, q_p, r, eta_u), n_a = 24 for the seed's model; its
covariance is blockdiag(P, Q, R, W_u) (eq. 32). Sigma points (eq. 33) with the scaling
n_a + kappa; weights kappa/(n_a + kappa) for the centre and 1/(2(n_a + kappa)) otherwise
(eq. 34). The paper's kappa = -21 gives a central weight of -7.

What we implement (the printed eq. 35-46 have typos, see seed-errata.md):
  propagate every sigma point (eq. 35-36) and predict its measurement (eq. 37);
  mean:        x_pred = sum_i W_i chi_i,  z_pred = sum_i W_i gamma_i        (eq. 39-41)
  covariances about the propagated CENTRAL point (chi_0, gamma_0), not the mean:
      P_x  = sum_i W_i (chi_i - chi_0)(chi_i - chi_0)^T
      P_z  = sum_i W_i (gamma_i - gamma_0)(gamma_i - gamma_0)^T
      P_xz = sum_i W_i (chi_i - chi_0)(gamma_i - gamma_0)^T
  The i = 0 term vanishes, so only the positive weights remain and [[P_x, P_xz],
  [P_xz^T, P_z]] is positive semidefinite for any kappa > -n_a: this is Julier and
  Uhlmann's modified form (the plain weighted covariance plus (mean - chi_0)(...)^T),
  which keeps the covariance positive definite with the negative central weight.
  update:      K = P_xz P_z^-1,  P = P_x - K P_z K^T                       (eq. 45-46)
  P is a Schur complement of that PSD matrix, hence PSD too. For a linear model chi_0
  is the mean and all of this is exactly the Kalman filter (tested).
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np


@dataclasses.dataclass(frozen=True)
class UTResult:
    mean: np.ndarray  # predicted mean of the state, (n,)
    P_pred: np.ndarray  # predicted covariance, (n, n)
    z_pred: np.ndarray  # predicted measurement, (m,)
    P_z: np.ndarray  # (m, m)
    P_xz: np.ndarray  # (n, m)
    P_upd: np.ndarray  # updated covariance, (n, n)
    gain: np.ndarray  # (n, m)

    def updated_mean(self, z: np.ndarray) -> np.ndarray:
        return self.mean + self.gain @ (z - self.z_pred)


def matrix_sqrt(A: np.ndarray) -> np.ndarray:
    """S with S S^T = A: Cholesky, or for a numerically semidefinite A the symmetric
    square root with negative round-off eigenvalues clipped to zero."""
    try:
        return np.linalg.cholesky(A)
    except np.linalg.LinAlgError:
        vals, vecs = np.linalg.eigh(0.5 * (A + A.T))
        return vecs * np.sqrt(np.clip(vals, 0.0, None))


def sigma_points(mean: np.ndarray, cov: np.ndarray, kappa: float) -> tuple[np.ndarray, np.ndarray]:
    """Sigma points (2n+1, n) and weights (2n+1,), eq. 33-34. ``cov`` must be PSD."""
    n = mean.size
    if not n + kappa > 0.0:
        raise ValueError(f"n + kappa must be positive (n = {n}, kappa = {kappa})")
    S = matrix_sqrt((n + kappa) * cov)
    pts = np.vstack([mean, mean + S.T, mean - S.T])
    w = np.full(2 * n + 1, 1.0 / (2.0 * (n + kappa)))
    w[0] = kappa / (n + kappa)
    return pts, w


def unscented_update(aug_mean: np.ndarray, aug_cov: np.ndarray, kappa: float,
                     transform: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]) -> UTResult:
    """One predict/update of the state part of the augmented state.

    ``transform(sigma)``: (N, n_a) sigma points -> ((N, n) propagated states,
    (N, m) their predicted measurements, noise included).
    """
    pts, w = sigma_points(aug_mean, aug_cov, kappa)
    chi, gam = transform(pts)
    mean = w @ chi
    z_pred = w @ gam
    dx = chi - chi[0]
    dz = gam - gam[0]
    P_x = (w[:, None] * dx).T @ dx
    P_z = (w[:, None] * dz).T @ dz
    P_xz = (w[:, None] * dx).T @ dz
    gain = np.linalg.solve(P_z.T, P_xz.T).T
    P_upd = P_x - gain @ P_z @ gain.T
    P_upd = 0.5 * (P_upd + P_upd.T)
    return UTResult(mean, P_x, z_pred, P_z, P_xz, P_upd, gain)
