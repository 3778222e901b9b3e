"""Conversions between coexplore/ROS messages and numpy arrays (shared by the rospy nodes).

Only this package imports rospy and message modules; the cores get plain arrays.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np
from geometry_msgs.msg import Point, Quaternion
from move_base_msgs.msg import MoveBaseGoal
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from coexplore.msg import Assignment, FrontierArray


@dataclass
class FrontierArrayData:
    """A validated ``coexplore/FrontierArray`` as arrays.

    ``distances`` (N, M) metres, ``+inf`` unreachable; ``sizes`` (M,) cells; ``goals`` and
    ``centroids`` (M, 2) metres in ``header.frame_id``; ``robot_xy`` (N, 2) from ``robot_poses``
    (NaN rows for robots frontier_node could not place) or ``None`` when the message carries no
    poses.
    """

    header: Header
    robot_names: List[str]
    distances: np.ndarray
    sizes: np.ndarray
    goals: np.ndarray
    centroids: np.ndarray
    robot_xy: Optional[np.ndarray]

    @property
    def n_frontiers(self) -> int:
        return int(self.sizes.shape[0])


def frontier_array_to_data(msg: FrontierArray) -> FrontierArrayData:
    """Validate and convert a FrontierArray; ``ValueError`` names what is malformed."""
    n, m = len(msg.robot_names), len(msg.frontiers)
    if len(msg.distances) != n * m:
        raise ValueError(f"FrontierArray: distances has {len(msg.distances)} entries, expected "
                         f"robots x frontiers = {n} x {m} = {n * m}")
    if msg.robot_poses and len(msg.robot_poses) != n:
        raise ValueError(f"FrontierArray: robot_poses has {len(msg.robot_poses)} entries for "
                         f"{n} robot_names")
    if len(set(msg.robot_names)) != n:
        raise ValueError(f"FrontierArray: robot_names are not unique: {list(msg.robot_names)}")
    D = np.asarray(msg.distances, dtype=np.float64).reshape(n, m)
    if np.isnan(D).any() or (D < 0).any():
        raise ValueError("FrontierArray: distances must be >= 0 or +inf (found NaN or negative)")
    goals = np.array([(f.goal.x, f.goal.y) for f in msg.frontiers], dtype=np.float64).reshape(m, 2)
    centroids = np.array([(f.centroid.x, f.centroid.y) for f in msg.frontiers],
                         dtype=np.float64).reshape(m, 2)
    if not (np.isfinite(goals).all() and np.isfinite(centroids).all()):
        raise ValueError("FrontierArray: frontier goals and centroids must be finite")
    sizes = np.array([f.size for f in msg.frontiers], dtype=np.float64)
    robot_xy = None
    if msg.robot_poses:
        robot_xy = np.array([(p.position.x, p.position.y) for p in msg.robot_poses],
                            dtype=np.float64).reshape(n, 2)
        robot_xy[~np.isfinite(robot_xy).all(axis=1)] = np.nan
    return FrontierArrayData(msg.header, list(msg.robot_names), D, sizes, goals, centroids,
                             robot_xy)


def yaw_to_quaternion(yaw: float) -> Quaternion:
    """A rotation about z by ``yaw`` radians."""
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def move_base_goal(frame_id: str, stamp, x: float, y: float, yaw: float = 0.0) -> MoveBaseGoal:
    """A MoveBaseGoal at (x, y) in ``frame_id`` facing ``yaw``."""
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = frame_id
    goal.target_pose.header.stamp = stamp
    goal.target_pose.pose.position = Point(x=float(x), y=float(y), z=0.0)
    goal.target_pose.pose.orientation = yaw_to_quaternion(yaw)
    return goal


def assignment_message(header: Header, strategy: str, robot_names: Sequence[str],
                       goals_xy: np.ndarray, frontier_indices: Sequence[int]) -> Assignment:
    """An Assignment; ``goals_xy`` rows are NaN for robots without a goal."""
    msg = Assignment()
    msg.header = Header(stamp=header.stamp, frame_id=header.frame_id)
    msg.strategy = strategy
    msg.robot_names = list(robot_names)
    msg.goals = [Point(x=float(x), y=float(y), z=0.0 if np.isfinite(x) else float("nan"))
                 for x, y in np.asarray(goals_xy, dtype=np.float64).reshape(-1, 2)]
    msg.frontier_indices = [int(i) for i in frontier_indices]
    return msg


#: Distinct line colours per robot (RGB), cycled.
ROBOT_COLOURS = ((0.9, 0.1, 0.1), (0.1, 0.6, 0.9), (0.2, 0.8, 0.2), (0.9, 0.6, 0.1),
                 (0.7, 0.2, 0.9), (0.1, 0.8, 0.8), (0.9, 0.9, 0.2), (0.5, 0.5, 0.5))


def assignment_markers(header: Header, robot_indices: Sequence[int], starts: np.ndarray,
                       ends: np.ndarray, line_width: float = 0.05) -> MarkerArray:
    """One LINE_LIST marker (ns ``assignment``, id 0): a line from each robot to its goal,
    coloured per robot index. An empty list clears the previous lines."""
    marker = Marker()
    marker.header = Header(stamp=header.stamp, frame_id=header.frame_id)
    marker.ns = "assignment"
    marker.id = 0
    marker.type = Marker.LINE_LIST
    marker.action = Marker.ADD
    marker.pose.orientation.w = 1.0
    marker.scale.x = line_width
    marker.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
    for index, start, end in zip(robot_indices, np.asarray(starts).reshape(-1, 2),
                                 np.asarray(ends).reshape(-1, 2)):
        r, g, b = ROBOT_COLOURS[int(index) % len(ROBOT_COLOURS)]
        colour = ColorRGBA(r=r, g=g, b=b, a=1.0)
        marker.points.extend([Point(x=float(start[0]), y=float(start[1]), z=0.05),
                              Point(x=float(end[0]), y=float(end[1]), z=0.05)])
        marker.colors.extend([colour, colour])
    return MarkerArray(markers=[marker])
