"""ROS bags -> the canonical flight log, as estimator_node would take the same topics live.

A ROS 2 bag (its folder with ``metadata.yaml``, or one ``.mcap`` or ``.db3`` file) or a ROS 1
``.bag`` (or a folder of split ``.bag`` files), read with the ``rosbags`` library: no ROS
install and no ``ros2 bag``. Message types come from the bag's own definitions (MCAP, ROS 1,
rosbag2 since Iron) or else from ROS 2 Jazzy's standard messages.

**Topics and types.** One table with the node (``ros_inputs.PROFILES``): ``profile`` is
``uav_sim`` (the simulator node's topics), ``mavros`` (an ArduPilot or PX4 autopilot through
mavros) or ``auto`` (the one whose IMU and GNSS velocity topics the bag has). Every input
parameter of the node overrides it under the same name (``imu_topic``, ``attitude_type``,
...; a topic ``none`` for the optional roles), and three more are the importer's own:
``air_density`` (kg/m^3, 1.225, the node's default), ``pitot_type`` and
``reference_wind_topic``.

**Conversions** (frames: ros_inputs.py, the one place; each as the node's callback):

| role | message | columns |
|---|---|---|
| imu | sensor_msgs/Imu: linear_acceleration, angular_velocity (FLU) | fx fy fz, p q r (FRD) |
| attitude | the Imu's orientation (``attitude_type`` imu) or geometry_msgs/QuaternionStamped, FLU relative to ENU; slerp | roll pitch yaw (FRD relative to NED) |
| gnss_velocity | geometry_msgs/TwistStamped linear: ENU, or ``body_flu`` (rotated with the attitude at its stamp) | vn ve vd |
| vertical_velocity | optional: TwistStamped linear.z (ENU up); mavros: local_position/velocity_local, since raw/gps_vel has no z | vd |
| pitot | sensor_msgs/FluidPressure, differential pressure (Pa): sqrt(2 dp / rho), signed; ``pitot_type`` ``vfr_hud``: mavros_msgs/VFR_HUD's airspeed (m/s) | pitot |
| altitude | geometry_msgs/PointStamped point.z, or std_msgs/Float64 (no header) | h |
| reference_wind | optional: geometry_msgs/TwistWithCovarianceStamped or TwistStamped, the air's velocity in ENU (mavros' wind_estimation since mavros PR #1432, 2020) | ref_wind_n ref_wind_e |

An orientation whose norm is not within 0.1 of 1 is left out, as the node rejects it.

**PX4's own topics** (``--profile px4``, or ``auto`` where the bag has
``/fmu/out/sensor_combined`` and no profile's IMU topic): a bag recorded from PX4's uXRCE-DDS
bridge holds px4_msgs, whose definitions MCAP keeps, so no px4_msgs install is needed. Their
fields are uORB's, so the px4 importer's conversions (``px4.from_topics``) read them:
``/fmu/out/sensor_combined``, ``vehicle_attitude``, ``vehicle_gps_position``,
``vehicle_local_position``, ``wind`` and, for the pitot, ``airspeed_validated`` (the bridge's
default export; ``-p pitot=differential_pressure`` where it exports that), under any
namespace and with or without a version suffix (``_v1``). Time is their ``timestamp`` (us
since PX4's boot), not the bag's clock. ``-p`` takes ``air_density`` and ``pitot`` there.

**Time.** Header stamps, as the node; t = 0 at the first IMU stamp. A Float64 has no header:
the node stamps it on arrival, here it takes the bag's receive time less the median of
(receive time - header stamp) of the IMU messages, so a bag recorded on another clock than
its stamps (simulation time) still lines up. The grid and the gap rules are resample.py's;
the pitot where it has no message (a dropout, or a gap of more than ``MAX_GAP`` s) is empty
(NaN: the estimator runs without it there), not a hole in the log.
"""
from __future__ import annotations

import collections
import dataclasses
import pathlib
import re

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from ..ros_inputs import (INPUT_KEYS, PROFILES, R_ENU_NED, R_FLU_FRD, airspeed_from_differential_pressure,
                          input_config)
from . import ImportError_, Imported, air_density, autopilot_params, library, px4
from .resample import RATE, assemble, clean, covered, quaternion_ned_frd, unit_quaternions

DESCRIPTION = "ROS 2 bag (folder, .mcap or .db3) or ROS 1 .bag: the estimator node's topics or PX4's (--profile, -p)"
OPTIONS = ("profile", "params")

EXTRA_KEYS = {"air_density": "1.225", "pitot_type": "fluid_pressure", "reference_wind_topic": ""}
REFERENCE_WIND = {"mavros": "/mavros/wind_estimation", "uav_sim": "none"}
OPTIONAL_ROLES = ("vertical_velocity", "pitot", "reference_wind")  # a topic "none" leaves them out

IMU, QUAT, TWIST, TWIST_COV = ("sensor_msgs/msg/Imu", "geometry_msgs/msg/QuaternionStamped",
                               "geometry_msgs/msg/TwistStamped", "geometry_msgs/msg/TwistWithCovarianceStamped")
PRESSURE, VFR_HUD, POINT, FLOAT64 = ("sensor_msgs/msg/FluidPressure", "mavros_msgs/msg/VFR_HUD",
                                     "geometry_msgs/msg/PointStamped", "std_msgs/msg/Float64")


def _topic(name: str) -> str:
    """A profile's topic as a bag names it: relative names (the simulator node's) from the root."""
    return name if name.startswith("/") else "/" + name


def _types(cfg: dict[str, str]) -> dict[str, tuple[str, ...]]:
    """role -> the message types it takes, by the config's ``*_type`` keys."""
    return {
        "imu": (IMU,),
        "attitude": (IMU,) if cfg["attitude_type"] == "imu" else (QUAT,),
        "gnss_velocity": (TWIST,),
        "vertical_velocity": (TWIST,),
        "pitot": (VFR_HUD,) if cfg["pitot_type"] == "vfr_hud" else (PRESSURE,),
        "altitude": (FLOAT64,) if cfg["altitude_type"] == "float64" else (POINT,),
        "reference_wind": (TWIST_COV, TWIST),
    }


def _open(path: pathlib.Path):
    highlevel = library("rosbags.highlevel", "rosbags", "ROS bags")
    AnyReader, AnyReaderError = highlevel.AnyReader, highlevel.AnyReaderError
    typesys = library("rosbags.typesys", "rosbags", "ROS bags")

    if path.is_dir() and not (path / "metadata.yaml").exists():
        paths = sorted(path.glob("*.bag"))  # a ROS 1 recording split into files
        if not paths:
            raise ImportError_(f"{path}: neither a ROS 2 bag (no metadata.yaml) nor a folder of ROS 1 .bag files")
    elif path.is_dir() or path.suffix in (".bag", ".mcap", ".db3"):
        paths = [path]
    elif not path.exists():
        raise ImportError_(f"{path}: no such file or folder")
    else:
        raise ImportError_(f"{path}: not a bag (give a ROS 2 bag's folder, a .mcap or .db3 file, or a ROS 1 .bag)")
    try:
        reader = AnyReader(paths, default_typestore=typesys.get_typestore(typesys.Stores.ROS2_JAZZY))
        reader.open()
    except (AnyReaderError, OSError, KeyError, ValueError) as exc:
        raise ImportError_(f"{path}: cannot read the bag: {exc}") from None
    return reader


def _choose_profile(profile: str, params: dict[str, str], topics: dict[str, str]) -> tuple[str, dict[str, str]]:
    """The profile (``auto``: the first whose IMU and GNSS velocity topics are in the bag) and its config."""
    node_params = {k: v for k, v in params.items() if k in INPUT_KEYS}
    candidates = list(PROFILES) if profile == "auto" else [profile]
    for name in candidates:
        try:
            cfg = input_config(name, node_params)
        except ValueError as exc:
            raise ImportError_(f"-p {exc}") from None
        if profile != "auto" or all(_topic(cfg[k]) in topics for k in ("imu_topic", "gnss_velocity_topic")):
            for key, default in EXTRA_KEYS.items():
                cfg[key] = params.get(key) or default
            if not cfg["reference_wind_topic"]:
                cfg["reference_wind_topic"] = REFERENCE_WIND[name]
            return name, cfg
    raise ImportError_("--profile auto: the bag has the IMU and GNSS velocity topics of no profile ("
                       + "; ".join(f"{n}: {_topic(p['imu_topic'])}, {_topic(p['gnss_velocity_topic'])}"
                                   for n, p in PROFILES.items())
                       + f"); its topics: {', '.join(sorted(topics)) or 'none'}. Give --profile and -p ROLE_topic=...")


def _check_topics(cfg: dict[str, str], topics: dict[str, str], explicit: set[str]) -> dict[str, str]:
    """role -> bag topic, every type checked; an optional role the bag lacks is left out
    unless the user named its topic (then it is an error, as is any required one missing)."""
    wanted, types = {}, _types(cfg)
    roles = ("imu", "attitude", "gnss_velocity", "vertical_velocity", "pitot", "altitude", "reference_wind")
    for role in roles:
        key = f"{role}_topic"
        if cfg[key] == "none":  # an optional role left out (read() refuses it for a required one)
            continue
        topic = _topic(cfg[key])
        if topic not in topics:
            if role == "reference_wind" and key not in explicit:
                continue
            hint = {"vertical_velocity": " (-p vertical_velocity_topic=none takes the GNSS velocity's own z)",
                    "pitot": " (-p pitot_topic=none: no pitot; the estimator runs without it)"}.get(role, "")
            raise ImportError_(f"no {role} topic {topic} in the bag{hint}; set -p {key}=... (the bag's topics: "
                               + ", ".join(f"{t} [{m}]" for t, m in sorted(topics.items())) + ")")
        if topics[topic] not in types[role]:
            hint = {"attitude": "attitude_type", "pitot": "pitot_type", "altitude": "altitude_type"}.get(role)
            raise ImportError_(f"topic {topic} is {topics[topic]} in the bag; the {role} needs "
                               f"{' or '.join(types[role])}" + (f" (see -p {hint})" if hint else ""))
        wanted[role] = topic
    return wanted


def _stamp_ns(msg) -> int:
    return int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)


def _messages(reader, topics, progress: bool):
    """(connection, receive time ns, message) of every message on ``topics``, in the bag's order,
    with a progress bar; a message that cannot be read is an ImportError_ naming its topic."""
    from tqdm import tqdm

    connections = [c for c in reader.connections if c.topic in topics]
    if not connections:  # (rosbags reads every topic when given none)
        return
    for conn, received, raw in tqdm(reader.messages(connections=connections), total=sum(c.msgcount for c in connections),
                                    unit=" msg", desc="import rosbag", disable=not progress, mininterval=1.0,
                                    leave=False):
        try:
            msg = reader.deserialize(raw, conn.msgtype)
        except Exception as exc:  # rosbags' AnyReaderError (e.g. no definition of the type), or a truncated
            raise ImportError_(f"{conn.topic}: a {conn.msgtype} message at {received} ns cannot be read: "  # message
                               f"{exc}") from None
        yield conn, received, msg


def _collect(reader, wanted: dict[str, str], cfg: dict[str, str], progress: bool) -> dict[str, list]:
    """role -> list of (stamp ns, receive ns, values) read from the bag, in the node's units and order
    (imu: FLU specific force then rates; attitude: quaternion x, y, z, w; velocities: linear x, y, z)."""
    by_topic = collections.defaultdict(list)
    for role, topic in wanted.items():
        by_topic[topic].append(role)
    rows: dict[str, list] = {role: [] for role in wanted}
    rho = float(cfg["air_density"])
    for conn, received, msg in _messages(reader, by_topic, progress):
        for role in by_topic[conn.topic]:
            if role == "imu":
                a, w = msg.linear_acceleration, msg.angular_velocity
                rows[role].append((_stamp_ns(msg), received, (a.x, a.y, a.z, w.x, w.y, w.z)))
            elif role == "attitude":
                o = msg.orientation if conn.msgtype == IMU else msg.quaternion
                rows[role].append((_stamp_ns(msg), received, (o.x, o.y, o.z, o.w)))
            elif role in ("gnss_velocity", "vertical_velocity", "reference_wind"):
                v = (msg.twist.twist if conn.msgtype == TWIST_COV else msg.twist).linear
                rows[role].append((_stamp_ns(msg), received, (v.x, v.y, v.z)))
            elif role == "pitot":
                speed = msg.airspeed if conn.msgtype == VFR_HUD else \
                    airspeed_from_differential_pressure(msg.fluid_pressure, rho)
                rows[role].append((_stamp_ns(msg), received, (speed,)))
            elif conn.msgtype == FLOAT64:  # altitude without a header: re-stamped in read()
                rows[role].append((received, received, (msg.data,)))
            else:
                rows[role].append((_stamp_ns(msg), received, (msg.point.z,)))
    return rows


def _rate(rows: list) -> float:
    """Messages per second over the span of their stamps (Hz; 0 below two messages)."""
    if len(rows) < 2:
        return 0.0
    stamps = [r[0] for r in rows]
    span = (max(stamps) - min(stamps)) * 1e-9
    return (len(rows) - 1) / span if span > 0 else 0.0


def _series(rows: list, t0_ns: int) -> tuple[np.ndarray, np.ndarray]:
    """(t in s from t0, (n, k) values), cleaned (resample.clean)."""
    stamps = np.array([r[0] for r in rows], dtype=np.int64)
    t, values = clean(stamps, np.array([r[2] for r in rows], dtype=float).reshape(len(rows), -1))
    return (t - t0_ns) * 1e-9, values


def _check_node_params(params: dict[str, str]) -> None:
    """The ``-p`` of the node's profiles (uav_sim, mavros), before the messages are read."""
    unknown = [k for k in params if k not in INPUT_KEYS and k not in EXTRA_KEYS]
    if unknown:
        raise ImportError_(f"-p {unknown[0]}: not a parameter of the rosbag import (known: "
                           f"{', '.join(INPUT_KEYS + tuple(EXTRA_KEYS))}; with --profile px4: air_density, pitot)")
    required = [k for k, v in params.items() if v == "none" and k.endswith("_topic")
                and k.removesuffix("_topic") not in OPTIONAL_ROLES]
    if required:
        raise ImportError_(f"-p {required[0]}=none: the {required[0].removesuffix('_topic')} is required")
    if params.get("pitot_type", "fluid_pressure") not in ("fluid_pressure", "vfr_hud"):
        raise ImportError_(f"-p pitot_type must be fluid_pressure or vfr_hud, not '{params['pitot_type']}'")
    air_density(params.get("air_density", "1.225"))


def _px4_topics(topics: dict[str, str]) -> dict[str, str]:
    """uORB name -> the bag's topic, for the uXRCE-DDS bridge's ``/fmu/out/<name>`` topics (under any
    namespace, with or without a message version suffix ``_v<N>``) that the px4 importer reads."""
    out: dict[str, str] = {}
    for topic in sorted(topics):
        m = re.fullmatch(r"(?:/[^/]+)*/fmu/out/([a-z0-9_]+?)(?:_v\d+)?", topic)
        if m and m.group(1) in px4.TOPICS:
            if m.group(1) in out:
                raise ImportError_(f"the bag has {out[m.group(1)]} and {topic}: one vehicle per import")
            out[m.group(1)] = topic
    return {name: out[name] for name in px4.TOPICS if name in out}


def _flatten(msg) -> dict[str, float]:
    """A px4_msgs message's numeric fields as ULog names them (arrays as ``q[0]`` ...)."""
    out = {}
    for f in dataclasses.fields(msg):
        v = getattr(msg, f.name)
        if isinstance(v, np.ndarray):
            out.update({f"{f.name}[{i}]": float(x) for i, x in enumerate(v.ravel())})
        elif isinstance(v, (bool, int, float, np.number)):
            out[f.name] = float(v)
    return out


def _read_px4(reader, topics: dict[str, str], params: dict[str, str], progress: bool, path) -> Imported:
    """A bag of PX4's own topics (px4_msgs, through the uXRCE-DDS bridge): the px4 importer's
    conversions on the same uORB fields, their ``timestamp`` (us since PX4's boot) as the time."""
    params, rho = autopilot_params(params, "rosbag import's px4 profile", px4.PITOTS,
                                   defaults={"pitot": "airspeed_validated"})  # what the bridge exports by default
    names = _px4_topics(topics)
    missing = [n for n in ("sensor_combined", "vehicle_attitude", "vehicle_local_position") if n not in names]
    if missing or not {"vehicle_gps_position", "sensor_gps"} & set(names):
        raise ImportError_(f"--profile px4: no /fmu/out/{(missing or ['vehicle_gps_position'])[0]} in the bag (PX4's "
                           "uXRCE-DDS topics: sensor_combined, vehicle_attitude, vehicle_gps_position, "
                           f"vehicle_local_position); its topics: {', '.join(sorted(topics)) or 'none'}")
    by_topic = {topic: name for name, topic in names.items()}
    rows: dict[str, list] = collections.defaultdict(list)
    for conn, _, msg in _messages(reader, by_topic, progress):
        rows[by_topic[conn.topic]].append(_flatten(msg))
    data = {name: {k: np.array([r.get(k, np.nan) for r in msgs]) for k in msgs[0]} for name, msgs in rows.items()}
    imported = px4.from_topics(data, params["pitot"], rho, f"{path}: ", "the bag")
    imported.notes.insert(0, "profile px4: " + ", ".join(f"{name} {topic} ({len(rows[name])} msgs)"
                                                           for name, topic in names.items() if name in rows))
    return imported


def read(path, profile: str = "auto", params: dict[str, str] | None = None, progress: bool = True) -> Imported:
    path = pathlib.Path(path)
    params = dict(params or {})
    if profile not in ("auto", "px4") + tuple(PROFILES):
        raise ImportError_(f"--profile must be auto, px4 or one of {', '.join(PROFILES)}, not '{profile}'")
    if profile != "px4" and any(v == "none" for k, v in params.items() if k.endswith("_topic")):
        _check_node_params(params)  # a required role left out: said before the bag is opened
    reader = _open(path)
    try:
        topics = {c.topic: c.msgtype for c in reader.connections}
        if profile == "px4" or (profile == "auto" and "sensor_combined" in _px4_topics(topics)
                                and not any(_topic(p["imu_topic"]) in topics for p in PROFILES.values())):
            return _read_px4(reader, topics, params, progress, path)
        _check_node_params(params)
        name, cfg = _choose_profile(profile, params, topics)
        wanted = _check_topics(cfg, topics, {k for k, v in params.items() if v})
        rows = _collect(reader, wanted, cfg, progress)
    finally:
        reader.close()

    for role in ("imu", "attitude", "gnss_velocity", "vertical_velocity", "altitude"):
        if role in wanted and len(rows[role]) < 2:
            raise ImportError_(f"{wanted[role]}: {len(rows[role])} message(s); the {role} needs at least 2")
    rates = {role: _rate(rows[role]) for role in wanted}
    notes = [f"profile {name}: " + ", ".join(f"{role} {topic} ({len(rows[role])} msgs, {rates[role]:.1f} Hz)"
                                             for role, topic in wanted.items())]
    if rates["imu"] < 0.9 * RATE:  # (a 10 Hz IMU is the grid's rate: 9.9999 Hz is not slow)
        notes.append(f"WARNING: the IMU topic {wanted['imu']} has {rates['imu']:.1f} Hz, less than the estimator's "
                     f"{RATE:g} Hz: its specific force and rates are interpolated between messages (a faster IMU "
                     "topic, -p imu_topic=..., e.g. mavros' /mavros/imu/data_raw, is better)")
    imu_stamps = np.array([r[0] for r in rows["imu"]], dtype=np.int64)
    t0_ns = int(imu_stamps.min())
    if cfg["altitude_type"] == "float64":
        offset = int(np.median(np.array([r[1] for r in rows["imu"]], dtype=np.int64) - imu_stamps))
        rows["altitude"] = [(r[0] - offset, r[1], r[2]) for r in rows["altitude"]]
        notes.append(f"altitude (Float64, no header) stamped at the bag's receive time less {offset * 1e-9:.3f} s "
                     "(the IMU's median receive delay)")

    t_imu, imu = _series(rows["imu"], t0_ns)
    t_att, quat = _series(rows["attitude"], t0_ns)
    good, quat = unit_quaternions(quat)
    if good.sum() < 2:
        raise ImportError_(f"{wanted['attitude']}: no orientation in the messages (quaternion norms not 1)")
    if not good.all():
        notes.append(f"{int((~good).sum())} attitude messages without a valid orientation left out")
    t_att = t_att[good]
    t_vel, vel = _series(rows["gnss_velocity"], t0_ns)
    if cfg["gnss_velocity_frame"] == "body_flu":  # rotated with the attitude at each velocity's stamp
        inside = (t_vel >= t_att[0]) & (t_vel <= t_att[-1]) & covered(t_att, t_vel)
        t_vel, vel = t_vel[inside], vel[inside]
        vel = Slerp(t_att, Rotation.from_quat(quat))(t_vel).apply(vel)  # FLU -> ENU
    optional = {}
    if "vertical_velocity" in wanted:
        t_vd, vd = _series(rows["vertical_velocity"], t0_ns)
        optional["vertical"] = (t_vd, -vd[:, 2:3])  # ENU up -> NED down
    if "pitot" in wanted:
        optional["pitot"] = _series(rows["pitot"], t0_ns)
    if "reference_wind" in wanted:
        t_w, w = _series(rows["reference_wind"], t0_ns)
        optional["wind"] = (t_w, (w @ R_ENU_NED)[:, :2])
    try:
        cols, grid_notes = assemble(
            (t_imu, np.hstack([imu[:, 0:3] @ R_FLU_FRD, imu[:, 3:6] @ R_FLU_FRD])),  # (R_FLU_FRD is symmetric)
            (t_att, quaternion_ned_frd(quat)), (t_vel, vel @ R_ENU_NED), _series(rows["altitude"], t0_ns), **optional)
    except ValueError as exc:
        raise ImportError_(f"{path}: {exc}") from None
    notes[1:1] = grid_notes[:1]
    notes += grid_notes[1:]
    if "ref_wind_n" in cols:
        notes.append(f"reference wind from {wanted['reference_wind']} in ref_wind_n ref_wind_e (NED, the air's "
                     "velocity; no estimator reads them)")
        if topics[wanted["reference_wind"]] == TWIST:
            notes.append("WARNING: the reference wind is a TwistStamped, as mavros' first wind plugin (2018-2020, "
                         "before mavros PR #1432) published it: that one gave where the wind comes FROM (the ALFA "
                         "flights); if this log is from it, its ref_wind_n ref_wind_e are negated")
    if "vertical_velocity" in wanted:
        notes.append(f"vd from {wanted['vertical_velocity']}")
    return Imported(cols, notes)
