"""world_frames: the static tf ``<world_frame> -> <robot>/map`` of each robot, from the robots'
known initial poses (``rosrun coexplore world_frames``; docs/real_robots.md).

Per-robot SLAM (slam_toolbox) puts each robot's map in its own frame ``<robot>/map``;
multirobot_map_merge with known initial poses merges the maps into ``/map`` in ``world`` but
publishes no tf, so nothing connects ``world`` to the robots: frontier_node, allocator_node and
every move_base need ``world -> <robot>/map``. This node publishes it, from the very parameters
multirobot_map_merge reads (``<robot>/map_merge/init_pose_x``, ``_y``, ``_z``, ``_yaw``), so the
two cannot disagree. (Debian 12 ships tf2_ros without its static_transform_publisher.)
"""
from __future__ import annotations

import math
from typing import List

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from coexplore.ros.naming import robot_scoped
from coexplore.ros.node import run_node
from coexplore.ros.rviz_config import robot_names


def init_pose(robot: str) -> List[float]:
    """``[x, y, z, yaw]`` from ``<robot>/map_merge/init_pose_*``; ValueError names what is missing."""
    values = []
    for key in ("x", "y", "z", "yaw"):
        name = f"{robot}/map_merge/init_pose_{key}" if robot else f"map_merge/init_pose_{key}"
        if not rospy.has_param(name):
            if key == "z":
                values.append(0.0)
                continue
            raise ValueError(f"{rospy.resolve_name(name)} is not set (the robot's initial pose "
                             "in the world frame, as multirobot_map_merge reads it)")
        value = rospy.get_param(name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{rospy.resolve_name(name)} must be a finite number, got {value!r}")
        values.append(float(value))
    return values


class WorldFrames:
    def __init__(self) -> None:
        robots = robot_names(rospy.get_param("~robots", 2))
        world = str(rospy.get_param("~world_frame", "world")).strip("/")
        map_frame = str(rospy.get_param("~map_frame", "map"))
        if not world or not map_frame.strip("/"):
            raise ValueError("~world_frame and ~map_frame must be frame names")
        self.transforms = []
        for robot in robots:
            x, y, z, yaw = init_pose(robot)
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id = world
            t.child_frame_id = robot_scoped(robot, map_frame).lstrip("/")
            t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
            t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            self.transforms.append(t)
        self.broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.broadcaster.sendTransform(self.transforms)
        rospy.loginfo("world_frames: %s", ", ".join(
            f"{t.header.frame_id} -> {t.child_frame_id} ({t.transform.translation.x:g}, "
            f"{t.transform.translation.y:g})" for t in self.transforms))


def main() -> int:
    return run_node("world_frames", WorldFrames)
