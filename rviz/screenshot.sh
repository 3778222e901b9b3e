#!/bin/bash
# Runs a short exploration with rviz under Xvfb and saves a screenshot (make screenshot).
# Usage: screenshot.sh OUT.png [WORLD] [ROBOTS] [SECONDS_BEFORE_SHOT]
# The screen is exactly the size of the window rviz_node configures for the world (the view fits
# the world and the legend), so the picture has no dead margins.
set -e
out=${1:?usage: screenshot.sh OUT.png [WORLD] [ROBOTS] [SECONDS]}
world=${2:-office}
robots=${3:-3}
wait_s=${4:-35}
here=$(cd "$(dirname "$0")" && pwd)
geometry=$(/usr/bin/python3 "$here/generate_rviz.py" --world "$world" --robots "$robots" --geometry)
display=:$((90 + RANDOM % 9))
export LIBGL_ALWAYS_SOFTWARE=1 DISPLAY=$display
Xvfb "$display" -screen 0 "${geometry}x24" >/dev/null 2>&1 &
xvfb=$!
results=$(mktemp -d)
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
cleanup() { kill -INT "$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true; kill "$xvfb" 2>/dev/null || true; rm -rf "$results"; }
trap cleanup EXIT
sleep 2
# realtime_factor 3: far enough into the run after $wait_s wall seconds to show maps, frontiers,
# goals and trajectories, before the exploration (and the launch) ends.
roslaunch -p "$port" coexplore sim.launch world:="$world" robots:="$robots" headless:=false \
  realtime_factor:=3 results_dir:="$results" >"$results/launch.log" 2>&1 &
launch=$!
sleep "$wait_s"
import -window root "$out"
echo "rviz screenshot ($geometry): $out"
