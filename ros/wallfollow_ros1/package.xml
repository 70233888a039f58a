<?xml version="1.0"?>
<package format="2">
  <name>wallfollow_ros1</name>
  <version>0.2.0</version>
  <description>Drives a robot with a wallfollow Q-table from its LaserScan (ROS 1).</description>
  <maintainer email="wallfollow@example.org">wallfollow</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
</package>
