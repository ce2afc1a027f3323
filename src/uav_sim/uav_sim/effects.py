"""The catalogue of model effects: small parametric terms a simulator model may lack.

Each effect has a stable identifier (a public name: CLI ``--hidden-effect NAME=VALUE``,
report keys, airframe files) and one parameter. :func:`apply_effects` adds effects to an
airframe; the same function serves

- the *hidden* form: ``airdata simulate --hidden-effect`` flies with the changed airframe
  and writes nothing about it into the log;
- the *fitted* form: the discrepancy workflow predicts the measurements with the changed
  airframe (uav_sim.equation_error) and writes the changed airframe file.

The value of each effect, as ``--hidden-effect`` takes it:

| id | value | where it acts |
|---|---|---|
| pitot_offset | m/s added to the pitot reading | SensorErrors.pitot_offset |
| pitot_scale | factor multiplying the pitot reading | pitot_scale (reading = u_r / pitot_scale) |
| accel_bias_x, _y, _z | m/s^2 added to that accelerometer axis | SensorErrors |
| accel_scale_z | factor on the z accelerometer reading | SensorErrors.accel_scale_z |
| gnss_velocity_delay | s of GNSS velocity latency | SensorErrors.gnss_velocity_delay |
| pitch_rate_lift | added to C_Lq | lift.C_Lq |
| elevator_lift | added to C_Ldelta_e | lift.C_Ldelta_e |
| stall_lift | added to the stall angle alpha0 of the blending, rad | lift.alpha0 |
| air_density | factor on rho | environment.rho, and the pitot: an airspeed sensor measures the differential pressure 1/2 rho V^2 and converts it with the density it was calibrated for, so its reading is multiplied by sqrt(factor) (SensorErrors.pitot_density_ratio) |

Effects compose: values of the same effect applied twice add (or multiply, for factors).
"""
from __future__ import annotations

import dataclasses

from .airframe import Airframe, AirframeError


class EffectError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class Effect:
    id: str
    description: str
    unit: str
    neutral: float  # the value that means "absent" (0 for added terms, 1 for factors)
    search: tuple[float, float]  # range the discrepancy workflow searches (hidden form: any valid value)
    needs: tuple[str, ...] = ()  # optional flight-log columns its fitted form needs
    channel: str = ""  # the equation-error channel it shows most in (uav_sim.equation_error)
    # realistic magnitudes (deviation from neutral, lo..hi) and signs, for the workflow's check
    realistic: tuple[float, float] = (0.0, 0.0)
    signs: tuple[float, ...] = (1.0, -1.0)

    def realistic_value(self, rng) -> float:
        """A value of realistic magnitude and random sign (``airdata discrepancy-check``)."""
        sign = self.signs[int(rng.integers(len(self.signs)))]
        return self.neutral + sign * float(rng.uniform(*self.realistic))

    @property
    def is_factor(self) -> bool:
        return self.neutral == 1.0


CATALOGUE: dict[str, Effect] = {e.id: e for e in (
    Effect("pitch_rate_lift", "lift from the pitch rate: C_L gains C_Lq q c/(2 Va)", "1 (per nondimensional q)", 0.0,
           (-8.0, 8.0), channel="fz", realistic=(3.0, 6.0)),
    Effect("elevator_lift", "lift from the elevator: C_L gains C_Ldelta_e delta_e", "1/rad", 0.0, (-1.0, 1.0),
           ("elevator",), channel="fz", realistic=(0.1, 0.3)),
    Effect("stall_lift", "lift lost at high angle of attack: the stall angle alpha0 moves", "rad", 0.0,
           (-0.2, 0.1), channel="fz", realistic=(0.05, 0.08), signs=(-1.0,)),
    Effect("accel_bias_x", "accelerometer bias on body x", "m/s^2", 0.0, (-2.0, 2.0), channel="fx",
           realistic=(0.1, 0.5)),
    Effect("accel_bias_y", "accelerometer bias on body y", "m/s^2", 0.0, (-2.0, 2.0), channel="fy",
           realistic=(0.1, 0.5)),
    Effect("accel_bias_z", "accelerometer bias on body z", "m/s^2", 0.0, (-2.0, 2.0), channel="fz",
           realistic=(0.1, 0.5)),
    Effect("accel_scale_z", "accelerometer scale error on body z", "factor", 1.0, (0.8, 1.2), channel="fz",
           realistic=(0.01, 0.04)),
    Effect("pitot_scale", "pitot reads a fixed fraction off (installation, position error)", "factor", 1.0,
           (0.7, 1.3), channel="pitot", realistic=(0.05, 0.15)),
    Effect("pitot_offset", "pitot reads a constant amount off (transducer zero offset)", "m/s", 0.0, (-3.0, 3.0),
           channel="pitot", realistic=(0.3, 1.0)),
    Effect("gnss_velocity_delay", "GNSS velocity lags the truth (receiver latency)", "s", 0.0, (0.0, 0.6),
           channel="fz", realistic=(0.05, 0.3), signs=(1.0,)),
    Effect("air_density", "air density differs from the model's (altitude, temperature): forces and pitot",
           "factor", 1.0, (0.7, 1.3), channel="fz", realistic=(0.05, 0.15)),
)}

def get_effect(name: str) -> Effect:
    try:
        return CATALOGUE[name]
    except KeyError:
        raise EffectError(f"unknown effect '{name}' (known: {', '.join(CATALOGUE)})") from None


def parse_effect(text: str) -> tuple[str, float]:
    """``NAME=VALUE`` -> (name, value), checked against the catalogue."""
    name, sep, value_text = text.partition("=")
    if not sep:
        raise EffectError(f"--hidden-effect must be NAME=VALUE, not '{text}'")
    effect = get_effect(name.strip())
    try:
        value = float(value_text)
    except ValueError:
        raise EffectError(f"--hidden-effect {effect.id}: the value must be a number, not '{value_text}'") from None
    check_value(effect.id, value)
    return effect.id, value


def check_value(name: str, value: float) -> None:
    effect = get_effect(name)
    if not value == value or value in (float("inf"), float("-inf")):
        raise EffectError(f"effect {name}: the value must be finite, not {value}")
    if effect.is_factor and not value > 0.0:
        raise EffectError(f"effect {name}: a factor must be positive, not {value}")
    if name == "gnss_velocity_delay" and not 0.0 <= value <= 2.0:
        raise EffectError(f"effect {name}: the delay must be in [0, 2] s, not {value}")


def apply_effects(af: Airframe, effects: dict[str, float]) -> Airframe:
    """The airframe with ``effects`` (id -> value, as in the module table) added."""
    lift, env, err, pitot_scale = af.lift, af.environment, af.sensor_errors, af.pitot_scale
    for name, value in effects.items():
        check_value(name, value)
        if name == "pitch_rate_lift":
            lift = dataclasses.replace(lift, C_Lq=lift.C_Lq + value)
        elif name == "elevator_lift":
            lift = dataclasses.replace(lift, C_Ldelta_e=lift.C_Ldelta_e + value)
        elif name == "stall_lift":
            lift = dataclasses.replace(lift, alpha0=lift.alpha0 + value)
        elif name == "air_density":
            env = dataclasses.replace(env, rho=env.rho * value)
            err = dataclasses.replace(err, pitot_density_ratio=err.pitot_density_ratio * value)
        elif name == "pitot_scale":
            pitot_scale = pitot_scale / value  # reading = u_r / pitot_scale
        elif name == "accel_scale_z":
            err = dataclasses.replace(err, accel_scale_z=err.accel_scale_z * value)
        elif name in ("pitot_offset", "accel_bias_x", "accel_bias_y", "accel_bias_z", "gnss_velocity_delay"):
            err = dataclasses.replace(err, **{name: getattr(err, name) + value})
        else:  # pragma: no cover - check_value rejects unknown names
            raise EffectError(f"unknown effect '{name}'")
    try:
        return dataclasses.replace(af, lift=lift, environment=env, sensor_errors=err, pitot_scale=pitot_scale)
    except AirframeError as exc:
        raise EffectError(str(exc)) from None
