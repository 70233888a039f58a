"""ros2 launch wallfollow_ros2 wallfollow.launch.py qtable:=/path/to/qtable.npy

safety_stop and control_period, left empty, are not passed: the node takes them from the policy.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

ARGS = [("qtable", None), ("scan_topic", "scan"), ("cmd_vel_topic", "cmd_vel"),
        ("speed_scale", "1.0"), ("safety_stop", ""), ("safety_half_angle", "30.0"),
        ("fallback", "nearest"), ("control_period", ""), ("min_valid_fraction", "0.5"),
        ("scan_timeout", "0.0")]


def _node(context):
    # An empty argument is left out, so that the node's default (the policy's value) holds.
    given = {n: LaunchConfiguration(n).perform(context) for n, _ in ARGS}
    return [Node(package="wallfollow_ros2", executable="wallfollow_node", name="wallfollow",
                 output="screen", parameters=[{n: LaunchConfiguration(n) for n, v in given.items() if v != ""}])]


def generate_launch_description():
    declared = [DeclareLaunchArgument(n) if d is None else DeclareLaunchArgument(n, default_value=d)
                for n, d in ARGS]
    return LaunchDescription(declared + [OpaqueFunction(function=_node)])
