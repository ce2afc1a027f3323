"""The estimator on simulated flights: where the simulator and the estimator meet.

- On noise-free data (no sensor noise, no turbulence) the MHE recovers the lift
  coefficients of the simplified model (eq. 1), the pitot scale and the steady wind.
  The reference for K*C_L0 and K*C_Lalpha is the least-squares fit of eq. 1 to the true
  airflow of the same flight (the airframe's own coefficients differ from eq. 1's by its
  neglected drag, elevator and pitch-rate terms: 0.0118/0.549 against about 0.015/0.50).
- A regression test on the first 200 s of the paper scenario, thresholds from the full run.
"""
from __future__ import annotations


import numpy as np
import pytest

from airdata_estimator.estimators import make_estimator
from airdata_estimator.evaluation import evaluate
from airdata_estimator.settings import load_settings
from sim_bridge import run_estimator, truth_columns
from uav_sim.airframe import load_airframe
from uav_sim.scenarios import get_scenario
from uav_sim.sensors import SensorConfig
from uav_sim.simulator import SimConfig, Simulator, WindConfig


def lift_fit(samples, t_from):
    """Least squares of eq. 1 on the true airflow: -f_z / Va^2 = K C_L0 + K C_Lalpha alpha."""
    sel = [s for s in samples if s.t >= t_from]
    y = np.array([-s.reading.accel[2] / s.airspeed ** 2 for s in sel])
    A = np.column_stack([np.ones(len(sel)), [s.alpha for s in sel]])
    return np.linalg.lstsq(A, y, rcond=None)[0]


@pytest.fixture(scope="module")
def noise_free_run():
    cfg = SimConfig(wind=WindConfig(6.0, 90.0, 0.0), seed=1,
                    sensors=SensorConfig(accel_noise=0.0, gnss_velocity_noise=0.0, pitot_noise=0.0))
    samples = Simulator(load_airframe("x8"), get_scenario("paper"), cfg).run(250.0)
    return samples, run_estimator(make_estimator("mhe", load_settings("default")), samples)


def test_mhe_recovers_parameters_on_noise_free_data(noise_free_run):
    samples, est = noise_free_run
    kcl0_ref, kcla_ref = lift_fit(samples, 100.0)
    late = est["t"] >= 200.0
    assert np.mean(est["kclalpha"][late]) == pytest.approx(kcla_ref, rel=0.10)
    assert np.mean(est["kcl0"][late]) == pytest.approx(kcl0_ref, abs=0.0015)
    assert np.mean(est["gamma"][late]) == pytest.approx(1.0, abs=0.005)
    np.testing.assert_allclose([np.mean(est["wind_n"][late]), np.mean(est["wind_e"][late])], [0.0, -6.0], atol=0.3)
    ev = evaluate(est, truth_columns(samples), skip_s=100.0)
    assert ev.rmse["alpha_aero_deg"] < 0.2 and ev.rmse["airspeed_mps"] < 0.02


def test_estimates_respect_the_parameter_bounds(noise_free_run):
    _, est = noise_free_run
    s = load_settings("default")
    for name, k in (("kcl0", 3), ("kclalpha", 4), ("gamma", 5)):
        assert np.all(est[name] >= s.p_min[k] - 1e-9) and np.all(est[name] <= s.p_max[k] + 1e-9)


# The first 200 s of the paper scenario, seed 0, evaluated over 100-200 s. The run is
# deterministic, so these are the full 700 s run's own numbers over the same 100 s
# (measured 2026-12-12 with the default config: MHE alpha_aero 0.268 deg, alpha_wind
# 0.474 deg, airspeed 0.024 m/s, beta 2.002 deg; EKF 1.611, 1.748, 0.059, 2.521), plus 15 %
# for platform differences in the solver's floating point. The full run's 100-700 s
# figures are in README.md.
REGRESSION = {"alpha_aero_deg": 0.268, "alpha_wind_deg": 0.474, "airspeed_mps": 0.024, "beta_deg": 2.002}


@pytest.fixture(scope="module")
def paper_start():
    samples = Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=0)).run(200.0)
    truth = truth_columns(samples)
    return {name: evaluate(run_estimator(make_estimator(name, load_settings("default")), samples), truth, 100.0)
            for name in ("mhe", "ekf")}


def test_paper_scenario_regression(paper_start):
    mhe, ekf = paper_start["mhe"], paper_start["ekf"]
    for key, value in REGRESSION.items():
        assert mhe.rmse[key] <= 1.15 * value, (key, mhe.rmse[key])
    # as in the paper: the MHE beats the EKF on alpha (both methods) and airspeed
    for key in ("alpha_aero_deg", "alpha_wind_deg", "airspeed_mps"):
        assert mhe.rmse[key] < ekf.rmse[key], key
    # and beats doing nothing on alpha and on the wind
    for key in ("alpha_aero_deg", "alpha_wind_deg", "wind_e_mps", "wind_n_mps", "wind_d_mps"):
        assert mhe.rmse[key] < mhe.baselines[key], key


@pytest.fixture(scope="module")
def solver_runs():
    samples = Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=0)).run(60.0)
    solvers = {"ipopt": {"solver": "ipopt"}, "fast": {"solver": "fast"},
               "rti": {"solver": "rti", "rti_iterations": 1}, "rti2": {"solver": "rti", "rti_iterations": 2},
               "rti-adaptive": {"solver": "rti", "rti_iterations": 1, "rti_extra_step_sigma": 0.03}}
    return {name: run_estimator(make_estimator("mhe", load_settings("default", **changes)), samples)
            for name, changes in solvers.items()}


def test_fast_solver_gives_the_ipopt_solution(solver_runs):
    """The eliminated formulation is the same NLP: the same estimates to the solver tolerance."""
    ref, fast = solver_runs["ipopt"], solver_runs["fast"]
    valid = ref["t"] >= 2.0  # after the first window
    for key in ("airspeed", "alpha_aero", "alpha_wind", "beta", "wind_n", "wind_e", "wind_d", "kcl0", "kclalpha",
                "gamma"):
        np.testing.assert_allclose(fast[key][valid], ref[key][valid], atol=1e-5, err_msg=key)


def test_fast_solver_gives_the_ipopt_solution_where_a_bound_binds():
    """HPIPM's interior point starts at mu0 = 1e-4 (mhe_nlp.HPIPM_MU0), which matters only
    where a bound binds: gamma free but bounded above at 0.98 (true 1.0), on the bound about 10 %
    of the ticks. Measured over these 60 s: fast within 8.5e-5 m/s of ipopt (8.2e-5 with mu0 10),
    angles within 1e-6 rad; bounds with a margin."""
    samples = Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=0)).run(60.0)
    base = load_settings("default")
    bound = {"p_max": base.p_max[:5] + (0.98,), "P0": base.P0[:8] + (1e-2,)}
    ref, fast = (run_estimator(make_estimator("mhe", base.replace(solver=n, **bound)), samples) for n in ("ipopt", "fast"))
    valid = ref["t"] >= 2.0
    assert np.mean(ref["gamma"][valid] >= 0.98 - 1e-6) > 0.05  # the bound binds
    assert np.all(fast["gamma"][valid] <= 0.98 + 1e-9)
    for key, atol in (("airspeed", 5e-4), ("wind_n", 5e-4), ("wind_e", 5e-4), ("alpha_aero", 1e-5), ("beta", 1e-5),
                      ("gamma", 5e-5), ("kclalpha", 1e-5)):
        np.testing.assert_allclose(fast[key][valid], ref[key][valid], atol=atol, err_msg=key)


def test_rti_stays_close_to_the_converged_solution(solver_runs):
    """One SQP step per tick tracks the converged solution: finite, and within a tolerance
    that catches a broken step (an RTI that does not move stays at the prior: alpha errors
    of degrees), not the measured RTI lag (README: bench)."""
    ref, rti = solver_runs["ipopt"], solver_runs["rti"]
    valid = ref["t"] >= 2.0
    for key in ref:
        assert np.all(np.isfinite(rti[key][valid])), key
    assert np.max(np.abs(np.degrees(rti["alpha_aero"][valid] - ref["alpha_aero"][valid]))) < 1.0
    assert np.max(np.abs(rti["airspeed"][valid] - ref["airspeed"][valid])) < 0.1


def test_two_gauss_newton_steps_reach_the_converged_solution(solver_runs):
    """The shipped solver (default.yaml: rti with 2 steps per tick) tracks ipopt tick by tick:
    measured over these 60 s, at most 0.06 deg of alpha, 0.0015 m/s, 0.01 deg of beta (one
    step: 0.57 deg, 0.0096 m/s, 0.22 deg); bounds with a margin, and the second step must help."""
    ref, rti2, rti = solver_runs["ipopt"], solver_runs["rti2"], solver_runs["rti"]
    valid = ref["t"] >= 2.0
    gap2 = {k: np.max(np.abs(rti2[k][valid] - ref[k][valid])) for k in ("alpha_aero", "airspeed", "beta")}
    gap1 = {k: np.max(np.abs(rti[k][valid] - ref[k][valid])) for k in ("alpha_aero", "airspeed", "beta")}
    assert gap2["alpha_aero"] < np.radians(0.25) and gap2["airspeed"] < 0.005 and gap2["beta"] < np.radians(0.1), gap2
    assert all(gap2[k] < gap1[k] / 3.0 for k in gap2), (gap1, gap2)


def test_an_extra_step_where_the_parameters_move_tracks_better_than_one(solver_runs):
    """rti_extra_step_sigma (settings.py): one step, and a second on the ticks where the first
    moved a parameter by more than 0.03 of its standard deviation. Measured over these 60 s,
    its RMS gap to ipopt is 2.2-3.7x smaller than one step's (alpha_aero 0.0015 against
    0.0048 rad, airspeed 0.0007 against 0.0027 m/s, beta 0.0007 against 0.0015 rad): at
    least 1.5x must hold (a second step that never runs, or one that goes astray, fails)."""
    ref, rti, adaptive = solver_runs["ipopt"], solver_runs["rti"], solver_runs["rti-adaptive"]
    valid = ref["t"] >= 2.0
    for key in ("alpha_aero", "airspeed", "beta"):
        assert np.all(np.isfinite(adaptive[key][valid])), key
        gap = np.sqrt(np.mean((adaptive[key][valid] - ref[key][valid]) ** 2))
        gap1 = np.sqrt(np.mean((rti[key][valid] - ref[key][valid]) ** 2))
        assert gap < gap1 / 1.5, (key, gap, gap1)


def test_the_pitot_jacobian_removes_the_scale_bias_in_turbulence():
    """A free gamma in W6 = 6 m/s turbulence with the paper's near-perfect sensors and a pitot
    reading 1/1.15 low: without the pitot's log-Jacobian (mhe_nlp._pitot_jacobian) the least
    squares of eq. 25 put it 6.4 % low on this flight (seed 41, measured 2026-12-18; 7.2 % on
    seed 42), with it (kappa 0.8, the formula's value for `default`'s noise: (0.0047 + 0.001) /
    (0.0047 + 0.001 + 1.32 x 0.001)) 0.7 % (seed 42: 0.1 %). Bounds: within 2 % with it, and
    without it at least 4 % low, so that the term is what does it; within 2 % with kappa from
    the formula per sample (gamma_jacobian_auto) too."""
    import dataclasses

    from uav_sim.sensors import sensor_config

    sensors = dataclasses.replace(sensor_config("paper"), pitot_scale=1.15)
    samples = Simulator(load_airframe("x8"), get_scenario("paper"),
                        SimConfig(wind=WindConfig(6.0, 90.0, 6.0), seed=41, sensors=sensors)).run(300.0)
    base = load_settings("default")
    free = {"P0": base.P0[:8] + (1e-2,), "Q": base.Q[:8] + (1e-10,),  # gamma free and bounded, as in `real`
            "p_min": base.p_min[:5] + (0.5,)}
    gamma = {}
    for kappa in (0.0, 0.8, "auto"):
        change = {"gamma_jacobian_auto": True} if kappa == "auto" else {"gamma_jacobian_weight": kappa}
        cols = run_estimator(make_estimator("mhe", base.replace(**free, **change)), samples)
        gamma[kappa] = float(np.median(cols["gamma"][cols["t"] >= 150.0]))
    assert abs(gamma[0.8] / 1.15 - 1.0) <= 0.02
    assert gamma[0.0] / 1.15 - 1.0 <= -0.04
    # gamma_jacobian_auto computes kappa from the same formula per sample: the same result
    assert abs(gamma["auto"] / 1.15 - 1.0) <= 0.02
