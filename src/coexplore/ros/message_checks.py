"""Checks of incoming ROS messages that the type system does not make (issue 11, item 1).

Every field of a ROS message can hold NaN, +-inf, 1e308 or an integer at its bounds, and every
array any length. The nodes run these checks in their ROS-input layer, before a value reaches a
core; each returns ``None`` for a usable value or a short text naming the field and what is wrong
(the node rejects/aborts a goal or drops a message with it, throttled, and keeps running).
"""
from __future__ import annotations

import math
from typing import Optional

__all__ = ["MAX_COORDINATE_M", "MAX_MAP_CELLS", "MAX_RESOLUTION_M", "MIN_RESOLUTION_M",
           "point_problem", "quaternion_problem", "pose_problem", "grid_size_problem",
           "grid_geometry_problem"]

#: |x|, |y|, |z| of any position we act on (m): a goal at 1e308 overflowed the planner's cell
#: arithmetic and killed sim_node; nothing we explore is 1000 km across.
MAX_COORDINATE_M = 1e6
#: Largest map accepted (cells), checked before ``data`` is converted: 2**31 x 2**31 claims with
#: a few bytes of data, or a real 400 M-cell grid, must not allocate first.
MAX_MAP_CELLS = 64_000_000
MIN_RESOLUTION_M, MAX_RESOLUTION_M = 1e-4, 1e3
#: A quaternion norm beyond this overflows the yaw computation (x * x for x = 1e308).
MAX_QUATERNION_NORM = 1e6


def point_problem(p, field: str) -> Optional[str]:
    """``p`` (x, y, z) finite and within ``MAX_COORDINATE_M`` of 0."""
    values = (p.x, p.y, p.z)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
        return f"{field} ({p.x}, {p.y}, {p.z}) is not finite"
    if max(abs(v) for v in values) > MAX_COORDINATE_M:
        return (f"{field} ({p.x:g}, {p.y:g}, {p.z:g}) is more than {MAX_COORDINATE_M:g} m "
                "from the origin")
    return None


def quaternion_problem(q, field: str) -> Optional[str]:
    """``q`` finite with a norm the yaw computation can take (0 means no orientation)."""
    values = (q.x, q.y, q.z, q.w)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
        return f"{field} ({q.x}, {q.y}, {q.z}, {q.w}) is not finite"
    if max(abs(v) for v in values) > MAX_QUATERNION_NORM:
        return f"{field} has components beyond {MAX_QUATERNION_NORM:g} (norm overflows)"
    return None


def pose_problem(pose, field: str) -> Optional[str]:
    """A geometry_msgs/Pose: position and orientation as above."""
    return point_problem(pose.position, f"{field}.position") or \
        quaternion_problem(pose.orientation, f"{field}.orientation")


def grid_size_problem(info) -> Optional[str]:
    """A nav_msgs/MapMetaData whose cell count we can hold (checked before ``data`` is read)."""
    cells = int(info.width) * int(info.height)
    if cells > MAX_MAP_CELLS:
        return (f"info: {info.width} x {info.height} = {cells} cells, more than "
                f"{MAX_MAP_CELLS}")
    return None


def grid_geometry_problem(info) -> Optional[str]:
    """A nav_msgs/MapMetaData with a finite positive resolution and a finite origin (checked
    first by the caller): the resolution within [``MIN_RESOLUTION_M``, ``MAX_RESOLUTION_M``]
    and the origin within ``MAX_COORDINATE_M``."""
    resolution = float(info.resolution)
    if not MIN_RESOLUTION_M <= resolution <= MAX_RESOLUTION_M:
        return (f"info.resolution must be in [{MIN_RESOLUTION_M:g}, {MAX_RESOLUTION_M:g}] m "
                f"per cell, got {resolution:g}")
    return pose_problem(info.origin, "info.origin")
