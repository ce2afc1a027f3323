"""The rosbag importer: bags written here with the rosbags library (ROS 2 MCAP and sqlite3,
ROS 1), frame conversions with known answers, the node's profiles, gaps, and errors that
name the topic; and the ALFA flight written as a mavros bag, which must import to the
same columns as the ALFA CSV importer."""
import csv
import math
import pathlib

import numpy as np
import pytest
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from airdata_estimator.importers import ImportError_, get_importer
from airdata_estimator.ros_inputs import quaternion_enu_flu_to_euler_ned_frd

ALFA = pathlib.Path(__file__).resolve().parents[4] / "shared" / "data" / "alfa"
T0_NS = 1_700_000_000_000_000_000
RHO = 1.225
VFR_HUD_MSG = """std_msgs/Header header
float32 airspeed
float32 groundspeed
int16 heading
float32 throttle
float32 altitude
float32 climb
"""
DEFAULTS = {"string": "", "bool": False}


def _build(ts, msgtype: str, values: dict):
    """A message of ``msgtype`` with ``values`` (nested dicts by field name) and zeros elsewhere."""
    kwargs = {}
    for name, (kind, spec) in ts.fielddefs[msgtype][1]:
        given = values.get(name)
        if kind == Nodetype.NAME:
            kwargs[name] = _build(ts, spec, given or {})
        elif kind == Nodetype.BASE:
            kwargs[name] = given if given is not None else DEFAULTS.get(spec[0], 0)
        else:  # a fixed array (covariances, px4_msgs' vectors) or a sequence, of its element's type
            size = spec[1] if kind == Nodetype.ARRAY else 0
            dtype = np.dtype(spec[0][1][0]) if spec[0][0] == Nodetype.BASE else float
            kwargs[name] = np.asarray(given if given is not None else np.zeros(size), dtype=dtype)
    return ts.types[msgtype](**kwargs)


def _header(t_ns: int, frame="map") -> dict:
    return {"stamp": {"sec": t_ns // 1_000_000_000, "nanosec": t_ns % 1_000_000_000}, "frame_id": frame}


def write_bag(path, storage: str, messages, extra_types: dict | None = None):
    """Write ``messages`` [(topic, msgtype, receive ns, values dict)] as a ROS 2 bag (``mcap``,
    ``sqlite3``) or a ROS 1 bag (``ros1``: ``path`` ends in .bag)."""
    ros1 = storage == "ros1"
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
    if extra_types:
        ts.register(extra_types)
    if ros1:
        from rosbags.rosbag1 import Writer
        writer = Writer(path)
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer
        writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP if storage == "mcap" else
                        StoragePlugin.SQLITE3)
    with writer:
        conns = {}
        for topic, msgtype, t_ns, values in sorted(messages, key=lambda m: m[2]):
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, msgtype, typestore=ts)
            msg = _build(ts, msgtype, values)
            data = ts.serialize_ros1(msg, msgtype) if ros1 else ts.serialize_cdr(msg, msgtype)
            writer.write(conns[topic], t_ns, data)
    return path


def _xyz(v):
    return {"x": v[0], "y": v[1], "z": v[2]}


def sim_topics(duration=3.0, quat=(0.0, 0.0, 0.0, 1.0), pitot_until=None, frame="enu", velocity=(3.0, 4.0, 1.0)):
    """The simulator node's topics (uav_sim profile) with constant values: 50 Hz IMU, 10 Hz others."""
    msgs = []
    for k in range(int(duration * 50) + 1):
        t = T0_NS + k * 20_000_000
        msgs.append(("/imu", "sensor_msgs/msg/Imu", t + 1_000_000, {
            "header": _header(t, "base_link"), "linear_acceleration": _xyz((1.0, 2.0, 10.0)),
            "angular_velocity": _xyz((0.1, 0.2, 0.3))}))
    for k in range(int(duration * 10) + 1):
        t = T0_NS + k * 100_000_000 + 5_000_000
        q = dict(zip("xyzw", quat))
        msgs.append(("/attitude", "geometry_msgs/msg/QuaternionStamped", t, {"header": _header(t), "quaternion": q}))
        msgs.append(("/gnss/velocity", "geometry_msgs/msg/TwistStamped", t, {
            "header": _header(t), "twist": {"linear": _xyz(velocity)}}))
        if pitot_until is None or t - T0_NS <= pitot_until * 1e9:
            msgs.append(("/pitot/differential_pressure", "sensor_msgs/msg/FluidPressure", t, {
                "header": _header(t, "base_link"), "fluid_pressure": 0.5 * RHO * 16.0 ** 2}))
        msgs.append(("/altitude", "geometry_msgs/msg/PointStamped", t, {
            "header": _header(t), "point": {"x": 0.0, "y": 0.0, "z": 50.0}}))
    return msgs


def _import(path, **options):
    return get_importer("rosbag").read(path, progress=False, **options)


@pytest.mark.parametrize("storage", ["mcap", "sqlite3", "ros1"])
def test_frames_on_a_hand_made_bag(tmp_path, storage):
    """FLU -> FRD, ENU -> NED and the quaternion -> Euler angles, as the node converts them; t = 0
    at the first IMU stamp; the 10 Hz grid over the span every topic covers."""
    quat = (0.1, -0.2, 0.3, 0.9)
    quat = tuple(np.array(quat) / np.linalg.norm(quat))
    path = write_bag(tmp_path / ("f.bag" if storage == "ros1" else "f"), storage, sim_topics(quat=quat))
    cols = _import(path).columns
    assert cols["t"][0] == pytest.approx(0.1) and cols["t"][-1] == pytest.approx(3.0) and len(cols["t"]) == 30
    expected = {"fx": 1.0, "fy": -2.0, "fz": -10.0, "p": 0.1, "q": -0.2, "r": -0.3, "vn": 4.0, "ve": 3.0,
                "vd": -1.0, "pitot": 16.0, "h": 50.0}
    for key, value in expected.items():
        np.testing.assert_allclose(cols[key], value, atol=1e-9, err_msg=key)
    roll, pitch, yaw = quaternion_enu_flu_to_euler_ned_frd(*quat)
    for key, value in (("roll", roll), ("pitch", pitch), ("yaw", yaw)):
        np.testing.assert_allclose(cols[key], value, atol=1e-9, err_msg=key)
    assert "ref_wind_n" not in cols


def test_body_frame_velocity_is_rotated_with_the_attitude(tmp_path):
    """gnss_velocity_frame body_flu: 10 m/s forward while heading east (yaw 90 deg) is 10 m/s east."""
    yaw_enu = 0.0  # FLU x along ENU x (east): heading east
    quat = (0.0, 0.0, math.sin(yaw_enu / 2), math.cos(yaw_enu / 2))
    path = write_bag(tmp_path / "b", "mcap", sim_topics(quat=quat, velocity=(10.0, 0.0, 1.0)))
    cols = _import(path, params={"gnss_velocity_frame": "body_flu"}).columns
    np.testing.assert_allclose(cols["yaw"], math.pi / 2, atol=1e-9)
    np.testing.assert_allclose(np.column_stack([cols["vn"], cols["ve"], cols["vd"]]), [[0.0, 10.0, -1.0]] * len(cols["t"]),
                               atol=1e-9)


def test_a_pitot_dropout_empties_the_pitot_not_the_log(tmp_path):
    path = write_bag(tmp_path / "d", "mcap", sim_topics(duration=6.0, pitot_until=2.0))
    imported = _import(path)
    t, pitot = imported.columns["t"], imported.columns["pitot"]
    assert t[-1] == pytest.approx(6.0)
    # the last pitot message is stamped 1.905 s: nothing after it is made up
    assert np.all(pitot[t <= 1.9] == pytest.approx(16.0)) and np.all(np.isnan(pitot[t > 1.9]))
    assert any("pitot empty on" in n for n in imported.notes)


def test_a_pitot_free_import_needs_to_be_asked_for(tmp_path):
    msgs = [m for m in sim_topics() if m[0] != "/pitot/differential_pressure"]
    path = write_bag(tmp_path / "n", "mcap", msgs)
    with pytest.raises(ImportError_, match=r"no pitot topic /pitot/differential_pressure in the bag.*pitot_topic=none"):
        _import(path)
    cols = _import(path, params={"pitot_topic": "none"}).columns
    assert np.all(np.isnan(cols["pitot"])) and np.all(cols["h"] == 50.0)


def mavros_topics(duration=3.0, clock_offset_ns=0, old_wind=False):
    """mavros' topics: imu/data with the attitude, raw/gps_vel without z, the fused vertical
    velocity, diff_pressure, rel_alt (Float64, no header) and wind_estimation; the bag's receive
    clock ``clock_offset_ns`` after the stamps (a bag recorded on another clock); ``old_wind``: the
    wind as a TwistStamped, as mavros' first wind plugin published it."""
    msgs = []
    quat = {"x": 0.0, "y": 0.0, "z": math.sin(0.25), "w": math.cos(0.25)}
    for k in range(int(duration * 50) + 1):
        t = T0_NS + k * 20_000_000
        msgs.append(("/mavros/imu/data", "sensor_msgs/msg/Imu", t + clock_offset_ns + 2_000_000, {
            "header": _header(t, "base_link"), "orientation": quat, "linear_acceleration": _xyz((0.5, 0.0, 9.8)),
            "angular_velocity": _xyz((0.0, 0.0, 0.05))}))
    for k in range(int(duration * 5) + 1):
        t = T0_NS + k * 200_000_000 + 10_000_000
        r = t + clock_offset_ns + 3_000_000
        msgs.append(("/mavros/global_position/raw/gps_vel", "geometry_msgs/msg/TwistStamped", r, {
            "header": _header(t), "twist": {"linear": _xyz((-2.0, 15.0, 0.0))}}))
        msgs.append(("/mavros/local_position/velocity_local", "geometry_msgs/msg/TwistStamped", r, {
            "header": _header(t), "twist": {"linear": _xyz((-2.0, 15.0, 0.7))}}))
        msgs.append(("/mavros/imu/diff_pressure", "sensor_msgs/msg/FluidPressure", r, {
            "header": _header(t), "fluid_pressure": 0.5 * RHO * 14.0 ** 2}))
        wind = {"linear": _xyz((1.5, -3.0, 0.0))}
        msgs.append(("/mavros/wind_estimation", "geometry_msgs/msg/TwistStamped", r, {"header": _header(t), "twist": wind})
                    if old_wind else ("/mavros/wind_estimation", "geometry_msgs/msg/TwistWithCovarianceStamped", r, {
                        "header": _header(t), "twist": {"twist": wind}}))
        # rel_alt climbs 1 m/s: a misplaced stamp shows as a misplaced altitude
        msgs.append(("/mavros/global_position/rel_alt", "std_msgs/msg/Float64", r, {"data": 100.0 + (t - T0_NS) * 1e-9}))
    return msgs


@pytest.mark.parametrize("offset_s", [0.0, 1000.0])
def test_the_mavros_profile_found_by_itself(tmp_path, offset_s):
    path = write_bag(tmp_path / "m", "mcap", mavros_topics(clock_offset_ns=int(offset_s * 1e9)))
    imported = _import(path)
    cols = imported.columns
    assert imported.notes[0].startswith("profile mavros: imu /mavros/imu/data (151 msgs, 50.0 Hz)")
    assert not any("WARNING" in n for n in imported.notes), imported.notes
    np.testing.assert_allclose(cols["vn"], 15.0, atol=1e-9)
    np.testing.assert_allclose(cols["ve"], -2.0, atol=1e-9)
    np.testing.assert_allclose(cols["vd"], -0.7, atol=1e-9)  # from velocity_local, not gps_vel's 0
    np.testing.assert_allclose(cols["pitot"], 14.0, atol=1e-9)
    np.testing.assert_allclose(cols["yaw"], math.pi / 2 - 0.5, atol=1e-9)  # ENU yaw 0.5 rad: heading 90 - 28.6 deg
    np.testing.assert_allclose(cols["ref_wind_n"], -3.0, atol=1e-9)
    np.testing.assert_allclose(cols["ref_wind_e"], 1.5, atol=1e-9)
    # Float64 altitude: stamped at its receive time less the IMU's median receive delay (2 ms + the
    # clock offset), so 1 ms after its true instant: 1 mm at 1 m/s
    np.testing.assert_allclose(cols["h"], 100.0 + cols["t"], atol=2e-3)


def test_a_twist_stamped_wind_is_taken_as_logged_and_warned_about(tmp_path):
    imported = _import(write_bag(tmp_path / "w", "sqlite3", mavros_topics(old_wind=True)))
    np.testing.assert_allclose(imported.columns["ref_wind_n"], -3.0, atol=1e-9)
    assert any(n.startswith("WARNING: the reference wind is a TwistStamped") for n in imported.notes), imported.notes


def test_vfr_hud_airspeed_from_the_bags_own_definition(tmp_path):
    """mavros_msgs is no ROS 2 standard message: its definition comes from the bag (MCAP stores it)."""
    msgs = [m for m in mavros_topics() if m[0] != "/mavros/imu/diff_pressure"]
    msgs += [("/mavros/vfr_hud", "mavros_msgs/msg/VFR_HUD", m[2], {"header": m[3]["header"], "airspeed": 13.5})
             for m in mavros_topics() if m[0] == "/mavros/imu/diff_pressure"]
    path = write_bag(tmp_path / "v", "mcap", msgs, extra_types=get_types_from_msg(VFR_HUD_MSG, "mavros_msgs/msg/VFR_HUD"))
    cols = _import(path, params={"pitot_topic": "/mavros/vfr_hud", "pitot_type": "vfr_hud"}).columns
    np.testing.assert_allclose(cols["pitot"], 13.5, atol=1e-6)


@pytest.mark.parametrize("options, message", [
    ({"profile": "mavros"}, r"no imu topic /mavros/imu/data in the bag; set -p imu_topic=\.\.\. \(the bag's topics: "
                            r"/altitude \[geometry_msgs/msg/PointStamped\], /attitude"),
    ({"params": {"attitude_type": "imu"}}, r"topic /attitude is geometry_msgs/msg/QuaternionStamped in the bag; the "
                                           r"attitude needs sensor_msgs/msg/Imu \(see -p attitude_type\)"),
    ({"params": {"imu_topic": "/imu2"}}, r"--profile auto: the bag has the IMU and GNSS velocity topics of no profile"),
    ({"params": {"imu_rate": "3"}}, r"-p imu_rate: not a parameter of the rosbag import"),
    ({"params": {"altitude_type": "int"}}, r"-p 'altitude_type' must be one of point_stamped, float64, not 'int'"),
    ({"params": {"air_density": "-1"}}, r"-p air_density must be a positive number"),
    ({"params": {"imu_topic": "none"}}, r"-p imu_topic=none: the imu is required"),
    ({"profile": "ulog"}, r"--profile must be auto, px4 or one of uav_sim, mavros, not 'ulog'"),
    ({"profile": "px4"}, r"--profile px4: no /fmu/out/sensor_combined in the bag \(PX4's uXRCE-DDS topics"),
    ({"params": {"reference_wind_topic": "/wind"}}, r"no reference_wind topic /wind in the bag"),
])
def test_bad_input_is_named(tmp_path, options, message):
    path = write_bag(tmp_path / "e", "mcap", sim_topics(duration=1.0))
    with pytest.raises(ImportError_, match=message):
        _import(path, **options)


def test_not_a_bag(tmp_path):
    (tmp_path / "x.csv").write_text("t\n")
    with pytest.raises(ImportError_, match=r"x.csv: not a bag"):
        _import(tmp_path / "x.csv")
    with pytest.raises(ImportError_, match=r"neither a ROS 2 bag \(no metadata.yaml\) nor a folder of ROS 1"):
        _import(tmp_path)
    (tmp_path / "broken.mcap").write_bytes(b"not an mcap file")
    with pytest.raises(ImportError_, match=r"broken.mcap: cannot read the bag"):
        _import(tmp_path / "broken.mcap")


# --- the ALFA flight as a mavros bag ------------------------------------------------------
PREFIX = "carbonZ_2018-07-18-15-53-31_1_engine_failure-"


def _alfa(topic: str) -> tuple[list[int], list[dict]]:
    with open(ALFA / f"{PREFIX}{topic}.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return [int(r["%time"]) for r in rows], rows


def alfa_as_mavros_bag(path, storage="mcap"):
    """ALFA's topics as mavros publishes them in ROS 2: header stamps = the receive times (%time),
    which the ALFA CSV importer uses; the pitot airspeed as the equivalent differential pressure
    (ALFA has no diff_pressure topic); ArduPilot's wind as today's mavros publishes it, the air's
    velocity (the 2018 mavros published where it came from: negated)."""
    msgs = []
    f = lambda r, k: float(r[f"field.{k}"])  # noqa: E731
    for topic, name in (("mavros-imu-data_raw", "/mavros/imu/data_raw"), ("mavros-imu-data", "/mavros/imu/data")):
        for t, r in zip(*_alfa(topic)):
            msgs.append((name, "sensor_msgs/msg/Imu", t, {
                "header": _header(t, "base_link"),
                "orientation": {a: f(r, f"orientation.{a}") for a in "xyzw"},
                "angular_velocity": {a: f(r, f"angular_velocity.{a}") for a in "xyz"},
                "linear_acceleration": {a: f(r, f"linear_acceleration.{a}") for a in "xyz"}}))
    for topic, name in (("mavros-global_position-raw-gps_vel", "/mavros/global_position/raw/gps_vel"),
                        ("mavros-local_position-velocity", "/mavros/local_position/velocity_local")):
        for t, r in zip(*_alfa(topic)):
            msgs.append((name, "geometry_msgs/msg/TwistStamped", t, {
                "header": _header(t), "twist": {"linear": {a: f(r, f"twist.linear.{a}") for a in "xyz"}}}))
    for t, r in zip(*_alfa("mavros-nav_info-airspeed")):
        v = f(r, "measured")
        msgs.append(("/mavros/imu/diff_pressure", "sensor_msgs/msg/FluidPressure", t, {
            "header": _header(t), "fluid_pressure": 0.5 * RHO * v * abs(v)}))
    for t, r in zip(*_alfa("mavros-global_position-rel_alt")):
        msgs.append(("/mavros/global_position/rel_alt", "std_msgs/msg/Float64", t, {"data": f(r, "data")}))
    for t, r in zip(*_alfa("mavros-wind_estimation")):
        msgs.append(("/mavros/wind_estimation", "geometry_msgs/msg/TwistWithCovarianceStamped", t, {
            "header": _header(t), "twist": {"twist": {"linear": _xyz((-f(r, "twist.linear.x"),
                                                                      -f(r, "twist.linear.y"), 0.0))}}}))
    return write_bag(path, storage, msgs)


@pytest.mark.skipif(not ALFA.is_dir(), reason="../shared/data/alfa is not beside this checkout")
def test_the_alfa_flight_as_a_bag_imports_as_the_csv_importer_does(tmp_path):
    bag = _import(alfa_as_mavros_bag(tmp_path / "alfa"), profile="mavros",
                  params={"imu_topic": "/mavros/imu/data_raw", "attitude_topic": "/mavros/imu/data"}).columns
    csv_cols = get_importer("alfa").read(ALFA).columns
    slow = _import(tmp_path / "alfa", profile="mavros")  # the profile's imu/data: ALFA logged it at 2.5 Hz
    assert any(n.startswith("WARNING: the IMU topic /mavros/imu/data has 2.5 Hz") for n in slow.notes), slow.notes
    # the same instants (the bag's grid also starts at the first data_raw stamp)
    np.testing.assert_allclose(bag["t"], csv_cols["t"], atol=1e-9)
    for key in ("fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "h", "ref_wind_n",
                "ref_wind_e"):
        np.testing.assert_allclose(bag[key], csv_cols[key], atol=1e-9, err_msg=key)
    # the pitot went through 0.5 rho v|v| and back
    np.testing.assert_allclose(bag["pitot"], csv_cols["pitot"], atol=1e-9)


# --- PX4's own topics through the uXRCE-DDS bridge (px4_msgs; their definitions in the bag) ---------
PX4_MSGS = {
    "px4_msgs/msg/SensorCombined": "uint64 timestamp\nfloat32[3] gyro_rad\nuint32 gyro_integral_dt\n"
                                   "int32 accelerometer_timestamp_relative\nfloat32[3] accelerometer_m_s2\n",
    "px4_msgs/msg/VehicleAttitude": "uint64 timestamp\nuint64 timestamp_sample\nfloat32[4] q\n",
    "px4_msgs/msg/SensorGps": "uint64 timestamp\nfloat32 vel_n_m_s\nfloat32 vel_e_m_s\nfloat32 vel_d_m_s\n"
                              "bool vel_ned_valid\n",
    "px4_msgs/msg/VehicleLocalPosition": "uint64 timestamp\nbool z_valid\nfloat32 z\nfloat32 vz\n",
    "px4_msgs/msg/AirspeedValidated": "uint64 timestamp\nfloat32 indicated_airspeed_m_s\n"
                                      "float32 true_airspeed_m_s\n",
    "px4_msgs/msg/Wind": "uint64 timestamp\nfloat32 windspeed_north\nfloat32 windspeed_east\n",
}


def px4_bag_topics(duration=3.0, euler=(0.1, -0.05, 2.0)):
    """The bridge's topics for a flight of constant values; the bag's receive clock is the wall
    clock, the messages' ``timestamp`` PX4's microseconds since boot (which the import uses)."""
    from scipy.spatial.transform import Rotation

    w, x, y, z = np.roll(Rotation.from_euler("ZYX", euler[::-1]).as_quat(), 1)
    boot_us, msgs = 50_000_000, []
    for k in range(int(duration * 100) + 1):
        us = boot_us + k * 10_000
        wall = T0_NS + us * 1000 + 3_000_000
        msgs.append(("/fmu/out/sensor_combined", "px4_msgs/msg/SensorCombined", wall, {
            "timestamp": us, "gyro_rad": [0.01, 0.02, -0.03], "accelerometer_timestamp_relative": 2000,
            "accelerometer_m_s2": [0.5, -0.2, -9.7]}))
        if k % 2 == 0:
            msgs.append(("/fmu/out/vehicle_attitude", "px4_msgs/msg/VehicleAttitude", wall, {
                "timestamp": us + 300, "timestamp_sample": us, "q": [w, x, y, z]}))
        if k % 10 == 0:
            msgs.append(("/fmu/out/vehicle_local_position_v1", "px4_msgs/msg/VehicleLocalPosition", wall, {
                "timestamp": us, "z_valid": True, "z": -80.0}))
            msgs.append(("/fmu/out/airspeed_validated", "px4_msgs/msg/AirspeedValidated", wall, {
                "timestamp": us, "indicated_airspeed_m_s": 16.5, "true_airspeed_m_s": 17.0}))
            msgs.append(("/fmu/out/wind", "px4_msgs/msg/Wind", wall, {
                "timestamp": us, "windspeed_north": -2.5, "windspeed_east": 4.0}))
        if k % 20 == 0:
            msgs.append(("/fmu/out/vehicle_gps_position", "px4_msgs/msg/SensorGps", wall, {
                "timestamp": us, "vel_n_m_s": 15.0, "vel_e_m_s": -4.0, "vel_d_m_s": 0.5, "vel_ned_valid": True}))
    return msgs


def test_a_bag_of_px4s_own_topics(tmp_path):
    """Found by itself (``/fmu/out/sensor_combined``; a topic with a version suffix too), read with
    the px4 importer's conversions on the same uORB fields, the pitot from airspeed_validated."""
    types = {}
    for name, text in PX4_MSGS.items():
        types.update(get_types_from_msg(text, name))
    euler = (0.1, -0.05, 2.0)
    imported = _import(write_bag(tmp_path / "px4", "mcap", px4_bag_topics(euler=euler), extra_types=types))
    cols = imported.columns
    assert imported.notes[0].startswith("profile px4: sensor_combined /fmu/out/sensor_combined (301 msgs)")
    assert cols["t"][0] == pytest.approx(0.1) and cols["t"][-1] == pytest.approx(3.0)  # the accelerometer 2 ms late
    expected = {"fx": 0.5, "fy": -0.2, "fz": -9.7, "p": 0.01, "q": 0.02, "r": -0.03, "vn": 15.0, "ve": -4.0,
                "vd": 0.5, "roll": euler[0], "pitch": euler[1], "yaw": euler[2], "pitot": 16.5, "h": 80.0,
                "ref_wind_n": -2.5, "ref_wind_e": 4.0}
    for key, value in expected.items():
        np.testing.assert_allclose(cols[key], value, atol=1e-5, err_msg=key)
    with pytest.raises(ImportError_, match=r"-p imu_topic: not a parameter of the rosbag import's px4 profile"):
        _import(tmp_path / "px4", params={"imu_topic": "/x"})
