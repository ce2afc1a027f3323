"""The unscented arrival-cost update: equal to the Kalman filter on a linear toy problem,
and positive semidefinite with the paper's negative central weight (kappa = -21)."""
import numpy as np
import pytest

from airdata_estimator.ukf import sigma_points, unscented_update


def _linear_problem(rng, n=9, nq=9, m=2, nu=4):
    A = np.eye(n) + 0.1 * rng.standard_normal((n, n))
    B = 0.3 * rng.standard_normal((n, nq))
    H = rng.standard_normal((m, n))
    Hu = rng.standard_normal((m, nu))  # input noise enters the measurement
    M = rng.standard_normal((n, n))
    P = M @ M.T / n + 0.1 * np.eye(n)
    Q = np.diag(rng.uniform(0.01, 0.5, nq))
    R = np.diag(rng.uniform(0.1, 1.0, m))
    Wu = np.diag(rng.uniform(0.01, 0.1, nu))
    return A, B, H, Hu, P, Q, R, Wu


def test_equals_kalman_filter_on_a_linear_problem():
    rng = np.random.default_rng(7)
    A, B, H, Hu, P, Q, R, Wu = _linear_problem(rng)
    n, nq, m, nu = 9, 9, 2, 4
    x = rng.standard_normal(n)
    z = rng.standard_normal(m)
    aug_mean = np.concatenate([x, np.zeros(nq + m + nu)])
    aug_cov = np.zeros((n + nq + m + nu,) * 2)
    aug_cov[:n, :n], aug_cov[n:n + nq, n:n + nq] = P, Q
    aug_cov[n + nq:n + nq + m, n + nq:n + nq + m] = R
    aug_cov[n + nq + m:, n + nq + m:] = Wu

    def transform(pts):
        chi = pts[:, :n] @ A.T + pts[:, n:n + nq] @ B.T
        return chi, chi @ H.T + pts[:, n + nq:n + nq + m] + pts[:, n + nq + m:] @ Hu.T

    res = unscented_update(aug_mean, aug_cov, kappa=-21.0, transform=transform)
    # Kalman filter
    x_pred = A @ x
    P_pred = A @ P @ A.T + B @ Q @ B.T
    S = H @ P_pred @ H.T + R + Hu @ Wu @ Hu.T
    K = P_pred @ H.T @ np.linalg.inv(S)
    np.testing.assert_allclose(res.mean, x_pred, atol=1e-6)
    np.testing.assert_allclose(res.P_pred, P_pred, atol=1e-6)
    np.testing.assert_allclose(res.P_z, S, atol=1e-6)
    np.testing.assert_allclose(res.gain, K, atol=1e-6)
    np.testing.assert_allclose(res.P_upd, P_pred - K @ S @ K.T, atol=1e-6)
    np.testing.assert_allclose(res.updated_mean(z), x_pred + K @ (z - H @ x_pred), atol=1e-6)


def test_negative_central_weight_keeps_covariance_psd():
    """A nonlinear map with kappa = -21 (central weight -7): the plain weighted covariance
    about the mean is indefinite (for |x|^2 it is -504 here), ours (about the central
    sigma point) is not."""
    rng = np.random.default_rng(3)
    n = 24
    mean = np.zeros(n)
    M = rng.standard_normal((n, n))
    cov = np.eye(n) + 0.01 * M @ M.T / n
    _, w = sigma_points(mean, cov, -21.0)
    assert w[0] == pytest.approx(-7.0) and w[1:].min() > 0

    def propagate(pts):
        return np.column_stack([np.sum(pts ** 2, axis=1), np.exp(pts[:, 2]), pts[:, 3] ** 3,
                                pts[:, 4] * pts[:, 5]])

    def transform(pts):
        chi = propagate(pts)
        return chi, np.column_stack([chi[:, 0] + chi[:, 1] ** 2 + pts[:, 10], np.tanh(chi[:, 2]) + pts[:, 11]])

    res = unscented_update(mean, cov, -21.0, transform)
    assert np.linalg.eigvalsh(res.P_pred).min() >= -1e-12
    assert np.linalg.eigvalsh(res.P_upd).min() >= -1e-12
    # the textbook form about the weighted mean would not be PSD here
    pts, w = sigma_points(mean, cov, -21.0)
    chi = propagate(pts)
    d = chi - w @ chi
    plain = (w[:, None] * d).T @ d
    assert np.linalg.eigvalsh(plain).min() < 0.0
