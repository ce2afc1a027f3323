"""evaluation.py on hand-made series: the flagged-tick scores against their definitions."""
import numpy as np
import pytest

from airdata_estimator.evaluation import evaluate, format_table
from airdata_estimator.samples import COLUMNS


def _series(n=3000, seed=4):
    rng = np.random.default_rng(seed)
    t = 0.1 * np.arange(n)
    gust_n = 0.6 * rng.standard_normal(n)
    truth = {"t": t, "true_wind_n": gust_n, "true_wind_e": np.full(n, -6.0), "true_wind_d": np.zeros(n),
             "true_airspeed": np.full(n, 18.0), "true_alpha": np.full(n, 0.05), "true_beta": np.zeros(n),
             "roll": np.zeros(n), "pitch": np.full(n, 0.05), "yaw": np.full(n, np.pi / 2), "vn": np.zeros(n),
             "ve": np.full(n, 12.0), "vd": np.zeros(n), "pitot": np.full(n, 18.0)}
    est = {c: np.zeros(n) for c in COLUMNS}
    est.update(t=t, airspeed=np.full(n, 18.0), alpha_aero=np.full(n, 0.05), alpha_wind=np.full(n, 0.05),
               wind_n=gust_n + 0.8 * rng.standard_normal(n), wind_e=np.full(n, -5.9), gamma=np.ones(n))
    est["wind_valid"] = (np.arange(n) % 3 == 0).astype(float)  # a third of the ticks
    return est, truth


def test_the_total_wind_is_scored_on_the_wind_valid_ticks_beside_the_baseline_there():
    est, truth = _series()
    ev = evaluate(est, truth, skip_s=100.0)
    keep = est["t"] >= 100.0 - 1e-9
    on = keep & (est["wind_valid"] > 0.5)
    w = ev.wind_valid
    assert w["share_valid"] == pytest.approx(on.sum() / keep.sum())
    rms = lambda v: float(np.sqrt(np.mean(v ** 2)))  # noqa: E731
    assert w["rmse_valid_n_mps"] == pytest.approx(rms((est["wind_n"] - truth["true_wind_n"])[on]))
    assert w["baseline_valid_n_mps"] == pytest.approx(rms(truth["true_wind_n"][on]))
    assert w["rmse_valid_e_mps"] == pytest.approx(0.1) and w["baseline_valid_e_mps"] == pytest.approx(6.0)
    # the north gust estimate with 0.8 m/s noise on a 0.6 m/s gust loses to zero, east beats it
    text = format_table(ev)
    assert "wind_valid on 33 % of the ticks; there the total wind RMSE n 0.7" in text
    assert "(LOSES to doing nothing), e 0.100 m/s against the baseline's 6.000 (beats doing nothing)" in text
    assert ev.as_json()["wind_valid"] == w


def test_no_wind_valid_column_no_wind_valid_score():
    est, truth = _series()
    del est["wind_valid"]
    assert evaluate(est, truth).wind_valid == {}


def test_the_steady_wind_is_scored_beside_no_wind_where_the_truth_has_it():
    est, truth = _series()
    n = est["t"].size
    truth.update(true_wind_s_n=np.zeros(n), true_wind_s_e=np.full(n, -6.0), true_wind_s_d=np.zeros(n))
    est.update(wind_s_n=np.full(n, 0.3), wind_s_e=np.full(n, -5.6), wind_s_d=np.zeros(n),
               wind_s_n_std=np.full(n, 0.2), wind_s_e_std=np.full(n, 0.1))
    ev = evaluate(est, truth, skip_s=100.0)
    assert ev.rmse["wind_s_n_mps"] == pytest.approx(0.3) and ev.baselines["wind_s_n_mps"] == pytest.approx(0.0)
    assert ev.rmse["wind_s_e_mps"] == pytest.approx(0.4) and ev.baselines["wind_s_e_mps"] == pytest.approx(6.0)
    assert ev.coverage["wind_s_n_mps"] == 1.0 and ev.coverage["wind_s_e_mps"] == 0.0  # 0.3 < 2 x 0.2; 0.4 > 2 x 0.1
    text = format_table(ev)
    assert "wind_s_n_mps" not in text.split("baselines:")[0]  # the table stays the total's
    assert "steady wind against the simulator's: n 0.300 m/s (no wind 0.000), e 0.400 m/s (no wind 6.000)" in text
    del truth["true_wind_s_n"], truth["true_wind_s_e"], truth["true_wind_s_d"]
    assert "wind_s_n_mps" not in evaluate(est, truth).rmse


def test_both_alphas_are_scored_on_the_alpha_valid_ticks_beside_the_baseline_there():
    est, truth = _series()
    n = est["t"].size
    # the baseline (pitch - flight-path angle) is exact here; alpha_aero is 2 deg off on the
    # first half, exact on the second, which alone is flagged valid
    est["alpha_aero"] = 0.05 + np.where(np.arange(n) < n // 2, np.radians(2.0), 0.0)
    est["alpha_valid"] = (np.arange(n) >= n // 2).astype(float)
    ev = evaluate(est, truth, skip_s=100.0)
    a = ev.alpha_valid
    keep = est["t"] >= 100.0 - 1e-9
    assert a["share_valid"] == pytest.approx((keep & (est["alpha_valid"] > 0.5)).sum() / keep.sum())
    assert a["rmse_valid_aero_deg"] == pytest.approx(0.0, abs=1e-9)
    assert a["baseline_valid_aero_deg"] == pytest.approx(0.0, abs=1e-9)
    assert ev.rmse["alpha_aero_deg"] == pytest.approx(1.0)  # every tick: 2 deg on a quarter of them
    text = format_table(ev)
    assert "alpha_valid on 75 % of the ticks; there alpha RMSE alpha_aero 0.000 deg against the baseline's 0.000" in text
    assert ev.as_json()["alpha_valid"] == a
    del est["alpha_valid"]
    assert evaluate(est, truth).alpha_valid == {}


def test_beta_valid_on_no_tick_says_so_instead_of_a_verdict_on_nan():
    est, truth = _series()
    est["beta_valid"] = np.zeros(est["t"].size)
    text = format_table(evaluate(est, truth, skip_s=100.0))
    assert "beta_valid on 0 % of the ticks; no tick to score" in text and "nan" not in text


def _blocked(detect_at=None, false_at=None):
    """A pitot frozen at 150 s whose reading drifts 1 m/s off the healthy one only from 250 s
    (the airspeed moving away), flagged from ``detect_at`` and for 2 s at ``false_at``."""
    est, truth = _series()
    t = truth["t"]
    truth["true_pitot"] = 18.0 + np.where(t >= 250.0, 1.5, 0.0)
    truth["pitot"] = np.full(t.size, 18.0)
    flag = np.zeros(t.size)
    if detect_at is not None:
        flag[t >= detect_at] = 1.0
    if false_at is not None:
        flag[(t >= false_at) & (t < false_at + 2.0)] = 1.0
    est["pitot_fault"] = flag
    return est, truth


def test_a_fault_found_before_it_shows_is_early_where_its_start_is_known():
    est, truth = _blocked(detect_at=170.0, false_at=120.0)
    f = evaluate(est, truth, fault_at=150.0).pitot_fault
    assert f["visible_from_s"] == pytest.approx(250.6)  # the 1-s mean passes 1 m/s after 7 samples of 1.5
    assert f["detected_at_s"] == pytest.approx(170.0) and f["delay_s"] == pytest.approx(-80.6)
    assert f["false_alarms"] == 1 and f["false_alarm_ticks"] == 20  # the one at 120 s, before the start
    assert "detected at 170.0 s (80.6 s before it became visible)" in format_table(evaluate(est, truth, fault_at=150.0))
    # without the start, every alarm before the reading is 1 m/s off is false (the old scoring)
    f = evaluate(est, truth).pitot_fault
    assert f["detected_at_s"] == pytest.approx(250.6) and f["false_alarms"] == 2


def test_a_fault_that_never_shows_but_is_found_says_so():
    est, truth = _blocked(detect_at=170.0)
    truth["true_pitot"] = np.full(truth["t"].size, 18.3)  # never 1 m/s off
    ev = evaluate(est, truth, fault_at=150.0)
    f = ev.pitot_fault
    assert f["visible_from_s"] is None and f["detected_at_s"] == pytest.approx(170.0) and f["delay_s"] is None
    assert "pitot fault never visible, detected at 170.0 s" in format_table(ev)


def test_airspeed_is_scored_on_the_airspeed_valid_ticks_beside_the_raw_pitot_there():
    est, truth = _series()
    n = est["t"].size
    truth["pitot"] = np.full(n, 19.0)  # the raw pitot 1 m/s high
    off = np.arange(n) < n // 2  # the estimate 3 m/s off on the first half, which alone is flagged invalid
    est["airspeed"] = np.where(off, 21.0, 18.0)
    est["airspeed_valid"] = (~off).astype(float)
    ev = evaluate(est, truth, skip_s=100.0)
    a = ev.airspeed_valid
    keep = est["t"] >= 100.0 - 1e-9
    assert a["share_valid"] == pytest.approx((keep & ~off).sum() / keep.sum())
    assert a["rmse_valid_mps"] == pytest.approx(0.0, abs=1e-9) and a["baseline_valid_mps"] == pytest.approx(1.0)
    assert "airspeed_valid on 75 % of the ticks; there airspeed RMSE 0.000 m/s against the baseline's 1.000" in format_table(ev)
    assert ev.as_json()["airspeed_valid"] == a
    del est["airspeed_valid"]
    assert evaluate(est, truth).airspeed_valid == {}


def test_the_stall_margin_is_scored_as_its_alpha_with_the_warnings_beside_the_true_alpha():
    """stall_margin + the stall angle against the true alpha; its coverage; the warnings' share."""
    est, truth = _series()
    n = est["t"].size
    stall = 0.267
    est["stall_margin"] = np.full(n, 0.05 + np.radians(0.5) - stall)  # alpha 0.5 deg high
    est["stall_margin_std"] = np.where(np.arange(n) % 2 == 0, np.radians(0.3), np.radians(0.2))  # covers half
    est["stall_warning"] = (np.arange(n) % 4 == 0).astype(float)
    ev = evaluate(est, truth, skip_s=100.0, stall_alpha=stall)
    assert ev.rmse["stall_margin_deg"] == pytest.approx(0.5)
    assert ev.baselines["stall_margin_deg"] == pytest.approx(0.0, abs=1e-9)  # pitch - flight path is exact here
    assert ev.coverage["stall_margin_deg"] == pytest.approx(0.5, abs=0.01)
    keep = est["t"] >= 100.0 - 1e-9
    assert ev.stall["warning_share"] == pytest.approx((keep & (est["stall_warning"] > 0.5)).sum() / keep.sum())
    assert ev.stall["true_alpha_max_deg"] == pytest.approx(np.degrees(0.05))
    assert "stall warning on 25.0 % of the ticks; true alpha at most 2.9 deg" in format_table(ev)
    assert ev.as_json()["stall"] == ev.stall
    assert "stall_margin_deg" not in evaluate(est, truth).rmse  # without the stall angle: not scored


def test_gamma_is_covered_against_the_effective_scale_on_the_healthy_used_ticks():
    """coverage["gamma"]: |gamma - median(u_r / true_pitot)| <= 2 gamma_std, on the ticks after
    skip whose reading is healthy and not flagged faulty."""
    est, truth = _series()
    n = est["t"].size
    truth["true_pitot"] = truth["pitot"] = np.full(n, 18.0 * np.cos(0.05) / 1.1)  # effective scale 1.1, healthy
    est["gamma"] = np.full(n, 1.12)
    est["gamma_std"] = np.where(np.arange(n) % 2 == 0, 0.011, 0.009)  # 0.02 within 2 x 0.011, not 2 x 0.009
    est["pitot_fault"] = np.zeros(n)
    ev = evaluate(est, truth, skip_s=100.0)
    assert ev.coefficients["gamma_effective_truth"] == pytest.approx(1.1)
    assert ev.coverage["gamma"] == pytest.approx(0.5, abs=0.01)
    est["pitot_fault"] = (np.arange(n) % 2 == 1).astype(float)  # the narrow ticks withheld
    assert evaluate(est, truth, skip_s=100.0).coverage["gamma"] == 1.0
    del truth["true_pitot"]
    assert "gamma" not in evaluate(est, truth).coverage


def test_the_lift_line_fit_recovers_eq_1_and_scores_the_coefficients_bands():
    """lift_line_fit is the least squares of eq. 1 in f_z: exact on noise-free f_z, and with
    white f_z noise within its analytic standard error; coverage["kcl0"], ["kclalpha"] are the
    shares of ticks after skip whose estimate is within 2 std of the fit."""
    from airdata_estimator.evaluation import lift_line_fit
    rng = np.random.default_rng(11)
    n = 4000
    v = 18.0 + 2.0 * rng.standard_normal(n)
    alpha = 0.05 + 0.02 * rng.standard_normal(n)
    fz = -v ** 2 * (0.012 + 0.55 * alpha)
    assert lift_line_fit(fz, v, alpha) == pytest.approx((0.012, 0.55), rel=1e-10)
    noisy = fz + 0.3 * rng.standard_normal(n)
    design = np.column_stack([v ** 2, v ** 2 * alpha])
    stderr = 0.3 * np.sqrt(np.diag(np.linalg.inv(design.T @ design)))
    kcl0, kclalpha = lift_line_fit(np.append(noisy, np.nan), np.append(v, 18.0), np.append(alpha, 0.05))
    assert abs(kcl0 - 0.012) < 4 * stderr[0] and abs(kclalpha - 0.55) < 4 * stderr[1]

    est, truth = _series()
    m = est["t"].size
    truth["true_airspeed"] = 18.0 + rng.standard_normal(m)
    truth["true_alpha"] = 0.05 + 0.01 * rng.standard_normal(m)
    truth["fz"] = -truth["true_airspeed"] ** 2 * (0.012 + 0.55 * truth["true_alpha"])
    est["kcl0"], est["kcl0_std"] = np.full(m, 0.013), np.full(m, 0.001)  # 0.001 off: within 2 std
    est["kclalpha"] = np.full(m, 0.50)
    est["kclalpha_std"] = np.where(np.arange(m) % 4 == 0, 0.03, 0.02)  # 0.05 off: within 2 x 0.03 only
    ev = evaluate(est, truth, skip_s=100.0)
    assert ev.coefficients["kcl0_fit_truth"] == pytest.approx(0.012, rel=1e-9)
    assert ev.coefficients["kclalpha_fit_truth"] == pytest.approx(0.55, rel=1e-9)
    assert ev.coverage["kcl0"] == 1.0 and ev.coverage["kclalpha"] == pytest.approx(0.25, abs=0.01)
    assert "eq. 1 fitted to the true airspeed and alpha 0.5500" in format_table(ev)
    del truth["fz"]
    assert "kcl0" not in evaluate(est, truth).coverage
