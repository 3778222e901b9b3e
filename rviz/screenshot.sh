#!/bin/bash
# Runs a short exploration with rviz under Xvfb and saves a screenshot (make screenshot).
# Usage: screenshot.sh OUT.png [WORLD] [ROBOTS] [SECONDS_BEFORE_SHOT]
set -e
out=${1:?usage: screenshot.sh OUT.png [WORLD] [ROBOTS] [SECONDS]}
world=${2:-office}
robots=${3:-3}
wait_s=${4:-35}
display=:$((90 + RANDOM % 9))
export LIBGL_ALWAYS_SOFTWARE=1 DISPLAY=$display
Xvfb "$display" -screen 0 1280x960x24 >/dev/null 2>&1 &
xvfb=$!
results=$(mktemp -d)
cleanup() { kill "$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true; kill "$xvfb" 2>/dev/null || true; rm -rf "$results"; }
trap cleanup EXIT
sleep 2
# realtime_factor 3: far enough into the run after $wait_s wall seconds to show maps, frontiers,
# goals and trajectories, before the exploration (and the launch) ends.
roslaunch coexplore sim.launch world:="$world" robots:="$robots" headless:=false realtime_factor:=3 \
  results_dir:="$results" >"$results/launch.log" 2>&1 &
launch=$!
sleep "$wait_s"
import -window root "$out"
echo "rviz screenshot: $out"
