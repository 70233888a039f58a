#!/usr/bin/env bash
# Generates the Python modules of gazebo_msgs with genpy, without a catkin workspace:
#   ros/gazebo_msgs/generate_py.sh OUT_DIR   ->  OUT_DIR/gazebo_msgs/{msg,srv}; add OUT_DIR to PYTHONPATH.
# Needs Debian's python3-genpy and the definitions of ros-std-msgs and ros-geometry-msgs.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: generate_py.sh OUT_DIR}
gen=/usr/lib/genpy
share=${ROS_SHARE:-/usr/share}
py=/usr/bin/python3
for need in "$gen/genmsg_py.py" "$share/std_msgs/msg/Header.msg" "$share/geometry_msgs/msg/Pose.msg"; do
  [ -e "$need" ] || { echo "generate_py.sh: $need missing (python3-genpy, ros-std-msgs, ros-geometry-msgs)" >&2; exit 2; }
done
inc=(-Igazebo_msgs:"$here/msg" -Istd_msgs:"$share/std_msgs/msg" -Igeometry_msgs:"$share/geometry_msgs/msg")
tmp=$(mktemp -d "$out.tmp.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/gazebo_msgs/msg" "$tmp/gazebo_msgs/srv"
"$py" "$gen/genmsg_py.py" -p gazebo_msgs "${inc[@]}" -o "$tmp/gazebo_msgs/msg" "$here"/msg/*.msg
"$py" "$gen/genmsg_py.py" --initpy -p gazebo_msgs -o "$tmp/gazebo_msgs/msg"
"$py" "$gen/gensrv_py.py" -p gazebo_msgs "${inc[@]}" -o "$tmp/gazebo_msgs/srv" "$here"/srv/*.srv
"$py" "$gen/gensrv_py.py" --initpy -p gazebo_msgs -o "$tmp/gazebo_msgs/srv"
touch "$tmp/gazebo_msgs/__init__.py"
mkdir -p "$out"
rm -rf "$out/gazebo_msgs"
mv "$tmp/gazebo_msgs" "$out/gazebo_msgs"
