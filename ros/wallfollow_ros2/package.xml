<?xml version="1.0"?>
<package format="3">
  <name>wallfollow_ros2</name>
  <version>0.2.0</version>
  <description>Drives a robot with a wallfollow Q-table from its LaserScan (ROS 2).</description>
  <maintainer email="wallfollow@example.org">wallfollow</maintainer>
  <license>MIT</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
