"""ROS 2 node: a learned wallfollow table drives the robot from its LaserScan.

Subscribes to `scan` (sensor_msgs/LaserScan), publishes `cmd_vel` (geometry_msgs/Twist) every
`control_period` seconds. All the logic is wallfollow.robot.TableController (tested without ROS).
"""
import rclpy
from geometry_msgs.msg import Twist
from rclpy.node import Node
from sensor_msgs.msg import LaserScan

from wallfollow.robot import ControllerParams, TableController


class WallFollowNode(Node):
    def __init__(self):
        super().__init__("wallfollow")
        d = ControllerParams()
        for name, default in (("qtable", d.qtable), ("speed_scale", d.speed_scale),
                              ("safety_stop", d.safety_stop), ("safety_half_angle", d.safety_half_angle),
                              ("fallback", d.fallback), ("control_period", d.control_period),
                              ("scan_topic", "scan"), ("cmd_vel_topic", "cmd_vel")):
            self.declare_parameter(name, default)
        p = lambda name: self.get_parameter(name).value  # noqa: E731
        self.params = ControllerParams(qtable=p("qtable"), speed_scale=float(p("speed_scale")),
                                       safety_stop=float(p("safety_stop")),
                                       safety_half_angle=float(p("safety_half_angle")),
                                       fallback=p("fallback"), control_period=float(p("control_period")))
        self.controller = TableController(self.params)
        warning = self.controller.startup_warning()
        if warning:
            self.get_logger().warn(warning)
        self.pub = self.create_publisher(Twist, p("cmd_vel_topic"), 1)
        self.create_subscription(LaserScan, p("scan_topic"), self.on_scan, 1)
        self.cmd, self.stamp = (0.0, 0.0), None
        self.create_timer(self.params.control_period, self.publish)

    def now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def on_scan(self, msg):
        self.cmd, self.stamp = self.controller.command(msg), self.now()

    def publish(self):
        t = Twist()
        # No scan for two periods: stop rather than drive blind.
        if self.stamp is not None and self.now() - self.stamp < 2 * self.params.control_period:
            t.linear.x, t.angular.z = self.cmd
        self.pub.publish(t)


def main():
    rclpy.init()
    node = WallFollowNode()
    try:
        rclpy.spin(node)
    finally:
        node.pub.publish(Twist())
        node.destroy_node()
        rclpy.shutdown()


if __name__ == "__main__":
    main()
