<?xml version="1.0"?>
<package format="2">
  <name>gazebo_msgs</name>
  <version>2.9.2</version>
  <description>The messages and services of Gazebo's ROS API that wallfollow_sim serves (ModelState,
    ModelStates, GetModelState, SetModelState), with Gazebo's definitions, so that course nodes
    written for Gazebo import them unchanged. Install the real gazebo_msgs instead where Gazebo is
    installed.</description>
  <maintainer email="wallfollow@example.org">wallfollow</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
