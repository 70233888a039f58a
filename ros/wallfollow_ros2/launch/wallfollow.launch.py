"""ros2 launch wallfollow_ros2 wallfollow.launch.py qtable:=/path/to/qtable.npy"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    args = [("qtable", None), ("scan_topic", "scan"), ("cmd_vel_topic", "cmd_vel"),
            ("speed_scale", "1.0"), ("safety_stop", "0.25"), ("safety_half_angle", "30.0"),
            ("fallback", "nearest"), ("control_period", "0.1"), ("min_valid_fraction", "0.5"),
            ("scan_timeout", "0.0")]
    declared = [DeclareLaunchArgument(n) if d is None else DeclareLaunchArgument(n, default_value=d)
                for n, d in args]
    node = Node(package="wallfollow_ros2", executable="wallfollow_node", name="wallfollow",
                output="screen", parameters=[{n: LaunchConfiguration(n) for n, _ in args}])
    return LaunchDescription(declared + [node])
