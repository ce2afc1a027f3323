"""sim_node: the ROS 2 face of the simulator.

Placeholder until the simulator issue: it starts, reports that no simulation runs yet
on its EstimatorStatus topic once a second, and shuts down cleanly on SIGINT.
"""
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from airdata_msgs.msg import EstimatorStatus


class SimNode(Node):
    def __init__(self) -> None:
        super().__init__("sim_node")
        self.declare_parameter("status_period", 1.0)
        self._pub = self.create_publisher(EstimatorStatus, "uav_sim/status", 10)
        period = self.get_parameter("status_period").value
        self._timer = self.create_timer(period, self._publish_status)
        self.get_logger().info("sim_node started (placeholder: no simulation runs yet)")

    def _publish_status(self) -> None:
        msg = EstimatorStatus()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.estimator = "none"
        msg.solver = "none"
        msg.status_text = "placeholder"
        self._pub.publish(msg)


def main(args=None) -> None:
    rclpy.init(args=args)
    node = SimNode()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
