"""``airdata run <package> <executable> [args...]``: start a node as ``ros2 run`` does.

``ros2 run`` looks the package up in the ament index (AMENT_PREFIX_PATH), takes
``<prefix>/lib/<package>/<executable>`` and executes it with the remaining arguments. We
do the same and replace this process with it (``os.execv``), so arguments (including
``--ros-args ...``), signals, standard streams and the exit code pass straight through.
"""
from __future__ import annotations

import argparse
import os
import pathlib


class RunError(Exception):
    user_error = True


def resolve_executable(package: str, executable: str) -> pathlib.Path:
    """The path ``ros2 run package executable`` would start; RunError if there is none."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        prefix = pathlib.Path(get_package_prefix(package))
    except PackageNotFoundError:
        raise RunError(f"package '{package}' not found in the ament index") from None
    libdir = prefix / "lib" / package
    path = libdir / executable
    if not (path.is_file() and os.access(path, os.X_OK)):
        found = sorted(p.name for p in libdir.glob("*") if p.is_file() and os.access(p, os.X_OK))
        raise RunError(
            f"no executable '{executable}' in package '{package}' "
            f"(it has: {', '.join(found) or 'none'})"
        )
    return path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("package")
    parser.add_argument("executable")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="passed on, e.g. --ros-args -p x:=1")


def main(args: argparse.Namespace) -> int:
    path = resolve_executable(args.package, args.executable)
    os.execv(str(path), [str(path), *args.args])
    return 0  # not reached
