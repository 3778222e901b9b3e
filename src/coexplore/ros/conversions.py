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

from coexplore.msg import Assignment, FrontierArray, TeamReport
from coexplore.ros.message_checks import (MAX_COORDINATE_M, grid_geometry_problem,
                                          grid_size_problem)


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
    #: (M, 2) m: the frontier cell each goal looks at (Frontier.target; a viewpoint's frontier
    #: cell, the goal itself without a footprint)
    targets: Optional[np.ndarray] = None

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
    targets = np.array([(f.target.x, f.target.y) for f in msg.frontiers],
                       dtype=np.float64).reshape(m, 2)
    if not (np.isfinite(goals).all() and np.isfinite(centroids).all() and
            np.isfinite(targets).all()):
        raise ValueError("FrontierArray: frontier goals, centroids and targets must be finite")
    if m and max(np.abs(goals).max(), np.abs(centroids).max(),
                 np.abs(targets).max()) > MAX_COORDINATE_M:
        raise ValueError(f"FrontierArray: frontier goals, centroids and targets must lie within "
                         f"{MAX_COORDINATE_M:g} m of the origin")
    sizes = np.array([f.size for f in msg.frontiers], dtype=np.float64)
    robot_xy = None
    if msg.robot_poses:
        robot_xy = np.array([(p.position.x, p.position.y) for p in msg.robot_poses],
                            dtype=np.float64).reshape(n, 2)
        with np.errstate(invalid="ignore"):
            unusable = ~(np.abs(robot_xy) <= MAX_COORDINATE_M).all(axis=1)   # NaN, inf, 1e308
        robot_xy[unusable] = np.nan
    return FrontierArrayData(msg.header, list(msg.robot_names), D, sizes, goals, centroids,
                             robot_xy, targets)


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


# ---- simulator, map merge and recorder (sim_node, map_merge_node, recorder_node) ---------------
# Maps and scans go through rospy.numpy_msg classes: their int8 / float32 arrays are serialised
# from and deserialised into numpy buffers directly (a 400 x 400 map is 160 000 cells, which the
# plain genpy classes would pack and unpack one Python int at a time).

def yaw_of(q) -> float:
    """Yaw (rotation about z, radians) of a geometry_msgs/Quaternion; an all-zero (unset)
    quaternion gives NaN."""
    x, y, z, w = float(q.x), float(q.y), float(q.z), float(q.w)
    if x == 0.0 and y == 0.0 and z == 0.0 and w == 0.0:
        return float("nan")
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def numpy_grid_class():
    """``rospy.numpy_msg`` flavour of nav_msgs/OccupancyGrid (``data`` as an int8 array)."""
    from nav_msgs.msg import OccupancyGrid
    from rospy.numpy_msg import numpy_msg
    return numpy_msg(OccupancyGrid)


def numpy_scan_class():
    """``rospy.numpy_msg`` flavour of sensor_msgs/LaserScan (``ranges`` as a float32 array)."""
    from rospy.numpy_msg import numpy_msg
    from sensor_msgs.msg import LaserScan
    return numpy_msg(LaserScan)


def occupancy_grid(grid: np.ndarray, resolution: float, origin: Sequence[float], frame_id: str,
                   stamp, msg_class=None):
    """An OccupancyGrid of the int8 ``grid`` (H, W), row 0 at ``origin`` = (x, y, yaw) of cell
    (0, 0)'s corner. ``msg_class`` defaults to :func:`numpy_grid_class` (``data`` is then a flat
    view of ``grid``; rospy serialises it during ``publish``)."""
    grid = np.asarray(grid)
    if grid.ndim != 2 or grid.dtype != np.int8:
        raise ValueError(f"occupancy_grid: grid must be an int8 (H, W) array, got {grid.dtype} "
                         f"{grid.shape}")
    msg = (msg_class or numpy_grid_class())()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.info.map_load_time = stamp
    msg.info.resolution = float(resolution)
    msg.info.height, msg.info.width = int(grid.shape[0]), int(grid.shape[1])
    msg.info.origin.position = Point(x=float(origin[0]), y=float(origin[1]), z=0.0)
    msg.info.origin.orientation = yaw_to_quaternion(float(origin[2]) if len(origin) > 2 else 0.0)
    msg.data = np.ascontiguousarray(grid).reshape(-1)
    return msg


@dataclass(frozen=True)
class GridGeometry:
    """Size, resolution and origin of an OccupancyGrid: what must agree for a cell-wise merge."""

    width: int
    height: int
    resolution: float
    origin: tuple   # (x, y, yaw)

    def differences(self, other: "GridGeometry") -> List[str]:
        """Human-readable list of what differs from ``other`` (empty when they match)."""
        out = []
        if (self.width, self.height) != (other.width, other.height):
            out.append(f"size {self.width}x{self.height} != {other.width}x{other.height}")
        if not math.isclose(self.resolution, other.resolution, rel_tol=1e-6):
            out.append(f"resolution {self.resolution:g} != {other.resolution:g}")
        if any(abs(a - b) > 1e-6 for a, b in zip(self.origin, other.origin)):
            out.append("origin ({:.3f}, {:.3f}, {:.3f}) != ({:.3f}, {:.3f}, {:.3f})".format(
                *self.origin, *other.origin))
        return out


def place_grid(grid: np.ndarray, source: GridGeometry, target: GridGeometry) -> np.ndarray:
    """``grid`` (laid out as ``source``) resampled onto ``target``'s cells, both in one frame:
    each target cell takes the source cell under its centre (nearest neighbour; rotated origins
    included), unknown (-1) where the source does not reach. This is how a SLAM map, whose size
    and origin are its own and grow with it, is read in the world's grid."""
    if not source.differences(target):
        return grid
    rows, cols = np.mgrid[0:target.height, 0:target.width]
    tc, ts = math.cos(target.origin[2]), math.sin(target.origin[2])
    u = (cols + 0.5) * target.resolution
    v = (rows + 0.5) * target.resolution
    x = target.origin[0] + tc * u - ts * v
    y = target.origin[1] + ts * u + tc * v
    sc, ss = math.cos(source.origin[2]), math.sin(source.origin[2])
    dx, dy = x - source.origin[0], y - source.origin[1]
    col = np.floor((sc * dx + ss * dy) / source.resolution).astype(np.int64)
    row = np.floor((-ss * dx + sc * dy) / source.resolution).astype(np.int64)
    inside = (col >= 0) & (col < source.width) & (row >= 0) & (row < source.height)
    out = np.full((target.height, target.width), -1, dtype=np.int8)
    out[inside] = grid[row[inside], col[inside]]
    return out


def grid_geometry(msg) -> GridGeometry:
    """The :class:`GridGeometry` of an OccupancyGrid."""
    info = msg.info
    o = info.origin
    return GridGeometry(int(info.width), int(info.height), float(info.resolution),
                        (float(o.position.x), float(o.position.y), yaw_of(o.orientation)
                         if any((o.orientation.x, o.orientation.y, o.orientation.z,
                                 o.orientation.w)) else 0.0))


def grid_of(msg) -> np.ndarray:
    """The (H, W) int8 array of an OccupancyGrid (plain or numpy_msg); ``ValueError`` when
    ``data`` does not hold width x height cells."""
    h, w = int(msg.info.height), int(msg.info.width)
    problem = grid_size_problem(msg.info)   # before data is converted (a 2**31 x 2**31 claim)
    if problem is not None:
        raise ValueError(f"OccupancyGrid: {problem}")
    data = msg.data
    if isinstance(data, np.ndarray):
        arr = data.astype(np.int8, copy=False)
    elif isinstance(data, (bytes, bytearray)):
        arr = np.frombuffer(data, dtype=np.int8)
    else:
        arr = np.asarray(data, dtype=np.int8)
    if arr.size != h * w:
        raise ValueError(f"OccupancyGrid: data has {arr.size} cells but width x height = "
                         f"{w} x {h} = {w * h}")
    # A first map with a NaN resolution or origin would fix map_merge_node's grid for good
    # (NaN compares unequal to every later map, or equal to all of them).
    resolution = float(msg.info.resolution)
    if not (math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"OccupancyGrid: resolution must be a positive number of metres per "
                         f"cell, got {resolution}")
    o = msg.info.origin
    if not all(math.isfinite(v) for v in (o.position.x, o.position.y, o.position.z, o.orientation.x,
                                          o.orientation.y, o.orientation.z, o.orientation.w)):
        raise ValueError("OccupancyGrid: origin position and orientation must be finite")
    problem = grid_geometry_problem(msg.info)
    if problem is not None:
        raise ValueError(f"OccupancyGrid: {problem}")
    return arr.reshape(h, w)


def laser_scan(ranges: np.ndarray, lidar: dict, frame_id: str, stamp, msg_class=None):
    """A LaserScan from ``ranges`` (metres; values >= ``range_max`` mean no return and become
    +inf, REP 117) and ``lidar`` = Simulator.lidar_info()."""
    msg = (msg_class or numpy_scan_class())()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.angle_min = float(lidar["angle_min"])
    msg.angle_max = float(lidar["angle_max"])
    msg.angle_increment = float(lidar["angle_increment"])
    msg.time_increment = 0.0
    msg.scan_time = float(lidar["scan_time"])
    msg.range_min = float(lidar["range_min"])
    msg.range_max = float(lidar["range_max"])
    r = np.asarray(ranges, dtype=np.float32)
    msg.ranges = np.where(r >= np.float32(lidar["range_max"]), np.float32(np.inf), r)
    msg.intensities = np.zeros(0, dtype=np.float32)
    return msg


def transform_stamped(parent: str, child: str, stamp, x: float, y: float, yaw: float):
    """A geometry_msgs/TransformStamped parent -> child: translation (x, y, 0), rotation yaw."""
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header = Header(stamp=stamp, frame_id=parent)
    t.child_frame_id = child
    t.transform.translation.x = float(x)
    t.transform.translation.y = float(y)
    t.transform.translation.z = 0.0
    t.transform.rotation = yaw_to_quaternion(float(yaw))
    return t


def odometry(frame_id: str, child: str, stamp, pose: Sequence[float],
             twist: Sequence[float]):
    """A nav_msgs/Odometry: ``pose`` (x, y, yaw) in ``frame_id``, ``twist`` (vx, vy, wz) in
    ``child``'s frame."""
    from nav_msgs.msg import Odometry
    msg = Odometry()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.child_frame_id = child
    msg.pose.pose.position = Point(x=float(pose[0]), y=float(pose[1]), z=0.0)
    msg.pose.pose.orientation = yaw_to_quaternion(float(pose[2]))
    msg.twist.twist.linear.x = float(twist[0])
    msg.twist.twist.linear.y = float(twist[1])
    msg.twist.twist.angular.z = float(twist[2])
    return msg


def pose_stamped(frame_id: str, stamp, x: float, y: float, yaw: float = 0.0):
    """A geometry_msgs/PoseStamped at (x, y) facing ``yaw``."""
    from geometry_msgs.msg import PoseStamped
    msg = PoseStamped()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.pose.position = Point(x=float(x), y=float(y), z=0.0)
    msg.pose.orientation = yaw_to_quaternion(float(yaw))
    return msg


def path_message(frame_id: str, stamp, xy: np.ndarray):
    """A nav_msgs/Path through the (K, 2) points ``xy`` (orientation: identity)."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path
    msg = Path()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    identity = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
    for x, y in np.asarray(xy, dtype=np.float64).reshape(-1, 2):
        p = PoseStamped()
        p.header = msg.header
        p.pose.position = Point(x=float(x), y=float(y), z=0.0)
        p.pose.orientation = identity
        msg.poses.append(p)
    return msg


def assignment_goals(msg: Assignment) -> dict:
    """``{robot name: (x, y) or None}`` of an Assignment (None: no goal for that robot)."""
    out = {}
    for k, name in enumerate(msg.robot_names):
        goal = msg.goals[k] if k < len(msg.goals) else None
        if goal is None or not (math.isfinite(goal.x) and math.isfinite(goal.y)):
            out[name] = None
        else:
            out[name] = (float(goal.x), float(goal.y))
    return out


def team_report_message(report, frame_id: str):
    """``coexplore/TeamReport`` of a :class:`coexplore.allocation.teammates.TeamReport`."""
    import json
    import rospy
    nan = float("nan")
    msg = TeamReport(robot=report.robot, goal_state=report.goal_state, done=bool(report.done))
    msg.header.stamp = rospy.Time.from_sec(max(0.0, report.stamp))
    msg.header.frame_id = frame_id
    msg.x, msg.y = report.xy if report.xy is not None else (nan, nan)
    msg.goal_x, msg.goal_y = report.goal if report.goal is not None else (nan, nan)
    msg.blacklist = "" if report.blacklist is None else json.dumps(report.blacklist,
                                                                    separators=(",", ":"))
    return msg


def team_report_of(msg):
    """The :class:`coexplore.allocation.teammates.TeamReport` of a ``coexplore/TeamReport``;
    ``ValueError`` naming the field that is malformed."""
    import json
    from coexplore.allocation.teammates import TeamReport as Report
    if not msg.robot:
        raise ValueError("robot must name the robot, got ''")

    def point(x: float, y: float, field: str):
        if math.isnan(x) and math.isnan(y):
            return None
        if not (math.isfinite(x) and math.isfinite(y)) or \
                max(abs(x), abs(y)) > MAX_COORDINATE_M:
            raise ValueError(f"{field} must be finite (both NaN: none), got ({x}, {y})")
        return float(x), float(y)

    try:
        blacklist = json.loads(msg.blacklist) if msg.blacklist else None
    except ValueError as exc:
        raise ValueError(f"blacklist is not JSON: {exc}") from None
    if blacklist is not None and not isinstance(blacklist, dict):
        raise ValueError(f"blacklist must be a JSON object, got {type(blacklist).__name__}")
    return Report(robot=msg.robot, stamp=msg.header.stamp.to_sec(),
                  xy=point(msg.x, msg.y, "x, y"), goal=point(msg.goal_x, msg.goal_y,
                                                             "goal_x, goal_y"),
                  goal_state=msg.goal_state, blacklist=blacklist, done=bool(msg.done))
