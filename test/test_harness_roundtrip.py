"""The integration harness itself: an airdata_msgs round trip between two processes,
the package nodes started as `ros2 run` starts them, and post-shutdown checks that fail."""
from __future__ import annotations

import pathlib
import sys

import pytest

from launch_harness import WaitTimeout

HELPERS = pathlib.Path(__file__).resolve().parent / "helpers"
ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_airdata_roundtrip_between_processes(launch, ros):
    from airdata_msgs.msg import AirData

    echo = launch.start([sys.executable, str(HELPERS / "echo_node.py")], name="echo_node")
    echo.wait_for_output(r"echo_node ready")
    pub = ros.node.create_publisher(AirData, "ping", 10)
    ros.wait_for_subscriber("ping")
    pongs = ros.subscribe("pong", AirData)
    ros.wait_for_publisher("pong")

    ping = AirData()
    ping.header.stamp.sec = 1234
    ping.header.stamp.nanosec = 5678
    ping.header.frame_id = "map"
    ping.airspeed = 17.5
    ping.alpha_aero = 0.05
    ping.beta = -0.01
    ping.wind.x, ping.wind.y, ping.wind.z = -6.0, 0.25, 0.1
    ping.wind_covariance = [float(i) for i in range(9)]
    ping.pitot_fault = True

    # Publish until the reply comes: the first messages may precede full discovery.
    def answered() -> bool:
        if not pongs:
            pub.publish(ping)
        return bool(pongs)

    ros.spin_until(answered, timeout=20.0, what="the echo on /pong")
    pong = pongs[0]
    assert pong.airspeed == pytest.approx(18.5)
    assert (pong.header.stamp.sec, pong.header.stamp.nanosec) == (1234, 5678)
    assert pong.header.frame_id == "map"
    assert (pong.wind.x, pong.wind.y, pong.wind.z) == (-6.0, 0.25, 0.1)
    assert list(pong.wind_covariance) == [float(i) for i in range(9)]
    assert pong.pitot_fault is True and pong.alpha_aero == 0.05 and pong.beta == -0.01

    launch.shutdown()
    echo.assert_clean_exit()


def _diagnostics_type():
    from diagnostic_msgs.msg import DiagnosticArray
    return DiagnosticArray


def _clock_type():
    from rosgraph_msgs.msg import Clock
    return Clock


@pytest.mark.parametrize("package, executable, topic, msg_type", [
    ("uav_sim", "sim_node", "/clock", _clock_type),
    ("airdata_estimator", "estimator_node", "/diagnostics", _diagnostics_type),
])
def test_package_node_starts_as_ros2_run_would(launch, ros, package, executable, topic, msg_type):
    proc = launch.run(package, executable)
    assert proc.cmd[0].endswith(f"install/{package}/lib/{package}/{executable}")
    ros.wait_for_messages(topic, msg_type(), count=1, timeout=30.0)
    ros.wait_for_node(executable)
    launch.shutdown()
    proc.assert_clean_exit()


def test_airdata_run_forwards_ros_args(launch, ros):
    """`./airdata run` passes --ros-args on: a remapped name and a parameter take effect."""
    from diagnostic_msgs.msg import DiagnosticArray

    proc = launch.start([str(ROOT / "airdata"), "run", "airdata_estimator", "estimator_node",
                         "--ros-args", "-r", "__node:=renamed_estimator",
                         "-p", "status_period:=0.1"], name="airdata-run")
    msgs = ros.wait_for_messages("/diagnostics", DiagnosticArray, count=6, timeout=30.0)
    ros.wait_for_node("renamed_estimator")
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in msgs[-5:]]
    period = (stamps[-1] - stamps[0]) / 4
    assert period == pytest.approx(0.1, abs=0.05)  # the parameter, not the 1 s default
    launch.shutdown()  # SIGINT reaches the node itself: ./airdata exec's into it
    proc.assert_clean_exit()


@pytest.mark.parametrize("mode, expected", [
    ("traceback", "a Python traceback on stderr"),
    ("exit3", "exit code 3"),
    ("ignore_sigint", "did not exit on SIGINT"),
])
def test_post_shutdown_checks_can_fail(launch, mode, expected):
    proc = launch.start([sys.executable, str(HELPERS / "faulty_node.py"), mode], name=mode)
    proc.expect_clean = False  # this test checks the check; teardown must not
    proc.wait_for_output("faulty_node ready")
    if mode != "ignore_sigint":
        proc.wait_for_exit(timeout=10)
    proc.shutdown(timeout=2.0)
    with pytest.raises(AssertionError, match=expected):
        proc.assert_clean_exit()
    if mode == "ignore_sigint":  # the hung process was aborted and left where it hung
        assert "most recent call first" in proc.stderr() and "faulty_node.py" in proc.stderr()
    with pytest.raises(AssertionError, match="post-shutdown checks failed"):
        proc.expect_clean = True
        try:
            launch.post_shutdown_checks()
        finally:
            proc.expect_clean = False


def test_wait_helpers_fail_loudly(ros):
    from std_msgs.msg import String

    with pytest.raises(WaitTimeout, match="1 message.*nobody_publishes_here"):
        ros.wait_for_messages("nobody_publishes_here", String, timeout=0.5)
