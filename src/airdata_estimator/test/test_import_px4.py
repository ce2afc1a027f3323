"""The PX4 ULog importer: logs written here in the ULog format (docs.px4.io, "ULog File
Format"), values with known answers, PX4's relative accelerometer stamps, validity flags,
the optional pitot and wind, and errors that name the topic or field."""
import struct

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from airdata_estimator.importers import ImportError_, get_importer

MAGIC = b"ULog\x01\x12\x35"
CODES = {"uint64_t": "Q", "int32_t": "i", "uint32_t": "I", "float": "f", "double": "d", "bool": "?", "uint8_t": "B"}


def _msg(kind: str, payload: bytes) -> bytes:
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def write_ulog(path, topics: dict, params: dict | None = None):
    """``topics``: name -> (fields [(type, name, size)], rows [tuple of values, arrays flattened]);
    the first field is ``uint64_t timestamp``. ``params``: name -> float."""
    out = bytearray(MAGIC + b"\x01" + struct.pack("<Q", 0))
    out += _msg("B", bytes(16) + struct.pack("<3Q", 0, 0, 0))
    for name, (fields, _) in topics.items():
        spec = "".join(f"{t}[{n}] {f};" if n else f"{t} {f};" for t, f, n in fields)
        out += _msg("F", f"{name}:{spec}".encode())
    for key, value in (params or {}).items():
        k = f"float {key}".encode()
        out += _msg("P", struct.pack("<B", len(k)) + k + struct.pack("<f", value))
    items = []
    for msg_id, (name, (fields, rows)) in enumerate(topics.items()):
        out += _msg("A", struct.pack("<BH", 0, msg_id) + name.encode())
        fmt = "<" + "".join(CODES[t] * max(n, 1) for t, _, n in fields)
        items += [(row[0], _msg("D", struct.pack("<H", msg_id) + struct.pack(fmt, *row))) for row in rows]
    for _, data in sorted(items, key=lambda item: item[0]):
        out += data
    path.write_bytes(bytes(out))
    return path


SENSOR_COMBINED = [("uint64_t", "timestamp", 0), ("float", "gyro_rad", 3), ("uint32_t", "gyro_integral_dt", 0),
                   ("int32_t", "accelerometer_timestamp_relative", 0), ("float", "accelerometer_m_s2", 3)]
ATTITUDE = [("uint64_t", "timestamp", 0), ("uint64_t", "timestamp_sample", 0), ("float", "q", 4)]
GPS = [("uint64_t", "timestamp", 0), ("float", "vel_n_m_s", 0), ("float", "vel_e_m_s", 0), ("float", "vel_d_m_s", 0),
       ("bool", "vel_ned_valid", 0)]
DPRES = [("uint64_t", "timestamp", 0), ("uint64_t", "timestamp_sample", 0), ("float", "differential_pressure_pa", 0)]
AIRSPEED = [("uint64_t", "timestamp", 0), ("float", "indicated_airspeed_m_s", 0), ("float", "true_airspeed_m_s", 0)]
LOCAL = [("uint64_t", "timestamp", 0), ("bool", "z_valid", 0), ("float", "z", 0), ("float", "vz", 0)]
WIND = [("uint64_t", "timestamp", 0), ("float", "windspeed_north", 0), ("float", "windspeed_east", 0)]
BOOT_US = 50_000_000  # the log starts 50 s after boot


def px4_topics(duration=3.0, euler=(0.1, -0.05, 2.0), dropout_after=None, accel_shift_us=2_000):
    """A flight of constant values: sensor_combined 100 Hz (its accelerometer ``accel_shift_us``
    from the gyro), attitude 50 Hz, GPS 5 Hz (the first invalid), 20 Hz pressure, 10 Hz position
    and wind. The specific force and rates are the same at every sample, so interpolation must
    return them exactly."""
    w, x, y, z = np.roll(Rotation.from_euler("ZYX", euler[::-1]).as_quat(), 1)
    ts = lambda hz, k: BOOT_US + int(round(k * 1e6 / hz))  # noqa: E731
    n = lambda hz: int(duration * hz) + 1  # noqa: E731
    sc = [(ts(100, k), 0.01, 0.02, -0.03, 0, accel_shift_us, 0.5, -0.2, -9.7) for k in range(n(100))]
    att = [(ts(50, k) + 300, ts(50, k), w, x, y, z) for k in range(n(50))]
    gps = [(ts(5, k), 15.0, -4.0, 0.5, k > 0) for k in range(n(5))]
    pa = 0.5 * 1.225 * 17.0 ** 2
    dp = [(ts(20, k), ts(20, k), pa) for k in range(n(20)) if dropout_after is None or k / 20 <= dropout_after]
    local = [(ts(10, k), True, -80.0, -0.5) for k in range(n(10))]
    wind = [(ts(10, k), -2.5, 4.0) for k in range(n(10))]
    return {"sensor_combined": (SENSOR_COMBINED, sc), "vehicle_attitude": (ATTITUDE, att),
            "vehicle_gps_position": (GPS, gps), "differential_pressure": (DPRES, dp),
            "vehicle_local_position": (LOCAL, local), "wind": (WIND, wind)}


def _import(path, **params):
    return get_importer("px4").read(path, params=params or None)


def test_a_hand_made_log_imports_with_known_values(tmp_path):
    euler = (0.1, -0.05, 2.0)
    imported = _import(write_ulog(tmp_path / "f.ulg", px4_topics(euler=euler), {"EKF2_GPS_DELAY": 110.0}))
    cols = imported.columns
    # t = 0 at the first sensor_combined sample; the first GPS sample is not valid: from 0.2 s
    assert cols["t"][0] == pytest.approx(0.2) and cols["t"][-1] == pytest.approx(3.0) and len(cols["t"]) == 29
    expected = {"fx": 0.5, "fy": -0.2, "fz": -9.7, "p": 0.01, "q": 0.02, "r": -0.03, "vn": 15.0, "ve": -4.0,
                "vd": 0.5, "roll": euler[0], "pitch": euler[1], "yaw": euler[2], "pitot": 17.0, "h": 80.0,
                "ref_wind_n": -2.5, "ref_wind_e": 4.0}
    for key, value in expected.items():
        np.testing.assert_allclose(cols[key], value, atol=1e-5, err_msg=key)  # float32 in the log
    assert any("EKF2_GPS_DELAY: 110 ms" in n for n in imported.notes), imported.notes


def test_the_indicated_airspeed_instead_of_the_pressure(tmp_path):
    topics = px4_topics()
    topics["airspeed"] = (AIRSPEED, [(BOOT_US + k * 50_000, 16.5, 17.3) for k in range(61)])
    cols = _import(write_ulog(tmp_path / "a.ulg", topics), pitot="airspeed").columns
    np.testing.assert_allclose(cols["pitot"], 16.5, atol=1e-5)


def test_a_pitot_dropout_and_a_log_without_wind(tmp_path):
    topics = px4_topics(duration=6.0, dropout_after=2.0)
    del topics["wind"]
    imported = _import(write_ulog(tmp_path / "d.ulg", topics))
    t, pitot = imported.columns["t"], imported.columns["pitot"]
    assert t[-1] == pytest.approx(6.0) and "ref_wind_n" not in imported.columns
    assert np.all(pitot[t <= 2.0] == pytest.approx(17.0, abs=1e-5)) and np.all(np.isnan(pitot[t > 2.0]))


def test_the_accelerometer_at_its_own_stamp(tmp_path):
    """sensor_combined's accelerometer is stamped timestamp + accelerometer_timestamp_relative:
    a specific force that ramps 1 m/s^2 per second read 50 ms later than the gyro must come
    out 0.05 m/s^2 lower at the same instant than read at the gyro's stamp."""
    topics = px4_topics()
    fields, rows = topics["sensor_combined"]
    ramp = [r[:5] + (50_000, (r[0] - BOOT_US) * 1e-6) + r[7:] for r in rows]
    topics["sensor_combined"] = (fields, ramp)
    cols = _import(write_ulog(tmp_path / "r.ulg", topics)).columns
    np.testing.assert_allclose(cols["fx"], cols["t"] - 0.05, atol=1e-5)


@pytest.mark.parametrize("change, message", [
    (lambda t: t.pop("vehicle_attitude"), r"no vehicle_attitude in the log \(the attitude\); its topics: "
                                          r"differential_pressure, sensor_combined"),
    (lambda t: t.pop("vehicle_gps_position"), r"no vehicle_gps_position or sensor_gps in the log"),
    (lambda t: t.update(vehicle_local_position=([("uint64_t", "timestamp", 0), ("float", "x", 0)], [(1, 0.0)])),
     r"topic vehicle_local_position has no field z \(fields: timestamp, x\)"),
])
def test_bad_logs_are_named(tmp_path, change, message):
    topics = px4_topics(duration=1.0)
    change(topics)
    with pytest.raises(ImportError_, match=message):
        _import(write_ulog(tmp_path / "e.ulg", topics))


@pytest.mark.parametrize("params, message", [
    ({"pitot": "vane"}, r"-p pitot must be differential_pressure or airspeed or airspeed_validated, not 'vane'"),
    ({"air_density": "x"}, r"-p air_density must be a positive number"),
    ({"imu_topic": "/imu"}, r"-p imu_topic: not a parameter of the px4 import \(known: air_density, pitot\)"),
])
def test_bad_parameters(tmp_path, params, message):
    with pytest.raises(ImportError_, match=message):
        _import(write_ulog(tmp_path / "p.ulg", px4_topics(duration=1.0)), **params)


def test_not_a_ulog(tmp_path):
    (tmp_path / "x.ulg").write_bytes(b"not a log at all, just text")
    with pytest.raises(ImportError_, match=r"x.ulg: not a readable ULog file"):
        _import(tmp_path / "x.ulg")
    with pytest.raises(ImportError_, match=r"nothing.ulg: no such file"):
        _import(tmp_path / "nothing.ulg")
