#!/usr/bin/env bash
# ROS 1 for real: a rosmaster on a free loopback port, then for each shipped course roslaunch
# wallfollow_ros1 sim.launch (the simulator node, lock-step on sim time, and the table node). Checks
# that the robot reaches the goal with 0 collisions and that the node's commands for the float32
# LaserScans it received equal wallfollow-eval --log's, step for step. Prints each course's real-time
# factor. Skipped (77) only when ROS 1 or the bindings are missing.
# Usage: ros1_test.sh BIN_DIR SOURCE_DIR [PART]; PART "report" (default): the launch file's
# defaults, the six courses of the report's robot and a course node written for Gazebo;
# "turtlebot3": a TurtleBot3 Burger policy in maps/turtlebot3_world.yaml (ctest ros1.turtlebot3).
set -euo pipefail
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd) part=${3:-report}
py=/usr/bin/python3
for tool in /usr/bin/rosmaster /usr/bin/roslaunch; do
  [ -x "$tool" ] || { echo "SKIP: $tool missing (scripts/deps.sh WALLFOLLOW_ROS_PACKAGES)"; exit 77; }
done
"$py" -c "import rospy, sensor_msgs.msg, nav_msgs.msg, tf2_msgs.msg, std_srvs.srv, genpy" 2>/dev/null ||
  { echo "SKIP: the ROS 1 Python packages are missing"; exit 77; }
compgen -G "$bin/python/wallfollow/_core*.so" >/dev/null || { echo "SKIP: bindings not built"; exit 77; }

tmp=$(mktemp -d)
master= launch=
cleanup() {
  if [ -n "$launch" ]; then kill -INT "$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true; fi
  if [ -n "$master" ]; then kill "$master" 2>/dev/null || true; wait "$master" 2>/dev/null || true; fi
  if [ -n "${WALLFOLLOW_KEEP:-}" ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
"$src/ros/gazebo_msgs/generate_py.sh" "$tmp/py"

port=$("$py" -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$tmp/ros_home
export ROS_PACKAGE_PATH=$src/ros PYTHONPATH=$bin/python:$tmp/py PATH=/usr/bin:$PATH
rosmaster --core -p "$port" >"$tmp/master.log" 2>&1 &
master=$!
for _ in $(seq 100); do
  "$py" -c "import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)" && break
  sleep 0.1
done

fail=0
# course NAME TABLE_DIR [sim.launch args]: the table node drives the sim on maps/NAME.yaml; its
# commands must be wallfollow-eval's for the same table and settings.
course() {
  local name=$1 table=$2 map=$src/maps/$1.yaml
  "$bin/wallfollow-eval" --qtable "$table/qtable.npy" --config "$table/config.yaml" \
    --map "$map" --log "$tmp/$name.csv" >/dev/null
  if ! timeout 120 roslaunch wallfollow_ros1 sim.launch map:="$map" qtable:="$table/qtable.npy" \
      real_time_factor:=0 lockstep:=true lockstep_timeout:=5 quit_when_done:=true max_sim_time:=140 \
      result_file:="$tmp/$name.json" "${@:3}" >"$tmp/$name.launch.log" 2>&1; then
    echo "FAIL $name: roslaunch failed"; tail -30 "$tmp/$name.launch.log"; fail=1; return
  fi
  "$py" - "$tmp/$name.json" "$tmp/$name.csv" "$name" <<'EOF' || { tail -30 "$tmp/$name.launch.log"; fail=1; }
import csv, json, sys
result = json.load(open(sys.argv[1]))
rows = [r for r in csv.DictReader(open(sys.argv[2])) if int(r["step"]) > 0]
expected = [(float(r["v"]), float(r["w"])) for r in rows]
got = [tuple(c) for c in result["commands"]]
differ = [k + 1 for k, (a, b) in enumerate(zip(got, expected)) if a != b]
ok = result["reached_goal"] and result["collisions"] == 0 and got == expected
print(f"{'PASS' if ok else 'FAIL'} {sys.argv[3]}: {result['end']} at {result['sim_time_s']:.1f} s sim, "
      f"{result['collisions']} collisions, {len(got)} commands ({len(expected)} in the eval log, "
      f"{len(differ)} differ{', first at step %d' % differ[0] if differ else ''}), "
      f"real-time factor {result['real_time_factor']:.1f}"
      f"{'; steps not answered by exactly one command: %s' % result['lockstep_odd_steps'][:5] if result['lockstep_odd_steps'] else ''}")
if differ:
    k = differ[0] - 1
    print("  applied:", got[max(0, k - 2):k + 4], "\n  eval log:", expected[max(0, k - 2):k + 4])
sys.exit(0 if ok else 1)
EOF
}
if [ "$part" = turtlebot3 ]; then
  # A TurtleBot3 Burger in its world: 0.12 m collision distance, and so the node's safety stop.
  "$bin/wallfollow-train" --robot turtlebot3_burger --seed 1 --out "$tmp/tb3" --no-figures --quiet >/dev/null
  course turtlebot3_world "$tmp/tb3" preset:=default robot:=turtlebot3_burger
  exit $fail
fi
# The launch file leaves safety_stop and control_period to the policy unless they are given.
params=$(roslaunch --dump-params wallfollow_ros1 wallfollow.launch qtable:=/q.npy)
given=$(roslaunch --dump-params wallfollow_ros1 wallfollow.launch qtable:=/q.npy safety_stop:=0.4)
if grep -q "safety_stop\|control_period" <<<"$params" || ! grep -q "safety_stop: 0.4" <<<"$given"; then
  echo "FAIL wallfollow.launch: safety_stop or control_period set by default, or not passed when given:"
  echo "$params"; echo "$given"; fail=1
else
  echo "PASS wallfollow.launch leaves safety_stop and control_period to the policy"
fi
# A command-line parameter that is not YAML ends the node at start-up in one line, exit 2 (it was
# rospy's traceback, exit 1).
rc=0
timeout 30 "$py" "$src/ros/wallfollow_ros1/scripts/wallfollow_node" __name:=badparam "_speed_scale:={a:" \
  >"$tmp/badparam.out" 2>"$tmp/badparam.err" || rc=$?
if [ "$rc" -ne 2 ] || grep -q Traceback "$tmp/badparam.err" || ! grep -q "^wallfollow: invalid command-line parameters" "$tmp/badparam.err"; then
  echo "FAIL a malformed parameter: exit $rc: $(cat "$tmp/badparam.err")"; fail=1
else
  echo "PASS a malformed parameter is one line, exit 2"
fi
# The six courses of the report's robot.
"$bin/wallfollow-train" --preset report --seed 3 --out "$tmp/table" --no-figures --quiet >/dev/null
# /use_sim_time that is not true or false (a text "off" from rosparam or a launch file, which
# rospy takes as true) ends the node at start-up in one line naming it, exit 2.
rosparam set /use_sim_time "'off'"
rc=0
timeout 30 "$py" "$src/ros/wallfollow_ros1/scripts/wallfollow_node" __name:=badclock \
  "_qtable:=$tmp/table/qtable.npy" >"$tmp/badclock.out" 2>"$tmp/badclock.err" || rc=$?
rosparam delete /use_sim_time
if [ "$rc" -ne 2 ] || grep -q Traceback "$tmp/badclock.err" || ! grep -q "/use_sim_time: expected true or false" "$tmp/badclock.err"; then
  echo "FAIL /use_sim_time 'off': exit $rc: $(cat "$tmp/badclock.err")"; fail=1
else
  echo "PASS /use_sim_time 'off' is one line naming it, exit 2"
fi
for name in i_turn inside_corner largemaze outside_corner straight u_turn; do
  course "$name" "$tmp/table"
done
# A course node written for Gazebo, unchanged: gazebo_msgs services, Pose2D commands, rospy.Rate on
# sim time, resets (the sim paced at real time, as such nodes expect).
roslaunch wallfollow_ros1 sim.launch map:="$src/maps/largemaze.yaml" >"$tmp/gazebo.launch.log" 2>&1 &
launch=$!
for _ in $(seq 100); do  # started once Gazebo (here: the sim) is up, on sim time
  "$py" -c "import rosgraph, sys; m = rosgraph.Master('/t'); sys.exit(0 if m.hasParam('/use_sim_time') and m.getParam('/use_sim_time') else 1)" 2>/dev/null && break
  sleep 0.1
done
if timeout 60 "$py" "$src/tests/ros/gazebo_course_node.py" >"$tmp/course_node.log" 2>&1; then
  echo "PASS a course node written for Gazebo: $(grep -c 'course node: ok' "$tmp/course_node.log") checks"
else
  echo "FAIL a course node written for Gazebo:"; cat "$tmp/course_node.log"; tail -20 "$tmp/gazebo.launch.log"; fail=1
fi
kill -INT "$launch" 2>/dev/null || true
wait "$launch" 2>/dev/null || true
launch=
exit $fail
