import pytest
import yaml

from airdata_estimator.settings import CONFIG_DIR, SettingsError, load_settings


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
