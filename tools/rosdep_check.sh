#!/bin/bash
# `rosdep check --from-paths . --ignore-src`: every key of package.xml resolves to a Debian 12
# package that is installed (make lint; make deps installs them).
#
# First with rosdep's configured sources (rosdep init / Debian's /etc/ros/rosdep: Debian's own
# rules plus ros/rosdistro's online rules and index). Where those cannot be reached (this project's
# machines reach only the Debian and PyPI registries), rosdep runs on local sources instead:
# Debian's rules (/usr/share/python3-rosdep2/debian.yaml, which maps every ROS package key) plus
# tools/rosdep/rosdistro_rules.yaml (ros/rosdistro's rules for the system keys, such as
# python3-numpy, copied verbatim by tools/rosdep/extract_rules.py) and an index without released
# distributions (Debian's ROS packages are not in the rosdistro index anyway). The script says
# which of the two it used.
#
# Usage: tools/rosdep_check.sh [ROS_HOME]  -- rosdep's cache goes to ROS_HOME/rosdep (kept, for
# catkin_lint), by default to a temporary directory: never the user's ~/.ros.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ROS_HOME=${1:-$work/home}
mkdir -p "$ROS_HOME"

if timeout 120 rosdep update >"$work/online.log" 2>&1; then
  echo "rosdep-check: rosdep's configured (online) sources"
else
  echo "rosdep-check: rosdep update with the configured sources failed (online rosdistro index unreachable):"
  grep -m 3 -E 'ERROR|error' "$work/online.log" | sed 's/^/    /' || true
  echo "rosdep-check: using local sources: Debian's debian.yaml + tools/rosdep/rosdistro_rules.yaml"
  rm -rf "$ROS_HOME/rosdep"
  mkdir -p "$work/sources.list.d"
  {
    echo "yaml file:///usr/share/python3-rosdep2/debian.yaml debian"
    echo "yaml file://$repo/tools/rosdep/rosdistro_rules.yaml"
  } >"$work/sources.list.d/10-local.list"
  printf '%%YAML 1.1\n---\ndistributions: {}\ntype: index\nversion: 4\n' >"$work/index-v4.yaml"
  export ROSDEP_SOURCE_PATH=$work/sources.list.d ROSDISTRO_INDEX_URL=file://$work/index-v4.yaml
  rosdep update >"$work/local.log" 2>&1 || { cat "$work/local.log"; exit 1; }
fi
cd "$repo"
echo "rosdep-check: keys: $(rosdep keys --from-paths . --ignore-src 2>/dev/null | sort | xargs)"
rosdep check --from-paths . --ignore-src
