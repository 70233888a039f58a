<!-- roslaunch wallfollow_ros1 sim.launch map:=/path/to/map.yaml [qtable:=/path/to/qtable.npy]
     The wallfollow simulator behind Gazebo's topics and services, on sim time (/clock); with a
     qtable, the table node drives it. See docs/ros.md. -->
<launch>
  <arg name="map"/>
  <arg name="task" default=""/>
  <arg name="preset" default="report"/>
  <arg name="settings" default=""/>
  <arg name="robot" default=""/>
  <arg name="model_name" default="triton_lidar"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="false"/>
  <arg name="lockstep_timeout" default="1.0"/>
  <arg name="max_sim_time" default="0"/>
  <arg name="quit_when_done" default="false"/>
  <arg name="result_file" default=""/>
  <arg name="pose2d_topic" default="/triton_lidar/vel_cmd"/>
  <arg name="pose2d_linear" default="y"/>
  <arg name="pose2d_angular" default="theta"/>
  <arg name="qtable" default=""/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="wallfollow_ros1" type="wallfollow_sim" name="wallfollow_sim" output="screen" required="true">
    <param name="map" type="str" value="$(arg map)"/>
    <param name="task" type="str" value="$(arg task)" if="$(eval arg('task') != '')"/>
    <param name="preset" type="str" value="$(arg preset)"/>
    <param name="settings" type="str" value="$(arg settings)"/>
    <param name="robot" type="str" value="$(arg robot)"/>
    <param name="model_name" type="str" value="$(arg model_name)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="max_sim_time" value="$(arg max_sim_time)"/>
    <param name="quit_when_done" value="$(arg quit_when_done)"/>
    <param name="result_file" type="str" value="$(arg result_file)"/>
    <param name="pose2d_topic" type="str" value="$(arg pose2d_topic)"/>
    <param name="pose2d_linear" type="str" value="$(arg pose2d_linear)"/>
    <param name="pose2d_angular" type="str" value="$(arg pose2d_angular)"/>
  </node>
  <include file="$(find wallfollow_ros1)/launch/wallfollow.launch" if="$(eval arg('qtable') != '')">
    <arg name="qtable" value="$(arg qtable)"/>
    <arg name="scan_topic" value="/scan"/>
    <arg name="cmd_vel_topic" value="/cmd_vel"/>
  </include>
</launch>
