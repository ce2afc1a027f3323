"""A bag of the simulator node's topics, recorded live (serialised by rclpy, as ``ros2 bag
record`` stores them), imports to the flight ``simulate`` logs for the same seed, and
``estimate`` runs on it; bad input to ``import rosbag`` is one line and exit code 2."""
from __future__ import annotations

import csv
import subprocess
import time

import numpy as np
import pytest

from test_cli import ROOT, airdata

DURATION = 30.0
SEED = 4
TOPICS = {"imu": "sensor_msgs/msg/Imu", "attitude": "geometry_msgs/msg/QuaternionStamped",
          "gnss/velocity": "geometry_msgs/msg/TwistStamped", "pitot/differential_pressure": "sensor_msgs/msg/FluidPressure",
          "altitude": "geometry_msgs/msg/PointStamped"}


def _record(launch, ros, path):
    """Record the simulator node's sensor topics into a ROS 2 bag (MCAP) as they arrive."""
    from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore
    from sensor_msgs.msg import FluidPressure, Imu

    classes = {"imu": Imu, "attitude": QuaternionStamped, "gnss/velocity": TwistStamped,
               "pitot/differential_pressure": FluidPressure, "altitude": PointStamped}
    received: list = []
    deep = QoSProfile(depth=500, reliability=ReliabilityPolicy.BEST_EFFORT)
    for name, cls in classes.items():  # raw: the CDR bytes as the middleware delivered them
        ros.node.create_subscription(cls, name, lambda data, n=name: received.append((n, time.time_ns(), data)),
                                     deep, raw=True)
    from rosgraph_msgs.msg import Clock
    ros.node.create_subscription(Clock, "/clock", lambda m: None, 10)  # wait_for_subscribers counts /clock too
    proc = launch.run("uav_sim", "sim_node", "--ros-args", "-p", "real_time_factor:=10.0", "-p", f"seed:={SEED}",
                      "-p", "sensors:=realistic", "-p", f"duration:={DURATION}", "-p", "shutdown_at_end:=true",
                      "-p", "wait_for_subscribers:=1")
    ros.spin_until(lambda: proc.returncode is not None, timeout=60.0, what="the simulator to end its flight")
    ros.spin_for(0.5)
    ts = get_typestore(Stores.ROS2_JAZZY)
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {name: writer.add_connection("/" + name, TOPICS[name], typestore=ts) for name in TOPICS}
        for name, t_ns, data in received:
            writer.write(conns[name], t_ns, data)
    return {name: sum(1 for r in received if r[0] == name) for name in TOPICS}


def _columns(path) -> dict[str, np.ndarray]:
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_a_recorded_bag_of_the_simulator_is_its_flight_log(launch, ros, tmp_path):
    counts = _record(launch, ros, tmp_path / "flight_bag")
    expected = int(DURATION * 10) + 1  # 10 Hz from t = 0, both ends
    assert all(n == expected for n in counts.values()), counts  # nothing lost on the way
    out, logged = tmp_path / "imported.csv", tmp_path / "logged.csv"
    r = airdata("import", "rosbag", str(tmp_path / "flight_bag"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "profile uav_sim: imu /imu (301 msgs), attitude /attitude (301 msgs)" in r.stdout, r.stdout
    s = airdata("simulate", "--scenario", "paper", "--seed", str(SEED), "--sensors", "realistic",
                "--duration", str(DURATION), "--out", str(logged))
    assert s.returncode == 0, s.stderr
    a, b = _columns(out), _columns(logged)
    np.testing.assert_allclose(a["t"], b["t"], atol=1e-9)
    for key in ("fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h"):
        # the same readings: the CSV's printed digits are the only difference
        np.testing.assert_allclose(a[key], b[key], atol=1e-6, rtol=1e-9, err_msg=key)
    assert not any(k.startswith("true_") for k in a)  # the truth topics are never imported
    est = tmp_path / "est.csv"
    e = airdata("estimate", str(out), "--config", "real", "--out", str(est))
    assert e.returncode == 0 and np.all(np.isfinite(_columns(est)["airspeed"])), e.stderr


@pytest.mark.parametrize("args, message", [
    (("import", "rosbag", "nosuch_bag", "--out", "x.csv"), "nosuch_bag: no such file or folder"),
    (("import", "alfa", "somewhere", "--profile", "mavros", "--out", "x.csv"),
     "--profile: the alfa importer takes no --profile"),
    (("import", "rosbag", "somewhere", "-p", "imu_topic", "--out", "x.csv"), "-p imu_topic: not NAME=VALUE"),
])
def test_import_rosbag_bad_input(tmp_path, args, message):
    result = subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr, result.stderr
