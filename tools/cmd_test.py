"""``airdata test [pytest args...]``: every test of the workspace, with pytest.

Runs the unit tests of each package (``src/*/test``) and the integration tests (``test/``)
as configured in ``pytest.ini``. Exit code: pytest's, except that "no test collected"
(pytest's 5) is a failure (1): a test run that ran nothing proves nothing.
"""
from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


PASS_ON_UNKNOWN_ARGS = True  # ./airdata test -k roundtrip -x: the options go to pytest


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.usage = "airdata test [pytest options...]"


def main(args: argparse.Namespace) -> int:
    env = dict(os.environ)
    # Traffic stays on this machine; each test picks its own ROS_DOMAIN_ID (test/conftest.py).
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.setdefault("MPLBACKEND", "Agg")
    cmd = [sys.executable, "-m", "pytest", *args.extra]
    code = subprocess.call(cmd, cwd=ROOT, env=env)
    if code == 5:
        sys.stderr.write("airdata test: error: pytest collected no test\n")
        return 1
    return code
