"""Airframes as data: typed parameter sets loaded from YAML files (one file per airframe).

``load_airframe("x8")`` loads ``uav_sim/airframes/x8.yaml``; any other argument that names
an existing file (or ends in ``.yaml``/``.yml``) is read as a path. Every section of the
file maps to one dataclass below; an unknown key or a missing required key is an
:class:`AirframeError` naming the file and the dotted key.

Units: SI throughout, angles in rad, body axes FRD. Aerodynamic coefficients are the
usual nondimensional stability derivatives (per rad; rate derivatives with respect to the
nondimensional rates p b/(2 Va), q c/(2 Va), r b/(2 Va)).
"""
from __future__ import annotations

import dataclasses
import math
import pathlib
import typing

import yaml

AIRFRAME_DIR = pathlib.Path(__file__).resolve().parent / "airframes"


class AirframeError(ValueError):
    """A bad airframe file or name (printed as one line by the command line)."""

    user_error = True


@dataclasses.dataclass(frozen=True)
class Inertia:
    Jx: float  # kg m^2
    Jy: float
    Jz: float
    Jxz: float


@dataclasses.dataclass(frozen=True)
class Geometry:
    S: float  # wing area, m^2
    b: float  # span, m
    c: float  # mean aerodynamic chord, m


@dataclasses.dataclass(frozen=True)
class Environment:
    rho: float = 1.225  # air density, kg/m^3
    g: float = 9.81  # gravity, m/s^2


@dataclasses.dataclass(frozen=True)
class Lift:
    """Seed eq. 47-49: linear lift blended into flat-plate lift past stall."""

    C_L0: float
    C_Lalpha: float
    C_Lq: float
    C_Ldelta_e: float
    M: float  # sigmoid steepness, 1/rad
    alpha0: float  # stall angle of the blending, rad


@dataclasses.dataclass(frozen=True)
class Drag:
    """Seed eq. 50-51. ``delta_e_form`` says how the elevator enters the drag.

    ``abs`` is seed eq. 51 as printed (C_Ddelta_e |delta_e|); ``square`` is C_Ddelta_e
    delta_e^2, the form the X8 source gives its coefficient for; ``linear`` is
    C_Ddelta_e delta_e, the form of Beard & McLain's Aerosonde model (and its reference
    numbers). Each airframe file names the form its coefficient was identified for.
    """

    C_Dp: float  # parasitic drag
    e: float  # Oswald efficiency
    C_Dq: float
    C_Ddelta_e: float
    delta_e_form: str = "abs"

    def __post_init__(self) -> None:
        if self.delta_e_form not in ("abs", "square", "linear"):
            raise AirframeError(f"drag.delta_e_form must be abs, square or linear, not {self.delta_e_form!r}")


@dataclasses.dataclass(frozen=True)
class Pitch:
    C_m0: float
    C_malpha: float
    C_mq: float
    C_mdelta_e: float


@dataclasses.dataclass(frozen=True)
class Lateral:
    """One lateral coefficient set (side force Y, roll l or yaw n)."""

    C0: float
    Cbeta: float
    Cp: float
    Cr: float
    Cdelta_a: float
    Cdelta_r: float


@dataclasses.dataclass(frozen=True)
class Propulsion:
    """Propeller thrust T (along body x) and torque Q (about body x, the roll moment is -Q).

    ``model: simple`` (X8, Gryte et al. 2018 / pyfly):
        Vd = Va + delta_t (k_motor - Va), T = 0.5 rho S_prop C_prop Vd (Vd - Va),
        Q = k_T_P (k_Omega delta_t)^2.
    ``model: motor_propeller`` (Aerosonde, Beard & McLain 2nd ed. chapter 4): a DC motor
        at V_in = V_max delta_t drives a propeller of diameter D_prop with thrust and torque
        coefficients quadratic in the advance ratio J.
    """

    model: str
    # simple
    S_prop: float = 0.0
    C_prop: float = 0.0
    k_motor: float = 0.0
    k_T_P: float = 0.0
    k_Omega: float = 0.0
    # motor_propeller
    D_prop: float = 0.0
    KV_rpm_per_volt: float = 0.0
    R_motor: float = 0.0
    i0: float = 0.0
    V_max: float = 0.0
    C_Q0: float = 0.0
    C_Q1: float = 0.0
    C_Q2: float = 0.0
    C_T0: float = 0.0
    C_T1: float = 0.0
    C_T2: float = 0.0

    _REQUIRED = {
        "simple": ("S_prop", "C_prop", "k_motor"),
        "motor_propeller": ("D_prop", "KV_rpm_per_volt", "R_motor", "i0", "V_max",
                            "C_Q0", "C_Q1", "C_Q2", "C_T0", "C_T1", "C_T2"),
    }


@dataclasses.dataclass(frozen=True)
class Controls:
    """Control surfaces. ``mixing: elevon`` (flying wing, no rudder): the right elevon is
    elevator - aileron, the left elevator + aileron (pyfly's convention), each limited to
    ``max_elevon``; ``conventional``: separate elevator, aileron and rudder limits."""

    mixing: str
    max_elevator: float  # rad
    max_aileron: float  # rad
    max_rudder: float = 0.0  # rad; 0 means no rudder
    max_elevon: float = 0.0  # rad, elevon mixing only

    def __post_init__(self) -> None:
        if self.mixing not in ("elevon", "conventional"):
            raise AirframeError(f"controls.mixing must be elevon or conventional, not {self.mixing!r}")

    @property
    def has_rudder(self) -> bool:
        return self.mixing == "conventional" and self.max_rudder > 0.0


@dataclasses.dataclass(frozen=True)
class SensorErrors:
    """Installation errors of this aircraft's sensors (what a calibration would find); all
    neutral by default. The simulator applies them (sensors.py); the discrepancy workflow
    (``airdata discrepancy``) writes the ones it identifies. Identifiers as in effects.py.

    - pitot_offset: m/s added to the pitot reading;
    - pitot_density_ratio: true air density over the density the airspeed sensor converts
      its differential pressure with: the reading is multiplied by its square root;
    - accel_bias_x/y/z: m/s^2 added to that accelerometer axis (body FRD);
    - accel_scale_z: factor on the z accelerometer reading;
    - gnss_velocity_delay: s by which the GNSS velocity lags the truth.
    """

    pitot_offset: float = 0.0
    pitot_density_ratio: float = 1.0
    accel_bias_x: float = 0.0
    accel_bias_y: float = 0.0
    accel_bias_z: float = 0.0
    accel_scale_z: float = 1.0
    gnss_velocity_delay: float = 0.0

    def __post_init__(self) -> None:
        if not self.pitot_density_ratio > 0.0 or not self.accel_scale_z > 0.0:
            raise AirframeError("sensor_errors.pitot_density_ratio and accel_scale_z must be positive")
        if not 0.0 <= self.gnss_velocity_delay <= 2.0:
            raise AirframeError(f"sensor_errors.gnss_velocity_delay must be in [0, 2] s, not {self.gnss_velocity_delay}")


@dataclasses.dataclass(frozen=True)
class Tuning:
    """The autopilot's design choices for this airframe (section ``autopilot``; Beard &
    McLain's symbols, chapter 6; autopilot.py derives the gains from them and the trim-
    linearised model). Angles in rad. The defaults are the X8's; an airframe file gives only
    what differs (the Aerosonde's file, and why)."""

    e_phi_max: float = math.radians(15.0)  # roll error that saturates the aileron
    delta_a_max: float = math.radians(20.0)  # aileron authority the roll loop may use
    zeta_phi: float = 0.9
    ki_phi: float = 0.05
    W_chi: float = 8.0  # bandwidth separation roll / course
    zeta_chi: float = 1.0
    phi_max: float = math.radians(35.0)
    e_theta_max: float = math.radians(10.0)
    delta_e_max: float = math.radians(15.0)
    zeta_theta: float = 0.9
    W_h: float = 12.0  # bandwidth separation pitch / altitude
    zeta_h: float = 1.0
    theta_max: float = math.radians(15.0)  # the altitude loop's pitch command limit
    omega_V: float = 0.4  # rad/s, airspeed loop bandwidth
    zeta_V: float = 1.0
    e_beta_max: float = math.radians(10.0)
    delta_r_max: float = math.radians(20.0)
    climb_rate_max: float = 1.5  # m/s, the altitude reference's rate limit

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not (value >= 0.0 if field.name == "ki_phi" else value > 0.0):
                raise AirframeError(f"autopilot.{field.name} must be {'non-negative' if field.name == 'ki_phi' else 'positive'}, not {value}")


@dataclasses.dataclass(frozen=True)
class Airframe:
    name: str
    source: str
    mass: float  # kg
    inertia: Inertia
    geometry: Geometry
    lift: Lift
    drag: Drag
    pitch: Pitch
    side_force: Lateral
    roll_moment: Lateral
    yaw_moment: Lateral
    propulsion: Propulsion
    controls: Controls
    environment: Environment = Environment()
    trim_airspeed: float = 18.0  # m/s, the cruise airspeed the autopilot is tuned at
    # The pitot's true scale: the reading is u_r / pitot_scale (the estimator's gamma).
    pitot_scale: float = 1.0
    sensor_errors: SensorErrors = SensorErrors()
    autopilot: Tuning = Tuning()

    @property
    def K(self) -> float:
        """K = rho S / (2 m), 1/m (seed eq. 1)."""
        return self.environment.rho * self.geometry.S / (2.0 * self.mass)

    @property
    def aspect_ratio(self) -> float:
        return self.geometry.b ** 2 / self.geometry.S

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _build(cls, data: typing.Any, where: str, key: str):
    """Build dataclass ``cls`` from mapping ``data``; errors name ``where`` and the key."""
    if not isinstance(data, dict):
        raise AirframeError(f"{where}: '{key}' must be a mapping")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for name in data:
        if name not in fields:
            raise AirframeError(f"{where}: unknown key '{key}{name}'")
    values = {}
    for name, field in fields.items():
        if name not in data:
            if field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
                raise AirframeError(f"{where}: missing required key '{key}{name}'")
            continue
        hint = hints[name]
        value = data[name]
        if dataclasses.is_dataclass(hint):
            value = _build(hint, value, where, f"{key}{name}.")
        elif hint is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise AirframeError(f"{where}: '{key}{name}' must be a finite number, not {value!r}")
            value = float(value)
        elif hint is str and not isinstance(value, str):
            raise AirframeError(f"{where}: '{key}{name}' must be a string")
        values[name] = value
    try:
        obj = cls(**values)
    except AirframeError as exc:  # a section's own check: say which file
        raise AirframeError(f"{where}: {exc}") from None
    if cls is Propulsion:
        required = Propulsion._REQUIRED.get(obj.model)
        if required is None:
            raise AirframeError(f"{where}: '{key}model' must be one of {', '.join(Propulsion._REQUIRED)}")
        for name in required:
            if name not in data:
                raise AirframeError(f"{where}: missing required key '{key}{name}' (model {obj.model})")
    return obj


def available_airframes() -> list[str]:
    return sorted(p.stem for p in AIRFRAME_DIR.glob("*.yaml"))


def airframe_path(name_or_path: str) -> pathlib.Path:
    path = pathlib.Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.is_file():
            raise AirframeError(f"airframe file {path} not found")
        return path
    builtin = AIRFRAME_DIR / f"{name_or_path}.yaml"
    if not builtin.is_file():
        raise AirframeError(
            f"unknown airframe '{name_or_path}' (built in: {', '.join(available_airframes())}; or give a .yaml path)"
        )
    return builtin


def load_airframe(name_or_path: str = "x8") -> Airframe:
    """Load a built-in airframe by name or an airframe file by path."""
    path = airframe_path(name_or_path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise AirframeError(f"{path}: not valid YAML ({exc.__class__.__name__})") from None
    return _build(Airframe, data, str(path), "")


def write_airframe(airframe: Airframe, path: pathlib.Path, header: str = "") -> None:
    """Write an airframe file that :func:`load_airframe` reads back unchanged."""
    text = yaml.safe_dump(airframe.to_dict(), sort_keys=False)
    prefix = "".join(f"# {line}\n" for line in header.splitlines())
    pathlib.Path(path).write_text(prefix + text)
