"""``airdata import SOURCE PATH --out FLIGHT.csv [--profile P] [-p NAME=VALUE ...]``: another
log format -> the canonical flight log (one importer module per source:
airdata_estimator/importers/). ``--profile`` is the rosbag importer's (the estimator node's
topic profile); ``-p`` the rosbag importer's (the node's input parameters, under the node's
names) and the px4 and ardupilot importers' (air_density, pitot). After the import the log's
frames and signs are checked against each other (``log_check``) and a failure is warned about."""
from __future__ import annotations

import argparse
import pathlib


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from airdata_estimator.importers import IMPORTERS

    parser.add_argument("source", help=f"log format: {', '.join(IMPORTERS)}")
    parser.add_argument("path", help="the log (file or folder, as the format has it)")
    parser.add_argument("--out", required=True, help="canonical flight log to write (CSV)")
    parser.add_argument("--profile", help="rosbag: the topics' profile, auto (default), uav_sim, mavros or px4 "
                                          "(PX4's uXRCE-DDS /fmu/out/ topics)")
    parser.add_argument("-p", "--param", action="append", default=[], metavar="NAME=VALUE",
                        help="rosbag: an input parameter of estimator_node (imu_topic, attitude_topic, "
                             "attitude_type, gnss_velocity_topic, gnss_velocity_frame, vertical_velocity_topic, "
                             "pitot_topic, altitude_topic, altitude_type) or air_density, pitot_type "
                             "(fluid_pressure | vfr_hud), reference_wind_topic; a topic 'none' leaves an optional "
                             "input out. px4, ardupilot and rosbag's px4 profile: air_density, pitot "
                             "(differential_pressure | airspeed; px4 also airspeed_validated). Repeatable")


def _options(args: argparse.Namespace, accepted: tuple[str, ...]) -> dict:
    from airdata_estimator.importers import ImportError_

    options = {}
    if args.profile is not None:
        options["profile"] = args.profile
    if args.param:
        params = {}
        for item in args.param:
            name, sep, value = item.partition("=")
            if not sep or not name.strip():
                raise ImportError_(f"-p {item}: not NAME=VALUE")
            params[name.strip()] = value.strip()
        options["params"] = params
    given = [k for k in options if k not in accepted]
    if given:
        flag = {"profile": "--profile", "params": "-p"}[given[0]]
        raise ImportError_(f"{flag}: the {args.source} importer takes no {flag}")
    return options


def main(args: argparse.Namespace) -> int:
    from airdata_estimator.flightlog import FlightLogError, kinematics_of, write_columns
    from airdata_estimator.importers import get_importer
    from airdata_estimator.log_check import check_log

    importer = get_importer(args.source)
    options = _options(args, getattr(importer, "OPTIONS", ()))
    out = pathlib.Path(args.out)
    if out.is_dir() or not out.parent.exists():
        raise FlightLogError(f"cannot write {out}: {'it is a directory' if out.is_dir() else 'no such folder'}")
    imported = importer.read(args.path, **options)
    rows = write_columns(out, imported.columns)
    print(f"import {args.source}: {args.path} -> {out}: {rows} rows, columns {' '.join(imported.columns)}")
    for note in imported.notes:
        print(f"  {note}")
    check = check_log(*kinematics_of(imported.columns))
    print(f"  {check.summary()}")
    for problem in check.problems():
        print(f"  WARNING: {problem}")
    # the next steps for a real flight: the real-sensor preset, the latency the log's own kinematics say
    est = out.with_name(out.stem + ".est.csv")
    print(f"next: ./airdata estimate {out} --config real --gnss-latency auto --out {est}")
    if "ref_wind_n" in imported.columns:
        print(f"then: ./airdata compare {est} --reference {out} --plots {out.with_name(out.stem + '_plots')}")
    return 0
