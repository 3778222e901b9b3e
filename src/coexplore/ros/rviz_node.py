"""rviz_node: rviz for the run's team (``rosrun coexplore rviz_node``; docs/ros_api.md).

Writes the rviz config for ``~robots`` (:mod:`coexplore.ros.rviz_config`: one display group and
one "2D Nav Goal" per robot, relative topics, the view fitted to the world), publishes the colour
legend as latched text markers, starts rviz on it in this node's namespace and exits with it.
With ``~relay_goals`` it forwards each ``<robot>/move_base_simple/goal`` (what that robot's
"2D Nav Goal" publishes) to the robot's ``<robot>/move_base`` action, for move_base stand-ins
that, unlike move_base, do not subscribe to that topic themselves (sim_node).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional

import actionlib
import rospy
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from coexplore import atomic, errors
from coexplore.ros import rviz_config
from coexplore.ros.rviz_config import Extent


def world_extent(world: str) -> Optional[Extent]:
    """The map-frame box of a shipped world or world file (None for ``''``)."""
    if not world:
        return None
    from coexplore.sim.importers import load_world

    w = load_world(world)
    width, height = w.size_m
    return Extent(w.origin[0], w.origin[1], w.origin[0] + width, w.origin[1] + height)


def legend_markers(robots: List[str], extent: Optional[Extent], frame: str) -> MarkerArray:
    """One TEXT_VIEW_FACING marker per robot (ns ``legend``), in the robot's colour."""
    out = MarkerArray()
    for i, (label, rgb, x, y) in enumerate(rviz_config.legend_entries(robots, extent)):
        m = Marker()
        m.header.frame_id = frame
        m.ns, m.id = "legend", i
        m.type, m.action = Marker.TEXT_VIEW_FACING, Marker.ADD
        m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, 0.5
        m.pose.orientation.w = 1.0
        m.scale.z = 0.5
        m.color = ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0)
        m.text = label
        out.markers.append(m)
    return out


class GoalRelay:
    """``<robot>/move_base_simple/goal`` -> ``<robot>/move_base`` action goal."""

    def __init__(self, robot: str):
        prefix = f"{robot}/" if robot else ""
        self.robot = robot or "robot"
        self.client = actionlib.SimpleActionClient(prefix + "move_base", MoveBaseAction)
        self.sub = rospy.Subscriber(prefix + "move_base_simple/goal", PoseStamped, self._on_goal,
                                    queue_size=1)

    def _on_goal(self, msg: PoseStamped) -> None:
        rospy.loginfo("rviz_node: 2D Nav Goal for %s: (%.2f, %.2f) in %s", self.robot,
                      msg.pose.position.x, msg.pose.position.y, msg.header.frame_id)
        self.client.send_goal(MoveBaseGoal(target_pose=msg))


def _config_path(robots: List[str]) -> Path:
    home = Path(os.environ.get("ROS_HOME", Path.home() / ".ros"))
    ns = rospy.get_namespace().strip("/").replace("/", "_") or "root"
    return home / "coexplore_rviz" / f"{ns}_{len(robots)}robots.rviz"


def main(argv: Optional[List[str]] = None) -> int:
    """The node's main behind the error boundary (coexplore.errors)."""
    return errors.boundary("rviz_node", lambda _: _main(argv), [])


def _main(argv: Optional[List[str]]) -> int:
    rospy.init_node("rviz_node", argv=argv if argv is not None else sys.argv)
    try:
        robots = rviz_config.robot_names(rospy.get_param("~robots", 3))
        view = rospy.get_param("~view_extent", [])
        extent = (Extent(*[float(v) for v in view]) if view else
                  world_extent(str(rospy.get_param("~world", ""))))
    except (ValueError, TypeError) as exc:
        rospy.logfatal("rviz_node: %s (~robots: a count or a list of names; ~world: a world name "
                       "or file; ~view_extent: [x0, y0, x1, y1])", exc)
        return 2
    frame = str(rospy.get_param("~global_frame", "map"))
    config = str(rospy.get_param("~config", ""))
    if not config:
        path = Path(str(rospy.get_param("~config_out", "")) or _config_path(robots))
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic.write_text(path, rviz_config.dump(rviz_config.config(robots, extent, frame)))
        config = str(path)
    legend_pub = rospy.Publisher("coexplore/legend_markers", MarkerArray, queue_size=1, latch=True)
    legend_pub.publish(legend_markers(robots, extent, frame))
    relays = [GoalRelay(r) for r in robots] if rospy.get_param("~relay_goals", False) else []
    if not rospy.get_param("~start_rviz", True):
        rospy.loginfo("rviz_node: config %s, legend%s; not starting rviz (~start_rviz false)", config,
                      ", relaying 2D Nav Goals to move_base" if relays else "")
        rospy.spin()
        return 0
    ns = rospy.get_namespace()
    argv_rviz = ["rviz", "-d", config, f"__ns:={ns}"] + str(rospy.get_param("~rviz_args", "")).split()
    rospy.loginfo("rviz_node: %s (robots %s%s)", " ".join(argv_rviz), robots,
                  ", relaying 2D Nav Goals to move_base" if relays else "")
    proc = subprocess.Popen(argv_rviz)
    rospy.on_shutdown(lambda: proc.poll() is None and proc.send_signal(signal.SIGINT))
    while not rospy.is_shutdown() and proc.poll() is None:
        time.sleep(0.2)  # wall clock: a paused /clock (lockstep) must not stall this loop
    if proc.poll() is None:
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
    return 0
