<!-- roslaunch wallfollow_ros1 wallfollow.launch qtable:=/path/to/qtable.npy -->
<launch>
  <arg name="qtable"/>
  <arg name="scan_topic" default="scan"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="speed_scale" default="1.0"/>
  <arg name="safety_stop" default="0.25"/>
  <arg name="fallback" default="nearest"/>
  <node pkg="wallfollow_ros1" type="wallfollow_node" name="wallfollow" output="screen">
    <param name="qtable" value="$(arg qtable)"/>
    <param name="scan_topic" value="$(arg scan_topic)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <param name="speed_scale" value="$(arg speed_scale)"/>
    <param name="safety_stop" value="$(arg safety_stop)"/>
    <param name="fallback" value="$(arg fallback)"/>
    <param name="control_period" value="0.1"/>
  </node>
</launch>
