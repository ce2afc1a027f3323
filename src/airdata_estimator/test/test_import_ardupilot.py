"""The ArduPilot dataflash importer: logs written here in the dataflash format (self-describing
FMT messages, ArduPilot's field formats from its LogStructure.h files), values with known
answers, instances, the 3D-fix gate, the optional pitot and wind, and errors."""
import math
import struct

import numpy as np
import pytest

from airdata_estimator.importers import ImportError_, get_importer

HEAD = b"\xa3\x95"
CODES = {"Q": ("Q", 1), "q": ("q", 1), "B": ("B", 1), "b": ("b", 1), "H": ("H", 1), "h": ("h", 1), "I": ("I", 1),
         "i": ("i", 1), "f": ("f", 1), "d": ("d", 1), "n": ("4s", 1), "N": ("16s", 1), "Z": ("64s", 1),
         "c": ("h", 100), "C": ("H", 100), "e": ("i", 100), "E": ("I", 100), "L": ("i", 1e7), "M": ("B", 1)}
FORMATS = {  # name -> (type id, format, columns), as ArduPilot's LogStructure.h files
    "PARM": (64, "QNf", "TimeUS,Name,Value"),
    "IMU": (65, "QBffffffIIfBBHH", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ,EG,EA,T,GH,AH,GHz,AHz"),
    "ATT": (66, "QccccCCCCB", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF"),
    "GPS": (67, "QBBIHBcLLeffffB", "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U"),
    "ARSP": (68, "QBffcffBBffB", "TimeUS,I,Airspeed,DiffPress,Temp,RawPress,Offset,U,H,Hfp,TR,Pri"),
    "POS": (69, "QLLfff", "TimeUS,Lat,Lng,Alt,RelHomeAlt,RelOriginAlt"),
    "XKF2": (70, "QBffff", "TimeUS,C,AX,AY,VWN,VWE"),
}


def _pack(fmt: str, values) -> bytes:
    out = b""
    for ch, v in zip(fmt, values):
        code, scale = CODES[ch]
        if code.endswith("s"):
            out += struct.pack("<" + code, v.encode() if isinstance(v, str) else v)
        elif code in "fd":
            out += struct.pack("<" + code, v)
        else:
            out += struct.pack("<" + code, int(round(v * scale)))
    return out


def write_bin(path, messages):
    """``messages``: [(name, {column: value})] in log order; columns not given are 0."""
    fmt_self = HEAD + bytes([0x80]) + struct.pack("<BB4s16s64s", 0x80, 89, b"FMT", b"BBnNZ",
                                                  b"Type,Length,Name,Format,Columns")
    out = bytearray(fmt_self)
    for name, (type_id, fmt, columns) in FORMATS.items():
        length = 3 + len(_pack(fmt, [0 if ch not in "nNZ" else "" for ch in fmt]))
        out += HEAD + bytes([0x80]) + struct.pack("<BB4s16s64s", type_id, length, name.encode(), fmt.encode(),
                                                  columns.encode())
    for name, values in messages:
        type_id, fmt, columns = FORMATS[name]
        row = [values.get(c, "" if ch in "nNZ" else 0) for c, ch in zip(columns.split(","), fmt)]
        out += HEAD + bytes([type_id]) + _pack(fmt, row)
    path.write_bytes(bytes(out))
    return path


BOOT_US = 20_000_000


def ardupilot_log(duration=3.0, gps_fix_from=0.2, pitot=True, wind=True):
    """A flight of constant values: IMU 50 Hz (a second IMU instance reading otherwise), ATT 25 Hz,
    GPS 5 Hz (no 3D fix before ``gps_fix_from`` s), ARSP 10 Hz, POS 10 Hz, XKF2 10 Hz (core 1 otherwise)."""
    msgs = [("PARM", {"TimeUS": BOOT_US - 1000, "Name": "GPS_DELAY_MS", "Value": 120.0}),
            ("PARM", {"TimeUS": BOOT_US - 1000, "Name": "ARSPD_RATIO", "Value": 1.9936})]
    us = lambda hz, k: BOOT_US + int(round(k * 1e6 / hz))  # noqa: E731
    for k in range(int(duration * 50) + 1):
        for inst, scale in ((0, 1.0), (1, 3.0)):
            msgs.append(("IMU", {"TimeUS": us(50, k), "I": inst, "GyrX": 0.01 * scale, "GyrY": 0.02, "GyrZ": -0.03,
                                 "AccX": 0.6, "AccY": -0.1 * scale, "AccZ": -9.75}))
        if k % 2 == 0:
            msgs.append(("ATT", {"TimeUS": us(50, k) + 500, "Roll": 12.5, "Pitch": -3.25, "Yaw": 300.0}))
        if k % 10 == 0:
            t = us(50, k)
            msgs.append(("GPS", {"TimeUS": t + 700, "I": 0, "Status": 3 if (t - BOOT_US) / 1e6 >= gps_fix_from else 1,
                                 "Spd": 16.0, "GCrs": 30.0, "VZ": 0.8}))
        if k % 5 == 0:
            t = us(50, k) + 300
            if pitot:
                msgs.append(("ARSP", {"TimeUS": t, "I": 0, "Airspeed": 18.2, "DiffPress": 0.5 * 1.225 * 17.0 ** 2}))
            msgs.append(("POS", {"TimeUS": t, "RelHomeAlt": 95.0}))
            if wind:
                msgs += [("XKF2", {"TimeUS": t, "C": c, "VWN": 3.0 + c, "VWE": -1.5}) for c in (0, 1)]
    return msgs


def _import(path, **params):
    return get_importer("ardupilot").read(path, params=params or None, progress=False)


def test_a_hand_made_log_imports_with_known_values(tmp_path):
    imported = _import(write_bin(tmp_path / "f.bin", ardupilot_log()))
    cols = imported.columns
    # the first 3D fix at 0.2007 s: from 0.3 s on the 10 Hz grid
    assert cols["t"][0] == pytest.approx(0.3) and cols["t"][-1] == pytest.approx(3.0) and len(cols["t"]) == 28
    course = math.radians(30.0)
    expected = {"fx": 0.6, "fy": -0.1, "fz": -9.75, "p": 0.01, "q": 0.02, "r": -0.03,  # instance 0's
                "vn": 16.0 * math.cos(course), "ve": 16.0 * math.sin(course), "vd": 0.8,
                "roll": math.radians(12.5), "pitch": math.radians(-3.25), "yaw": math.radians(300.0 - 360.0),
                "pitot": 17.0, "h": 95.0, "ref_wind_n": 3.0, "ref_wind_e": -1.5}
    for key, value in expected.items():
        np.testing.assert_allclose(cols[key], value, atol=1e-5, err_msg=key)
    assert "the log's GPS_DELAY_MS: 120" in imported.notes and "the log's ARSPD_RATIO: 1.9936" in imported.notes


def test_the_airspeed_field_and_a_log_without_pitot_or_wind(tmp_path):
    cols = _import(write_bin(tmp_path / "a.bin", ardupilot_log()), pitot="airspeed").columns
    np.testing.assert_allclose(cols["pitot"], 18.2, atol=1e-5)
    imported = _import(write_bin(tmp_path / "n.bin", ardupilot_log(pitot=False, wind=False)))
    assert np.all(np.isnan(imported.columns["pitot"])) and "ref_wind_n" not in imported.columns
    assert any(n.startswith("no pitot readings") for n in imported.notes)


def test_no_3d_fix_is_named(tmp_path):
    with pytest.raises(ImportError_, match=r"GPS has no 3D fix \(Status >= 3\) in the log"):
        _import(write_bin(tmp_path / "g.bin", ardupilot_log(gps_fix_from=99.0)))


def test_missing_messages_are_named(tmp_path):
    msgs = [m for m in ardupilot_log() if m[0] != "ATT"]
    with pytest.raises(ImportError_, match=r"no ATT messages in the log \(the attitude; check LOG_BITMASK\); it has: "
                                           r"ARSP, GPS, IMU, POS, XKF2"):
        _import(write_bin(tmp_path / "m.bin", msgs))


@pytest.mark.parametrize("params, message", [
    ({"pitot": "vane"}, r"-p pitot must be differential_pressure or airspeed, not 'vane'"),
    ({"air_density": "0"}, r"-p air_density must be a positive number"),
    ({"profile": "x"}, r"-p profile: not a parameter of the ardupilot import"),
])
def test_bad_parameters(tmp_path, params, message):
    with pytest.raises(ImportError_, match=message):
        _import(write_bin(tmp_path / "p.bin", ardupilot_log(duration=1.0)), **params)


def test_garbage_inside_a_log_is_skipped_and_counted(tmp_path, capfd):
    path = write_bin(tmp_path / "g.bin", ardupilot_log())
    data = path.read_bytes()
    path.write_bytes(data[:5000] + b"\x00" * 700 + data[5000:])  # a torn block in the middle
    imported = _import(path)
    assert any("bad bytes skipped" in n for n in imported.notes), imported.notes
    assert "bad header" not in capfd.readouterr().err  # pymavlink's chatter is not the user's
    assert len(imported.columns["t"]) >= 25


def test_not_a_dataflash_log(tmp_path):
    with pytest.raises(ImportError_, match=r"nothing.bin: no such file"):
        _import(tmp_path / "nothing.bin")
    (tmp_path / "text.bin").write_bytes(b"hello, this is no log" * 40)
    with pytest.raises(ImportError_, match=r"text.bin: not a dataflash log \(no FMT message"):
        _import(tmp_path / "text.bin")
