"""The ALFA importer: frame conversions on hand-made topics with known answers, and the real flight."""
import math
import pathlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from airdata_estimator.importers import ImportError_, get_importer
from airdata_estimator.importers.alfa import TOPICS

ALFA = pathlib.Path(__file__).resolve().parents[4] / "shared" / "data" / "alfa"
T0_NS = 1_531_943_810_000_000_000
PREFIX = "flight-"


def _write(folder, suffix, fields, rows):
    with open(folder / f"{PREFIX}{suffix}", "w") as fh:
        fh.write(",".join(["%time"] + fields) + "\n")
        for t, values in rows:
            fh.write(",".join([str(T0_NS + int(round(t * 1e9)))] + [repr(float(v)) for v in values]) + "\n")


def _flight(folder, quat_xyzw):
    times = [0.0, 0.5, 1.0]
    vec = ["x", "y", "z"]
    _write(folder, TOPICS["imu_raw"], [f"field.angular_velocity.{a}" for a in vec]
           + [f"field.linear_acceleration.{a}" for a in vec], [(t, (0.1, 0.2, 0.3, 1.0, 2.0, 10.0)) for t in times])
    _write(folder, TOPICS["imu"], [f"field.orientation.{a}" for a in ("x", "y", "z", "w")],
           [(t, quat_xyzw) for t in times])
    _write(folder, TOPICS["gps_vel"], ["field.twist.linear.x", "field.twist.linear.y", "field.twist.linear.z"],
           [(t, (3.0, 4.0, 0.0)) for t in times])
    _write(folder, TOPICS["velocity"], ["field.twist.linear.z"], [(t, (1.0,)) for t in times])
    _write(folder, TOPICS["airspeed"], ["field.commanded", "field.measured"], [(t, (15.0, 16.0)) for t in times])
    _write(folder, TOPICS["rel_alt"], ["field.data"], [(t, (50.0,)) for t in times])
    _write(folder, "failure_status-engines.csv", ["field.data"], [(0.8, (1.0,))])
    _write(folder, "mavros-wind_estimation.csv", ["field.twist.linear.x", "field.twist.linear.y"],
           [(t, (1.0, 2.0)) for t in times])


@pytest.mark.parametrize("enu_flu_euler_deg, ned_frd_rpy_deg", [
    # (ZYX yaw, pitch, roll of FLU relative to ENU) -> (roll, pitch, yaw of FRD relative to NED)
    ((0.0, 0.0, 0.0), (0.0, 0.0, 90.0)),  # nose east
    ((90.0, 0.0, 0.0), (0.0, 0.0, 0.0)),  # nose north
    ((0.0, -10.0, 0.0), (0.0, 10.0, 90.0)),  # nose up: a negative rotation about FLU's left axis
    ((90.0, 0.0, 20.0), (20.0, 0.0, 0.0)),  # right wing down: positive about FLU's forward axis
])
def test_frames_on_hand_made_topics(tmp_path, enu_flu_euler_deg, ned_frd_rpy_deg):
    quat = Rotation.from_euler("ZYX", enu_flu_euler_deg, degrees=True).as_quat()
    _flight(tmp_path, quat)
    cols = get_importer("alfa").read(tmp_path).columns
    np.testing.assert_allclose(cols["t"], np.arange(11) / 10.0, atol=1e-9)  # t = 0 at the first imu/data_raw
    assert cols["p"] == pytest.approx([0.1] * 11) and cols["q"] == pytest.approx([-0.2] * 11)
    assert cols["r"] == pytest.approx([-0.3] * 11)
    assert cols["fx"] == pytest.approx([1.0] * 11) and cols["fy"] == pytest.approx([-2.0] * 11)
    assert cols["fz"] == pytest.approx([-10.0] * 11)
    assert cols["vn"] == pytest.approx([4.0] * 11) and cols["ve"] == pytest.approx([3.0] * 11)
    assert cols["vd"] == pytest.approx([-1.0] * 11)
    assert cols["pitot"] == pytest.approx([16.0] * 11) and cols["h"] == pytest.approx([50.0] * 11)
    rpy = np.degrees([cols["roll"][0], cols["pitch"][0], cols["yaw"][0]])
    rpy[2] = (rpy[2] + 180.0) % 360.0 - 180.0
    np.testing.assert_allclose(rpy, ned_frd_rpy_deg, atol=1e-9)
    assert list(cols["engine_failure"]) == [0.0] * 8 + [1.0] * 3
    # the 2018 mavros' wind twist (1, 2) points where the wind comes from: the air moves the other way
    assert cols["ref_wind_n"] == pytest.approx([-2.0] * 11) and cols["ref_wind_e"] == pytest.approx([-1.0] * 11)


def test_missing_topic_is_named(tmp_path):
    _flight(tmp_path, (0.0, 0.0, 0.0, 1.0))
    (tmp_path / f"{PREFIX}{TOPICS['rel_alt']}").unlink()
    with pytest.raises(ImportError_, match="global_position-rel_alt"):
        get_importer("alfa").read(tmp_path)


def test_unknown_source():
    with pytest.raises(ImportError_, match="unknown import source 'ulog'"):
        get_importer("ulog")


@pytest.mark.skipif(not ALFA.is_dir(), reason="the ALFA flight is not beside the workspace")
def test_the_real_flight():
    cols = get_importer("alfa").read(ALFA).columns
    t = cols["t"]
    assert t[0] >= 0.0 and np.allclose(np.diff(t), 0.1, atol=1e-6) and 125.0 < t[-1] < 135.0
    for c in ("fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h"):
        assert np.all(np.isfinite(cols[c])), c
    assert np.median(cols["fz"]) == pytest.approx(-9.8, abs=0.5)  # level flight: specific force up is -z in FRD
    failed = t[cols["engine_failure"] > 0]
    assert failed.size and 110.0 < failed[0] < 120.0 and failed[-1] == t[-1]  # the last ~16 s
    speed = np.hypot(cols["ref_wind_n"], cols["ref_wind_e"])
    assert 0.5 < np.nanmedian(speed) < 15.0
    # the roll rate p is the derivative of roll (FLU -> FRD signs agree)
    roll_rate = np.gradient(np.unwrap(cols["roll"]), t)
    assert np.corrcoef(roll_rate[5:-5], cols["p"][5:-5])[0, 1] > 0.8
    assert math.isfinite(float(np.mean(cols["yaw"])))
