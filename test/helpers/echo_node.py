"""Test helper: subscribes airdata_msgs/AirData on `ping`, republishes it on `pong` with
airspeed + 1 m/s, so a round trip proves the message crossed a process boundary both ways."""
import signal
import threading

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from airdata_msgs.msg import AirData


class EchoNode(Node):
    def __init__(self) -> None:
        super().__init__("echo_node")
        self._pub = self.create_publisher(AirData, "pong", 10)
        self.create_subscription(AirData, "ping", self._on_ping, 10)
        self.get_logger().info("echo_node ready")

    def _on_ping(self, msg: AirData) -> None:
        msg.airspeed += 1.0
        self._pub.publish(msg)


def main() -> None:
    # SIGINT sets a flag and raises nothing. rclpy's own handler, which chains to this one, shuts
    # the context down. Python's default would raise KeyboardInterrupt at whatever bytecode runs,
    # e.g. inside a Future.__del__, where Python prints "Exception ignored ... KeyboardInterrupt"
    # on stderr and swallows it (seen once in CI, 2026-12-17).
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda _signum, _frame: stop.set())
    rclpy.init()
    node = EchoNode()
    try:
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while rclpy.ok() and not stop.is_set():  # bounded waits: SIGINT shuts the context down even
            executor.spin_once(timeout_sec=0.5)  # when rclpy misses waking the wait set (CI, 2026-12-13)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():  # after SIGINT the context is shut down: "context is not valid" is a normal stop
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
