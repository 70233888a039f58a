"""ROS 2 node: a learned wallfollow table drives the robot from its LaserScan.

Subscribes to `scan` (sensor_msgs/LaserScan, sensor-data QoS: best effort, as LiDAR drivers
publish) and publishes the command for each scan on `cmd_vel` (geometry_msgs/Twist) as it arrives;
a timer every `control_period` republishes it when scans come slower than that, and publishes a
stop when the scan is stale or cannot be trusted. All the logic is
wallfollow.robot.TableController (tested without ROS); this file only declares typed parameters,
subscribes, publishes, and stops the robot before rclpy shuts down.
"""
import sys

import rclpy
from geometry_msgs.msg import Twist
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import LaserScan

from wallfollow.robot import ControllerParams, ScanWatchdog, TableController

_FLOATS = ("speed_scale", "safety_stop", "safety_half_angle", "control_period", "min_valid_fraction",
           "scan_timeout")
_STRINGS = ("qtable", "fallback", "scan_topic", "cmd_vel_topic")
# Unset (or empty) by default: the policy's collision distance and control period.
_FROM_POLICY = ("safety_stop", "control_period")


class WallFollowNode(Node):
    def __init__(self):
        super().__init__("wallfollow")
        d = ControllerParams()
        defaults = {name: getattr(d, name) for name in _FLOATS + ("qtable", "fallback")}
        defaults.update(scan_topic="scan", cmd_vel_topic="cmd_vel")
        values = {}
        for name, default in defaults.items():
            # Dynamic typing: a launch file's `speed_scale: 1` (an integer) is a valid float.
            self.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
            values[name] = self._typed(name, self.get_parameter(name).value)
        self.controller = TableController(ControllerParams(**{k: v for k, v in values.items() if hasattr(d, k)}))
        self.params = self.controller.params  # unset ones resolved from the policy
        self.get_logger().info(f"{self.controller.policy.source or self.params.qtable} (robot "
                               f"{self.controller.policy.robot}): safety_stop {self.params.safety_stop:.3f} m, "
                               f"control_period {self.params.control_period:.3f} s")
        warning = self.controller.startup_warning()
        if warning:
            self.get_logger().warn(warning)
        # On sim time the scans' stamps are the simulator's clock, ahead of ours when /clock lags.
        self.watchdog = ScanWatchdog(self.params.control_period, self.params.scan_timeout,
                                     same_clock=self._use_sim_time())
        self.cmd, self.published = (0.0, 0.0), None
        self.pub = self.create_publisher(Twist, values["cmd_vel_topic"], 10)
        self.sub = self.create_subscription(LaserScan, values["scan_topic"], self.on_scan,
                                            qos_profile_sensor_data)
        self.timer = self.create_timer(self.params.control_period, self.tick)

    def _use_sim_time(self):
        try:
            return bool(self.get_parameter("use_sim_time").value)
        except Exception:  # noqa: BLE001 -- not declared (older rclpy): wall time
            return False

    def _typed(self, name, value):
        if name in _FROM_POLICY and (value is None or value == ""):
            return None
        if name in _FLOATS:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"parameter {name}: expected a number, got {value!r}")
            return float(value)
        if not isinstance(value, str):
            raise ValueError(f"parameter {name}: expected a string, got {value!r}")
        return value

    def now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def send(self, cmd, at=None):
        t = Twist()
        t.linear.x, t.angular.z = cmd
        self.pub.publish(t)
        self.published = self.now() if at is None else at

    def on_scan(self, msg):
        self.cmd = self.controller.command(msg)
        dated = self.watchdog.on_scan(self.now(), msg)
        reason = self.controller.stop_reason
        if reason == "obstacle ahead":
            # The safety stop, said so (a robot standing still for no visible reason).
            self.get_logger().info(
                f"stopping, a return within {self.params.safety_half_angle:.0f} degrees ahead is "
                f"nearer than safety_stop {self.params.safety_stop:.3f} m", throttle_duration_sec=2.0)
        elif reason is not None:
            self.get_logger().warn("stopping, the scan cannot be trusted: " + reason,
                                   throttle_duration_sec=2.0)
        self.send(self.cmd, dated)

    def tick(self):
        if self.watchdog.stamp is None:
            return  # no scan yet: nothing to command
        now = self.now()
        if not self.watchdog.fresh(now):
            self.get_logger().warn(f"no scan for {self.watchdog.timeout():.2f} s, stopping",
                                   throttle_duration_sec=2.0)
            self.cmd = (0.0, 0.0)
            self.send(self.cmd)
        elif self.published is None or now - self.published > 1.5 * self.params.control_period:
            self.send(self.cmd)  # scans slower than the control period: keep the base fed

    def stop(self):
        """A zero Twist, while the context is still valid (never after rclpy shut down)."""
        if rclpy.ok():
            self.pub.publish(Twist())


def _init():
    """rclpy.init without rclpy's SIGINT handler where rclpy has that option (Humble and later), so
    that Ctrl-C reaches us as KeyboardInterrupt before the context is shut down."""
    try:
        from rclpy.signals import SignalHandlerOptions
    except ImportError:
        rclpy.init()
        return
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)


def main(args=None):
    _init()
    node = None
    code = 0
    try:
        node = WallFollowNode()
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    except (ValueError, OSError) as e:
        # A bad parameter or table: one line naming it, exit 2 (bad input), no traceback.
        print(f"wallfollow_node: {e}", file=sys.stderr)
        code = 2
    except Exception as e:  # noqa: BLE001 -- ExternalShutdownException and friends
        if type(e).__name__ != "ExternalShutdownException":
            raise
    finally:
        if node is not None:
            node.stop()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    if code:
        sys.exit(code)


if __name__ == "__main__":
    main()
