"""sim_node: every documented topic at 10 Hz of simulation time, /clock at the requested
real-time factor, REP-103 frames, clean SIGINT, and a bad parameter as one line + exit 2."""
from __future__ import annotations

import time

import numpy as np
import pytest

RTF = 5.0


def _stamp(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def test_sim_node_topics_rate_clock_and_shutdown(launch, ros):
    from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import FluidPressure, Imu
    from std_msgs.msg import Float64MultiArray

    from airdata_msgs.msg import AeroCoefficients, AirData

    topics = {
        "imu": (Imu, "base_link"),
        "attitude": (QuaternionStamped, "map"),
        "gnss/velocity": (TwistStamped, "map"),
        "pitot/differential_pressure": (FluidPressure, "base_link"),
        "altitude": (PointStamped, "map"),
        "controls": (Float64MultiArray, None),
        "truth/air_data": (AirData, "map"),
        "truth/aero_coefficients": (AeroCoefficients, ""),
    }
    # best effort as the publisher, but a deep queue: this test's executor must not drop a message
    deep = QoSProfile(depth=200, reliability=ReliabilityPolicy.BEST_EFFORT)
    received = {name: ros.subscribe(name, t, deep) for name, (t, _) in topics.items()}
    clock: list = []
    ros.node.create_subscription(Clock, "/clock", lambda m: clock.append((time.monotonic(), m)), 10)

    proc = launch.run("uav_sim", "sim_node", "--ros-args", "-p", f"real_time_factor:={RTF}", "-p", "seed:=2")
    ros.spin_until(lambda: len(received["imu"]) >= 5, timeout=30.0, what="the first imu messages")
    ros.spin_for(4.0)
    launch.shutdown()
    proc.assert_clean_exit()

    for name, (msg_type, frame) in topics.items():
        msgs = received[name]
        assert len(msgs) > 50, f"{name}: only {len(msgs)} messages"
        if frame is not None:
            assert {m.header.frame_id for m in msgs} == {frame}, name
            stamps = np.array([_stamp(m) for m in msgs])
            steps = np.diff(stamps)
            assert np.allclose(steps, 0.1, atol=1e-6), f"{name}: stamps not at 10 Hz: {set(np.round(steps, 4))}"

    # /clock: simulation time advances RTF times faster than the wall clock (a loose band:
    # this checks the factor is applied, not the machine's speed)
    (w0, c0), (w1, c1) = clock[5], clock[-1]
    factor = (_clock_s(c1) - _clock_s(c0)) / (w1 - w0)
    assert RTF * 0.7 < factor < RTF * 1.3, factor

    # REP-103 content: level-ish flight, FLU specific force points up (+z), ENU velocity
    # northward at the start (course 0)
    fz_up = np.median([m.linear_acceleration.z for m in received["imu"]])
    assert 8.0 < fz_up < 12.0  # about 1 g upward on average (the launch pull-up reaches 1.35 g)
    north = [m.twist.linear.y for m in received["gnss/velocity"] if _stamp(m) < 40.0]
    assert north and np.median(north) > 10.0  # ENU: y is north (course 0 until the circles at 40 s)
    alt = received["altitude"][-1].point.z
    assert 40.0 < alt < 110.0
    truth = received["truth/air_data"][-1]
    assert 15.0 < truth.airspeed < 21.0
    assert truth.wind_steady.x == pytest.approx(-6.0, abs=1e-9)  # ENU: the air moves west
    coef = received["truth/aero_coefficients"][-1]
    assert coef.k_clalpha == pytest.approx(0.549, abs=1e-3) and coef.gamma == 1.0
    pitot = received["pitot/differential_pressure"][-1]
    assert 0.5 * 1.225 * 14.0 ** 2 < pitot.fluid_pressure < 0.5 * 1.225 * 22.0 ** 2


def _clock_s(msg) -> float:
    return msg.clock.sec + 1e-9 * msg.clock.nanosec


def test_sim_node_waits_for_its_subscribers(launch, ros):
    """wait_for_subscribers:=2 holds the flight at t = 0 while /clock and each sensor topic
    have one subscriber (this test's), and flies from the start once they have two."""
    from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
    from rclpy.qos import qos_profile_sensor_data
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import FluidPressure, Imu

    types = {"imu": Imu, "attitude": QuaternionStamped, "gnss/velocity": TwistStamped,
             "pitot/differential_pressure": FluidPressure, "altitude": PointStamped, "/clock": Clock}
    imu = ros.subscribe("imu", Imu, qos_profile_sensor_data)
    for name, t in types.items():
        if name != "imu":
            ros.subscribe(name, t, qos_profile_sensor_data if name != "/clock" else 10)
    proc = launch.run("uav_sim", "sim_node", "--ros-args", "-p", "real_time_factor:=10.0",
                      "-p", "wait_for_subscribers:=2")
    ros.wait_for_node("sim_node")
    ros.spin_for(3.0)
    assert imu == [], "flew before its subscribers were there"
    for name, t in types.items():
        ros.subscribe(name, t, qos_profile_sensor_data if name != "/clock" else 10)
    ros.spin_until(lambda: len(imu) >= 5, timeout=30.0, what="imu messages once there are two subscribers")
    launch.shutdown()
    proc.assert_clean_exit()
    assert _stamp(imu[0]) == pytest.approx(0.0, abs=1e-6)  # the whole flight, from its first sample
    # the same flight as `simulate` logs for the same seed (the sample at t = 0 included): an
    # estimator on the topics and `estimate` on the log see the same readings
    from uav_sim.airframe import load_airframe
    from uav_sim.ros_frames import frd_to_flu
    from uav_sim.scenarios import get_scenario
    from uav_sim.sensors import sensor_config
    from uav_sim.simulator import SimConfig, Simulator, WindConfig

    logged = Simulator(load_airframe("x8"), get_scenario("paper"),
                       SimConfig(wind=WindConfig(6.0, 90.0, 6.0), sensors=sensor_config("paper", {}), seed=0,
                                 rate=10.0)).run(0.4)
    for msg, s in zip(imu, logged):
        assert _stamp(msg) == pytest.approx(s.t, abs=1e-9)
        a = msg.linear_acceleration
        assert [a.x, a.y, a.z] == pytest.approx(list(frd_to_flu(s.reading.accel)), abs=1e-12)


def test_sim_node_bad_parameter_is_one_line_and_exit_2(launch):
    proc = launch.run("uav_sim", "sim_node", "--ros-args", "-p", "airframe:=x9")
    proc.expect_clean = False
    assert proc.wait_for_exit(timeout=30.0) == 2
    err = proc.stderr()
    assert "unknown airframe 'x9'" in err and "Traceback" not in err
