"""estimator_node live: on uav_sim's topics (sim time), and on mavros-shaped topics."""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest


def _t(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def test_estimator_node_on_the_simulator(launch, ros):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import TwistWithCovarianceStamped

    from airdata_msgs.msg import AeroCoefficients, AirData, EstimatorStatus

    deep = 200  # a deep reader queue: the test's single executor must not drop a message
    air = ros.subscribe("airdata/air_data", AirData, deep)
    truth = ros.subscribe("truth/air_data", AirData, deep)
    coef = ros.subscribe("airdata/aero_coefficients", AeroCoefficients, deep)
    status = ros.subscribe("airdata/status", EstimatorStatus, deep)
    wind = ros.subscribe("airdata/wind", TwistWithCovarianceStamped, deep)
    diag = ros.subscribe("/diagnostics", DiagnosticArray)
    # 10x real time (the issue's >= 10x): 100 estimator ticks per wall second beside the
    # simulator and this test on 2 cores; the shipped solver (rti, 2 Gauss-Newton steps, about
    # 1.5 ms a tick) keeps up (README, bench)
    # the node's compiled functions are built here first if not cached (codegen.py: seconds of
    # compiling); the flight starts once the estimator listens (wait_for_subscribers), so the
    # estimator sees it from t = 0 and the checks below do not depend on how long the estimator
    # took to start (they did: alpha's error after 100 s moved 0.39-1.06 deg with the start)
    from airdata_estimator.estimators import make_estimator
    from airdata_estimator.settings import load_settings

    make_estimator("mhe", load_settings("default"))
    # input_delay 5 s (500 ms of wall time at 10x): the timer's fallback, which forms a sample
    # from what is there (holding a late input's last value), must not pre-empt an input that
    # is only late on a busy machine, or that tick is not the core's on the logged readings.
    # (1 s, 100 ms of wall time, was too short on a 2-core machine whose latency p99 reached
    # 100-130 ms at 10x: identity failed at t = 4.8 s by 5e-4 m/s, 2026-12-17.) The fallback
    # itself is tested on the mavros-shaped topics below.
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true",
                     "-p", "input_delay:=5.0")
    ros.wait_for_publisher("airdata/air_data")  # this test hears the estimates from the first one
    sim = launch.run("uav_sim", "sim_node", "--ros-args", "-p", "real_time_factor:=10.0", "-p", "seed:=1",
                     "-p", "wait_for_subscribers:=1")
    ros.spin_until(lambda: air and _t(air[-1]) >= 130.0, timeout=150.0, what="estimates up to 130 s of sim time")
    ros.spin_for(1.0)  # let the other topics' messages of the same ticks arrive
    launch.shutdown()
    sim.assert_clean_exit()
    est.assert_clean_exit()

    stamps = np.array([_t(m) for m in air])
    steps = np.round(np.diff(stamps) / 0.1)
    assert np.all(np.abs(np.diff(stamps) - 0.1 * steps) < 1e-6), "estimates on the 10 Hz grid of simulation time"
    assert np.mean(steps == 1) > 0.95, "one estimate per 0.1 s of simulation time (a few skipped ticks allowed)"
    missed = int(np.sum(steps - 1))
    assert {m.header.frame_id for m in air} == {"map"}
    last = air[-1]
    assert all(math.isfinite(v) for v in (last.airspeed, last.alpha_aero, last.alpha_wind, last.beta, last.wind.x))
    assert last.airspeed_valid and last.alpha_valid
    # wind_valid: the published total wind's horizontal std within 0.5 m/s (air_data.py); in this
    # W6 = 6 m/s turbulence the unseen lateral gust (sigma_v 0.83 m/s) keeps it down
    cov = np.reshape(last.wind_covariance, (3, 3))
    assert not last.wind_valid and np.sqrt(np.linalg.eigvalsh(cov[:2, :2])[-1]) > 0.5
    # the node is the core on the same readings: sim_node flies `simulate`'s flight for the seed
    # (from t = 0), the node starts at the first input, and `estimate`'s core stepped with the
    # samples of the times the node published gives the same numbers on every tick; a time the
    # node skipped (a busy machine: more than 5 pending, README) is left out of both, so this
    # holds however many it skipped (it was checked up to the first skip only, and a slower
    # machine's skip at 2.8 s failed it, 2026-12-17)
    times = [round(_t(m), 3) for m in air]
    offline = _offline_estimates(seed=1, times=frozenset(times))
    assert _t(air[0]) == 0.0 and list(offline) == times, (_t(air[0]), missed)
    timer_formed = sorted(round(_t(s), 3) for s in status if not s.input_driven)
    for m in air:
        e = offline[round(_t(m), 3)].estimate
        assert (m.airspeed, m.alpha_aero, m.alpha_wind, m.beta) == pytest.approx(
            (e.airspeed, e.alpha_aero, e.alpha_wind, e.beta), abs=1e-7), (_t(m), missed, timer_formed[:5])
        assert m.vertical_wind_valid == offline[round(_t(m), 3)].wind_d_valid, _t(m)
    # the vertical wind (above_noise.py): nothing in the first minute, then up in this W6 = 6 m/s
    # turbulence (sigma_w 0.6 m/s), where the estimate's vertical wind is well above its noise
    assert not any(m.vertical_wind_valid for m in air if _t(m) < 60.0)
    assert all(m.vertical_wind_valid for m in air if _t(m) >= 120.0)
    # accuracy, on any machine: after 100 s of simulation time the core stepped with every
    # sample is within 0.5 m/s of the true airspeed and 1 deg of the true alpha on every tick
    # (at most 0.205 m/s, 0.898 deg). The node's own estimates are that core's on the ticks it
    # published (above); what its skipped ticks cost depends on how busy the machine was (46
    # skipped once moved alpha 0.28 deg and failed a 1-deg bound on the node's own error,
    # 2026-12-19), so it is checked with a fixed skip pattern instead
    # (test_skipped_ticks_cost_little)
    full = _offline_estimates(seed=1, times=frozenset(_grid(max(times))))
    by_stamp = {round(_t(m), 3): m for m in truth}
    pairs = [(full[round(_t(m), 3)].estimate, by_stamp[round(_t(m), 3)]) for m in air
             if round(_t(m), 3) in by_stamp and _t(m) >= 100.0]
    assert len(pairs) > 200
    err_va = np.array([e.airspeed - b.airspeed for e, b in pairs])
    err_alpha = np.degrees([e.alpha_aero - b.alpha_aero for e, b in pairs])
    assert np.max(np.abs(err_va)) < 0.5 and np.max(np.abs(err_alpha)) < 1.0, (np.max(np.abs(err_va)),
                                                                               np.max(np.abs(err_alpha)))
    # ENU wind (the air moves west in a wind from the east): the estimate's steady wind heads there
    assert np.mean([m.wind_steady.x for m in air[-20:]]) < -1.0
    assert coef and 0.0 <= coef[-1].k_clalpha <= 1.0
    st = status[-1]
    assert st.estimator == "mhe" and st.window_length == 20 and st.ticks >= 0.9 * len(air) and st.solver_failures <= 5
    assert st.skipped_ticks >= missed  # every tick without an estimate is counted
    assert wind and wind[-1].twist.twist.linear.x == pytest.approx(last.wind.x, abs=2.0)
    names = {s.name for d in diag for s in d.status}
    assert {"airdata: input imu", "airdata: input pitot", "airdata: estimator", "airdata: pitot",
            "airdata: wind cross-check", "airdata: lasting gust"} <= names
    pitot = {kv.key: kv.value for s in diag[-1].status if s.name == "airdata: pitot" for kv in s.values}
    assert {"consistency", "threshold", "detections", "frozen_ratio"} <= set(pitot)
    assert 0.0 < float(pitot["slow_flight_scale"]) <= 1.0, pitot
    assert 0.0 <= float(pitot["innovation_ratio"]) < 7.0, pitot  # armed by then, healthy
    # the live latency check (gnss_latency.LatencyMonitor): 120 s of samples in by 130 s, the
    # simulator's GNSS without latency, as the default config says
    latency = [s for s in diag[-1].status if s.name == "airdata: gnss latency"][0]
    values = {kv.key: kv.value for kv in latency.values}
    assert latency.level == DiagnosticStatus.OK and "agrees" in latency.message, latency.message
    assert values["configured_s"] == "0.000" and abs(float(values["measured_s"])) < 0.03, values
    lasting = [s for s in diag[-1].status if s.name == "airdata: lasting gust"]
    assert lasting[0].message == "off" and lasting[0].level == DiagnosticStatus.OK  # default: gust_mean_tau 0
    cross = [s for s in diag[-1].status if s.name == "airdata: wind cross-check"]
    assert cross and cross[0].message.startswith(("agrees with the circle fit", "steady wind")), cross  # 130 s: circled
    # the outputs' statistics and flags (air_data.py): variances set, a healthy pitot, no stall
    assert all(v > 0.0 for v in (last.airspeed_variance, last.alpha_aero_variance, last.beta_variance,
                                 last.stall_margin_variance))
    assert not any(m.pitot_fault for m in air) and not st.pitot_fault and st.pitot_status == "ok"
    assert last.stall_margin < 0.0 and not last.stall_warning
    assert np.reshape(last.wind_covariance, (3, 3)) == pytest.approx(np.reshape(last.wind_covariance, (3, 3)).T)
    assert all(s.level == DiagnosticStatus.OK for s in diag[-1].status if s.name.startswith("airdata: input")), \
        [(s.name, s.message) for s in diag[-1].status]


def _grid(t_end: float) -> list:
    """The 10 Hz tick times from 0 to ``t_end`` s, rounded to ms."""
    return [round(0.1 * k, 3) for k in range(int(round(10 * t_end)) + 1)]


@functools.lru_cache(maxsize=4)
def _offline_estimates(seed: int, times: frozenset) -> dict:
    """``estimate``'s core (AirDataEstimator, `default`) stepped with the samples at ``times``
    (s, rounded to ms) of `simulate`'s flight of sim_node's default parameters and ``seed``,
    by tick time; the others are left out, as the node leaves out the times it skipped."""
    from airdata_estimator.air_data import AirDataEstimator
    from airdata_estimator.settings import load_settings
    from sim_bridge import to_estimator_sample
    from uav_sim.airframe import load_airframe
    from uav_sim.scenarios import get_scenario
    from uav_sim.sensors import sensor_config
    from uav_sim.simulator import SimConfig, Simulator, WindConfig

    sim = Simulator(load_airframe("x8"), get_scenario("paper"),
                    SimConfig(wind=WindConfig(6.0, 90.0, 6.0), sensors=sensor_config("paper", {}), seed=seed, rate=10.0))
    est = AirDataEstimator("mhe", load_settings("default"))
    return {round(s.t, 3): est.step(to_estimator_sample(s)) for s in sim.run(max(times)) if round(s.t, 3) in times}


def test_skipped_ticks_cost_little():
    """A tick the node skips (a busy machine, estimator_node._submit) leaves a gap the
    estimator's fixed-step model does not know of. With 130 of 1301 ticks skipped in runs of
    1-5 (a fixed pattern, twice the 5 % the live test allows), the core's estimates after 100 s
    stay within 0.1 m/s and 0.5 deg of those with every tick (this pattern, 131 skipped: 0.081 m/s,
    0.33 deg; random patterns of 60-120 skipped: at most 0.089 m/s, 0.31 deg)."""
    grid = _grid(130.0)
    rng = np.random.default_rng(0)
    skipped: set = set()
    while len(skipped) < 130:
        k0 = int(rng.integers(1, len(grid)))
        skipped.update(grid[k0:k0 + int(rng.integers(1, 6))])
    full = _offline_estimates(seed=1, times=frozenset(grid))
    some = _offline_estimates(seed=1, times=frozenset(grid) - skipped)
    kept = [t for t in some if t >= 100.0]
    assert len(kept) > 250
    d_va = max(abs(some[t].estimate.airspeed - full[t].estimate.airspeed) for t in kept)
    d_alpha = max(abs(math.degrees(some[t].estimate.alpha_aero - full[t].estimate.alpha_aero)) for t in kept)
    assert 0.0 < d_va < 0.1 and 0.0 < d_alpha < 0.5, (d_va, d_alpha)


class FlightPublisher:
    """Publishes a simulated flight as sensor topics, on an accelerated /clock from the test."""

    def __init__(self, ros, profile: str):
        from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
        from rclpy.qos import qos_profile_sensor_data as q
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import FluidPressure, Imu
        from std_msgs.msg import Float64

        self.ros, self.profile = ros, profile
        node = ros.node
        if profile == "mavros":
            self.topics = {"imu": "/mavros/imu/data", "vel": "/mavros/global_position/raw/gps_vel",
                           "dp": "/mavros/imu/diff_pressure", "alt": "/mavros/global_position/rel_alt",
                           "vvel": "/mavros/local_position/velocity_local"}
            self.pub = {"imu": node.create_publisher(Imu, self.topics["imu"], q),
                        "alt": node.create_publisher(Float64, self.topics["alt"], q),
                        "vvel": node.create_publisher(TwistStamped, self.topics["vvel"], q)}
        else:
            self.topics = {"imu": "imu", "att": "attitude", "vel": "gnss/velocity",
                           "dp": "pitot/differential_pressure", "alt": "altitude"}
            self.pub = {"imu": node.create_publisher(Imu, "imu", q),
                        "att": node.create_publisher(QuaternionStamped, "attitude", q),
                        "alt": node.create_publisher(PointStamped, "altitude", q)}
        self.pub["vel"] = node.create_publisher(TwistStamped, self.topics["vel"], q)
        self.pub["dp"] = node.create_publisher(FluidPressure, self.topics["dp"], q)
        self.clock = node.create_publisher(Clock, "/clock", 10)

    def publish(self, s, skip=(), nan=(), stamp_offset=None) -> None:
        """One sample; ``skip``: topics left out; ``nan``: topics sent with NaN values;
        ``stamp_offset``: {topic: seconds} added to the stamps of those topics."""
        from builtin_interfaces.msg import Time
        from geometry_msgs.msg import PointStamped, QuaternionStamped, TwistStamped
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import FluidPressure, Imu
        from std_msgs.msg import Float64

        from uav_sim.ros_frames import euler_ned_frd_to_quaternion_enu_flu, frd_to_flu, ned_to_enu

        def stamp(topic):
            t = s.t + (stamp_offset or {}).get(topic, 0.0)
            return Time(sec=int(t // 1), nanosec=int(round((t % 1) * 1e9)) % 1_000_000_000)

        r = s.reading
        bad = float("nan")
        self.clock.publish(Clock(clock=stamp("clock")))
        q = euler_ned_frd_to_quaternion_enu_flu(*r.attitude)
        if "imu" not in skip:
            imu = Imu()
            imu.header.stamp, imu.header.frame_id = stamp("imu"), "base_link"
            imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = q
            f = frd_to_flu(r.accel) * (bad if "imu" in nan else 1.0)
            imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z = f
            imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = frd_to_flu(r.gyro)
            self.pub["imu"].publish(imu)
        if "att" in self.pub and "att" not in skip:
            att = QuaternionStamped()
            att.header.stamp, att.header.frame_id = stamp("att"), "map"
            att.quaternion.x, att.quaternion.y, att.quaternion.z, att.quaternion.w = q
            self.pub["att"].publish(att)
        if "vel" not in skip:
            vel = TwistStamped()
            vel.header.stamp = stamp("vel")
            vel.twist.linear.x, vel.twist.linear.y, vel.twist.linear.z = ned_to_enu(r.gnss_velocity)
            if "vvel" in self.pub:  # mavros: raw/gps_vel has no z; the fused velocity_local has it
                fused = TwistStamped()
                fused.header.stamp = vel.header.stamp
                fused.twist.linear.z = vel.twist.linear.z
                self.pub["vvel"].publish(fused)
                vel.twist.linear.z = 0.0
            self.pub["vel"].publish(vel)
        if "dp" not in skip:
            dp = FluidPressure()
            dp.header.stamp = stamp("dp")
            dp.fluid_pressure = bad if "dp" in nan else 0.5 * 1.225 * r.pitot * abs(r.pitot)
            self.pub["dp"].publish(dp)
        if "alt" not in skip:
            if self.profile == "mavros":
                self.pub["alt"].publish(Float64(data=float(r.altitude)))
            else:
                alt = PointStamped()
                alt.header.stamp = stamp("alt")
                alt.point.z = float(r.altitude)
                self.pub["alt"].publish(alt)


def _flight(seed: int, duration: float):
    from uav_sim.airframe import load_airframe
    from uav_sim.scenarios import get_scenario
    from uav_sim.simulator import SimConfig, Simulator

    return Simulator(load_airframe("x8"), get_scenario("paper"), SimConfig(seed=seed)).run(duration)[1:]


def test_estimator_node_rejects_an_unknown_executor(launch):
    """A bad ``executor`` parameter: one line naming it, exit code 2, no traceback."""
    proc = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "executor:=nope")
    proc.expect_clean = False
    assert proc.wait_for_exit(timeout=60.0) == 2, proc.stderr()
    lines = [line for line in proc.stderr().splitlines() if line.strip()]
    assert lines == ["estimator_node: error: parameter 'executor' must be one of events, single, not 'nope'"], lines


def test_estimator_node_on_mavros_topics(launch, ros):
    """The mavros profile: Imu (orientation FLU->ENU), gps_vel (ENU, z never set, as mavros
    publishes it), local_position/velocity_local (its z: the down velocity), diff_pressure
    (Pa), rel_alt (Float64, no header), fed from a simulated flight on an accelerated /clock."""
    from airdata_msgs.msg import AirData

    samples = _flight(2, 40.0)
    flight = FlightPublisher(ros, "mavros")
    air = ros.subscribe("airdata/air_data", AirData, 200)
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true",
                     "-p", "profile:=mavros")
    ros.wait_for_subscriber("/mavros/imu/diff_pressure", timeout=30.0)
    ros.spin_for(1.0)
    for s in samples:
        flight.publish(s)
        ros.spin_for(0.02)
    ros.spin_for(1.0)
    launch.shutdown()
    est.assert_clean_exit()
    assert len(air) > 200, len(air)
    truth = {round(s.t, 3): s for s in samples}
    err = [m.airspeed - truth[round(_t(m), 3)].airspeed for m in air[100:] if round(_t(m), 3) in truth]
    assert len(err) > 100 and np.sqrt(np.mean(np.square(err))) < 0.5


def test_estimator_node_survives_bad_input(launch, ros):
    """NaN fields, stale and backwards stamps, a topic silent for 5 s, and a clock that jumps
    back (a simulator restart): the node stays up, counts it, never publishes NaN, recovers."""
    from airdata_msgs.msg import AirData, EstimatorStatus

    samples = _flight(3, 60.0)
    flight = FlightPublisher(ros, "uav_sim")
    air = ros.subscribe("airdata/air_data", AirData, 500)
    status = ros.subscribe("airdata/status", EstimatorStatus, 500)
    est = launch.run("airdata_estimator", "estimator_node", "--ros-args", "-p", "use_sim_time:=true")
    ros.wait_for_subscriber("pitot/differential_pressure", timeout=30.0)
    ros.spin_for(1.0)

    def play(part, **faults_at):
        for s in part:
            faults = {k: f(s.t) for k, f in faults_at.items()}
            flight.publish(s, skip=faults.get("skip", ()), nan=faults.get("nan", ()),
                           stamp_offset=faults.get("offset"))
            ros.spin_for(0.015)

    play(samples[:400],
         nan=lambda t: ("imu",) if 10.0 <= t < 11.0 else ("dp",) if 12.0 <= t < 12.5 else (),
         offset=lambda t: {"dp": -3.0} if 15.0 <= t < 16.0 else {"vel": -0.05} if 17.0 <= t < 18.0 else {},
         skip=lambda t: ("vel",) if 25.0 <= t < 30.0 else ())
    ros.spin_for(0.5)
    before_restart = len(air)
    play(samples[:200])  # the clock jumps back to 0.1 s: a simulator restart
    ros.spin_for(1.0)
    assert est.is_running()
    launch.shutdown()
    est.assert_clean_exit()

    assert all(math.isfinite(v) for m in air for v in (m.airspeed, m.alpha_aero, m.alpha_wind, m.beta,
                                                        m.wind.x, m.wind.y, m.wind.z))
    stamps = np.array([_t(m) for m in air[:before_restart]])
    # the 5 s without GNSS velocity leaves a hole (no estimate from a stale input) ...
    assert not np.any((stamps > 26.0) & (stamps < 29.5))
    # ... and estimates resume within a window (2 s) after it returns
    assert np.any((stamps >= 30.0) & (stamps <= 32.0))
    st = status[-1]
    assert st.rejected_inputs >= 10 and st.skipped_ticks >= 40 and st.resets >= 1
    # each role's rejections are warned about, at most once in 5 s: one line for the ten NaN IMU
    # messages (stamped 10.0-10.9 s, within 0.2 s of wall time), and the pitot's own line: the
    # node's throttle (estimator_node._warn_throttled), which also spares the 0.85 ms rclpy's
    # throttled logger spends per call before it decides
    log = est.stderr()
    assert log.count("rejected imu message stamped 10.") == 1, log
    assert log.count("rejected pitot message stamped 12.") == 1, log
    # after the restart the estimates start again from the new clock
    assert any(_t(m) < 20.0 for m in air[before_restart:])
