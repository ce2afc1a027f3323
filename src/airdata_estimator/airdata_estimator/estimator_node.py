"""estimator_node: the MHE (or EKF) live on ROS 2 topics.

A thin adapter (robot_localization's split): the core (``mhe.py``/``ekf.py``) knows
nothing of ROS; this node owns the parameters, subscriptions, time, diagnostics and the
rejection of bad or old data. Frames and time alignment: ``ros_inputs.py``.

Samples are formed on the estimator's grid (``rate`` Hz of the inputs' stamps) from the
buffered inputs (interpolated, never extrapolated) and handed to a worker thread that runs
one estimator step and publishes. A sample time runs as soon as every input has a message
stamped at or after it (``SampleAssembler.ready``: input-driven, the latency is the solve);
a timer on the node clock (simulation time with ``use_sim_time``) is the fallback, forming
``tick time - input_delay`` from whatever is there (late, slow or stale inputs; a tick
whose timer fired late also forms the sample times it missed, so the estimator's 10 Hz
grid stays uniform). ``EstimatorStatus.latency`` is the wall time from the arrival of the
input that completed a sample (or the timer tick) to its publication. A busy worker is
never queued behind: its pending sample times are formed together once it is free, at
most 5 (half a second); older ones are given up and counted (``EstimatorStatus.skipped_ticks``,
with the times whose inputs never came), so the executor is never blocked by a solve and
the estimator never falls behind.
(A skipped time leaves a gap the estimator's fixed-step model does not know of; at our
solve times, about 3 ms of a 100 ms tick, it does not happen at 10 Hz. At 100 Hz of inputs,
the simulator at 10x real time on 2 cores, it does: see README "Speed".)

The executor (``executor``): rclpy's C++ EventsExecutor by default (``EstimatorNode.make_executor``), the
SingleThreadedExecutor on request or where this rclpy has none. The subscriptions use the
sensor-data QoS (best effort) with a 50-deep queue.

Inputs by role, each with a topic and a type parameter (profiles: ``profile:=uav_sim``,
the default, or ``profile:=mavros``; any ``<role>_topic``/``<role>_type`` given overrides):

| role | types |
|---|---|
| imu | sensor_msgs/Imu (FLU specific force and rates; its orientation is used when attitude_type is imu) |
| attitude | geometry_msgs/QuaternionStamped, or ``imu`` (the Imu's orientation) |
| gnss_velocity | geometry_msgs/TwistStamped: ``enu`` (x east, y north) or ``body_flu`` (rotated with the attitude) |
| vertical_velocity | optional (``""``: the GNSS velocity's own z): geometry_msgs/TwistStamped, ENU, its ``linear.z`` the up velocity; ``mavros``: ``/mavros/local_position/velocity_local``, since ``raw/gps_vel`` has no z |
| pitot | sensor_msgs/FluidPressure (differential pressure, Pa, converted with air_density) |
| altitude | geometry_msgs/PointStamped (``point.z``) or std_msgs/Float64 (no header: stamped on arrival) |

The estimator is ``air_data.AirDataEstimator``: the MHE or EKF behind the pitot monitor,
with the outputs' standard deviations, ``beta_valid``, ``alpha_valid`` and the stall margin. A pitot without
messages for ``pitot_timeout`` seconds does not stop the estimator: its samples then go
without the pitot (``pitot_fault``); a pitot that is only late is waited for.

Outputs: ``airdata/air_data`` (AirData, with variances, validity flags, pitot_fault, stall
margin), ``airdata/aero_coefficients``, ``airdata/status`` (EstimatorStatus, with the pitot
monitor's state), ``airdata/wind`` (geometry_msgs/TwistWithCovarianceStamped, ENU velocity
of the air mass, as mavros' wind_estimation), ``/diagnostics`` (1 Hz; an ``airdata: pitot``
entry, ERROR while the pitot is judged faulty; ``airdata: gnss latency``, WARN where the last
10 minutes of samples show the GNSS velocity later or earlier than the config's latencies
say, ``gnss_latency.LatencyMonitor``).
"""
from __future__ import annotations

import collections
import concurrent.futures
import dataclasses
import gc
import logging
import math
import signal
import sys
import threading
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped, TwistWithCovarianceStamped
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import FluidPressure, Imu
from std_msgs.msg import Float64

from airdata_msgs.msg import AeroCoefficients, AirData, EstimatorStatus

try:  # rclpy's C++ events executor (this workspace's rclpy 7.1.6, Jazzy, has it; older releases may not)
    from rclpy.experimental.events_executor import EventsExecutor
except ImportError:
    EventsExecutor = None

from . import route_messages
from .air_data import AirDataEstimator
from .estimators import ESTIMATORS
from .gnss_latency import LatencyMonitor, latency_text
from .ros_inputs import (INPUT_KEYS, SampleAssembler, airspeed_from_differential_pressure, covariance_ned_to_enu,
                         enu_to_ned, flu_to_frd, input_config, ned_to_enu, quaternion_enu_flu_to_euler_ned_frd)
from .samples import rotation_nb
from .settings import load_settings

class ParameterError(ValueError):
    user_error = True


def _warn_status(name: str, hardware_id: str, warn: bool, message: str, **values: str) -> DiagnosticStatus:
    """A /diagnostics entry that is WARN or OK, with its key-value pairs."""
    s = DiagnosticStatus(name=name, hardware_id=hardware_id, message=message,
                         level=DiagnosticStatus.WARN if warn else DiagnosticStatus.OK)
    s.values = [KeyValue(key=k, value=v) for k, v in values.items()]
    return s


def _stamp(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def _to_time(t: float):
    from builtin_interfaces.msg import Time
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=min(999_999_999, int(round((t - sec) * 1e9))))


class _RosLogHandler(logging.Handler):
    """The estimator core's Python log records (e.g. "compiling ... once") in the node's log."""

    def __init__(self, logger):
        super().__init__(logging.INFO)
        self.ros_logger = logger

    def emit(self, record: logging.LogRecord) -> None:
        log = self.ros_logger.warn if record.levelno >= logging.WARNING else self.ros_logger.info
        log(record.getMessage())


class EstimatorNode(Node):
    def __init__(self) -> None:
        super().__init__("estimator_node")
        p = self.declare_parameter
        p("profile", "uav_sim")  # uav_sim | mavros: default topics and types
        p("estimator", "mhe")  # mhe | ekf
        p("config", "default")  # estimator settings: preset name or YAML path
        p("window", 0)  # MHE window L; 0: the config's
        p("input_delay", 0.1)  # s: samples are formed this far behind the tick (sensor latency)
        p("max_age", 0.5)  # s: oldest input used by zero-order hold; older inputs are stale
        p("pitot_timeout", 2.0)  # s without pitot messages before the estimator runs without the pitot
        p("air_density", 1.225)  # kg/m^3, converts the pitot's differential pressure
        p("frame_id", "map")  # ENU frame of the published wind
        p("status_period", 1.0)  # s between /diagnostics messages
        p("executor", "events")  # events (rclpy's C++ EventsExecutor) | single (SingleThreadedExecutor)
        for role in ("imu", "attitude", "gnss_velocity", "pitot", "altitude", "vertical_velocity"):
            p(f"{role}_topic", "")  # "": the profile's; vertical_velocity "none": the GNSS velocity's z
        p("attitude_type", "")
        p("gnss_velocity_frame", "")
        p("altitude_type", "")
        g = lambda name: self.get_parameter(name).value  # noqa: E731

        try:
            self.cfg = input_config(g("profile"), {k: g(k) for k in INPUT_KEYS})
        except ValueError as exc:
            raise ParameterError(f"parameter {exc}") from None
        if g("estimator") not in ESTIMATORS:
            raise ParameterError(f"parameter 'estimator' must be one of {', '.join(ESTIMATORS)}")
        self.vertical_source = self.cfg["vertical_velocity_topic"] not in ("", "none")
        settings = load_settings(g("config"), window=g("window") or None)
        if self.vertical_source and settings.gnss_vertical_velocity_latency is None:
            # an autopilot's fused velocity is of its own stamp: 0, unless the config says otherwise
            settings = dataclasses.replace(settings, gnss_vertical_velocity_latency=0.0)
        route_messages(_RosLogHandler(self.get_logger()))
        self.settings = settings
        self.estimator_name = g("estimator")
        self.estimator = AirDataEstimator(self.estimator_name, settings)
        self.period = settings.dt
        self.input_delay = float(g("input_delay"))
        self.rho = float(g("air_density"))
        self.frame_id = g("frame_id")
        self.pitot_timeout = float(g("pitot_timeout"))
        self.assembler = SampleAssembler(max_age=float(g("max_age")), gnss_latency=settings.gnss_latencies,
                                         pitot_timeout=self.pitot_timeout, vertical_velocity=self.vertical_source)
        self.latency_monitor = LatencyMonitor(settings.gnss_latencies)  # /diagnostics: gnss latency
        if self.input_delay < max(settings.gnss_latencies):
            raise ParameterError(f"parameter 'input_delay' ({self.input_delay} s) must be at least the config's "
                                 f"GNSS latency ({max(settings.gnss_latencies)} s)")
        self._warned: dict[str, float] = {}  # key -> monotonic time it was last logged (_warn_throttled)
        self._body_velocities: list = []  # (stamp, FLU velocity) awaiting an attitude (body_flu frame)

        # sensor-data QoS (best effort, so any publisher matches) with a deeper queue than its 5:
        # at 100 Hz a 5-deep queue overflows in a 50 ms stall of this process; 50 holds 0.5 s
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.VOLATILE)
        c = self.cfg
        self.create_subscription(Imu, c["imu_topic"], self._on_imu, qos)
        if c["attitude_type"] == "quaternion_stamped":
            self.create_subscription(QuaternionStamped, c["attitude_topic"], self._on_attitude, qos)
        elif c["attitude_topic"] != c["imu_topic"]:
            self.create_subscription(Imu, c["attitude_topic"], self._on_imu_attitude, qos)
        self.create_subscription(TwistStamped, c["gnss_velocity_topic"], self._on_velocity, qos)
        if self.vertical_source:
            self.create_subscription(TwistStamped, c["vertical_velocity_topic"], self._on_vertical_velocity, qos)
        self.create_subscription(FluidPressure, c["pitot_topic"], self._on_pitot, qos)
        if c["altitude_type"] == "point_stamped":
            self.create_subscription(PointStamped, c["altitude_topic"], self._on_altitude, qos)
        else:
            self.create_subscription(Float64, c["altitude_topic"], self._on_altitude_float, qos)

        self.pub_air = self.create_publisher(AirData, "airdata/air_data", 10)
        self.pub_coef = self.create_publisher(AeroCoefficients, "airdata/aero_coefficients", 10)
        self.pub_status = self.create_publisher(EstimatorStatus, "airdata/status", 10)
        self.pub_wind = self.create_publisher(TwistWithCovarianceStamped, "airdata/wind", 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)

        self._worker = concurrent.futures.ThreadPoolExecutor(max_workers=1)
        self._busy = threading.Lock()
        self.executor_kind = g("executor")
        if self.executor_kind not in ("events", "single"):
            raise ParameterError(f"parameter 'executor' must be one of events, single, not '{self.executor_kind}'")
        if self.executor_kind == "events" and EventsExecutor is None:
            self.get_logger().warn("this rclpy has no EventsExecutor (rclpy.experimental): using the "
                                   "SingleThreadedExecutor")
            self.executor_kind = "single"
        # the worker wakes the executor when it is free (_on_input runs there, where the inputs
        # are): through a guard condition, or a task for the events executor (which has no guard
        # conditions; its task queue is thread-safe): set by make_executor (spun otherwise, e.g. by
        # rclpy.spin(node), the next input or the timer runs what is pending)
        self._wake = lambda: None
        self.counts = {"ticks": 0, "skipped": 0, "starved": 0, "failures": 0, "resets": 0, "non_finite": 0,
                       "input_driven": 0}
        self.latencies: collections.deque = collections.deque(maxlen=200)  # s, input in -> estimate out
        self._last_now = -math.inf
        self._carried = {"rejected": 0, "dropped": 0}  # input counts of buffers before a reset
        self._last_missing: list[str] = []
        self._last_estimate = None
        self._last_sample_t = -math.inf
        self._ready_mark = (math.nan, 0.0)  # (sample time, wall time it became formable)
        self.create_timer(self.period, self._tick)
        self.create_timer(float(g("status_period")), self._publish_diagnostics)
        self.get_logger().info(
            f"estimator_node: {g('estimator')} (config {g('config')}, L = {settings.window}), profile "
            f"{g('profile')}, inputs {c['imu_topic']}, {c['attitude_topic']}, {c['gnss_velocity_topic']}, "
            f"{c['pitot_topic']}, {c['altitude_topic']}"
            + (f", the down velocity from {c['vertical_velocity_topic']}" if self.vertical_source else "")
            + f"; GNSS latency {latency_text(settings.gnss_latencies)} s")
        # The start-up's objects (rclpy, CasADi, the compiled functions: about 40 000) are never
        # garbage: out of the collector's sight, a full collection took about 1 ms instead of
        # 31-36 ms, a stall of 3 ticks at 100 Hz of inputs (bench node row, 2026-12-17).
        gc.freeze()

    # --- inputs -------------------------------------------------------------------------
    def _add(self, role: str, t: float, values) -> None:
        """Buffer one input; a rejected one (NaN/Inf, duplicate or old stamp) is counted and warned about."""
        if not self.assembler.buffers[role].add(t, values):
            self._warn_throttled(f"rejected {role}", lambda: (
                f"rejected {role} message stamped {t:.3f} s (non-finite, duplicate or too old; "
                f"{self.assembler.buffers[role].stats.rejected} so far)"))
            return
        self._on_input()

    def _warn_throttled(self, key: str, message, period: float = 5.0) -> None:
        """A warning at most every ``period`` s per ``key``; ``message()`` makes the text. Checked
        here, before the logger is called: rclpy's ``throttle_duration_sec`` decides after it has
        looked up the caller (inspect, realpath), 0.85 ms a call even when nothing is logged, and
        these warnings can come with every input message or tick (a rejected input, a pitot fault)."""
        now = time.monotonic()
        if now - self._warned.get(key, -math.inf) >= period:
            self._warned[key] = now
            self.get_logger().warn(message())

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_imu(self, msg: Imu) -> None:
        t = _stamp(msg)
        f = flu_to_frd([msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z])
        w = flu_to_frd([msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z])
        self._add("imu", t, (f[0], f[1], f[2], w[1]))
        if self.cfg["attitude_type"] == "imu" and self.cfg["attitude_topic"] == self.cfg["imu_topic"]:
            self._on_imu_attitude(msg)

    def _on_imu_attitude(self, msg: Imu) -> None:
        o = msg.orientation
        self._add_attitude(_stamp(msg), (o.x, o.y, o.z, o.w))

    def _on_attitude(self, msg: QuaternionStamped) -> None:
        o = msg.quaternion
        self._add_attitude(_stamp(msg), (o.x, o.y, o.z, o.w))

    def _add_attitude(self, t: float, q) -> None:
        if not (all(map(math.isfinite, q)) and abs(math.sqrt(sum(c * c for c in q)) - 1.0) < 0.1):
            self._add("attitude", t, (math.nan,) * 3)  # counted as rejected
            return
        self._add("attitude", t, quaternion_enu_flu_to_euler_ned_frd(*q))
        self._flush_body_velocities()

    def _on_velocity(self, msg: TwistStamped) -> None:
        v = (msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z)
        if self.cfg["gnss_velocity_frame"] == "enu":
            self._add("gnss_velocity", _stamp(msg), enu_to_ned(v))
        else:
            self._body_velocities.append((_stamp(msg), flu_to_frd(v)))
            self._flush_body_velocities()

    def _on_vertical_velocity(self, msg: TwistStamped) -> None:
        self._add("vertical_velocity", _stamp(msg), (-msg.twist.linear.z,))  # ENU up -> NED down

    def _flush_body_velocities(self) -> None:
        """Rotate body-frame velocities into NED once the attitude at their stamp is known."""
        att = self.assembler.buffers["attitude"]
        keep = []
        for t, v_frd in self._body_velocities:
            e = att.at(t)
            if e is None and att.stats.last_stamp < t:
                keep.append((t, v_frd))
                continue
            if e is not None:
                self._add("gnss_velocity", t, rotation_nb(*e).T @ v_frd)
        self._body_velocities = keep[-50:]

    def _on_pitot(self, msg: FluidPressure) -> None:
        self._add("pitot", _stamp(msg), (airspeed_from_differential_pressure(msg.fluid_pressure,
                                                                                              self.rho),))

    def _on_altitude(self, msg: PointStamped) -> None:
        self._add("altitude", _stamp(msg), (msg.point.z,))

    def _on_altitude_float(self, msg: Float64) -> None:
        self._add("altitude", self._now(), (msg.data,))  # no header: stamp on arrival

    # --- ticks --------------------------------------------------------------------------
    def _reset(self, why: str) -> None:
        """Start afresh: empty input buffers and the estimator back at its prior."""
        for b in self.assembler.buffers.values():  # the status counts since start-up
            self._carried["rejected"] += b.stats.rejected
            self._carried["dropped"] += b.stats.dropped
        self.assembler = SampleAssembler(max_age=self.assembler.buffers["imu"].max_age,
                                         gnss_latency=self.settings.gnss_latencies,
                                         pitot_timeout=self.pitot_timeout, vertical_velocity=self.vertical_source)
        self.counts["resets"] += self.estimator.resets  # the old estimator's own resets
        self.estimator = AirDataEstimator(self.estimator_name, self.settings)
        self._last_sample_t = -math.inf
        self._last_estimate = None
        self.counts["resets"] += 1
        self.get_logger().warn(f"estimator reset: {why}")

    def _on_input(self) -> None:
        """Run the next sample times at once when their last input has arrived (``ready``):
        the latency is then the solve, not ``input_delay``; the first is the earliest time all
        inputs reach (``first_time``). The timer stays the fallback for late, missing or stale
        inputs (zero-order hold, the pitot timeout; a pitot that never sends)."""
        starting = not math.isfinite(self._last_sample_t)  # the grid starts at the first time every input reaches
        t = self.assembler.first_time(self.period) if starting else self._last_sample_t + self.period
        if t is None or not self.assembler.ready(round(t, 9)):
            return
        if starting:
            self._last_sample_t = t - self.period
        if self._ready_mark[0] != round(t, 9):  # when the next sample became formable: latency from here
            self._ready_mark = (round(t, 9), time.monotonic())
        for _ in range(50):  # the newest sample time the inputs allow
            if not self.assembler.ready(round(t + self.period, 9)):
                break
            t += self.period
        if self._busy.acquire(blocking=False):  # busy: the next input or the timer tries again
            self._submit(t, input_driven=True, since=self._ready_mark[1])

    def _tick(self) -> None:
        now = self._now()
        if now < self._last_now - 1.0 and self._busy.acquire(blocking=False):
            self._busy.release()
            self._reset(f"the clock jumped back from {self._last_now:.1f} s to {now:.1f} s")
        self._last_now = now
        t = round((now - self.input_delay) / self.period) * self.period
        if t <= self._last_sample_t + 1e-9:
            return
        if self._busy.acquire(blocking=False):  # busy: these times stay pending
            self._submit(t, input_driven=False)

    def _submit(self, t_newest: float, input_driven: bool, since: float | None = None) -> None:
        """Form the pending sample times up to ``t_newest`` and hand them to the worker (``_busy``
        is held). Normally one; after a slow solve or a late timer the ones missed too, so the
        estimator's grid stays uniform, but at most 5: older pending times are skipped and
        counted (``skipped_ticks``), so the estimator never falls further behind. ``since``: the
        wall time the oldest of them became formable (the latency's start; default now)."""
        formed = time.monotonic() if since is None else since
        start = self._last_sample_t + self.period if math.isfinite(self._last_sample_t) else t_newest
        first = max(start, t_newest - 4 * self.period)
        behind = int(round((first - start) / self.period))
        if behind > 0:  # more than 5 pending: the oldest are given up
            self.counts["skipped"] += behind
            self._last_sample_t = first - self.period
        times = [first + k * self.period for k in range(int(round((t_newest - first) / self.period)) + 1)]
        samples = []
        for ts in times:
            sample, missing = self.assembler.sample(round(ts, 9))
            self._last_missing = missing
            if sample is None:
                self.counts["starved"] += 1  # attempts without every input (diagnostics)
                if self._last_estimate is not None:
                    self._warn_throttled("no sample", lambda: (f"no sample at t = {ts:.1f} s: stale or missing "
                                                               f"input {', '.join(missing)}"))
            else:
                samples.append(sample)
                self.latency_monitor.add(sample.t, self.assembler.specific_force(sample.t), sample.euler,
                                         sample.v_ned)
        if not samples and not input_driven:
            self._busy.release()  # the timer's times stay pending: an input may only be late
            return
        self.counts["skipped"] += len(times) - len(samples)  # these times cannot be formed any more
        self._last_sample_t = times[-1]
        if not samples:
            self._busy.release()
            return
        self._worker.submit(self._solve, samples, formed, input_driven)

    def _solve(self, samples, formed: float, input_driven: bool) -> None:
        try:
            for sample in samples:
                resets = self.estimator.resets
                air = self.estimator.step(sample)
                est = air.estimate
                self.counts["ticks"] += 1
                if self.estimator.resets > resets:
                    self.get_logger().warn(f"estimator reset to its prior: {self.estimator.reset_reason}")
                if not est.solver.success:
                    self.counts["failures"] += 1
                if not est.is_finite():  # never publish NaN (AirDataEstimator resets first; a last guard)
                    self.counts["non_finite"] += 1
                    self._reset(f"non-finite estimate at t = {sample.t:.1f} s")
                    return
                self._last_estimate = est
                self._publish(air, formed, input_driven)
        except Exception as exc:  # never let a bad tick kill the worker silently
            self.counts["failures"] += 1
            self.get_logger().error(f"estimator step failed at t = {samples[-1].t:.2f} s: {exc}")
        finally:
            self._busy.release()
            self._wake()  # the inputs of the next sample may have come meanwhile

    def _publish(self, out, formed: float, input_driven: bool) -> None:
        est = out.estimate
        stamp = _to_time(est.t)
        P = est.cov

        def cov_enu(cov_ned):  # row-major, for the messages' float64[9]
            return [float(v) for v in covariance_ned_to_enu(cov_ned).ravel()]

        air = AirData()
        air.header.stamp, air.header.frame_id = stamp, self.frame_id
        air.airspeed, air.alpha_aero, air.alpha_wind, air.beta = est.airspeed, est.alpha_aero, est.alpha_wind, est.beta
        air.airspeed_variance = out.airspeed_std ** 2
        air.alpha_aero_variance = out.alpha_aero_std ** 2
        air.alpha_wind_variance = out.alpha_wind_std ** 2
        air.beta_variance = out.beta_std ** 2
        for vec, value in ((air.wind, est.wind), (air.wind_steady, est.p[0:3]), (air.wind_turbulent, est.x)):
            vec.x, vec.y, vec.z = (float(v) for v in ned_to_enu(value))
        air.wind_steady_covariance = cov_enu(P[3:6, 3:6])
        air.wind_turbulent_covariance = cov_enu(P[0:3, 0:3])
        air.wind_covariance = cov_enu(out.wind_cov)
        air.airspeed_valid = out.airspeed_valid  # the airspeed's std within airspeed_valid_std (air_data.py)
        air.alpha_valid = out.alpha_valid  # falls where alpha_aero's std exceeds alpha_valid_std (air_data.py)
        air.wind_valid = out.wind_valid  # the total wind's horizontal std within wind_valid_std (air_data.py)
        air.beta_valid = out.beta_valid  # falls where the lateral wind is not observable (air_data.py)
        air.vertical_wind_valid = out.wind_d_valid  # the vertical wind beats zero (above_noise.py)
        air.pitot_fault = out.pitot_fault
        air.stall_margin, air.stall_margin_variance = out.stall_margin, out.stall_margin_std ** 2
        air.stall_warning = out.stall_warning
        if out.stall_warning:
            self._warn_throttled("stall", lambda: (
                f"stall warning: alpha {math.degrees(out.stall_margin + self.settings.stall_alpha):.1f} deg, "
                f"2-sigma bound past the stall angle "
                f"{math.degrees(self.settings.stall_alpha):.1f} deg"))
        if out.pitot_fault:
            self._warn_throttled("pitot", lambda: (f"pitot fault: {out.pitot_status}; airspeed from the "
                                                   f"aerodynamic model and GNSS"))
        self.pub_air.publish(air)

        coef = AeroCoefficients()
        coef.header.stamp = stamp
        coef.k_cl0, coef.k_clalpha, coef.gamma = (float(v) for v in est.p[3:6])
        coef.k_cl0_variance, coef.k_clalpha_variance, coef.gamma_variance = (float(v) ** 2 for v in est.p_std[3:6])
        self.pub_coef.publish(coef)

        wind = TwistWithCovarianceStamped()
        wind.header.stamp, wind.header.frame_id = stamp, self.frame_id
        wind.twist.twist.linear.x, wind.twist.twist.linear.y, wind.twist.twist.linear.z = (
            air.wind.x, air.wind.y, air.wind.z)
        cov = np.zeros((6, 6))
        cov[0:3, 0:3] = np.reshape(air.wind_covariance, (3, 3))
        cov = cov.ravel()
        cov[[21, 28, 35]] = -1.0  # angular part unused
        wind.twist.covariance = list(cov)
        self.pub_wind.publish(wind)

        latency = time.monotonic() - formed
        self.latencies.append(latency)
        self.counts["input_driven"] += input_driven
        st = self._status(est, stamp)
        st.latency, st.input_driven = latency, input_driven
        self.pub_status.publish(st)

    def _excitation(self) -> float:
        core = self.estimator.core
        ex = getattr(core, "excitation", None)
        return float(ex()) if callable(ex) and len(getattr(core, "window", ())) > 1 else 0.0

    def _status(self, est, stamp) -> EstimatorStatus:
        st = EstimatorStatus()
        st.header.stamp = stamp
        st.estimator = self.estimator.name
        st.solver = est.solver.name
        st.return_status = 0 if est.solver.success else -1
        st.status_text = est.solver.status
        st.iterations = int(est.solver.iterations)
        st.solve_time = float(est.solver.solve_time)
        st.cost = float(est.solver.cost) if math.isfinite(est.solver.cost) else 0.0
        st.window_length = int(self.settings.window) if self.estimator.name == "mhe" else 0
        st.excitation = self._excitation()
        st.excited = st.excitation >= 0.5
        bufs = self.assembler.buffers.values()
        st.ticks = self.counts["ticks"]
        st.skipped_ticks = self.counts["skipped"]
        st.rejected_inputs = self._carried["rejected"] + sum(b.stats.rejected for b in bufs)
        st.dropped_inputs = self._carried["dropped"] + sum(b.stats.dropped for b in bufs)
        st.solver_failures = self.counts["failures"]
        st.resets = self.counts["resets"] + self.estimator.resets
        m = self.estimator.monitor
        st.pitot_fault, st.pitot_status = bool(m.fault), m.status
        st.pitot_consistency = float(m.statistic)
        st.pitot_fault_detections = int(m.detections)
        return st

    def _publish_diagnostics(self) -> None:
        now = self._now()
        arr = DiagnosticArray()
        arr.header.stamp = _to_time(now)
        for role, buf in self.assembler.buffers.items():
            s = DiagnosticStatus(name=f"airdata: input {role}", hardware_id=self.cfg.get(f"{role}_topic", role))
            age = buf.age(now)
            rate = buf.stats.rate()
            if buf.stats.received == 0:
                s.level, s.message = DiagnosticStatus.ERROR, "no messages"
            elif age > 4 * self.assembler.buffers[role].max_age:
                s.level, s.message = DiagnosticStatus.ERROR, f"stale ({age:.1f} s)"
            elif rate < 0.8 / self.period and role != "altitude":
                s.level, s.message = DiagnosticStatus.WARN, f"slow ({rate:.1f} Hz)"
            else:
                s.level, s.message = DiagnosticStatus.OK, "ok"
            s.values = [KeyValue(key="rate_hz", value=f"{rate:.2f}"), KeyValue(key="age_s", value=f"{age:.3f}"),
                        KeyValue(key="received", value=str(buf.stats.received)),
                        KeyValue(key="rejected", value=str(buf.stats.rejected)),
                        KeyValue(key="dropped", value=str(buf.stats.dropped))]
            arr.status.append(s)
        est = self._last_estimate
        s = DiagnosticStatus(name="airdata: estimator", hardware_id=self.estimator.name)
        if est is None:
            s.level = DiagnosticStatus.WARN
            s.message = f"no estimate yet (missing: {', '.join(self._last_missing) or 'none'})"
        else:
            s.level = DiagnosticStatus.OK if est.solver.success and est.valid else DiagnosticStatus.WARN
            s.message = est.solver.status
            s.values = [KeyValue(key="solve_time_ms", value=f"{1e3 * est.solver.solve_time:.2f}"),
                        KeyValue(key="iterations", value=str(est.solver.iterations)),
                        KeyValue(key="excitation", value=f"{self._excitation():.2f}"),
                        # the turbulence intensity in use (turbulence_w6: a number, auto or measured)
                        KeyValue(key="w6_mps", value=f"{self.estimator.s.w6(est.p[0:3], self.estimator.w6_measured):.2f}"),
                        KeyValue(key="latency_median_ms", value=f"{1e3 * float(np.median(self.latencies)):.2f}"
                                 if self.latencies else "-"),
                        *[KeyValue(key=k, value=str(v)) for k, v in self.counts.items()]]
        arr.status.append(s)
        m = self.estimator.monitor
        s = DiagnosticStatus(name="airdata: pitot", hardware_id=self.cfg.get("pitot_topic", "pitot"))
        s.level = DiagnosticStatus.ERROR if m.fault else DiagnosticStatus.OK
        s.message = m.status
        s.values = [KeyValue(key="consistency", value=f"{m.statistic:.3f}"),
                    # grows with the check's own spread and its alpha-error floor
                    KeyValue(key="threshold", value=f"{m.threshold:.3f}"),
                    KeyValue(key="detections", value=str(m.detections)),
                    KeyValue(key="frozen_ratio", value=f"{m.frozen_ratio:.3f}"),  # pitot_frozen_ratio's
                    KeyValue(key="slow_flight_scale", value=f"{m.slow_flight_scale:.2f}"),  # pitot_fault_airspeed_power
                    KeyValue(key="innovation_ratio", value=f"{m.innovation_ratio:.2f}")]  # pitot_innovation_sigmas
        arr.status.append(s)
        fit = self.estimator.circle_fit
        arr.status.append(_warn_status("airdata: wind cross-check", self.estimator.name,
                                       *self.estimator.cross_check_status(),
                                       distance_mps=f"{self.estimator.cross_check_distance:.2f}",
                                       fit_time_s=f"{fit.t:.1f}" if fit else "-",
                                       fit_gamma=f"{fit.gamma:.4f}" if fit else "-"))
        self.latency_monitor.update()  # a refit every 30 s: about 20 ms on 600 s of samples
        lat = self.latency_monitor.measured  # "H" or "H,V" (horizontal, vertical) s
        arr.status.append(_warn_status("airdata: gnss latency", self.cfg.get("gnss_velocity_topic", ""),
                                       *self.latency_monitor.status(),
                                       configured_s=latency_text(self.latency_monitor.configured),
                                       measured_s=latency_text(lat[0]) if lat else "-",
                                       std_s=latency_text(lat[1]) if lat else "-"))
        d_va, d_alpha_aero, d_alpha_wind = self.estimator.lasting
        arr.status.append(_warn_status("airdata: lasting gust", self.estimator.name,
                                       *self.estimator.lasting_gust_status(),
                                       airspeed_mps=f"{d_va:.3f}",
                                       alpha_aero_deg=f"{math.degrees(d_alpha_aero):.3f}",
                                       alpha_wind_deg=f"{math.degrees(d_alpha_wind):.3f}",
                                       lift_drift=f"{self.estimator.lift_drift:.2f}"))
        self.pub_diag.publish(arr)

    def make_executor(self):
        """The executor the ``executor`` parameter names, with this node added, and the worker's
        way to wake it (``_wake``).

        ``events`` (the default): rclpy's C++ EventsExecutor. With the SingleThreadedExecutor the
        node's executor thread, which takes the input messages (six topics with /clock) and runs
        the timers, used 70-100 % of a core at 100 Hz of inputs (the simulator at 10x real time
        on 2 cores) and starved the worker; with the events executor 50-70 %. Skipped ticks in
        four alternating 120 s runs: 13, 23, 0, 8 against 20, 7, 34, 20 (docs/bench-history.md)."""
        if self.executor_kind == "events":
            executor = EventsExecutor()
            self._wake = lambda: executor.create_task(self._on_input)
        else:
            executor = SingleThreadedExecutor()
            self._wake = self.create_guard_condition(self._on_input).trigger
        executor.add_node(self)
        return executor

    def destroy_node(self):
        self._worker.shutdown(wait=True)
        return super().destroy_node()


def main(args=None) -> None:
    # SIGINT sets a flag and raises nothing. rclpy's own handler, which chains to this one, shuts
    # the context down. Python's default would raise KeyboardInterrupt at whatever bytecode runs,
    # e.g. inside a Future.__del__, where Python prints "Exception ignored ... KeyboardInterrupt"
    # on stderr and swallows it (seen once in CI, 2026-12-17).
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda _signum, _frame: stop.set())
    rclpy.init(args=args)
    node, code = None, 0
    try:
        node = EstimatorNode()
        executor = node.make_executor()
        while rclpy.ok() and not stop.is_set():  # bounded waits: SIGINT shuts the context down even
            executor.spin_once(timeout_sec=0.5)  # when rclpy misses waking the wait set (CI, 2026-12-13)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:
        if not rclpy.ok():  # SIGINT shut the context down under a callback or a wait (an rclpy
            pass  # race: "context is not valid" from publish or the wait set): a normal stop
        elif not getattr(exc, "user_error", False):
            raise
        else:
            sys.stderr.write(f"estimator_node: error: {exc}\n")  # a bad parameter: one line, exit 2
            code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)
