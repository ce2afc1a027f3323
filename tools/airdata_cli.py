"""The airdata command line: one table of subcommands, each a module with two functions.

This file is where the simulator and the estimator meet (they never import each other).
At start-up it imports only the standard library, so that ``./airdata`` can reject an
unknown subcommand (``--check-command``) and print help before the environment exists.

A subcommand is one row of ``COMMANDS``: ``name -> (module, help)``. The module defines
``add_arguments(parser)`` and ``main(args) -> int`` (and ``PASS_ON_UNKNOWN_ARGS = True`` if
unknown options go to ``args.extra`` instead of being an error). To add one, write the module in the
package it belongs to and add its row. A module signals bad user input (a missing file,
a bad column, a bad value) by raising an exception with ``user_error = True``; it is
printed as one line and the exit code is 2, without a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent

COMMANDS: dict[str, tuple[str, str]] = {
    "setup": ("", "create/refresh .venv and build the workspace (handled by ./airdata)"),
    "shell": ("", "a subshell with the workspace sourced (handled by ./airdata)"),
    "test": ("cmd_test", "run every test (package unit tests and test/) with pytest"),
    "demo": ("cmd_demo", "the main job: simulator and estimator live (see README)"),
    "run": ("cmd_run", "run <package> <executable> [args...], as `ros2 run` does"),
    "simulate": ("uav_sim.cli_simulate", "fly a scenario in the X8 simulator and write a flight log (CSV)"),
    "trim": ("uav_sim.cli_trim", "the wings-level or climbing trim of an airframe"),
    "estimate": ("airdata_estimator.cli_estimate", "run the MHE or the EKF over a flight log (CSV)"),
    "evaluate": ("airdata_estimator.cli_evaluate", "RMSE of an estimate against a simulated flight's truth"),
    "compare": ("airdata_estimator.cli_compare", "an estimate's wind against a real flight's reference wind "
                                                 "(e.g. ArduPilot's), with plots"),
    "bench": ("cmd_bench", "time and accuracy of every estimator mode (ipopt, fast, rti, ekf) on one flight"),
    "import": ("cmd_import", "convert another log format (rosbag: ROS 2/ROS 1 bags; px4: ULog; ardupilot: dataflash .bin; "
                                   "alfa: mavros CSVs) to the "
                                   "canonical flight log"),
    "discrepancy": ("cmd_discrepancy", "where a simulator model and a flight log disagree, the missing effect, "
                                       "and the gap before/after adding it"),
    "discrepancy-check": ("cmd_discrepancy_check", "how often discrepancy names the right hidden effect "
                                                   "(11 effects x seeds, null, pairs; an hour)"),
    "reproduce": ("cmd_reproduce", "the paper's results table over 5 seeds and 3 other winds (minutes)"),
    "reproduce-realistic": ("cmd_reproduce_realistic",
                            "realistic sensors: accuracy over 5 seeds, pitot faults, false alarms (about 5 minutes)"),
    "tune-check": ("cmd_tune_check", "a preset against the best tuning of 20 variants on flights it never saw "
                                     "(realistic sensors, 5 seeds; about 20 minutes)"),
}


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one line and exit code 2."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def build_parser(only: str | None = None) -> ArgumentParser:
    parser = ArgumentParser(
        prog="airdata",
        description="Air-data estimation for small fixed-wing UAVs (ROS 2 Jazzy workspace).",
    )
    sub = parser.add_subparsers(dest="command", metavar="<command>", parser_class=ArgumentParser)
    for name, (module, text) in COMMANDS.items():
        cmd = sub.add_parser(name, help=text, description=text)
        if module and (only is None or only == name):
            importlib.import_module(module).add_arguments(cmd)
    return parser


def _show_library_messages() -> None:
    """The estimator's own messages (e.g. "compiling ... once") on stderr, as airdata's."""
    import logging

    from airdata_estimator import route_messages

    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("airdata: %(message)s"))
    route_messages(handler)


def main(argv: list[str]) -> int:
    if argv[:1] == ["--check-command"]:
        name = argv[1] if len(argv) > 1 else ""
        if name in COMMANDS and COMMANDS[name][0]:
            return 0
        sys.stderr.write(
            f"airdata: error: unknown command '{name}' (commands: {', '.join(COMMANDS)})\n"
        )
        return 2
    if not argv or argv[0] in ("-h", "--help", "help"):
        build_parser(only="").print_help()
        return 0
    parser = build_parser(only=argv[0])
    args, extra = parser.parse_known_args(argv)
    module = COMMANDS[args.command][0]
    if not module:
        parser.error(f"'{args.command}' is handled by the ./airdata script")
    command = importlib.import_module(module)
    if extra and not getattr(command, "PASS_ON_UNKNOWN_ARGS", False):
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    args.extra = extra
    _show_library_messages()
    try:
        return int(command.main(args) or 0)
    except KeyboardInterrupt:
        sys.stderr.write("airdata: interrupted\n")
        return 130
    except BrokenPipeError:  # the reader of stdout left (`| head`): stop without a traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # Python's docs: the exit's flush
        return 141  # as a shell reports SIGPIPE (128 + 13)
    except Exception as exc:  # one line for bad user input, a traceback for our bugs
        if getattr(exc, "user_error", False):
            sys.stderr.write(f"airdata {args.command}: error: {exc}\n")
            return 2
        raise


if __name__ == "__main__":
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
    os.environ.setdefault("AIRDATA_ROOT", str(ROOT))
    sys.exit(main(sys.argv[1:]))
