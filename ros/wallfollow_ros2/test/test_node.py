"""The ROS 2 node with a fake rclpy (test/fake): typed parameters, sensor-data QoS, a command per
scan, the stale-scan stop, and a clean shutdown. Run by tests/ros2_test.sh with test/fake and the
wallfollow package on PYTHONPATH."""

import math

import numpy as np
import pytest
import rclpy

from sensor_msgs.msg import LaserScan
from wallfollow_ros2 import node as ros2_node


def wall_right(d=0.75, n=360):
    s = np.sin(np.arange(n) * math.pi / 180)
    r = np.full(n, np.inf)
    r[s < -1e-6] = -d / s[s < -1e-6]
    r[r > 10] = np.inf
    return r


def scan(r):
    return LaserScan(ranges=[float(v) for v in r], angle_min=float(np.float32(0.0)),
                     angle_increment=float(np.float32(math.pi / 180)), range_min=float(np.float32(0.2)))


@pytest.fixture
def table(tmp_path):
    q = np.zeros((81, 9))
    q[:, 7] = 1.0  # (0.8, 0) everywhere
    path = tmp_path / "qtable.npy"
    np.save(path, q)
    rclpy.reset()
    rclpy.init()
    yield str(path)
    rclpy.reset()


def published():
    return [(e[1], e[2].linear.x, e[2].angular.z) for e in rclpy.EVENTS if e[0] == "publish"]


def test_integers_for_float_parameters_are_accepted(table):
    rclpy.OVERRIDES.update(qtable=table, speed_scale=1, safety_stop=0, control_period=1, scan_timeout=2)
    n = ros2_node.WallFollowNode()
    assert n.params.speed_scale == 1.0 and isinstance(n.params.speed_scale, float)
    assert n.params.control_period == 1.0 and n.params.scan_timeout == 2.0
    rclpy.OVERRIDES.update(speed_scale="fast")
    with pytest.raises(ValueError, match="speed_scale: expected a number"):
        ros2_node.WallFollowNode()


def test_safety_stop_and_control_period_come_from_the_policy_unless_given(table):
    rclpy.OVERRIDES.update(qtable=table)
    n = ros2_node.WallFollowNode()  # a bare table: the report's robot
    assert n.params.safety_stop == 0.3 and n.params.control_period == 0.1
    (period, _), = n.timers
    assert period == 0.1
    rclpy.OVERRIDES.update(safety_stop="", control_period="")  # empty, as from a launch file
    assert ros2_node.WallFollowNode().params.safety_stop == 0.3
    rclpy.OVERRIDES.update(safety_stop=0.2, control_period=0.05)
    n = ros2_node.WallFollowNode()
    assert n.params.safety_stop == 0.2 and n.params.control_period == 0.05


def test_scans_are_subscribed_best_effort_and_answered_at_once(table):
    rclpy.OVERRIDES.update(qtable=table, speed_scale=0.5)
    n = ros2_node.WallFollowNode()
    (_, topic, callback, qos), = n.subscriptions
    assert topic == "scan" and qos.reliability == "best_effort"
    n.clock.t = 5.0
    callback(scan(wall_right()))
    assert published() == [("cmd_vel", 0.4, 0.0)]
    callback(scan(np.full(360, np.nan)))  # cannot be trusted: stop
    assert published()[-1] == ("cmd_vel", 0.0, 0.0)
    assert any("cannot be trusted" in w for w in n.logger.warnings)
    ahead = wall_right()
    ahead[0] = 0.25  # straight ahead, nearer than the Triton's safety_stop 0.3 m
    callback(scan(ahead))
    assert published()[-1] == ("cmd_vel", 0.0, 0.0)
    assert any("nearer than safety_stop 0.300 m" in w for w in n.logger.warnings)


def test_a_stale_scan_stops_the_robot(table):
    rclpy.OVERRIDES.update(qtable=table)
    n = ros2_node.WallFollowNode()
    (period, tick), = n.timers
    tick()
    assert published() == []  # no scan yet: nothing to command
    n.clock.t = 1.0
    n.on_scan(scan(wall_right()))
    n.clock.t = 1.1
    tick()
    assert len(published()) == 1  # fresh and just answered: no republish
    n.clock.t = 1.3
    tick()
    assert published()[-1] == ("cmd_vel", 0.8, 0.0)  # slower scans: the base kept fed
    n.clock.t = 3.0
    tick()
    assert published()[-1] == ("cmd_vel", 0.0, 0.0)


def test_ctrl_c_stops_the_robot_before_rclpy_shuts_down(table, monkeypatch):
    rclpy.OVERRIDES.update(qtable=table)

    def spin(node):
        node.on_scan(scan(wall_right()))
        raise KeyboardInterrupt

    rclpy.SPIN = spin
    monkeypatch.setattr(rclpy, "init", lambda **kw: (rclpy.INIT_KWARGS.update(kw), setattr(rclpy, "_ok", True)))
    ros2_node.main()
    kinds = [e[0] for e in rclpy.EVENTS]
    assert kinds[-1] == "shutdown" and kinds.count("shutdown") == 1
    assert published()[-1] == ("cmd_vel", 0.0, 0.0)  # the zero Twist went out before shutdown
    assert rclpy.INIT_KWARGS.get("signal_handler_options").name == "NO"


def test_an_external_shutdown_publishes_nothing_after_it(table):
    rclpy.OVERRIDES.update(qtable=table)

    class ExternalShutdownException(Exception):
        pass

    def spin(node):
        rclpy.shutdown()  # e.g. rclpy's own signal handler, or `ros2 lifecycle`
        raise ExternalShutdownException

    rclpy.SPIN = spin
    ros2_node.main()  # the fake raises on a publish after shutdown
    assert [e[0] for e in rclpy.EVENTS] == ["shutdown"]
