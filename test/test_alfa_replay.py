"""Real data through the mavros profile: the ALFA flight (../shared/data/alfa, a Carbon-Z
T-28 under ArduPlane, logged with mavros) replayed as mavros topics into estimator_node,
its horizontal wind compared with ArduPilot's own wind_estimation.

Replayed as logged (header stamps, on a /clock from this test at 4x real time):
/mavros/imu/data_raw (10 Hz specific force and rates), /mavros/imu/data (its 2.5 Hz
attitude, which the node interpolates), /mavros/global_position/raw/gps_vel (ENU; its z is
never set by mavros), /mavros/local_position/velocity (the autopilot's fused velocity, as
/mavros/local_position/velocity_local: the profile's down velocity),
/mavros/global_position/rel_alt (Float64), and the logged pitot airspeed
(nav_info/airspeed 'measured', ~19 Hz) as the equivalent differential pressure
0.5 rho V^2 with rho = 1.225 kg/m^3 (ALFA has no diff_pressure topic; the node converts
back with the same rho). Asserted only what is physically defensible: no NaN, the node
survives, and after convergence the mean wind points within 45 deg of ArduPilot's.
ArduPilot's wind as this 2018 mavros logged it points where the wind comes FROM; it is
turned into the air's velocity by the importer's ``ardupilot_air_velocity_enu`` (its
docstring has the mavros history). Compared as logged, the two pointed about 165 deg apart,
which was a strict xfail here until 2026-12-12.
"""
from __future__ import annotations

import csv
import math
import pathlib

import numpy as np
import pytest

from airdata_estimator.importers.alfa import ardupilot_air_velocity_enu

ALFA = pathlib.Path(__file__).resolve().parents[2] / "shared" / "data" / "alfa"
PREFIX = "carbonZ_2018-07-18-15-53-31_1_engine_failure-"
RHO = 1.225
SPEED = 4.0  # replay speed (x real time)


def _read(topic: str) -> dict[str, np.ndarray]:
    with open(ALFA / f"{PREFIX}{topic}.csv") as fh:
        rows = list(csv.DictReader(fh))
    out = {}
    for key in rows[0]:
        try:
            out[key] = np.array([float(r[key]) for r in rows])
        except ValueError:
            pass
    return out


def _stamps(d):
    key = "field.header.stamp" if "field.header.stamp" in d else "%time"
    return d[key] * 1e-9


_RESULT: dict = {}


def _replay(launch, ros) -> dict:
    """Replay the flight once per test session; the wind estimates and the comparison."""
    if _RESULT:
        return _RESULT
    from builtin_interfaces.msg import Time
    from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
    from rclpy.qos import qos_profile_sensor_data as q
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import FluidPressure, Imu
    from std_msgs.msg import Float64

    raw, att, vel = _read("mavros-imu-data_raw"), _read("mavros-imu-data"), _read("mavros-global_position-raw-gps_vel")
    vvel = _read("mavros-local_position-velocity")  # the autopilot's fused velocity: its z, the profile's vertical
    alt, asp, ref = (_read("mavros-global_position-rel_alt"), _read("mavros-nav_info-airspeed"),
                     _read("mavros-wind_estimation"))
    t0 = _stamps(raw)[0] - 1000.0  # clock starts at 1000 s

    events = []
    for i, t in enumerate(_stamps(raw)):
        events.append((t - t0, "raw", i))
    for name, d in (("att", att), ("vel", vel), ("vvel", vvel), ("alt", alt), ("asp", asp)):
        for i, t in enumerate(_stamps(d)):
            events.append((t - t0, name, i))
    events.sort()

    pub = {"raw": ros.node.create_publisher(Imu, "/mavros/imu/data_raw", q),
           "att": ros.node.create_publisher(Imu, "/mavros/imu/data", q),
           "vel": ros.node.create_publisher(TwistStamped, "/mavros/global_position/raw/gps_vel", q),
           "vvel": ros.node.create_publisher(TwistStamped, "/mavros/local_position/velocity_local", q),
           "alt": ros.node.create_publisher(Float64, "/mavros/global_position/rel_alt", q),
           "asp": ros.node.create_publisher(FluidPressure, "/mavros/imu/diff_pressure", q),
           "clock": ros.node.create_publisher(Clock, "/clock", 10)}
    from diagnostic_msgs.msg import DiagnosticArray

    wind = ros.subscribe("airdata/wind", TwistWithCovarianceStamped, 500)
    diag = ros.subscribe("/diagnostics", DiagnosticArray, 50)
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true",
                     "-p", "profile:=mavros", "-p", "imu_topic:=/mavros/imu/data_raw",
                     "-p", "attitude_topic:=/mavros/imu/data", "-p", "input_delay:=0.5", "-p", "max_age:=0.6")
    ros.wait_for_subscriber("/mavros/imu/diff_pressure", timeout=30.0)
    ros.spin_for(1.0)

    def stamp(t):
        return Time(sec=int(t // 1), nanosec=int(round((t % 1) * 1e9)) % 1_000_000_000)

    last_clock = -1.0
    for t, name, i in events:
        if t - last_clock >= 0.05:
            pub["clock"].publish(Clock(clock=stamp(t)))
            ros.spin_for(0.05 / SPEED)
            last_clock = t
        if name in ("raw", "att"):
            d = raw if name == "raw" else att
            m = Imu()
            m.header.stamp, m.header.frame_id = stamp(t), "base_link"
            m.orientation.x, m.orientation.y = d["field.orientation.x"][i], d["field.orientation.y"][i]
            m.orientation.z, m.orientation.w = d["field.orientation.z"][i], d["field.orientation.w"][i]
            for axis in "xyz":
                setattr(m.angular_velocity, axis, d[f"field.angular_velocity.{axis}"][i])
                setattr(m.linear_acceleration, axis, d[f"field.linear_acceleration.{axis}"][i])
            pub[name].publish(m)
        elif name in ("vel", "vvel"):
            d = vel if name == "vel" else vvel
            m = TwistStamped()
            m.header.stamp = stamp(t)
            m.twist.linear.x, m.twist.linear.y = d["field.twist.linear.x"][i], d["field.twist.linear.y"][i]
            m.twist.linear.z = d["field.twist.linear.z"][i]
            pub[name].publish(m)
        elif name == "alt":
            pub["alt"].publish(Float64(data=float(alt["field.data"][i])))
        else:
            v = asp["field.measured"][i]
            m = FluidPressure()
            m.header.stamp, m.fluid_pressure = stamp(t), 0.5 * RHO * v * abs(v)
            pub["asp"].publish(m)
    ros.spin_for(1.0)
    running = est.is_running()
    launch.shutdown()
    est.assert_clean_exit()
    w = np.array([[m.twist.twist.linear.x, m.twist.twist.linear.y] for m in wind])
    tw = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in wind])
    assert np.all(np.isfinite(w))
    ref_t = _stamps(ref) - t0
    ref_w = np.column_stack(ardupilot_air_velocity_enu(np.interp(tw, ref_t, ref["field.twist.linear.x"]),
                                                       np.interp(tw, ref_t, ref["field.twist.linear.y"])))
    late = tw >= tw[0] + 60.0  # after convergence (the first minute: circles after take-off)
    diff = w[late] - ref_w[late]
    rms = float(np.sqrt(np.mean(np.sum(diff ** 2, axis=1))))
    mean_est, mean_ref = w[late].mean(axis=0), ref_w[late].mean(axis=0)
    cross = mean_ref[0] * mean_est[1] - mean_ref[1] * mean_est[0]
    angle = math.degrees(math.atan2(cross, float(mean_ref @ mean_est)))
    print(f"ALFA: horizontal wind RMS difference to ArduPilot {rms:.2f} m/s after 60 s; mean estimate "
          f"{np.linalg.norm(mean_est):.2f} m/s, ArduPilot {np.linalg.norm(mean_ref):.2f} m/s, "
          f"direction difference {angle:.1f} deg")
    latency = [s for d in diag for s in d.status if s.name == "airdata: gnss latency"]
    print(f"ALFA: the node's GNSS latency check: {latency[-1].message if latency else 'none'}")
    _RESULT.update(running=running, n=len(wind), finite=bool(np.all(np.isfinite(w))), rms=rms, angle=angle,
                   latency=latency[-1] if latency else None)
    return _RESULT


@pytest.mark.skipif(not ALFA.is_dir(), reason="../shared/data/alfa is not beside this checkout")
def test_alfa_replay_through_mavros_profile(launch, ros):
    r = _replay(launch, ros)
    assert r["running"] and r["finite"] and r["n"] > 500  # survives real data, never NaN


@pytest.mark.skipif(not ALFA.is_dir(), reason="../shared/data/alfa is not beside this checkout")
def test_alfa_wind_direction_agrees_with_ardupilot(launch, ros):
    assert abs(_replay(launch, ros)["angle"]) < 45.0


@pytest.mark.skipif(not ALFA.is_dir(), reason="../shared/data/alfa is not beside this checkout")
def test_alfa_live_latency_check_finds_ardupilots_gnss_delay(launch, ros):
    """The node's `default` config assumes no GNSS latency (and the profile's fused down
    velocity none); its own samples of this flight show the raw GNSS horizontal velocity
    late and the fused vertical on time (`estimate` on the imported log: 0.138 +- 0.010 and
    0.001 +- 0.017 s), so `/diagnostics` warns and names both values."""
    from diagnostic_msgs.msg import DiagnosticStatus

    status = _replay(launch, ros)["latency"]
    values = {kv.key: kv.value for kv in status.values}
    assert values["configured_s"] == "0.000" and values["measured_s"] != "-", status.message
    horizontal = float(values["measured_s"].split(",")[0])
    assert abs(horizontal - 0.14) < 0.03 and float(values["std_s"].split(",")[0]) < 0.03, values
    assert status.level == DiagnosticStatus.WARN and "set gnss_velocity_latency to 0.1" in status.message, status.message
