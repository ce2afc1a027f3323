"""Wind: direction convention and the Dryden turbulence statistics (seed eq. 8-12, MIL-F-8785C)."""
import math

import numpy as np
import pytest

from uav_sim.wind import DrydenTurbulence, intensities, length_scales, steady_wind_ned


def test_meteorological_direction():
    np.testing.assert_allclose(steady_wind_ned(6.0, 90.0), [0.0, -6.0, 0.0], atol=1e-12)  # from east, moving west
    np.testing.assert_allclose(steady_wind_ned(3.0, 0.0), [-3.0, 0.0, 0.0], atol=1e-12)  # from north, moving south
    np.testing.assert_allclose(steady_wind_ned(8.0, 225.0), [8 / math.sqrt(2), 8 / math.sqrt(2), 0.0], atol=1e-12)


def test_scales_and_intensities_follow_mil_f_8785c():
    h = 150.0
    Lu, Lv, Lw = length_scales(h)
    assert Lu == Lv == pytest.approx(150.0 / (0.177 + 0.0027 * 150.0) ** 1.2) and Lw == 150.0
    su, sv, sw = intensities(h, 6.0)
    assert sw == pytest.approx(0.6)
    # with the standard's 0.1 factor (the seed's eq. 11 omits it): 0.75 m/s at 150 m, not 7.5 m/s
    assert su == sv == pytest.approx(0.6 / (0.177 + 0.0027 * 150.0) ** 0.4)
    assert su == pytest.approx(0.745, abs=1e-3)


def test_dryden_std_and_correlation_time():
    """A long run at constant airspeed and altitude: sample std within 4 standard errors of
    sigma, and the correlation time (from the lag-1 autocorrelation) within 4 standard
    errors of L/Va. Standard errors from the number of independent samples T/(2 tau)."""
    Va, h, dt, T = 18.0, 100.0, 0.1, 40000.0
    n = int(T / dt)
    turb = DrydenTurbulence(6.0, np.random.default_rng(42))
    turb.start_stationary(Va, h)
    x = np.empty((n, 3))
    for k in range(n):
        x[k] = turb.step(dt, Va, h)
    sig = np.array(intensities(h, 6.0))
    tau = np.array(length_scales(h)) / Va
    n_eff = T / (2.0 * tau)
    std = x.std(axis=0)
    assert np.all(np.abs(std / sig - 1.0) < 4.0 / np.sqrt(2.0 * n_eff)), (std, sig)
    rho1 = np.array([np.corrcoef(x[:-1, i], x[1:, i])[0, 1] for i in range(3)])
    tau_hat = -dt / np.log(rho1)
    phi = np.exp(-dt / tau)
    se_phi = np.sqrt((1.0 - phi ** 2) / n)  # AR(1) estimator standard error
    se_tau = dt / (phi * np.log(phi) ** 2) * se_phi
    assert np.all(np.abs(tau_hat - tau) < 4.0 * se_tau), (tau_hat, tau, se_tau)
    assert np.all(np.abs(x.mean(axis=0)) < 4.0 * sig / np.sqrt(n_eff))
