"""Fixtures of the workspace's integration tests (see launch_harness.py for the shape)."""
from __future__ import annotations

import os

import pytest

from launch_harness import Launcher, RosTestEnv, next_domain_id

# Every test's DDS traffic stays on this machine.
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture
def domain_id() -> int:
    """This test's own ROS_DOMAIN_ID."""
    return next_domain_id()


@pytest.fixture
def ros(domain_id):
    """An rclpy node in the test process on this test's domain, for the active tests."""
    env = RosTestEnv(domain_id)
    yield env
    env.close()


@pytest.fixture
def launch(domain_id, tmp_path):
    """Start processes as `ros2 run` would; at teardown SIGINT them and check a clean exit."""
    launcher = Launcher(domain_id, tmp_path)
    yield launcher
    launcher.shutdown()
    launcher.post_shutdown_checks()
