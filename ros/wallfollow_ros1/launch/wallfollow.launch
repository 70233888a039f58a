<!-- roslaunch wallfollow_ros1 wallfollow.launch qtable:=/path/to/qtable.npy
     safety_stop and control_period left empty come from the policy (policy.json). -->
<launch>
  <arg name="qtable"/>
  <arg name="scan_topic" default="scan"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="speed_scale" default="1.0"/>
  <arg name="safety_stop" default=""/>
  <arg name="safety_half_angle" default="30.0"/>
  <arg name="fallback" default="nearest"/>
  <arg name="control_period" default=""/>
  <arg name="min_valid_fraction" default="0.5"/>
  <arg name="scan_timeout" default="0.0"/>
  <node pkg="wallfollow_ros1" type="wallfollow_node" name="wallfollow" output="screen" required="true">
    <param name="qtable" value="$(arg qtable)"/>
    <param name="scan_topic" value="$(arg scan_topic)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <param name="speed_scale" value="$(arg speed_scale)"/>
    <param name="safety_stop" value="$(arg safety_stop)" if="$(eval arg('safety_stop') != '')"/>
    <param name="safety_half_angle" value="$(arg safety_half_angle)"/>
    <param name="fallback" value="$(arg fallback)"/>
    <param name="control_period" value="$(arg control_period)" if="$(eval arg('control_period') != '')"/>
    <param name="min_valid_fraction" value="$(arg min_valid_fraction)"/>
    <param name="scan_timeout" value="$(arg scan_timeout)"/>
  </node>
</launch>
