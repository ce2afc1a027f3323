"""Recorded flights in the autopilots' formats import to the flight ``simulate`` logs: a bag of
the simulator node's topics recorded live (serialised by rclpy, as ``ros2 bag record`` stores
them), and a PX4 ULog and an ArduPilot dataflash log written from a simulated flight (at the
precision those logs keep), on which ``estimate`` is as accurate as on the original log; bad
input to ``import`` is one line and exit code 2."""
from __future__ import annotations

import csv
import importlib.util
import json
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


def _package_test(name: str):
    """A helper module of the estimator package's tests (its ULog writer), loaded by path."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "src" / "airdata_estimator" / "test" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _as_px4_log(f: dict, path):
    """The flight as PX4 would log it: sensor_combined (FRD), vehicle_attitude (q w, x, y, z FRD ->
    NED), vehicle_gps_position (NED), differential_pressure (0.5 rho u|u|), vehicle_local_position
    (z down) and EKF2's wind (here the true steady wind, which no estimator reads); float32."""
    from scipy.spatial.transform import Rotation

    px4 = _package_test("test_import_px4")
    us = (12_000_000 + np.round(f["t"] * 1e6)).astype(int).tolist()  # boot 12 s before the flight
    quat = np.roll(Rotation.from_euler("ZYX", np.column_stack([f["yaw"], f["pitch"], f["roll"]])).as_quat(), 1, axis=1)
    topics = {
        "sensor_combined": (px4.SENSOR_COMBINED, [(u, f["p"][i], f["q"][i], f["r"][i], 0, 0, f["fx"][i], f["fy"][i],
                                                   f["fz"][i]) for i, u in enumerate(us)]),
        "vehicle_attitude": (px4.ATTITUDE, [(u, u, *quat[i]) for i, u in enumerate(us)]),
        "vehicle_gps_position": (px4.GPS, [(u, f["vn"][i], f["ve"][i], f["vd"][i], True) for i, u in enumerate(us)]),
        "differential_pressure": (px4.DPRES, [(u, u, 0.5 * 1.225 * f["pitot"][i] * abs(f["pitot"][i]))
                                              for i, u in enumerate(us)]),
        "vehicle_local_position": (px4.LOCAL, [(u, True, -f["h"][i], 0.0) for i, u in enumerate(us)]),
        "wind": (px4.WIND, [(u, f["true_wind_s_n"][i], f["true_wind_s_e"][i]) for i, u in enumerate(us)]),
    }
    return px4.write_ulog(path / "flight.ulg", topics)


def _as_ardupilot_log(f: dict, path):
    """The flight as ArduPlane would log it: IMU (FRD), ATT (centidegrees: ArduPilot's 0.01 deg),
    GPS (ground speed, course, VZ down; a 3D fix), ARSP (DiffPress), POS (RelHomeAlt), XKF2 (here
    the true steady wind, which no estimator reads)."""
    ap = _package_test("test_import_ardupilot")
    msgs = []
    for i, t in enumerate(f["t"]):
        us = 12_000_000 + int(round(t * 1e6))
        msgs.append(("IMU", {"TimeUS": us, "GyrX": f["p"][i], "GyrY": f["q"][i], "GyrZ": f["r"][i], "AccX": f["fx"][i],
                             "AccY": f["fy"][i], "AccZ": f["fz"][i]}))
        msgs.append(("ATT", {"TimeUS": us, "Roll": np.degrees(f["roll"][i]), "Pitch": np.degrees(f["pitch"][i]),
                             "Yaw": np.degrees(f["yaw"][i]) % 360.0}))
        msgs.append(("GPS", {"TimeUS": us, "Status": 3, "Spd": float(np.hypot(f["vn"][i], f["ve"][i])),
                             "GCrs": float(np.degrees(np.arctan2(f["ve"][i], f["vn"][i])) % 360.0), "VZ": f["vd"][i]}))
        msgs.append(("ARSP", {"TimeUS": us, "DiffPress": 0.5 * 1.225 * f["pitot"][i] * abs(f["pitot"][i])}))
        msgs.append(("POS", {"TimeUS": us, "RelHomeAlt": f["h"][i]}))
        msgs.append(("XKF2", {"TimeUS": us, "VWN": f["true_wind_s_n"][i], "VWE": f["true_wind_s_e"][i]}))
    return ap.write_bin(path / "flight.bin", msgs)


@pytest.mark.parametrize("source, write, angle_tol, speed_tol", [
    ("px4", _as_px4_log, 2e-6, 2e-6),
    ("ardupilot", _as_ardupilot_log, 1e-4, 2e-5),  # its course in float32 degrees: 2e-5 deg x 18 m/s
])
def test_an_autopilot_log_of_a_simulated_flight_is_its_flight_log(tmp_path, source, write, angle_tol, speed_tol):
    """A 150 s realistic-sensor flight written as the autopilot logs it, then imported: the logged
    flight to the log's own precision (float32; ArduPilot's attitude in 0.01 deg), and the MHE's
    errors on it those on the original log."""
    logged = tmp_path / "logged.csv"
    s = airdata("simulate", "--scenario", "paper", "--seed", "5", "--sensors", "realistic", "--duration", "150",
                "--out", str(logged))
    assert s.returncode == 0, s.stderr
    f = _columns(logged)
    log_file, imported = write(f, tmp_path), tmp_path / "imported.csv"
    r = airdata("import", source, str(log_file), "--out", str(imported))
    assert r.returncode == 0, r.stderr
    # the log's frames and signs checked against each other: every axis tested and right
    assert "log check (slope" in r.stdout and "untested" not in r.stdout and "WARNING" not in r.stdout, r.stdout
    assert f"next: ./airdata estimate {imported} --config real --gnss-latency auto" in r.stdout, r.stdout
    assert f"then: ./airdata compare {tmp_path / 'imported.est.csv'} --reference {imported}" in r.stdout, r.stdout
    a = _columns(imported)
    np.testing.assert_allclose(a["t"], f["t"], atol=1e-9)
    for key in ("fx", "fy", "fz", "p", "q", "r", "vd", "pitot", "h"):
        np.testing.assert_allclose(a[key], f[key], rtol=2e-6, atol=2e-6, err_msg=key)  # float32: 6e-8 relative
    for key in ("vn", "ve"):
        np.testing.assert_allclose(a[key], f[key], rtol=2e-6, atol=speed_tol, err_msg=key)
    for key in ("roll", "pitch", "yaw"):
        np.testing.assert_allclose(np.angle(np.exp(1j * (a[key] - f[key]))), 0.0, atol=angle_tol, err_msg=key)
    np.testing.assert_allclose(a["ref_wind_n"], f["true_wind_s_n"], atol=1e-5)
    errors = {}
    for name, log in (("logged", logged), ("imported", imported)):
        est, metrics = tmp_path / f"{name}.est.csv", tmp_path / f"{name}.json"
        e = airdata("estimate", str(log), "--config", "real", "--out", str(est))
        assert e.returncode == 0, e.stderr
        v = airdata("evaluate", str(est), "--truth", str(logged), "--json", str(metrics))
        assert v.returncode == 0, v.stderr
        errors[name] = json.loads(metrics.read_text())["rmse"]
    print(f"RMSE on the logged / the imported {source} log:", {
        k: (round(errors["logged"][k], 4), round(errors["imported"][k], 4)) for k in ("airspeed_mps", "alpha_aero_deg",
                                                                                     "wind_n_mps")})
    for key in ("airspeed_mps", "alpha_aero_deg", "wind_n_mps", "wind_e_mps"):
        assert errors["imported"][key] == pytest.approx(errors["logged"][key], rel=0.02, abs=1e-3), (key, errors)
    # the user's next step: our wind beside the autopilot's (here the true steady wind in its place)
    cmp = tmp_path / "compare.json"
    c = airdata("compare", str(tmp_path / "imported.est.csv"), "--reference", str(imported), "--json", str(cmp))
    assert c.returncode == 0, c.stderr
    diff = json.loads(cmp.read_text())["rms_diff"]
    assert diff["wind_n_mps"] < 1.0 and diff["wind_e_mps"] < 1.0, diff


def test_a_recorded_bag_of_the_simulator_is_its_flight_log(launch, ros, tmp_path):
    counts = _record(launch, ros, tmp_path / "flight_bag")
    expected = int(DURATION * 10) + 1  # 10 Hz from t = 0, both ends
    assert all(n == expected for n in counts.values()), counts  # nothing lost on the way
    out, logged = tmp_path / "imported.csv", tmp_path / "logged.csv"
    r = airdata("import", "rosbag", str(tmp_path / "flight_bag"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "profile uav_sim: imu /imu (301 msgs, 10.0 Hz), attitude /attitude (301 msgs, 10.0 Hz)" in r.stdout, r.stdout
    assert "WARNING" not in r.stdout, r.stdout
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
    (("import", "px4", "flight.ulg", "--profile", "mavros", "--out", "x.csv"),
     "--profile: the px4 importer takes no --profile"),
    (("import", "px4", "nosuch.ulg", "--out", "x.csv"), "nosuch.ulg: no such file (give a PX4 .ulg log)"),
    (("import", "ardupilot", "nosuch.bin", "--out", "x.csv"), "nosuch.bin: no such file (give an ArduPilot .bin log)"),
])
def test_import_bad_input(tmp_path, args, message):
    result = subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr, result.stderr


@pytest.mark.parametrize("command", [("estimate", "{log}", "--out", "e.csv"), ("evaluate", "e.csv", "--truth", "{log}"),
                                     ("compare", "e.csv", "--reference", "{log}"), ("discrepancy", "{log}", "--out", "r")])
@pytest.mark.parametrize("name, source", [("flight.ulg", "px4"), ("flight.bin", "ardupilot"), ("flight.mcap", "rosbag")])
def test_a_native_log_given_where_a_flight_log_belongs_says_how_to_convert_it(tmp_path, command, name, source):
    """The commands that read flight logs (CSV) refuse an autopilot's binary log by name, with the
    import to run, instead of a traceback."""
    (tmp_path / name).write_bytes(b"\xa3\x95\x80\x00binary log" * 20)
    from airdata_estimator.cli_estimate import EXTRA
    from airdata_estimator.air_data import ALL_COLUMNS

    header = tuple(ALL_COLUMNS) + EXTRA  # the columns estimate writes, one row
    (tmp_path / "e.csv").write_text(",".join(header) + "\n" + ",".join("0" for _ in header) + "\n")
    args = [a.format(log=name) for a in command]
    result = subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
    assert f"{name}: not a CSV flight log (binary data). Convert it first: ./airdata import {source} {name} " \
           "--out flight.csv" in result.stderr, result.stderr
