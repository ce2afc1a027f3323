"""``airdata demo``: the main job, live.

Starts uav_sim's ``sim_node`` (the X8 on the paper's mission, wind 6 m/s from 90 deg)
faster than real time and airdata_estimator's ``estimator_node`` on its topics (as
``ros2 run`` would, on a private ROS domain confined to this machine), prints the live
estimates beside the truth every 20 s of flight, and at the end the RMSE table beside the
trivial baselines and the paper. ``--out DIR`` also writes ``DIR/metrics.json`` (the
schema of ``evaluate --json``) and figures 5-10 as PNG.
"""
from __future__ import annotations

import argparse
import math
import pathlib
import sys
import time

from ros_processes import NodeProcesses, log_dir, private_domain, stamp_seconds as _t


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--duration", type=float, default=300.0, help="seconds of flight (default 300)")
    parser.add_argument("--rtf", type=float, default=5.0, help="real-time factor (default 5)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--estimator", default="mhe", choices=("mhe", "ekf"))
    parser.add_argument("--skip", type=float, default=100.0, help="seconds left out of the RMSE (default 100)")
    parser.add_argument("--out", help="folder for metrics.json (the schema of evaluate --json) and figures 5-10")


class DemoError(Exception):
    user_error = True


def main(args: argparse.Namespace) -> int:
    if not (args.duration > args.skip >= 0.0 and args.rtf > 0.0):
        raise DemoError("need --duration > --skip >= 0 and --rtf > 0")
    if args.out:
        try:
            pathlib.Path(args.out).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise DemoError(f"cannot create {args.out}: {exc.strerror}") from None
    domain = private_domain()
    import numpy as np
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import FluidPressure, Imu

    from airdata_estimator.evaluation import evaluate, format_table
    from airdata_estimator.ros_inputs import airspeed_from_differential_pressure, quaternion_enu_flu_to_euler_ned_frd
    from airdata_msgs.msg import AeroCoefficients, AirData

    logdir = log_dir("demo")
    nodes = NodeProcesses([
        ("uav_sim", "sim_node", ["-p", f"real_time_factor:={args.rtf}", "-p", f"seed:={args.seed}",
                                 "-p", "wait_for_subscribers:=1",
                                 "-p", f"duration:={args.duration + 2.0}"]),
        ("airdata_estimator", "estimator_node", ["-p", "use_sim_time:=true", "-p", f"estimator:={args.estimator}"]),
    ], logdir).start()
    print(f"demo: sim_node (X8, paper mission, wind 6 m/s from 90 deg, seed {args.seed}) at {args.rtf:g}x real "
          f"time and estimator_node ({args.estimator}) on ROS domain {domain}; {args.duration:g} s of flight "
          f"(about {args.duration / args.rtf:.0f} s); logs in {logdir}")
    rclpy.init()
    node = rclpy.create_node("airdata_demo")
    data = {k: {} for k in ("est", "coef", "truth", "att", "vel", "pitot")}
    node.create_subscription(AirData, "airdata/air_data", lambda m: data["est"].__setitem__(round(_t(m), 3), m), 500)
    node.create_subscription(AeroCoefficients, "airdata/aero_coefficients",
                             lambda m: data["coef"].__setitem__(round(_t(m), 3), m), 500)
    node.create_subscription(AirData, "truth/air_data", lambda m: data["truth"].__setitem__(round(_t(m), 3), m), 500)
    q = qos_profile_sensor_data
    node.create_subscription(Imu, "imu", lambda m: data["att"].__setitem__(round(_t(m), 3), m.orientation), q)
    node.create_subscription(TwistStamped, "gnss/velocity",
                             lambda m: data["vel"].__setitem__(round(_t(m), 3), m.twist.linear), q)
    node.create_subscription(FluidPressure, "pitot/differential_pressure",
                             lambda m: data["pitot"].__setitem__(round(_t(m), 3), m.fluid_pressure), q)
    deg = math.degrees(1.0)
    next_print, t_last, started = 20.0, 0.0, time.monotonic()
    try:
        while t_last < args.duration:
            rclpy.spin_once(node, timeout_sec=0.1)
            if nodes.exited():
                raise DemoError(f"a node exited early; see {logdir}")
            if time.monotonic() - started > 60.0 and not data["est"]:
                raise DemoError(f"no estimates after 60 s; see {logdir}")
            if data["est"]:
                t_last = max(data["est"])
                if t_last >= next_print and t_last in data["truth"]:
                    e, tr = data["est"][t_last], data["truth"][t_last]
                    c = data["coef"].get(t_last)
                    print(f"t {t_last:6.1f} s | airspeed {e.airspeed:6.2f} (true {tr.airspeed:6.2f}) m/s | alpha "
                          f"{e.alpha_aero * deg:5.2f} (true {tr.alpha_aero * deg:5.2f}) deg | beta {e.beta * deg:5.2f} "
                          f"(true {tr.beta * deg:5.2f}) deg | wind E/N {e.wind.x:5.2f}/{e.wind.y:5.2f} (true "
                          f"{tr.wind.x:5.2f}/{tr.wind.y:5.2f}) m/s"
                          + (f" | K*C_Lalpha {c.k_clalpha:.3f}" if c else ""), flush=True)
                    next_print += 20.0
    except KeyboardInterrupt:
        print("demo: interrupted")
    finally:
        nodes.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    common = sorted(set(data["est"]) & set(data["truth"]) & set(data["att"]) & set(data["vel"]) & set(data["pitot"])
                    & set(data["coef"]))
    if len(common) < 10:
        raise DemoError(f"too few estimates received ({len(common)}); see {logdir}")
    est_cols = {"t": [], "airspeed": [], "alpha_aero": [], "alpha_wind": [], "beta": [], "wind_n": [], "wind_e": [],
                "wind_d": [], "kcl0": [], "kclalpha": [], "gamma": [], "kcl0_std": [], "kclalpha_std": [],
                "gamma_std": []}
    tru = {k: [] for k in ("t", "true_wind_n", "true_wind_e", "true_wind_d", "true_airspeed", "true_alpha",
                           "true_beta", "roll", "pitch", "yaw", "vn", "ve", "vd", "pitot")}
    for t in common:
        e, c, tr = data["est"][t], data["coef"][t], data["truth"][t]
        for k, v in (("t", t), ("airspeed", e.airspeed), ("alpha_aero", e.alpha_aero), ("alpha_wind", e.alpha_wind),
                     ("beta", e.beta), ("wind_n", e.wind.y), ("wind_e", e.wind.x), ("wind_d", -e.wind.z),
                     ("kcl0", c.k_cl0), ("kclalpha", c.k_clalpha), ("gamma", c.gamma),
                     ("kcl0_std", math.sqrt(max(c.k_cl0_variance, 0.0))),
                     ("kclalpha_std", math.sqrt(max(c.k_clalpha_variance, 0.0))),
                     ("gamma_std", math.sqrt(max(c.gamma_variance, 0.0)))):
            est_cols[k].append(v)
        o, v = data["att"][t], data["vel"][t]
        roll, pitch, yaw = quaternion_enu_flu_to_euler_ned_frd(o.x, o.y, o.z, o.w)
        for k, val in (("t", t), ("true_wind_n", tr.wind.y), ("true_wind_e", tr.wind.x), ("true_wind_d", -tr.wind.z),
                       ("true_airspeed", tr.airspeed), ("true_alpha", tr.alpha_aero), ("true_beta", tr.beta),
                       ("roll", roll), ("pitch", pitch), ("yaw", yaw), ("vn", v.y), ("ve", v.x), ("vd", -v.z),
                       ("pitot", airspeed_from_differential_pressure(data["pitot"][t], 1.225))):
            tru[k].append(val)
    ev = evaluate({k: np.asarray(v, float) for k, v in est_cols.items()},
                  {k: np.asarray(v, float) for k, v in tru.items()}, args.skip)
    print()
    print(format_table(ev, args.estimator))
    if args.out:
        import json

        from airdata_estimator.plots import write_plots
        out = pathlib.Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "metrics.json").write_text(json.dumps(ev.as_json(), indent=2))
        print(f"demo: {out / 'metrics.json'} and {len(write_plots({args.estimator: ev}, out))} PNG figures in {out}")
    print(f"demo: nodes exited with {nodes.summary()}")
    if not nodes.clean():
        print(nodes.failure_logs(), file=sys.stderr)
    return 0 if nodes.clean() else 1
