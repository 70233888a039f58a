#!/usr/bin/env python3
"""A course node as written for Gazebo and the Triton: places the robot with
/gazebo/set_model_state, drives it with geometry_msgs/Pose2D on /triton_lidar/vel_cmd (forward
speed in y, turn rate in theta) timed by rospy.Rate on sim time, reads it back with
/gazebo/get_model_state, resets with /gazebo/reset_world and /gazebo/reset_simulation, and
checks /scan. Exits 0 when wallfollow_sim behaved as Gazebo would (tests/ros1_test.sh)."""
import math
import sys

import rospy
from gazebo_msgs.msg import ModelState
from gazebo_msgs.srv import GetModelState, SetModelState
from geometry_msgs.msg import Pose2D
from sensor_msgs.msg import LaserScan
from std_msgs.msg import UInt32
from std_srvs.srv import Empty


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def check(ok, what):
    if not ok:
        rospy.logerr("course node: FAILED: " + what)
        sys.exit(1)
    rospy.loginfo("course node: ok: " + what)


def main():
    rospy.init_node("course_node")
    for name in ("/gazebo/get_model_state", "/gazebo/set_model_state", "/gazebo/reset_world",
                 "/gazebo/reset_simulation", "/gazebo/pause_physics", "/gazebo/unpause_physics"):
        rospy.wait_for_service(name, timeout=30)
    get = rospy.ServiceProxy("/gazebo/get_model_state", GetModelState)
    set_state = rospy.ServiceProxy("/gazebo/set_model_state", SetModelState)
    reset_world = rospy.ServiceProxy("/gazebo/reset_world", Empty)
    reset_sim = rospy.ServiceProxy("/gazebo/reset_simulation", Empty)
    pub = rospy.Publisher("/triton_lidar/vel_cmd", Pose2D, queue_size=1)
    scan = rospy.wait_for_message("/scan", LaserScan, timeout=30)
    check(len(scan.ranges) == 360 and scan.range_min > 0, "a 360-beam LaserScan on /scan")
    home = get("triton_lidar", "world")
    check(home.success, "get_model_state of triton_lidar")
    check(not get("no_such_model", "").success, "get_model_state of an unknown model fails")

    state = ModelState(model_name="triton_lidar")
    state.pose.position.x, state.pose.position.y = 3.0, -3.0
    state.pose.orientation.z, state.pose.orientation.w = math.sin(math.pi / 4), math.cos(math.pi / 4)
    check(set_state(state).success, "set_model_state")
    rospy.sleep(0.3)  # sim time: the new pose is applied at the next step
    p = get("triton_lidar", "world").pose
    check(abs(p.position.x - 3.0) < 1e-6 and abs(p.position.y + 3.0) < 1e-6 and abs(yaw_of(p.orientation) - math.pi / 2) < 1e-6,
          "the robot is where set_model_state put it")

    rate = rospy.Rate(10)  # sim time
    t0 = rospy.get_time()
    while rospy.get_time() - t0 < 1.0 - 1e-6:
        pub.publish(Pose2D(x=0.0, y=0.3, theta=0.0))
        rate.sleep()
    pub.publish(Pose2D())
    rospy.sleep(0.3)
    p = get("triton_lidar", "world").pose
    moved = p.position.y + 3.0
    check(0.2 < moved < 0.45 and abs(p.position.x - 3.0) < 1e-3, f"Pose2D y=0.3 for 1 s moved it {moved:.3f} m ahead")

    reset_world()
    rospy.sleep(0.3)
    p = get("triton_lidar", "world").pose
    check(math.hypot(p.position.x - home.pose.position.x, p.position.y - home.pose.position.y) < 1e-6,
          "reset_world puts it back at the start")
    collisions = rospy.wait_for_message("/wallfollow_sim/collisions", UInt32, timeout=10).data
    check(collisions == 0, "no collision so far")
    reset_sim()
    rospy.loginfo("course node: all checks passed")


if __name__ == "__main__":
    main()
