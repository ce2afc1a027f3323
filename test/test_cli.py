"""The ./airdata entry script: bad input is one clear line and exit code 2."""
from __future__ import annotations

import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def airdata(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args, message", [
    (("frobnicate",), "unknown command 'frobnicate'"),
    (("run",), "the following arguments are required: package, executable"),
    (("run", "no_such_package", "x"), "package 'no_such_package' not found"),
    (("run", "uav_sim", "no_such_exe"), "no executable 'no_such_exe' in package 'uav_sim' (it has: sim_node"),
    (("setup", "extra"), "setup takes no arguments"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    result = airdata(*args)
    assert result.returncode == 2, result
    lines = [line for line in result.stderr.splitlines() if not line.startswith("airdata setup")]
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert "Traceback" not in result.stderr


def test_help_lists_the_commands():
    result = airdata("--help")
    assert result.returncode == 0
    for name in ("setup", "shell", "test", "demo", "run"):
        assert name in result.stdout


def test_setup_is_idempotent_and_fast_when_nothing_changed():
    result = airdata("setup")
    assert result.returncode == 0, result.stderr
    assert "colcon build" not in result.stdout + result.stderr
    assert "installing" not in result.stdout + result.stderr


def test_demo_placeholder_says_so():
    result = airdata("demo")
    assert result.returncode == 0
    assert "placeholder" in result.stdout
