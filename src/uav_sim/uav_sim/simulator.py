"""The closed-loop simulation: airframe + wind + autopilot + sensors, one ``step()`` per sample.

The 6-DOF model is integrated with fixed-step RK4 at ``dt`` (0.01 s by default); the
autopilot and the turbulence update at every integration step; the sensors are sampled
at ``rate`` (10 Hz) and each :class:`Sample` also carries the truth (wind, airspeed,
alpha, beta) for evaluation. Random streams are independent per subsystem (turbulence,
sensors), all derived from one ``seed``, so changing a sensor's noise leaves the
turbulence of a run unchanged.
"""
from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np

from .aerodynamics import Deflections
from .airframe import Airframe
from .autopilot import Autopilot, Command, mix_controls, saturate
from .dynamics import RK4, InertiaTerms, airflow_of_state, derivatives, gravity_direction
from .rotations import R_nb, quaternion_to_euler
from .scenarios import Scenario
from .sensors import Fault, Reading, SensorConfig, Sensors
from .trim import compute_trim, trim_state
from .wind import DrydenTurbulence, steady_wind_ned


class SimulationError(ValueError):
    user_error = True


@dataclasses.dataclass(frozen=True)
class WindConfig:
    speed: float = 6.0  # steady wind speed, m/s
    from_deg: float = 90.0  # meteorological: the direction the wind blows FROM, deg from north
    w6: float = 6.0  # wind speed 6 m above ground, drives the turbulence intensity, m/s


@dataclasses.dataclass(frozen=True)
class SimConfig:
    wind: WindConfig = WindConfig()
    sensors: SensorConfig = SensorConfig()
    seed: int = 0
    dt: float = 0.01  # s, integration step
    rate: float = 10.0  # Hz, sensor sampling
    faults: tuple[Fault, ...] = ()  # sensor faults (sensors.py)

    def __post_init__(self) -> None:
        if not 0.0 < self.dt <= 0.01:
            raise SimulationError(f"integration step dt must be in (0, 0.01] s, not {self.dt}")
        steps = 1.0 / (self.rate * self.dt)
        if abs(steps - round(steps)) > 1e-9:
            raise SimulationError(f"the sample period 1/{self.rate} s must be a multiple of dt {self.dt} s")


@dataclasses.dataclass(frozen=True)
class Sample:
    t: float  # s
    reading: Reading
    deflections: Deflections
    command: Command
    # truth
    wind: np.ndarray  # total wind, NED, m/s
    wind_steady: np.ndarray  # steady part, NED, m/s
    airspeed: float
    alpha: float
    beta: float
    position: np.ndarray  # NED, m
    euler: np.ndarray  # true roll, pitch, yaw, rad
    course: float  # rad


class Simulator:
    def __init__(self, airframe: Airframe, scenario: Scenario, config: SimConfig = SimConfig()):
        self.af = airframe
        self.scenario = scenario
        self.config = config
        self.inertia = InertiaTerms.of(airframe)
        self._rk4 = RK4(airframe, self.inertia, config.dt)
        self.airspeed_command = airframe.trim_airspeed
        self.trim = compute_trim(airframe, self.airspeed_command, 0.0)
        self.autopilot = Autopilot(airframe, self.trim)
        turb_seq, sensor_seq = np.random.SeedSequence(config.seed).spawn(2)
        self.sensor_rng = np.random.default_rng(sensor_seq)
        self.turbulence = DrydenTurbulence(config.wind.w6, np.random.default_rng(turb_seq))
        self.wind_steady = steady_wind_ned(config.wind.speed, config.wind.from_deg)
        self.pitot_scale = config.sensors.pitot_scale or airframe.pitot_scale
        self.sensors = Sensors(config.sensors, self.sensor_rng, airframe.sensor_errors, self.pitot_scale, config.faults)
        # GNSS velocity latency: the airframe's installation delay plus the receiver's
        self.gnss_delay = airframe.sensor_errors.gnss_velocity_delay + config.sensors.gnss_velocity_latency
        self.t = 0.0
        self.steps_per_sample = int(round(1.0 / (config.rate * config.dt)))
        self.turbulence.start_stationary(self.airspeed_command, scenario.start_altitude)
        self.x = self._initial_state()
        self.deflections = self.trim.deflections
        # GNSS velocity history (t, v_ned) for a delayed receiver (SensorErrors.gnss_velocity_delay)
        self._v_history: collections.deque = collections.deque()
        self._record_velocity()

    def _record_velocity(self) -> None:
        delay = self.gnss_delay
        if delay <= 0.0:
            return
        self._v_history.append((self.t, R_nb(self.x[6:10]) @ self.x[3:6]))
        while len(self._v_history) > 2 and self._v_history[1][0] <= self.t - delay - 1e-9:
            self._v_history.popleft()

    def _gnss_velocity(self, v_ned: np.ndarray) -> np.ndarray:
        """The velocity a receiver lagging by the delay reports (linear interpolation in the
        integration-step history; before the history covers the delay, the oldest value)."""
        delay = self.gnss_delay
        if delay <= 0.0:
            return v_ned
        t_want = self.t - delay
        times = [t for t, _ in self._v_history]
        values = np.array([v for _, v in self._v_history])
        return np.array([np.interp(t_want, times, values[:, i]) for i in range(3)])

    def _initial_state(self) -> np.ndarray:
        """Trim at the start altitude; ground velocity = air-relative + wind (steady + turbulent).

        With ``scenario.crab_start`` the heading is crabbed into the steady crosswind so that
        the ground course is the start course (heading = course - asin(crosswind / Va));
        otherwise the nose is on the course, which hands the autopilot a course error of up
        to ~15 deg at t = 0 that the rudderless X8 answers with a roll-yaw transient."""
        sc, tr = self.scenario, self.trim
        w = self.wind_steady
        heading = sc.start_course
        if sc.crab_start:
            crosswind = -w[0] * math.sin(sc.start_course) + w[1] * math.cos(sc.start_course)
            heading -= math.asin(max(-0.9, min(0.9, crosswind / tr.airspeed)))
        x = trim_state(tr.airspeed, tr.alpha, tr.beta, tr.phi, tr.theta, heading, sc.start_altitude)
        x[3:6] += R_nb(x[6:10]).T @ self.wind
        return x

    @property
    def wind(self) -> np.ndarray:
        return self.wind_steady + self.turbulence.state

    def _integrate(self) -> None:
        cfg = self.config
        for _ in range(self.steps_per_sample):
            wind = self.wind
            cmd = self.scenario.command(self.t, self.airspeed_command)
            self.deflections = self.autopilot.update(self.x, wind, cmd, cfg.dt)
            extra = self.scenario.elevator_excitation(self.t)
            if extra:
                d = self.deflections
                self.deflections = mix_controls(self.af, Deflections(saturate(d.elevator + extra, self.af.controls.max_elevator), d.aileron, d.rudder, d.throttle))
            self.x = self._rk4(self.x, self.deflections, wind)
            self.t = round(self.t + cfg.dt, 9)
            self._record_velocity()
            flow = airflow_of_state(self.x, self.wind)
            self.turbulence.step(cfg.dt, flow.Va, -self.x[2])
            if not np.all(np.isfinite(self.x)) or -self.x[2] < -1.0:
                raise SimulationError(f"the simulation left the flight envelope at t = {self.t:.2f} s "
                                      f"(altitude {-self.x[2]:.1f} m)")

    def sample(self) -> Sample:
        """The sensors and the truth at the current time (inputs: the last deflections)."""
        x, wind = self.x, self.wind
        _, fm, flow = derivatives(x, self.deflections, wind, self.af, self.inertia)
        m, g = self.af.mass, self.af.environment.g
        # specific force: the non-gravitational force per unit mass (what an accelerometer reads)
        specific_force = np.array([fm.fx, fm.fy, fm.fz]) / m - g * np.array(gravity_direction(x))
        v_ned = R_nb(x[6:10]) @ x[3:6]
        euler = np.array(quaternion_to_euler(x[6:10]))
        reading = self.sensors.read(self.t, specific_force, x[10:13], self._gnss_velocity(v_ned), flow.ur,
                                    euler, -x[2])
        return Sample(
            t=self.t, reading=reading, deflections=self.deflections,
            command=self.scenario.command(self.t, self.airspeed_command),
            wind=wind.copy(), wind_steady=self.wind_steady.copy(),
            airspeed=flow.Va, alpha=flow.alpha, beta=flow.beta,
            position=x[0:3].copy(), euler=euler, course=math.atan2(v_ned[1], v_ned[0]),
        )

    def step(self) -> Sample:
        """Advance one sample period (1/rate s) and return the sample at its end."""
        self._integrate()
        return self.sample()

    def run(self, duration: float, progress=None) -> list[Sample]:
        """Samples at t = 0, 1/rate, ... up to ``duration`` (s) inclusive."""
        if not (duration >= 0.0 and math.isfinite(duration)):
            raise SimulationError(f"duration must be a non-negative number of seconds, not {duration}")
        n = int(round(duration * self.config.rate))
        samples = [self.sample()]
        for _ in range(n):
            samples.append(self.step())
            if progress is not None:
                progress(1)
        return samples
