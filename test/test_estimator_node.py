"""estimator_node live: on uav_sim's topics (sim time), and on mavros-shaped topics."""
from __future__ import annotations

import math

import numpy as np
import pytest


def _t(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def test_estimator_node_on_the_simulator(launch, ros):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import TwistWithCovarianceStamped

    from airdata_msgs.msg import AeroCoefficients, AirData, EstimatorStatus

    deep = 200  # a deep reader queue: the test's single executor must not drop a message
    air = ros.subscribe("airdata/air_data", AirData, deep)
    truth = ros.subscribe("truth/air_data", AirData, deep)
    coef = ros.subscribe("airdata/aero_coefficients", AeroCoefficients, deep)
    status = ros.subscribe("airdata/status", EstimatorStatus, deep)
    wind = ros.subscribe("airdata/wind", TwistWithCovarianceStamped, deep)
    diag = ros.subscribe("/diagnostics", DiagnosticArray)
    sim = launch.run("uav_sim", "sim_node", "--ros-args", "-p", "real_time_factor:=4.0", "-p", "seed:=1")
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true")
    ros.spin_until(lambda: len(air) >= 150, timeout=90.0, what="150 AirData estimates")
    ros.spin_for(1.0)  # let the other topics' messages of the same ticks arrive
    launch.shutdown()
    sim.assert_clean_exit()
    est.assert_clean_exit()

    stamps = np.array([_t(m) for m in air])
    assert np.allclose(np.diff(stamps), 0.1, atol=1e-6), "one estimate per 0.1 s of simulation time"
    assert {m.header.frame_id for m in air} == {"map"}
    last = air[-1]
    assert all(math.isfinite(v) for v in (last.airspeed, last.alpha_aero, last.alpha_wind, last.beta, last.wind.x))
    assert last.airspeed_valid and last.wind_valid
    by_stamp = {round(_t(m), 3): m for m in truth}
    pairs = [(m, by_stamp[round(_t(m), 3)]) for m in air[50:] if round(_t(m), 3) in by_stamp]
    assert len(pairs) > 50
    err_va = np.array([a.airspeed - b.airspeed for a, b in pairs])
    assert np.sqrt(np.mean(err_va ** 2)) < 0.5  # live estimates track the truth
    # ENU wind (the air moves west in a wind from the east): the estimate's steady wind heads there
    assert np.mean([m.wind_steady.x for m in air[-20:]]) < -1.0
    assert coef and 0.0 <= coef[-1].k_clalpha <= 1.0
    st = status[-1]
    assert st.estimator == "mhe" and st.window_length == 20 and st.ticks >= 145 and st.solver_failures <= 5
    assert st.skipped_ticks <= 3 + 25  # the window start-up: ticks before every input has arrived
    assert wind and wind[-1].twist.twist.linear.x == pytest.approx(last.wind.x, abs=2.0)
    names = {s.name for d in diag for s in d.status}
    assert {"airdata: input imu", "airdata: input pitot", "airdata: estimator"} <= names
    assert all(s.level == DiagnosticStatus.OK for s in diag[-1].status if s.name.startswith("airdata: input")), \
        [(s.name, s.message) for s in diag[-1].status]


def test_estimator_node_on_mavros_topics(launch, ros):
    """The mavros profile: Imu (orientation FLU->ENU), gps_vel (ENU), diff_pressure (Pa),
    rel_alt (Float64, no header), fed from a simulated flight on an accelerated /clock."""
    from geometry_msgs.msg import TwistStamped
    from rosgraph_msgs.msg import Clock
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import FluidPressure, Imu
    from std_msgs.msg import Float64

    from airdata_msgs.msg import AirData
    from uav_sim.airframe import load_airframe
    from uav_sim.ros_frames import euler_ned_frd_to_quaternion_enu_flu, frd_to_flu, ned_to_enu
    from uav_sim.scenarios import get_scenario
    from uav_sim.simulator import SimConfig, Simulator

    samples = Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=2)).run(40.0)[1:]
    q = qos_profile_sensor_data
    pubs = {"imu": ros.node.create_publisher(Imu, "/mavros/imu/data", q),
            "vel": ros.node.create_publisher(TwistStamped, "/mavros/global_position/raw/gps_vel", q),
            "dp": ros.node.create_publisher(FluidPressure, "/mavros/imu/diff_pressure", q),
            "alt": ros.node.create_publisher(Float64, "/mavros/global_position/rel_alt", q),
            "clock": ros.node.create_publisher(Clock, "/clock", 10)}
    air = ros.subscribe("airdata/air_data", AirData, 200)
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true",
                     "-p", "profile:=mavros")
    ros.wait_for_subscriber("/mavros/imu/diff_pressure", timeout=30.0)
    ros.spin_for(1.0)
    from builtin_interfaces.msg import Time
    for s in samples:
        stamp = Time(sec=int(s.t), nanosec=int(round((s.t - int(s.t)) * 1e9)) % 1_000_000_000)
        r = s.reading
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp, "base_link"
        qx, qy, qz, qw = euler_ned_frd_to_quaternion_enu_flu(*r.attitude)
        imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = qx, qy, qz, qw
        imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z = frd_to_flu(r.accel)
        imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = frd_to_flu(r.gyro)
        vel = TwistStamped()
        vel.header.stamp = stamp
        vel.twist.linear.x, vel.twist.linear.y, vel.twist.linear.z = ned_to_enu(r.gnss_velocity)
        dp = FluidPressure()
        dp.header.stamp, dp.fluid_pressure = stamp, 0.5 * 1.225 * r.pitot * abs(r.pitot)
        pubs["clock"].publish(Clock(clock=stamp))
        pubs["imu"].publish(imu)
        pubs["vel"].publish(vel)
        pubs["dp"].publish(dp)
        pubs["alt"].publish(Float64(data=float(r.altitude)))
        ros.spin_for(0.02)
    ros.spin_for(1.0)
    launch.shutdown()
    est.assert_clean_exit()
    assert len(air) > 200, len(air)
    truth = {round(s.t, 3): s for s in samples}
    err = [m.airspeed - truth[round(_t(m), 3)].airspeed for m in air[100:] if round(_t(m), 3) in truth]
    assert len(err) > 100 and np.sqrt(np.mean(np.square(err))) < 0.5
