"""sim_node: the simulator on ROS 2 topics, at the sensor rate, with its own /clock.

A thin adapter around :class:`uav_sim.simulator.Simulator`: a wall timer advances the
simulation one sample period per tick (period = 1 / (rate * real_time_factor)), then
publishes the sensors (REP-103: ENU/FLU, SensorDataQoS), the truth, and ``/clock`` (the
simulation time) so that nodes with ``use_sim_time`` follow. Every stamp is simulation
time. Topics (relative names, so a namespace or remapping moves them):

| topic | type | frame | content |
|---|---|---|---|
| imu | sensor_msgs/Imu | base_link (FLU) | specific force, body rates, AHRS attitude (FLU rel. ENU) |
| attitude | geometry_msgs/QuaternionStamped | map (ENU) | AHRS attitude of base_link |
| gnss/velocity | geometry_msgs/TwistStamped | map (ENU) | GNSS velocity over ground (linear; angular unused) |
| pitot/differential_pressure | sensor_msgs/FluidPressure | base_link | 0.5 rho u_m abs(u_m), Pa, u_m the pitot reading |
| altitude | geometry_msgs/PointStamped | map (ENU) | z: altitude above ground, m; x, y: east, north of the start |
| controls | std_msgs/Float64MultiArray | - | elevator, aileron, rudder (rad, FRD sign convention), throttle (0..1) |
| truth/air_data | airdata_msgs/AirData | map (ENU) | true airspeed, alpha, beta, wind (total, steady, turbulent) |
| truth/aero_coefficients | airdata_msgs/AeroCoefficients | - | the airframe's K*C_L0, K*C_Lalpha and the true pitot scale |
| /clock | rosgraph_msgs/Clock | - | simulation time |
"""
from __future__ import annotations

import math
import signal
import sys
import threading

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, Imu
from std_msgs.msg import Float64MultiArray

from airdata_msgs.msg import AeroCoefficients, AirData

from .airframe import load_airframe
from .ros_frames import euler_ned_frd_to_quaternion_enu_flu, frd_to_flu, ned_to_enu
from .scenarios import get_scenario
from .sensors import sensor_config
from .simulator import SimConfig, Simulator, WindConfig


def to_time(t: float) -> Time:
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)) % 1_000_000_000)


def _set_vector(msg_vector, values) -> None:
    msg_vector.x, msg_vector.y, msg_vector.z = (float(v) for v in values)


class SimNode(Node):
    def __init__(self) -> None:
        super().__init__("sim_node")
        p = self.declare_parameter
        p("scenario", "paper")
        p("airframe", "x8")
        p("seed", 0)
        p("wind_speed", 6.0)  # m/s, steady wind
        p("wind_from_deg", 90.0)  # meteorological: the direction the wind blows FROM
        p("w6", -1.0)  # m/s, wind speed 6 m above ground for the turbulence; < 0: wind_speed
        p("rate", 10.0)  # Hz, sensor sampling (and publishing) rate in simulation time
        p("real_time_factor", 1.0)  # simulation seconds per wall second
        p("duration", -1.0)  # s of simulation; < 0: the scenario's (700 s for paper)
        p("sensors", "paper")  # sensor preset (sensors.py): paper or realistic
        p("pitot_scale", 0.0)  # true pitot scale gamma: reading = u_r / gamma; <= 0: the preset's (paper: 1)
        p("air_density", -1.0)  # kg/m^3 for the pitot's differential pressure; < 0: the airframe's
        p("shutdown_at_end", False)  # exit when the duration is reached (else idle)
        p("wait_for_subscribers", 0)  # start the flight only when /clock and every sensor topic have this many
        g = lambda name: self.get_parameter(name).value  # noqa: E731

        scenario = get_scenario(g("scenario"))
        self.airframe = load_airframe(g("airframe"))
        w6 = g("w6") if g("w6") >= 0.0 else g("wind_speed")
        rate = float(g("rate"))
        config = SimConfig(wind=WindConfig(g("wind_speed"), g("wind_from_deg"), w6),
                           sensors=sensor_config(g("sensors"), {"pitot_scale": g("pitot_scale")} if g("pitot_scale") > 0 else {}),
                           seed=g("seed"), rate=rate)
        self.sim = Simulator(self.airframe, scenario, config)
        self._flying = False  # the sample at t = 0 has been published
        self.duration = scenario.duration if g("duration") < 0.0 else g("duration")
        self.rho = g("air_density") if g("air_density") > 0.0 else self.airframe.environment.rho
        self.shutdown_at_end = g("shutdown_at_end")
        self.wait_for = int(g("wait_for_subscribers"))
        rtf = float(g("real_time_factor"))
        if rtf <= 0.0 or rate <= 0.0:
            raise ValueError("real_time_factor and rate must be positive")
        self.sensor_cfg = config.sensors

        qos = qos_profile_sensor_data
        self.pub_imu = self.create_publisher(Imu, "imu", qos)
        self.pub_att = self.create_publisher(QuaternionStamped, "attitude", qos)
        self.pub_vel = self.create_publisher(TwistStamped, "gnss/velocity", qos)
        self.pub_pitot = self.create_publisher(FluidPressure, "pitot/differential_pressure", qos)
        self.pub_alt = self.create_publisher(PointStamped, "altitude", qos)
        self.pub_ctl = self.create_publisher(Float64MultiArray, "controls", qos)
        self.pub_truth = self.create_publisher(AirData, "truth/air_data", 10)
        self.pub_coef = self.create_publisher(AeroCoefficients, "truth/aero_coefficients", 10)
        self.pub_clock = self.create_publisher(Clock, "/clock", QoSProfile(depth=10))
        self.timer = self.create_timer(1.0 / (rate * rtf), self._tick)
        self.get_logger().info(
            f"sim_node: {self.airframe.name}, scenario {scenario.name}, {self.duration:g} s at {rate:g} Hz, "
            f"real-time factor {rtf:g}, wind {g('wind_speed'):g} m/s from {g('wind_from_deg'):g} deg, W6 {w6:g}")

    def _tick(self) -> None:
        if self.wait_for > 0:  # e.g. an estimator started beside it: fly once it listens
            pubs = (self.pub_clock, self.pub_imu, self.pub_att, self.pub_vel, self.pub_pitot, self.pub_alt)
            if any(pub.get_subscription_count() < self.wait_for for pub in pubs):
                return
            self.wait_for = 0
            self.get_logger().info("sim_node: subscribers present, the flight starts")
        if self.sim.t >= self.duration - 1e-9:
            self.timer.cancel()
            self.get_logger().info(f"sim_node: mission complete at t = {self.sim.t:.1f} s")
            if self.shutdown_at_end:
                raise SystemExit(0)
            return
        # the first tick publishes the state at t = 0, as `simulate` logs it: the same seed gives
        # the same readings (the sensors draw their noise in the same order) on both
        sample = self.sim.step() if self._flying else self.sim.sample()
        self._flying = True
        stamp = to_time(sample.t)
        self.pub_clock.publish(Clock(clock=stamp))
        self._publish(sample, stamp)

    def _publish(self, s, stamp) -> None:
        r, cfg = s.reading, self.sensor_cfg
        q_enu_flu = euler_ned_frd_to_quaternion_enu_flu(*r.attitude)

        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp, "base_link"
        imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = (float(v) for v in q_enu_flu)
        imu.orientation_covariance = [cfg.attitude_noise ** 2, 0.0, 0.0, 0.0, cfg.attitude_noise ** 2, 0.0,
                                      0.0, 0.0, cfg.attitude_noise ** 2]
        _set_vector(imu.angular_velocity, frd_to_flu(r.gyro))
        imu.angular_velocity_covariance = [cfg.gyro_noise ** 2, 0.0, 0.0, 0.0, cfg.gyro_noise ** 2, 0.0,
                                           0.0, 0.0, cfg.gyro_noise ** 2]
        _set_vector(imu.linear_acceleration, frd_to_flu(r.accel))
        imu.linear_acceleration_covariance = [cfg.accel_noise ** 2, 0.0, 0.0, 0.0, cfg.accel_noise ** 2, 0.0,
                                              0.0, 0.0, cfg.accel_noise ** 2]
        self.pub_imu.publish(imu)

        att = QuaternionStamped()
        att.header.stamp, att.header.frame_id = stamp, "map"
        att.quaternion = imu.orientation
        self.pub_att.publish(att)

        vel = TwistStamped()
        vel.header.stamp, vel.header.frame_id = stamp, "map"
        _set_vector(vel.twist.linear, ned_to_enu(r.gnss_velocity))
        self.pub_vel.publish(vel)

        if math.isfinite(r.pitot):  # no message while the pitot has no sample (pitot_dropout)
            pit = FluidPressure()
            pit.header.stamp, pit.header.frame_id = stamp, "base_link"
            pit.fluid_pressure = 0.5 * self.rho * r.pitot * abs(r.pitot)
            pit.variance = (self.rho * abs(r.pitot) * cfg.pitot_noise) ** 2
            self.pub_pitot.publish(pit)

        alt = PointStamped()
        alt.header.stamp, alt.header.frame_id = stamp, "map"
        alt.point.x, alt.point.y, alt.point.z = float(s.position[1]), float(s.position[0]), float(r.altitude)
        self.pub_alt.publish(alt)

        d = s.deflections
        self.pub_ctl.publish(Float64MultiArray(data=[d.elevator, d.aileron, d.rudder, d.throttle]))

        truth = AirData()
        truth.header.stamp, truth.header.frame_id = stamp, "map"
        truth.airspeed = float(s.airspeed)
        truth.alpha_aero = truth.alpha_wind = float(s.alpha)
        truth.beta = float(s.beta)
        _set_vector(truth.wind, ned_to_enu(s.wind))
        _set_vector(truth.wind_steady, ned_to_enu(s.wind_steady))
        _set_vector(truth.wind_turbulent, ned_to_enu(s.wind - s.wind_steady))
        truth.airspeed_valid = truth.alpha_valid = truth.beta_valid = truth.wind_valid = True
        truth.vertical_wind_valid = True
        self.pub_truth.publish(truth)

        coef = AeroCoefficients()
        coef.header.stamp = stamp
        coef.k_cl0 = self.airframe.K * self.airframe.lift.C_L0
        coef.k_clalpha = self.airframe.K * self.airframe.lift.C_Lalpha
        coef.gamma = float(self.sim.pitot_scale)
        self.pub_coef.publish(coef)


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
        node = SimNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while rclpy.ok() and not stop.is_set():  # bounded waits: SIGINT shuts the context down even
            executor.spin_once(timeout_sec=0.5)  # when rclpy misses waking the wait set (CI, 2026-12-13)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except SystemExit as end:  # shutdown_at_end
        code = int(end.code or 0)
    except Exception as exc:
        if not rclpy.ok():  # SIGINT shut the context down under a callback or a wait (an rclpy
            pass  # race: "context is not valid" from publish or the wait set): a normal stop
        elif not getattr(exc, "user_error", False):
            raise
        else:
            sys.stderr.write(f"sim_node: error: {exc}\n")  # a bad parameter: one line, exit code 2
            code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)
