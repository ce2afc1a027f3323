import dataclasses

import pytest
import yaml

from airdata_estimator.settings import CONFIG_DIR, SettingsError, load_settings, settings_from_dict


def test_presets_load_and_paper_is_the_paper():
    s = load_settings("paper")
    assert s.window == 20 and s.collocation_degree == 5 and s.arrival_weight == 20.0 and s.kappa == -21.0
    assert s.p0 == (0.0, 0.0, 0.0, 0.01, 0.0, 1.0)
    assert s.R_normal == (1.0, 0.1) and s.R_maneuver == (1.2, 0.1)
    assert s.p_min[3:] == (-0.1, 0.0, 0.0) and s.p_max[3:] == (0.2, 1.0, 2.0)
    assert load_settings("default").window == 20


def test_overrides_and_errors(tmp_path):
    assert load_settings("paper", window=10).window == 10
    data = yaml.safe_load((CONFIG_DIR / "paper.yaml").read_text())
    data["windw"] = 3
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(SettingsError, match="unknown key 'windw'"):
        load_settings(str(bad))
    del data["windw"]
    data["P0"] = [1.0, 2.0]
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(SettingsError, match="'P0' must have 9 values"):
        load_settings(str(bad))
    with pytest.raises(SettingsError, match="unknown estimator config 'nope'"):
        load_settings("nope")


def test_w6_auto_uses_the_steady_wind():
    s = load_settings("paper")
    assert s.w6((3.0, -4.0, 1.0)) == pytest.approx(5.0)
    assert s.w6((0.0, 0.0, 0.0)) == s.turbulence_w6_min
    assert s.replace(turbulence_w6="6").w6((0.0, 0.0, 0.0)) == 6.0


def test_known_pitch_rate_lift_moves_to_the_measurement():
    """Settings.lift_pitch_rate k_q: f_z + k_q Va q with Va = gamma * pitot; 0 leaves the sample alone."""
    from airdata_estimator.samples import Sample, with_known_lift

    s = Sample(1.0, -9.0, 0.2, (18.0, 0.0, 0.0), (0.0, 0.05, 0.0), 17.5, 100.0)
    assert with_known_lift(s, 0.0, 1.0) is s
    moved = with_known_lift(s, 0.09, 1.1)
    assert moved.fz == pytest.approx(-9.0 + 0.09 * 1.1 * 17.5 * 0.2)
    assert (moved.q, moved.pitot, moved.v_ned) == (s.q, s.pitot, s.v_ned)
    assert load_settings("default").lift_pitch_rate == 0.0  # eq. 1 as printed unless configured


def test_real_preset_and_the_new_settings_are_checked():
    s = load_settings("real")
    assert s.gnss_velocity_latency == 0.1 and s.turbulence_mean_tau == 0.0 and s.gamma_jacobian_weight == 0.15
    assert s.gamma_jacobian_auto and not load_settings("default").gamma_jacobian_auto
    assert s.P0[8] == 1e-2 and s.W[6] == 0.045 and s.attitude_std == pytest.approx((0.0087, 0.0349))
    assert s.solver == "rti" and s.rti_iterations == 2
    d = load_settings("default")
    assert d.turbulence_mean_tau == 0.0 and d.gnss_velocity_latency == 0.0  # off unless configured
    assert d.gamma_jacobian_weight == 0.0
    for key, value, message in [("attitude_std", (0.1,), "'attitude_std' must have 2 values"),
                                ("attitude_std", (-0.1, 0.0), "'attitude_std' must be non-negative"),
                                ("pitot_fault_threshold", 0.0, "'pitot_fault_threshold' must be positive"),
                                ("pitot_fault_airspeed_power", -0.5, "'pitot_fault_airspeed_power' and 'pitot_innovation_sigmas' \\(0: off\\) must be non-negative"),
                                ("pitot_innovation_sigmas", -1.0, "'pitot_innovation_sigmas' \\(0: off\\) must be non-negative"),
                                ("gnss_velocity_latency", 2.0, "'gnss_velocity_latency' must be in"),
                                ("turbulence_mean_tau", -1.0, "'turbulence_mean_tau' must be non-negative"),
                                ("gamma_jacobian_weight", 1.5, r"'gamma_jacobian_weight' must be in \[0, 1\]"),
                                ("gamma_jacobian_weight", 0.5, r"needs a positive lower bound on gamma"),
                                ("rti_iterations", 0, "'rti_iterations' must be at least 1"),
                                ("rti_extra_step_sigma", -0.1, "'rti_extra_step_sigma' must be non-negative"),
                                ("sqp_tol", 0.0, "'sqp_tol' must be positive")]:
        with pytest.raises(SettingsError, match=message):
            load_settings("default", **{key: value})
    assert d.codegen is True and load_settings("paper").codegen is True
    with pytest.raises(SettingsError, match="'codegen' must be true or false"):
        settings_from_dict({**dataclasses.asdict(d), "codegen": 1})


@pytest.mark.parametrize("name", ["mhe", "ekf"])
def test_estimators_run_without_the_pitot(name):
    """A pitot that stops (NaN) mid-flight: estimates stay finite and the airspeed follows
    GNSS and the lift (level flight north in still air at 18 m/s, eq. 1 exact)."""
    import math
    import numpy as np
    from airdata_estimator.estimators import make_estimator
    from airdata_estimator.samples import Sample
    s = load_settings("default")
    est = make_estimator(name, s)
    alpha, va = 0.03, 18.0
    kcl0, kcla = 0.0118, 0.549
    fz = -va ** 2 * (kcl0 + kcla * alpha)
    out = []
    for i in range(120):
        pitot = va * math.cos(alpha) if i < 60 else math.nan
        out.append(est.step(Sample(0.1 * i, fz, 0.0, (va * math.cos(alpha), 0.0, va * math.sin(alpha)),
                                   (0.0, alpha, 0.0), pitot, 100.0)))
    late = out[60:]
    assert all(np.all(np.isfinite(e.row())) for e in late)
    assert all(abs(e.airspeed - va) < 0.5 for e in late)


@pytest.mark.parametrize("name", ["mhe", "ekf"])
def test_huber_gate_keeps_fz_spikes_from_dragging_the_lift(name):
    """Level flight with f_z spikes of +25 m/s^2 on one sample in eight (vibration, a hard
    landing of the accelerometer): with plain least squares the lift the estimator learns
    (K C_L at the flight's alpha) is dragged toward the spikes; with fz_huber_k = 3 much less."""
    import math
    import numpy as np
    from airdata_estimator.estimators import make_estimator
    from airdata_estimator.samples import Sample
    alpha, va, kcl = 0.03, 18.0, 0.0118 + 0.549 * 0.03
    errors = {}
    for k in (0.0, 3.0):
        est = make_estimator(name, load_settings("default", fz_huber_k=k))
        rng = np.random.default_rng(4)
        for i in range(300):
            fz = -va ** 2 * kcl + 0.3 * rng.standard_normal() + (25.0 if i % 8 == 3 else 0.0)
            e = est.step(Sample(0.1 * i, fz, 0.0, (va * math.cos(alpha), 0.0, va * math.sin(alpha)),
                                (0.0, alpha, 0.0), va * math.cos(alpha), 100.0))
        errors[k] = abs(e.p[3] + e.p[4] * e.alpha_wind - kcl)
    assert errors[3.0] < 0.5 * errors[0.0], errors


def test_imu_pitch_offset_turns_the_attitude_to_the_airframe():
    """An IMU mounted 3 deg nose-up: its pitch reads 3 deg more than the airframe's. With
    imu_pitch_offset the estimator's alpha from the wind triangle is the airframe's; also
    exact when banked (the offset is a rotation about body y, not a pitch subtraction)."""
    import math
    import numpy as np
    from scipy.spatial.transform import Rotation
    from airdata_estimator.estimators import make_estimator
    from airdata_estimator.samples import Sample, with_imu_pitch_offset
    d = math.radians(3.0)
    banked = Sample(0.0, -9.8, 0.0, (18.0, 0.0, 0.0), (0.5, 0.1, 1.0), 18.0, 100.0)
    turned = with_imu_pitch_offset(banked, d)
    expect = Rotation.from_euler("ZYX", [1.0, 0.1, 0.5]) * Rotation.from_euler("Y", -d)
    got = Rotation.from_euler("ZYX", [turned.euler[2], turned.euler[1], turned.euler[0]])
    assert (got.inv() * expect).magnitude() < 1e-12
    alpha, va = 0.03, 18.0
    results = {}
    for offset in (0.0, d):
        est = make_estimator("mhe", load_settings("default", imu_pitch_offset=offset))
        for i in range(100):
            # level flight north at alpha: velocity (va, 0, 0) NED, airframe pitch alpha
            e = est.step(Sample(0.1 * i, -va ** 2 * (0.0118 + 0.549 * alpha), 0.0, (va, 0.0, 0.0),
                                (0.0, alpha + d, 0.0), va * math.cos(alpha), 100.0))
        results[offset] = e.alpha_wind
    assert results[d] == pytest.approx(alpha, abs=math.radians(0.2))
    assert results[0.0] - alpha == pytest.approx(d, abs=math.radians(0.5))
