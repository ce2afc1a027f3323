"""Our nodes as child processes, as ``ros2 run`` starts them (the demo and the benchmark).

``private_domain()`` confines ROS traffic to this machine on a ROS domain of its own;
``stamp_seconds`` reads a header stamp; ``NodeProcesses`` starts executables resolved through the ament index, logs each to
``LOGDIR/<exe>.log`` and stops them with SIGINT (after 15 s SIGABRT, which with PYTHONFAULTHANDLER writes
every thread's stack to the log; then SIGKILL), keeping the exit codes.
"""
from __future__ import annotations

import math
import os
import pathlib
import random
import signal
import subprocess

from cmd_run import resolve_executable


def private_domain() -> str:
    """Set ROS_DOMAIN_ID (101-200, from the pid), LOCALHOST discovery and, for the children,
    PYTHONFAULTHANDLER (see ``abort_hung``); returns the domain."""
    domain = str(random.Random(os.getpid()).randint(101, 200))
    os.environ.update(ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1",
                      PYTHONFAULTHANDLER="1")
    return domain


def stamp_seconds(msg) -> float:
    """A stamped message's ``header.stamp`` in seconds."""
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def log_dir(name: str) -> pathlib.Path:
    path = pathlib.Path(os.environ.get("AIRDATA_ROOT", ".")) / "log" / name
    path.mkdir(parents=True, exist_ok=True)
    return path


def abort_hung(popen: subprocess.Popen) -> None:
    """A process still running after SIGINT: SIGABRT (with PYTHONFAULTHANDLER a hung Python
    process writes every thread's stack to its stderr), then SIGKILL if that does not end it
    within 5 s. Also the test harness's (test/launch_harness.py)."""
    popen.send_signal(signal.SIGABRT)
    try:
        popen.wait(5)
    except subprocess.TimeoutExpired:
        popen.kill()
        popen.wait(5)


class NodeProcesses:
    """``with NodeProcesses([(package, executable, [ros args...]), ...], logdir) as nodes:``
    (or ``start()`` ... ``stop()``)."""

    def __init__(self, specs, logdir: pathlib.Path):
        self.specs, self.logdir = specs, logdir
        self.procs: list = []
        self.codes: list[tuple[str, object]] = []

    def __enter__(self) -> "NodeProcesses":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def start(self, only=None) -> "NodeProcesses":
        """Start the nodes not started yet (``only``: just those executables)."""
        started = {name for name, _, _ in self.procs}
        for pkg, exe, params in self.specs:
            if exe in started or (only is not None and exe not in only):
                continue
            out = open(self.logdir / f"{exe}.log", "w")
            self.procs.append((exe, subprocess.Popen([str(resolve_executable(pkg, exe)), "--ros-args", *params],
                                                     stdout=out, stderr=subprocess.STDOUT), out))
        return self

    def exited(self) -> bool:
        """Has any of them exited already?"""
        return any(p.poll() is not None for _, p, _ in self.procs)

    def stop(self) -> None:
        """SIGINT to each, then wait (after 15 s SIGABRT: the stacks go to the log; then kill); the
        exit codes go to ``codes``."""
        for _, p, _ in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for name, p, out in self.procs:
            try:
                self.codes.append((name, p.wait(15)))
            except subprocess.TimeoutExpired:
                abort_hung(p)
                self.codes.append((name, f"killed (hung after SIGINT; stacks in {out.name})"))
            out.close()

    def cpu_seconds(self, exe: str) -> float:
        """CPU time (user + system, s) the running node ``exe`` has used so far, from
        /proc/<pid>/stat (Linux); NaN where that cannot be read."""
        for name, p, _ in self.procs:
            if name == exe:
                try:
                    fields = pathlib.Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
                    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime, stime
                except (OSError, ValueError, IndexError):
                    return math.nan
        return math.nan

    def clean(self) -> bool:
        return all(c == 0 for _, c in self.codes)

    def failure_logs(self, lines: int = 60) -> str:
        """The last ``lines`` of the log of each node that did not exit with 0 (a hung one's
        stacks are there)."""
        parts = []
        for name, code in self.codes:
            if code != 0:
                text = (self.logdir / f"{name}.log").read_text(errors="replace").splitlines()[-lines:]
                parts.append(f"--- {name} ({code}): last {len(text)} lines of {self.logdir / name}.log\n"
                             + "\n".join(text))
        return "\n".join(parts)

    def summary(self) -> str:
        return ", ".join(f"{n} {c}" for n, c in self.codes)
