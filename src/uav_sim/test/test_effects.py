"""The effect catalogue: each effect's hidden form (what the simulator flies) and its
fitted form (what the discrepancy workflow predicts) agree, and parsing rejects bad input."""
import math

import numpy as np
import pytest

from uav_sim.airframe import load_airframe
from uav_sim.effects import CATALOGUE, EffectError, apply_effects, parse_effect
from uav_sim.equation_error import Flight, AirframeModel
from uav_sim.flightlog import COLUMNS, sample_row
from uav_sim.scenarios import get_scenario
from uav_sim.sensors import SensorConfig
from uav_sim.simulator import SimConfig, Simulator, WindConfig

NOISE_FREE = SensorConfig(accel_noise=0.0, gnss_velocity_noise=0.0, pitot_noise=0.0)
# One value per effect, large enough to be visible in a 60 s noise-free flight.
VALUES = {"pitch_rate_lift": 3.0, "elevator_lift": 0.2, "stall_lift": -0.15, "accel_bias_x": 0.3,
          "accel_bias_y": -0.3, "accel_bias_z": 0.4, "accel_scale_z": 1.03, "pitot_scale": 0.9,
          "pitot_offset": 0.5, "gnss_velocity_delay": 0.2, "air_density": 0.9}


def _fly(effects, duration=60.0):
    sim = Simulator(apply_effects(load_airframe("x8"), effects), get_scenario("sysid"),
                    SimConfig(wind=WindConfig(5.0, 45.0, 0.0), sensors=NOISE_FREE, seed=3))
    rows = np.array([sample_row(s) for s in sim.run(duration)])
    return {c: rows[:, i] for i, c in enumerate(COLUMNS)}


def test_catalogue_is_the_issue_list():
    assert set(CATALOGUE) == set(VALUES)


@pytest.mark.parametrize("name", sorted(VALUES))
def test_hidden_and_fitted_forms_agree(name):
    """Simulated with the effect, the nominal model misses it; the model with the effect at
    the simulated value predicts every channel (up to the GNSS channel's 10 Hz quadrature)."""
    cols = _fly({name: VALUES[name]})
    flight = Flight.from_columns({k: v for k, v in cols.items() if not k.startswith("true_")})
    wind = np.column_stack([cols["true_wind_s_n"], cols["true_wind_s_e"], cols["true_wind_s_d"]])
    model = AirframeModel(load_airframe("x8"), flight, wind)
    meas, nominal, fitted = model.measured(), model.predict({}), model.predict({name: VALUES[name]})
    inner = slice(25, -25)  # the delay's interpolation is held at the log's ends
    worst_nominal = 0.0
    for c in model.channels:
        err_fit = np.nanmax(np.abs(meas[c] - fitted[c])[inner])
        err_nom = np.nanmax(np.abs(meas[c] - nominal[c])[inner])
        if c.startswith("gnss"):
            assert err_fit < 2.0, c  # difference quotient vs trapezoid of 10 Hz samples (doublets)
        else:
            assert err_fit < 1e-9, c
            worst_nominal = max(worst_nominal, err_nom)
    assert worst_nominal > 1e-3  # the effect is visible to the nominal model


def test_gnss_delay_lags_the_truth():
    """The delayed receiver reports the velocity of `delay` seconds earlier."""
    af = apply_effects(load_airframe("x8"), {"gnss_velocity_delay": 0.3})
    cfg = SimConfig(wind=WindConfig(5.0, 45.0, 0.0), sensors=NOISE_FREE, seed=3)
    delayed = Simulator(af, get_scenario("sysid"), cfg).run(40.0)
    prompt = Simulator(load_airframe("x8"), get_scenario("sysid"), cfg).run(40.0)
    # at t the delayed reading equals the prompt reading at t - 0.3 s (3 samples earlier)
    for k in range(100, 400, 37):
        np.testing.assert_allclose(delayed[k].reading.gnss_velocity, prompt[k - 3].reading.gnss_velocity, atol=1e-9)


def test_effects_compose_and_factors_multiply():
    af = load_airframe("x8")
    twice = apply_effects(apply_effects(af, {"air_density": 0.9, "pitot_offset": 0.2}),
                          {"air_density": 0.9, "pitot_offset": 0.3})
    assert twice.environment.rho == pytest.approx(af.environment.rho * 0.81)
    assert twice.sensor_errors.pitot_density_ratio == pytest.approx(0.81)
    assert twice.sensor_errors.pitot_offset == pytest.approx(0.5)
    assert apply_effects(af, {"pitot_scale": 0.8}).pitot_scale == pytest.approx(1.25)  # reading x 0.8


@pytest.mark.parametrize("text, message", [
    ("pitot_offset", "NAME=VALUE"), ("wind_shear=1", "unknown effect"), ("pitot_scale=abc", "must be a number"),
    ("air_density=-1", "must be positive"), ("gnss_velocity_delay=5", "[0, 2] s"), ("accel_bias_x=nan", "finite"),
])
def test_parse_effect_errors(text, message):
    with pytest.raises(EffectError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_effect(text)


def test_parse_effect():
    assert parse_effect("accel_bias_z=0.25") == ("accel_bias_z", 0.25)
    assert math.isclose(parse_effect(" stall_lift=-0.05")[1], -0.05)
