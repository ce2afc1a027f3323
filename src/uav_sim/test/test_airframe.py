import dataclasses
import math

import pytest
import yaml

from uav_sim.airframe import AirframeError, Tuning, available_airframes, load_airframe, write_airframe


def test_builtin_airframes_load():
    assert {"x8", "aerosonde"} <= set(available_airframes())
    x8 = load_airframe("x8")
    assert x8.controls.mixing == "elevon" and not x8.controls.has_rudder
    assert load_airframe("aerosonde").controls.has_rudder


def test_autopilot_section_overrides_only_what_it_names():
    """The X8 flies the defaults; the Aerosonde's file sets its slower outer loops (its
    comment: the book's simulator's bandwidth separations and pitch limit) and nothing else."""
    default = Tuning()
    assert load_airframe("x8").autopilot == default
    aerosonde = load_airframe("aerosonde").autopilot
    assert (aerosonde.W_chi, aerosonde.W_h, aerosonde.theta_max) == (20.0, 30.0, 0.5236)
    assert dataclasses.replace(aerosonde, W_chi=default.W_chi, W_h=default.W_h, theta_max=default.theta_max) == default


def test_x8_K_and_lift_products_match_the_seed():
    """x8-parameters.md: K = rho S/(2 m) = 0.1366 1/m, K C_L0 ~ 0.0118, K C_Lalpha ~ 0.549."""
    x8 = load_airframe("x8")
    assert x8.K == pytest.approx(1.225 * 0.75 / (2 * 3.364))
    assert x8.K == pytest.approx(0.1366, abs=5e-5)
    assert x8.K * x8.lift.C_L0 == pytest.approx(0.0118, abs=5e-5)
    assert x8.K * x8.lift.C_Lalpha == pytest.approx(0.549, abs=5e-4)


def _x8_dict():
    from uav_sim.airframe import AIRFRAME_DIR
    return yaml.safe_load((AIRFRAME_DIR / "x8.yaml").read_text())


def _set(data, key, value):
    section, _, name = key.rpartition(".")
    (data[section] if section else data)[name] = value


def _delete(data, key):
    section, _, name = key.rpartition(".")
    del (data[section] if section else data)[name]


@pytest.mark.parametrize("edit, message", [
    (lambda d: _set(d, "lift.C_Lalfa", 1.0), r"bad.yaml: unknown key 'lift.C_Lalfa'"),
    (lambda d: _delete(d, "pitch.C_mq"), r"missing required key 'pitch.C_mq'"),
    (lambda d: _delete(d, "propulsion.k_motor"), r"missing required key 'propulsion.k_motor' \(model simple\)"),
    (lambda d: _set(d, "mass", "abc"), r"'mass' must be a finite number"),
    (lambda d: _set(d, "mass", math.nan), r"'mass' must be a finite number"),
    (lambda d: _set(d, "mass", True), r"'mass' must be a finite number"),
    (lambda d: _set(d, "autopilot", {"W_hh": 30.0}), r"bad.yaml: unknown key 'autopilot.W_hh'"),
    (lambda d: _set(d, "autopilot", {"W_h": -1.0}), r"bad.yaml: autopilot.W_h must be positive, not -1.0"),
    (lambda d: _set(d, "drag.delta_e_form", "cubic"), r"bad.yaml: drag.delta_e_form must be"),
])
def test_bad_files_name_the_key(tmp_path, edit, message):
    data = _x8_dict()
    edit(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(AirframeError, match=message):
        load_airframe(str(path))


def test_unknown_name_and_missing_file():
    with pytest.raises(AirframeError, match="unknown airframe 'x9'"):
        load_airframe("x9")
    with pytest.raises(AirframeError, match="not found"):
        load_airframe("/nonexistent/plane.yaml")


def test_write_and_reload_roundtrip(tmp_path):
    x8 = load_airframe("x8")
    path = tmp_path / "copy.yaml"
    write_airframe(x8, path, header="a copy")
    assert load_airframe(str(path)) == x8
