"""The estimator node's end-to-end latency, for ``airdata bench``.

``sim_node`` (paper scenario, seed 0, wind 6 m/s from 90 deg) publishes its sensors at
10 Hz of simulation time, at ``rtf`` times real time (so 10 x rtf input messages per second
per topic), and ``estimator_node`` (the default config) runs on them as ``ros2 run`` would,
on a private ROS domain. From ``airdata/status``: per tick the node's latency (wall time
from the input that completed the sample, or the timer tick that formed it, to the
publication: ``EstimatorStatus.latency``), whether the tick was input-driven, and the
skipped ticks; from ``airdata/air_data`` against ``truth/air_data``: the RMSE of the live
estimates after ``skip`` seconds of flight; from /proc: the CPU time the estimator node used
per tick and the cores it and the simulator kept busy (what says whether a skipped tick is
the node's or a full machine's).

The estimator starts first; the simulator starts once this process has discovered the
estimator's status publisher, and holds its flight until the estimator's subscriptions are
matched (``wait_for_subscribers``), so every tick is observed. (Before, both started
together and this listener's discovery took 2-3 s of wall time: the first ~240 ticks at 10x
went unseen, which read as a late first estimate. The estimator had run them: the first
status received then counted 244 ticks.) ``first_estimate_s`` is the flight time of the
estimator's first tick (from the status's tick count, so not the listener's).
"""
from __future__ import annotations

import math
import sys
import time


class NodeBenchError(Exception):
    user_error = True


def measure(rtf: float, duration: float, skip: float, executor: str = "events") -> dict:
    """Run sim_node at ``rtf`` x real time for ``duration`` s of flight; the latency row.
    ``executor``: the estimator node's ``executor`` parameter (events, the default, or single)."""
    import numpy as np
    import rclpy

    from airdata_msgs.msg import AirData, EstimatorStatus
    from ros_processes import NodeProcesses, log_dir, private_domain, stamp_seconds as _t

    private_domain()
    logdir = log_dir("bench")
    status, est, truth = [], {}, {}
    nodes = NodeProcesses([  # the flight starts when the estimator listens (wait_for_subscribers)
        ("airdata_estimator", "estimator_node", ["-p", "use_sim_time:=true", "-p", f"executor:={executor}"]),
        ("uav_sim", "sim_node", ["-p", f"real_time_factor:={rtf}", "-p", "seed:=0",
                                 "-p", f"duration:={duration + 2.0}", "-p", "wait_for_subscribers:=1"]),
    ], logdir)
    rclpy.init()
    node = rclpy.create_node("airdata_bench")
    node.create_subscription(EstimatorStatus, "airdata/status", status.append, 1000)
    node.create_subscription(AirData, "airdata/air_data", lambda m: est.__setitem__(round(_t(m), 3), m), 1000)
    node.create_subscription(AirData, "truth/air_data", lambda m: truth.__setitem__(round(_t(m), 3), m), 1000)
    started = time.monotonic()
    sys.stderr.write(f"bench: estimator_node on sim_node at {rtf:g}x real time, {duration:g} s of flight ...\n")
    try:
        nodes.start(only=["estimator_node"])
        while node.count_publishers("airdata/status") < 1:  # this listener sees the estimator
            rclpy.spin_once(node, timeout_sec=0.05)
            if nodes.exited() or time.monotonic() - started > 60.0:
                raise NodeBenchError(f"bench: estimator_node did not come up; see {logdir}")
        nodes.start()
        cpu0, wall0 = None, math.nan  # from the first estimate on: the flight, not the start-up
        while not (status and _t(status[-1]) >= duration - 0.5):
            if cpu0 is None and status:
                cpu0 = {exe: nodes.cpu_seconds(exe) for exe in ("estimator_node", "sim_node")}
                wall0, ticks0 = time.monotonic(), int(status[-1].ticks)  # the ticks run by then
            rclpy.spin_once(node, timeout_sec=0.05)
            if nodes.exited():
                raise NodeBenchError(f"bench: a node exited early; see {logdir}")
            if time.monotonic() - started > duration / rtf + 120.0:
                raise NodeBenchError(f"bench: the node run did not finish; see {logdir}")
        cpu = {exe: nodes.cpu_seconds(exe) - cpu0[exe] for exe in cpu0}
        wall, ticks = time.monotonic() - wall0, int(status[-1].ticks) - ticks0
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        nodes.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    lat = np.array([1e3 * s.latency for s in status])
    pairs = [(est[k], truth[k]) for k in est if k in truth and k >= skip]
    err = {"alpha_aero": [e.alpha_aero - t.alpha_aero for e, t in pairs], "beta": [e.beta - t.beta for e, t in pairs],
           "airspeed": [e.airspeed - t.airspeed for e, t in pairs]}
    rms = {k: math.sqrt(float(np.mean(np.square(v)))) if v else math.nan for k, v in err.items()}
    stamps = sorted(_t(s) for s in status)
    first = min(status, key=_t)
    return {"mode": "node", "window": 20, "executor": executor, "real_time_factor": rtf, "input_rate_hz": 10.0 * rtf,
            "median_ms": float(np.median(lat)), "p90_ms": float(np.percentile(lat, 90)),
            "p99_ms": float(np.percentile(lat, 99)), "max_ms": float(np.max(lat)),
            "rmse_alpha_aero_deg": math.degrees(rms["alpha_aero"]), "rmse_beta_deg": math.degrees(rms["beta"]),
            "rmse_airspeed_mps": rms["airspeed"], "ticks": len(status),
            "skipped_ticks": int(status[-1].skipped_ticks), "input_driven_share": float(np.mean([s.input_driven
                                                                                                 for s in status])),
            "missing_ticks": int(round((stamps[-1] - stamps[0]) / 0.1)) + 1 - len(stamps),
            "first_estimate_s": round(_t(first) - 0.1 * (first.ticks - 1), 3),  # the estimator's first tick
            "solve_median_ms": float(np.median([1e3 * s.solve_time for s in status])),
            # CPU time per tick (all its threads: input messages, timers, the worker) and the
            # share of one core it and the simulator used over the flight's wall time
            "node_cpu_ms_per_tick": 1e3 * cpu["estimator_node"] / max(ticks, 1),
            "node_cpu_cores": cpu["estimator_node"] / wall, "sim_cpu_cores": cpu["sim_node"] / wall,
            "clean_exit": nodes.clean()}
