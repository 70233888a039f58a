#!/usr/bin/env bash
# The ROS 2 package without ROS 2 (Debian has none): colcon (colcon-common-extensions from PyPI, in
# a throw-away venv) builds ros/wallfollow_ros2 as the README says, the executable must land in
# lib/wallfollow_ros2 where `ros2 run` and launch files look (not bin/), the installed entry point
# runs (on a fake rclpy), and the node's logic is tested with the fake rclpy (test/fake).
# Skipped (77) when colcon cannot be installed or python3-pytest is missing.
# Usage: ros2_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
py=/usr/bin/python3
"$py" -c "import numpy, pytest" 2>/dev/null || { echo "SKIP: python3-numpy or python3-pytest missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! { "$py" -m venv "$tmp/venv" >/dev/null 2>&1 &&
       "$tmp/venv/bin/pip" install -q colcon-common-extensions >"$tmp/pip.log" 2>&1; }; then
  echo "SKIP: colcon-common-extensions could not be installed"; tail -3 "$tmp/pip.log" 2>/dev/null; exit 77
fi
pkg=$src/ros/wallfollow_ros2
cd "$tmp"
"$tmp/venv/bin/colcon" --log-base log build --base-paths "$pkg" --build-base build --install-base install \
  >colcon.log 2>&1 || { cat colcon.log; exit 1; }
inst=$tmp/install/wallfollow_ros2
exe=$inst/lib/wallfollow_ros2/wallfollow_node
[ -x "$exe" ] || { echo "FAIL: $exe missing; installed: $(cd "$inst" && find . -type f | head -20)"; exit 1; }
[ ! -e "$inst/bin/wallfollow_node" ] || { echo "FAIL: also in bin/"; exit 1; }
[ -f "$inst/share/wallfollow_ros2/launch/wallfollow.launch.py" ] || { echo "FAIL: launch file not installed"; exit 1; }
[ -f "$inst/share/ament_index/resource_index/packages/wallfollow_ros2" ] || { echo "FAIL: not in the ament index"; exit 1; }
echo "colcon: installed $exe"
# The installed entry point on the fake rclpy (Ctrl-C at once): starts, stops the robot, exits 0.
site=$(echo "$inst"/lib/python3*/site-packages)
"$tmp/venv/bin/python" -c "import numpy as np; q = np.zeros((81, 9)); q[:, 4] = 1; np.save('qtable.npy', q)" 2>/dev/null ||
  "$py" -c "import numpy as np; q = np.zeros((81, 9)); q[:, 4] = 1; np.save('qtable.npy', q)"
PYTHONPATH=$pkg/test/fake:$site:$bin/python:$src/python "$py" "$exe"
echo "entry point: ran and exited cleanly"
PYTHONPATH=$pkg/test/fake:$site:$bin/python:$src/python \
  "$py" -m pytest -q -p no:cacheprovider "$pkg/test"
