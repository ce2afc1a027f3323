"""Integration-test harness shaped like launch_testing, on plain pytest.

launch_testing (and ``ros2 launch``) is not installable from PyPI, so integration tests
follow its shape with these pieces instead:

1. **Launch**: :class:`Launcher` starts executables as processes, resolved through the
   ament index exactly as ``ros2 run <pkg> <exe>`` resolves them (or any command line),
   each with the test's own ``ROS_DOMAIN_ID`` and ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.
2. **Wait until ready**: :class:`RosTestEnv` holds an rclpy node in the test process, on the
   same domain, with ``wait_for_publisher``, ``wait_for_messages`` and ``spin_until``;
   :meth:`ManagedProcess.wait_for_output` waits for a line on a process's output. Each
   wait has a timeout and fails the test loudly, naming what it waited for.
3. **Active tests** run while the processes run.
4. **Post-shutdown checks**: :meth:`Launcher.shutdown` sends SIGINT (as Ctrl-C or
   ``ros2 launch`` does), waits, and :meth:`ManagedProcess.assert_clean_exit` checks the
   exit code is 0, no kill was needed and stderr holds no Python traceback. The ``launch``
   fixture runs these checks for every process still expected to be clean at teardown.

No ROS imports at module level: pytest can collect this file in any environment.
"""
from __future__ import annotations

import itertools
import os
import pathlib
import re
import signal
import subprocess
import time
from typing import Callable

from cmd_run import resolve_executable  # tools/: the resolution `./airdata run` uses, as ros2 run
from ros_processes import abort_hung  # tools/: SIGABRT (the stacks), then SIGKILL

ROOT = pathlib.Path(__file__).resolve().parent.parent
_domain_counter = itertools.count()


def next_domain_id() -> int:
    """A ROS_DOMAIN_ID for one test: distinct within a run, spread across runs by PID.

    Domain ids 1..100 (0 is everybody's default, and Fast DDS's port formula caps ids at 232).
    """
    return 1 + (os.getpid() * 7 + next(_domain_counter)) % 100


def ros_environment(domain_id: int) -> dict[str, str]:
    """The environment for a process of one test: this one's, confined to localhost."""
    env = dict(os.environ)
    env.update(
        ROS_DOMAIN_ID=str(domain_id),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        PYTHONUNBUFFERED="1",
        PYTHONFAULTHANDLER="1",  # a hang killed at shutdown leaves its threads' stacks (shutdown)
        RCUTILS_COLORIZED_OUTPUT="0",
    )
    return env


class WaitTimeout(AssertionError):
    """A wait-until-ready helper ran out of time."""


class ManagedProcess:
    """One started process; its stdout and stderr go to files (no pipe can fill up)."""

    def __init__(self, cmd: list[str], name: str, env: dict[str, str], logdir: pathlib.Path):
        self.cmd = [str(c) for c in cmd]
        self.name = name
        self.expect_clean = True
        self.killed = False
        self.stdout_path = logdir / f"{name}.stdout"
        self.stderr_path = logdir / f"{name}.stderr"
        self._out = open(self.stdout_path, "wb")
        self._err = open(self.stderr_path, "wb")
        self.popen = subprocess.Popen(
            self.cmd, env=env, stdout=self._out, stderr=self._err, stdin=subprocess.DEVNULL
        )

    @property
    def returncode(self) -> int | None:
        return self.popen.poll()

    def is_running(self) -> bool:
        return self.popen.poll() is None

    def stdout(self) -> str:
        return self.stdout_path.read_text(errors="replace")

    def stderr(self) -> str:
        return self.stderr_path.read_text(errors="replace")

    def output(self) -> str:
        return self.stdout() + self.stderr()

    def wait_for_output(self, pattern: str, timeout: float = 20.0) -> re.Match:
        """Wait until stdout or stderr holds a line matching ``pattern`` (a regex)."""
        regex = re.compile(pattern, re.MULTILINE)
        deadline = time.monotonic() + timeout
        while True:
            match = regex.search(self.output())
            if match:
                return match
            if not self.is_running():
                raise WaitTimeout(
                    f"{self.name} exited (code {self.returncode}) before printing /{pattern}/:\n"
                    f"{self._tail()}"
                )
            if time.monotonic() > deadline:
                raise WaitTimeout(f"{self.name} printed no /{pattern}/ within {timeout} s:\n{self._tail()}")
            time.sleep(0.05)

    def wait_for_exit(self, timeout: float = 20.0) -> int:
        try:
            return self.popen.wait(timeout)
        except subprocess.TimeoutExpired:
            raise WaitTimeout(f"{self.name} still running after {timeout} s") from None

    def shutdown(self, sig: int = signal.SIGINT, timeout: float = 15.0) -> int:
        """Send ``sig`` if still running, wait up to ``timeout`` s, kill if it hangs."""
        if self.is_running():
            self.popen.send_signal(sig)
            try:
                self.popen.wait(timeout)
            except subprocess.TimeoutExpired:
                self.killed = True
                abort_hung(self.popen)  # its stacks (PYTHONFAULTHANDLER, ros_environment) are in the failure
        self._out.close()
        self._err.close()
        return self.popen.returncode

    def clean_exit_problems(self) -> list[str]:
        """What the post-shutdown check finds wrong (empty when the exit was clean)."""
        problems = []
        if self.is_running():
            problems.append("still running")
        if self.killed:
            problems.append("did not exit on SIGINT and had to be killed")
        if self.returncode not in (None, 0):
            problems.append(f"exit code {self.returncode}")
        if "Traceback (most recent call last)" in self.stderr():
            problems.append("a Python traceback on stderr")
        return problems

    def assert_clean_exit(self) -> None:
        problems = self.clean_exit_problems()
        if problems:
            raise AssertionError(f"{self.name} ({' '.join(self.cmd)}): {'; '.join(problems)}\n{self._tail()}")

    def _tail(self, lines: int = 60) -> str:
        text = self.output().splitlines()[-lines:]
        return "\n".join(f"  | {line}" for line in text)


class Launcher:
    """Starts the processes of one test and shuts them down (SIGINT) at its end."""

    def __init__(self, domain_id: int, logdir: pathlib.Path):
        self.domain_id = domain_id
        self.env = ros_environment(domain_id)
        self.logdir = logdir
        self.processes: list[ManagedProcess] = []

    def start(self, cmd: list[str], name: str | None = None) -> ManagedProcess:
        name = name or pathlib.Path(str(cmd[0])).name
        name = f"{len(self.processes):02d}-{name}"
        proc = ManagedProcess(cmd, name, self.env, self.logdir)
        self.processes.append(proc)
        return proc

    def run(self, package: str, executable: str, *args: str, name: str | None = None) -> ManagedProcess:
        """Start ``executable`` of ``package`` exactly as ``ros2 run`` would, with ``args``."""
        return self.start([str(resolve_executable(package, executable)), *args], name or executable)

    def shutdown(self) -> None:
        for proc in reversed(self.processes):
            proc.shutdown()

    def post_shutdown_checks(self) -> None:
        problems = [
            f"{p.name}: {'; '.join(p.clean_exit_problems())}\n{p._tail()}"
            for p in self.processes
            if p.expect_clean and p.clean_exit_problems()
        ]
        if problems:
            raise AssertionError("post-shutdown checks failed:\n" + "\n".join(problems))


class RosTestEnv:
    """An rclpy context and node in the test process, on the test's ROS domain."""

    def __init__(self, domain_id: int):
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self.domain_id = domain_id
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(f"test_probe_{os.getpid()}", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()

    def spin_until(self, predicate: Callable[[], bool], timeout: float, what: str) -> None:
        """Spin the test node until ``predicate()`` holds; fail naming ``what`` on timeout."""
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                raise WaitTimeout(f"timed out after {timeout} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def wait_for_publisher(self, topic: str, timeout: float = 20.0) -> None:
        self.spin_until(lambda: self.node.count_publishers(topic) > 0, timeout, f"a publisher on {topic}")

    def wait_for_subscriber(self, topic: str, timeout: float = 20.0) -> None:
        self.spin_until(lambda: self.node.count_subscribers(topic) > 0, timeout, f"a subscriber on {topic}")

    def subscribe(self, topic: str, msg_type, qos=10) -> list:
        """Subscribe and return the (growing) list the messages are appended to."""
        received: list = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def wait_for_messages(self, topic: str, msg_type, count: int = 1, timeout: float = 20.0, qos=10) -> list:
        received = self.subscribe(topic, msg_type, qos)
        self.spin_until(lambda: len(received) >= count, timeout, f"{count} message(s) on {topic}")
        return received

    def wait_for_node(self, name: str, timeout: float = 20.0) -> None:
        """Wait until a node of this name is in the ROS graph (discovery can lag its data)."""
        self.spin_until(lambda: name in self.node_names(), timeout, f"node {name} in the graph")

    def node_names(self) -> list[str]:
        return [name for name, _ns in self.node.get_node_names_and_namespaces()]
