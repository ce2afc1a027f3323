"""Equation error of an airframe model on a measured flight: what the model says each
sensor should have read, at the measured state, next to what it read.

This is the simulator's side of the discrepancy workflow (``airdata discrepancy``); the
ranking and the report are in airdata_estimator.discrepancy, which knows nothing of
airframes. Inputs are the flight's measured arrays and a wind (NED, m/s, per sample) from
an estimator run on the same log; truth columns are never used.

Channels (all per sample; NaN where undefined):

- ``fx``, ``fy``, ``fz`` (m/s^2): the accelerometer against the model's aerodynamic and
  propulsive force over the mass at the airflow below, with the sensor errors applied;
- ``pitot`` (m/s): the pitot reading against u_r / pitot_scale (and the sensor errors);
- ``gnss_n``, ``gnss_e``, ``gnss_d`` (m/s^2): kinematic consistency, the GNSS velocity's
  difference quotient over each sample interval against the accelerometer rotated to NED
  plus gravity (mean of the interval's two ends); needs no force model.

The airflow is kinematic: v_r = R_b^n^T (v_GNSS - wind) (seed eq. 5), so alpha and beta
come from the GNSS velocity, the attitude and the steady wind, independent of any force
model. (An estimator's turbulence estimate is deliberately not used: it is driven by the
estimator's own lift model and would absorb the very lift effects being looked for.) The
vertical wind is taken as zero. An estimator's steady wind is not accurate enough for
this (an error of 0.1 m/s is already 0.3 deg of alpha, 1 m/s^2 of f_z): the model offers
a horizontal wind *correction* as nuisance parameters (``nuisance_size``: north and east
values at knots every ``wind_knot_s`` seconds, linear in between), which the workflow
fits together with every candidate effect. In turbulence the unknown gusts are noise in every force
channel: identification flights are flown in calm air for this reason.

The fitted form of every catalogue effect (effects.py) is the airframe with the effect
applied, predicted by the same force model the simulator flies (aerodynamics.py), so the
hidden and the fitted form are one function. The GNSS delay also shifts the velocity used
for the airflow (the model sees v(t) = v_GNSS(t + delay)).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .aerodynamics import Deflections, airflow_from_relative, forces_and_moments
from .airframe import Airframe
from .effects import CATALOGUE, Effect, apply_effects
from .rotations import euler_to_R_nb

CHANNELS = ("fx", "fy", "fz", "pitot", "gnss_n", "gnss_e", "gnss_d")
UNITS = {"fx": "m/s^2", "fy": "m/s^2", "fz": "m/s^2", "pitot": "m/s",
         "gnss_n": "m/s^2", "gnss_e": "m/s^2", "gnss_d": "m/s^2"}
# The smallest systematic disagreement per channel worth a change of the model: an effect
# that closes less than this of a channel's gap is not named, however consistent (with the
# seed's sensors, a 0.001 m/s pitot makes a 0.0005 m/s improvement "significant").
RESOLUTION = {"fx": 0.02, "fy": 0.02, "fz": 0.02, "pitot": 0.05, "gnss_n": 0.02, "gnss_e": 0.02, "gnss_d": 0.02}
CONTROLS = ("elevator", "aileron", "rudder", "throttle")


@dataclasses.dataclass(frozen=True)
class Flight:
    """Measured arrays of one flight, n samples; NED/FRD, SI."""

    t: np.ndarray  # (n,) s
    accel: np.ndarray  # (n, 3) specific force, body FRD, m/s^2
    rates: np.ndarray  # (n, 3) p, q, r, rad/s
    v_ned: np.ndarray  # (n, 3) GNSS velocity, m/s
    euler: np.ndarray  # (n, 3) roll, pitch, yaw, rad
    pitot: np.ndarray  # (n,) m/s
    h: np.ndarray  # (n,) m
    controls: np.ndarray | None  # (n, 4) elevator, aileron, rudder (rad), throttle (0..1); None if not logged

    @classmethod
    def from_columns(cls, cols: dict[str, np.ndarray]) -> "Flight":
        """From canonical flight-log columns (flightlog.py names); controls only if all four are there."""
        stack = lambda *names: np.column_stack([np.asarray(cols[n], dtype=float) for n in names])  # noqa: E731
        controls = stack(*CONTROLS) if all(c in cols for c in CONTROLS) else None
        return cls(np.asarray(cols["t"], float), stack("fx", "fy", "fz"), stack("p", "q", "r"),
                   stack("vn", "ve", "vd"), stack("roll", "pitch", "yaw"), np.asarray(cols["pitot"], float),
                   np.asarray(cols["h"], float), controls)


def _shift(t: np.ndarray, values: np.ndarray, dt: float) -> np.ndarray:
    """values(t + dt) by linear interpolation per column, held at the ends."""
    if dt == 0.0:
        return values
    return np.column_stack([np.interp(t + dt, t, values[:, i]) for i in range(values.shape[1])])


class AirframeModel:
    """Predicted sensor channels of ``airframe`` on ``flight`` with ``wind_ned`` (n, 3)."""

    def __init__(self, airframe: Airframe, flight: Flight, wind_ned: np.ndarray, wind_knot_s: float = 60.0):
        self.airframe = airframe
        self.flight = flight
        self.wind = np.asarray(wind_ned, dtype=float).copy()
        self.wind[:, 2] = 0.0  # see the module docstring
        fl = flight
        # hat functions of the wind correction: (n, knots)
        span = max(float(fl.t[-1] - fl.t[0]), 1e-9)
        knots = fl.t[0] + np.linspace(0.0, span, max(2, int(np.ceil(span / wind_knot_s)) + 1))
        eye = np.eye(len(knots))
        self._basis = np.column_stack([np.interp(fl.t, knots, eye[k]) for k in range(len(knots))])
        self._n_wind = 2 * len(knots)
        self.nuisance_size = self._n_wind
        self.resolution = RESOLUTION
        self.R_bn = _body_to_ned(fl.euler)  # (n, 3, 3)
        self.skipped: dict[str, str] = {}
        if fl.controls is None:
            self.channels = tuple(c for c in CHANNELS if c != "fx")
            for e in CATALOGUE.values():
                if e.needs:
                    self.skipped[e.id] = (f"the log has no control columns ({', '.join(CONTROLS)}): "
                                          f"its fitted form needs {', '.join(e.needs)}")
        else:
            self.channels = CHANNELS
        self._cache: dict = {}
        self._measured = self._measured_channels()

    # -- what was measured -------------------------------------------------------------
    def _measured_channels(self) -> dict[str, np.ndarray]:
        fl = self.flight
        out = {"fx": fl.accel[:, 0], "fy": fl.accel[:, 1], "fz": fl.accel[:, 2], "pitot": fl.pitot}
        dvdt = np.full((len(fl.t), 3), np.nan)
        dvdt[:-1] = np.diff(fl.v_ned, axis=0) / np.diff(fl.t)[:, None]
        for i, c in enumerate(("gnss_n", "gnss_e", "gnss_d")):
            out[c] = dvdt[:, i]
        return {c: out[c] for c in self.channels}

    def measured(self) -> dict[str, np.ndarray]:
        return self._measured

    def candidates(self) -> dict[str, Effect]:
        return {k: e for k, e in CATALOGUE.items() if k not in self.skipped}

    def with_effects(self, effects: dict[str, float]) -> Airframe:
        return apply_effects(self.airframe, effects)

    # -- what the model predicts -----------------------------------------------------
    def wind_ned(self, nuisance: np.ndarray | None = None) -> np.ndarray:
        """The wind (n, 3), NED, m/s: the given one plus the correction ``nuisance``."""
        if nuisance is None:
            return self.wind
        corr = self._basis @ np.asarray(nuisance, dtype=float)[: self._n_wind].reshape(-1, 2)
        return self.wind + np.column_stack([corr, np.zeros(len(corr))])

    def airflow(self, delay: float = 0.0, nuisance: np.ndarray | None = None):
        """Kinematic airflow (aerodynamics.Airflow of arrays) with the GNSS velocity advanced by ``delay`` s."""
        v = _shift(self.flight.t, self.flight.v_ned, delay)
        vr = np.einsum("nji,nj->ni", self.R_bn, v - self.wind_ned(nuisance))  # R_bn^T (v - w)
        return airflow_from_relative(vr[:, 0], vr[:, 1], vr[:, 2])

    def _forces(self, af: Airframe, nuisance) -> tuple[np.ndarray, np.ndarray]:
        """Predicted specific force (n, 3) and u_r (n,), cached per airframe and nuisance."""
        key = (af.lift, af.environment, af.sensor_errors.gnss_velocity_delay,
               None if nuisance is None else np.asarray(nuisance, dtype=float).tobytes())
        if key not in self._cache:
            flow = self.airflow(af.sensor_errors.gnss_velocity_delay, nuisance)
            if len(self._cache) > 256:
                self._cache.clear()
            self._cache[key] = (self._specific_force(af, flow, nuisance), flow.ur)
        return self._cache[key]

    def _specific_force(self, af: Airframe, flow, nuisance) -> np.ndarray:
        """Aerodynamic + propulsive force over the mass (n, 3) at ``flow``: the simulator's force model."""
        fl = self.flight
        c = fl.controls if fl.controls is not None else np.zeros((len(fl.t), 4))
        fm = forces_and_moments(af, (0.0, 0.0, 0.0), tuple(fl.rates.T), flow,
                                Deflections(c[:, 0], c[:, 1], c[:, 2], c[:, 3]))
        return np.column_stack([fm.fx, fm.fy, fm.fz]) / af.mass

    def predict(self, effects: dict[str, float], nuisance: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Every channel as the model with ``effects`` (id -> value) and the wind correction
        ``nuisance`` (``nuisance_size``; None: none) predicts it."""
        af = self.with_effects(effects)
        err = af.sensor_errors
        force, ur = self._forces(af, nuisance)
        bias = np.array([err.accel_bias_x, err.accel_bias_y, err.accel_bias_z])
        scale = np.array([1.0, 1.0, err.accel_scale_z])
        f_pred = force * scale + bias
        out = {"fx": f_pred[:, 0], "fy": f_pred[:, 1], "fz": f_pred[:, 2],
               "pitot": ur / af.pitot_scale * np.sqrt(err.pitot_density_ratio) + err.pitot_offset}
        fl = self.flight
        f_true = (fl.accel - bias) / scale
        a_ned = np.einsum("nij,nj->ni", self.R_bn, f_true)
        a_ned[:, 2] += af.environment.g
        t_mid = 0.5 * (fl.t[1:] + fl.t[:-1])
        a_mid = 0.5 * (a_ned[1:] + a_ned[:-1])
        pred = np.full((len(fl.t), 3), np.nan)
        pred[:-1] = _shift(t_mid, a_mid, -err.gnss_velocity_delay)
        for i, c in enumerate(("gnss_n", "gnss_e", "gnss_d")):
            out[c] = pred[:, i]
        return {c: out[c] for c in self.channels}

    def conditions(self, nuisance: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Flight conditions per sample for locating the disagreement (rad, rad/s, m/s, m)."""
        fl = self.flight
        flow = self.airflow(0.0, nuisance)
        out = {"alpha": flow.alpha, "pitch_rate": fl.rates[:, 1], "airspeed": flow.Va,
               "bank": fl.euler[:, 0], "altitude": fl.h}
        if fl.controls is not None:
            out["elevator"] = fl.controls[:, 0]
        return out


def _body_to_ned(euler: np.ndarray) -> np.ndarray:
    """Rotation body FRD -> NED for each row of ``euler`` (n, 3) of ZYX angles: (n, 3, 3)."""
    return np.array([euler_to_R_nb(*e) for e in euler])


class LiftOnlyModel(AirframeModel):
    """The estimator's own measurement model (seed eq. 1 and eq. 24), in this module's terms:
    f_z = -K Va^2 C_L with C_L = C_L0 + C_Lalpha alpha, and the pitot reading u_r / gamma;
    no drag, no thrust, no stall, no pitch-rate or elevator lift (until an effect adds them).
    K*C_L0, K*C_Lalpha and gamma are the estimator's estimates; K, the chord and the mass
    come from ``airframe`` only to express the effects in its units (pitch_rate_lift then
    adds C_Lq, and the estimator's k_q = K C_Lq c / 2: ``pitch_rate_term``).

    Channels: fz, pitot and the GNSS kinematic channels (eq. 1 says nothing about f_x, f_y).
    Besides the wind correction, the nuisance holds corrections of C_L0 and C_Lalpha: the
    estimator fits them itself, so the question is what is missing from eq. 1's *form*.
    """

    def __init__(self, airframe: Airframe, flight: Flight, wind_ned: np.ndarray, kcl0: float, kclalpha: float,
                 gamma: float, wind_knot_s: float = 60.0):
        K = airframe.K
        lift = dataclasses.replace(airframe.lift, C_L0=kcl0 / K, C_Lalpha=kclalpha / K, C_Lq=0.0, C_Ldelta_e=0.0)
        super().__init__(dataclasses.replace(airframe, lift=lift, pitot_scale=gamma), flight, wind_ned, wind_knot_s)
        self.channels = tuple(c for c in self.channels if c not in ("fx", "fy"))
        self._measured = {c: self._measured[c] for c in self.channels}
        self.nuisance_size = self._n_wind + 2
        self.skipped["stall_lift"] = "the estimator's lift curve (eq. 1) is linear: it has no stall angle to move"
        for axis in ("x", "y"):
            self.skipped[f"accel_bias_{axis}"] = f"eq. 1 models f_z only: there is no f_{axis} channel"

    def pitch_rate_term(self, C_Lq: float) -> float:
        """The estimator's k_q = K C_Lq c / 2 (Settings.lift_pitch_rate) of a fitted C_Lq."""
        return self.airframe.K * C_Lq * self.airframe.geometry.c / 2.0

    def _specific_force(self, af: Airframe, flow, nuisance) -> np.ndarray:
        """Eq. 1's f_z (n, 3 with zero x, y), with the nuisance's C_L0, C_Lalpha corrections."""
        fl = self.flight
        lf = af.lift
        if nuisance is not None:
            d_cl0, d_cla = np.asarray(nuisance, dtype=float)[self._n_wind:]
            lf = dataclasses.replace(lf, C_L0=lf.C_L0 + d_cl0, C_Lalpha=lf.C_Lalpha + d_cla)
        elevator = fl.controls[:, 0] if fl.controls is not None else 0.0
        cl = (lf.C_L0 + lf.C_Lalpha * flow.alpha + lf.C_Lq * af.geometry.c / (2.0 * flow.Va) * fl.rates[:, 1]
              + lf.C_Ldelta_e * elevator)
        fz = -0.5 * af.environment.rho * af.geometry.S / af.mass * flow.Va ** 2 * cl
        zeros = np.zeros_like(fz)
        return np.column_stack([zeros, zeros, fz])
