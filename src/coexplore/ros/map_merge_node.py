"""map_merge_node: ``/map`` as the cell-wise maximum of the robots' ``robot_i/map`` (docs/ros_api.md).

With known initial poses every robot map shares one grid (size, resolution, origin), so the merge
is ``numpy.maximum`` over the robots' maps: occupied (100) > free (0) > unknown (-1). The first
accepted map fixes the geometry; a map of another size, resolution or origin is rejected with a
(throttled) error and that robot is left out until it sends a matching one. With ``~grid_width``
> 0 the robot maps need not share a grid: each is placed on the fixed ``~grid_*`` grid in
``~global_frame`` through the static tf from that frame to the map's own frame (world_frames
publishes it from the initial poses; nearest cell, rotations included), as a real team's SLAM
maps need: each in its robot's frame, with its own size and origin, growing.

Merges are stamped: every stamp a robot map arrives with is a merge to publish, in stamp order,
once every *awaited* robot has sent a map stamped at or after it (topics are not ordered with
respect to each other, so robot_1's map of t + 1 may come before robot_2's map of t). The merge
of stamp t takes each robot's newest map stamped at or before t. A robot is awaited unless it is
silent: it kept a merge waiting for ``~wait_timeout`` (wall clock), or its maps are rejected, or
it is gone: its newest map is more than ``~robot_timeout`` (sim time) older than the team's newest
*and* it has sent nothing for ``~wait_timeout`` of wall time. (Sim time alone is no measure of
being gone: a headless run crosses ``~robot_timeout`` of sim time in a fraction of a wall second,
so under load a robot whose maps merely come late, still arriving, was left out of the merges of
its own stamps.) A silent robot's last map stays in the merge; it is awaited again as soon as it
sends a map. A robot that never sent a map is awaited until it makes a merge wait
``~wait_timeout``. ``~publish_period`` (sim s, 0 = off) skips merges stamped sooner than that
after the last published one.

``~republish_period`` (ROS s, 0 = off): when nothing was published for that long, the current
merge goes out again, stamped with the current time (the period counts from when the last
``/map`` was sent, not from its stamp, which is the robot maps' and may lie anywhere). A SLAM node publishes a robot's map only
after the robot moved (slam_toolbox's ``minimum_travel_distance``, gmapping's
``linearUpdate``), and frontier_node computes frontiers and distances only when a map comes: a
team standing still at the start had one ``/map`` and nothing after it, so a plan that could not
be sent then (move_base not up yet, a robot not in tf yet) was never made again. The stamp is
the time of sending (frontier_node looks the robots up in tf at it); a robot map that arrives
later with an older stamp is still merged and published under its own stamp.

Robot maps may clear (sim_node under fidelity ``stage``, or any probabilistic SLAM: a cell goes
back from occupied to free or unknown), so a merge is not accumulated but kept equal to the
cell-wise max of the robots' current maps, incrementally: when a robot's contribution changes,
only the cells where its new map differs from its previous one are recomputed, as the max over
every robot's current map at those cells. (Reading an incoming map is O(cells) anyway; the merge
costs O(changed cells x robots), not O(cells x robots) per merge.)

So with the simulator, which publishes all robot maps with one stamp, ``/map`` is exactly the
cell-wise max of the robot maps of each stamp (in lockstep, with ``~publish_period`` = the
planning period: one per planning tick, stamped with the tick), and a late or killed robot costs
at most one ``~wait_timeout``. The ROS API is documented in docs/ros_api.md.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Dict, List, Optional, Set, Tuple

import numpy as np
import rospy
import tf2_ros
from tf2_msgs.msg import TFMessage

from coexplore.ros.conversions import (GridGeometry, grid_geometry, grid_of, numpy_grid_class,
                                       occupancy_grid, place_grid, yaw_of)
from coexplore.ros.node import guarded, read_number, run_node

__all__ = ["MapMerger", "MapMergeNode", "main"]


def robot_names_param(value) -> List[str]:
    """``~robots``: a count N (robot_0 ... robot_{N-1}) or a list of names."""
    if isinstance(value, bool):
        raise ValueError(f"~robots must be a robot count or a list of names, got {value!r}")
    if isinstance(value, int) and value >= 1:
        return [f"robot_{i}" for i in range(value)]
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) and v for v in value):
        if len(set(value)) != len(value):
            raise ValueError(f"~robots has duplicate names: {list(value)}")
        return list(value)
    raise ValueError(f"~robots must be a robot count >= 1 or a list of names, got {value!r}")


class MapMerger:
    """The merge and publication rule of the module docstring, without ROS I/O (testable).

    Stamps are integer nanoseconds (exact, like ROS times); ``robot_timeout`` and
    ``publish_period`` are seconds of sim time, ``wait_timeout`` wall-clock seconds. :meth:`feed`
    and :meth:`due` return the merges now due as ``[(stamp, grid), ...]`` in stamp order.
    """

    def __init__(self, names: List[str], robot_timeout: float, wait_timeout: float,
                 publish_period: float = 0.0, republish_period: float = 0.0,
                 wait_for: Optional[List[str]] = None) -> None:
        self.names = list(names)
        #: the robots a merge waits for (None: every one); the others' maps join the next merge
        #: (a robot's knowledge merge: teammates' maps come late, with their old stamps)
        self.wait_for = None if wait_for is None else set(wait_for)
        self.robot_timeout_ns = int(round(float(robot_timeout) * 1e9))
        self.wait_timeout = float(wait_timeout)
        self.publish_period_ns = int(round(float(publish_period) * 1e9))
        self.republish_period_ns = int(round(float(republish_period) * 1e9))
        #: ROS time (ns) the latest ``/map`` was sent at, merge or republication (:meth:`sent`)
        self.last_sent: Optional[int] = None
        self.geometry: Optional[GridGeometry] = None
        self.maps: Dict[str, Dict[int, np.ndarray]] = {n: {} for n in self.names}
        self.newest: Dict[str, int] = {}
        self.heard: Dict[str, float] = {}      # robot -> wall time of its last map
        self.wall = 0.0                        # the latest wall time fed or asked about
        self.pending: Dict[int, float] = {}    # stamp -> wall time it was first seen
        self.silent: Set[str] = set()
        self.newly_silent: List[str] = []      # for the node's log
        self.last_published: Optional[int] = None
        self.last_processed: Optional[int] = None
        #: The incremental merge: each robot's map in it (stamp, grid) and the merged grid.
        self.current: Dict[str, Tuple[int, np.ndarray]] = {}
        self.merged_grid: Optional[np.ndarray] = None

    def check_geometry(self, geometry: GridGeometry) -> List[str]:
        """What differs from the merge's geometry (the first accepted map's)."""
        if self.geometry is None:
            return []
        return geometry.differences(self.geometry)

    def feed(self, name: str, grid: np.ndarray, stamp: int, geometry: GridGeometry,
             wall: float) -> List[Tuple[int, np.ndarray]]:
        """A map of robot ``name`` (already geometry-checked); the merges now due."""
        if self.geometry is None:
            self.geometry = geometry
        self.maps.setdefault(name, {})[stamp] = grid
        self.newest[name] = max(stamp, self.newest.get(name, stamp))
        self.heard[name] = wall
        self.silent.discard(name)
        if self.last_processed is None or stamp > self.last_processed:
            self.pending.setdefault(stamp, wall)
        return self.due(wall)

    def reject(self, name: str, wall: float) -> List[Tuple[int, np.ndarray]]:
        """Robot ``name`` sent a map that cannot be merged: do not wait for it."""
        self.silent.add(name)
        return self.due(wall)

    def awaited(self, wall: Optional[float] = None) -> List[str]:
        """Robots whose maps a merge waits for (at wall time ``wall``, default the latest
        seen): not silent and not gone (behind the team's newest map by ``robot_timeout`` of sim
        time *and* unheard of for ``wait_timeout`` of wall time)."""
        wall = self.wall if wall is None else wall
        return [n for n in self.names if n not in self.silent and
                (self.wait_for is None or n in self.wait_for) and
                (n not in self.newest or not self.gone(n, wall))]

    def gone(self, name: str, wall: Optional[float] = None) -> bool:
        """Whether robot ``name`` (one that sent a map) is gone at wall time ``wall`` (default
        the latest seen): behind the team's newest map by ``robot_timeout`` of sim time *and*
        unheard of for ``wait_timeout`` of wall time."""
        wall = self.wall if wall is None else wall
        team_newest = max(self.newest.values()) if self.newest else 0
        return self.newest[name] < team_newest - self.robot_timeout_ns and \
            wall - self.heard[name] >= self.wait_timeout

    def missing(self, stamp: int, wall: Optional[float] = None) -> List[str]:
        """Awaited robots without a map stamped at or after ``stamp``."""
        return [n for n in self.awaited(wall) if self.newest.get(n, -1) < stamp]

    def due(self, wall: float) -> List[Tuple[int, np.ndarray]]:
        """The merges that are complete, or have waited ``wait_timeout`` (their missing robots
        become silent), oldest first; throttled ones are dropped."""
        self.wall = max(self.wall, wall)
        out = []
        while self.pending:
            stamp = min(self.pending)
            missing = self.missing(stamp, wall)
            if missing:
                if wall - self.pending[stamp] < self.wait_timeout:
                    break
                self.silent.update(missing)
                self.newly_silent.extend(missing)
            del self.pending[stamp]
            self.last_processed = stamp
            if self.publish_period_ns > 0 and self.last_published is not None and \
                    stamp < self.last_published + self.publish_period_ns:
                continue
            self.last_published = stamp
            out.append((stamp, self.merge_at(stamp)))
        self.prune()
        return out

    def sent(self, now: int) -> None:
        """A ``/map`` went out at ROS time ``now`` (ns): the ``republish_period`` restarts."""
        self.last_sent = now

    def republish(self, now: int) -> Optional[Tuple[int, np.ndarray]]:
        """``(now, merge)`` when ``republish_period`` > 0 and no ``/map`` was :meth:`sent` in the
        ``republish_period`` before ``now`` (ROS time, ns), else ``None``: the current merge
        again, to be stamped ``now`` (and :meth:`sent`). ROS time going back (a restarted
        simulator) restarts the period."""
        if self.republish_period_ns <= 0 or self.merged_grid is None or self.last_sent is None:
            return None
        if now < self.last_sent:
            self.last_sent = now
            return None
        if now - self.last_sent < self.republish_period_ns:
            return None
        return now, self.merged_grid.copy()

    def merge_at(self, stamp: int) -> np.ndarray:
        """The merge of ``stamp`` (a fresh array equal to :meth:`merged`), updated incrementally
        from the last one. Merges go in stamp order, so each robot's newest map at or before the
        stamp only moves forward (or appears); a map that differs from the robot's previous one
        recomputes just the cells where they differ."""
        dirty = []
        for name, maps in self.maps.items():
            usable = [s for s in maps if s <= stamp]
            if not usable:
                continue
            s = max(usable)
            grid = maps[s]
            previous = self.current.get(name)
            if previous is not None and previous[1] is grid:
                continue
            self.current[name] = (s, grid)
            if self.merged_grid is None:
                continue
            flat = grid.reshape(-1)
            if previous is None:
                dirty.append(np.flatnonzero(flat >= 0))
            else:
                dirty.append(np.flatnonzero(previous[1].reshape(-1) != flat))
        if not self.current:
            raise ValueError("no robot map to merge")
        if self.merged_grid is None:
            grids = [g for _, g in self.current.values()]
            self.merged_grid = np.array(grids[0], dtype=np.int8) if len(grids) == 1 \
                else np.maximum.reduce(grids).astype(np.int8)
        elif dirty:
            cells = np.unique(np.concatenate(dirty))
            if cells.size:
                values = np.full(cells.size, -1, dtype=np.int8)
                for _, g in self.current.values():
                    np.maximum(values, g.reshape(-1)[cells], out=values)
                self.merged_grid.reshape(-1)[cells] = values
        return self.merged_grid.copy()

    def merged(self, stamp: Optional[int] = None) -> np.ndarray:
        """Cell-wise max of each robot's newest map stamped at or before ``stamp`` (default:
        its newest map), computed from scratch: the reference :meth:`merge_at` is checked
        against."""
        grids = []
        for maps in self.maps.values():
            usable = [s for s in maps if stamp is None or s <= stamp]
            if usable:
                grids.append(maps[max(usable)])
        if not grids:
            raise ValueError("no robot map to merge")
        return np.array(grids[0], dtype=np.int8) if len(grids) == 1 else np.maximum.reduce(grids)

    def prune(self) -> None:
        """Keep, per robot, its newest map at or before the oldest merge still to come, and the
        newer ones."""
        floor = min(self.pending) if self.pending else self.last_processed
        if floor is None:
            return
        for maps in self.maps.values():
            older = [s for s in maps if s <= floor]
            for s in older:
                if s != max(older):
                    del maps[s]


def wait_for_param(names: List[str]) -> Optional[List[str]]:
    """``~wait_for``: the robots of ``~robots`` a merge waits for (default: every one)."""
    value = rospy.get_param("~wait_for", None)
    if value is None:
        return None
    if not isinstance(value, list) or not all(isinstance(v, str) and v in names for v in value):
        raise ValueError(f"~wait_for must be a list of robots of ~robots ({names}), got {value!r}")
    return list(value)


def in_frame(geometry: GridGeometry, pose: Tuple[float, float, float]) -> GridGeometry:
    """``geometry`` with its origin expressed in the frame where its own frame sits at ``pose``."""
    x, y, yaw = pose
    ox, oy, oyaw = geometry.origin
    c, s = math.cos(yaw), math.sin(yaw)
    return GridGeometry(geometry.width, geometry.height, geometry.resolution,
                        (x + c * ox - s * oy, y + s * ox + c * oy, yaw + oyaw))


def placement_grid() -> Optional[GridGeometry]:
    """``~grid_width`` > 0: the fixed grid (``~grid_origin`` [x, y], ``~grid_width`` x
    ``~grid_height`` m, ``~grid_resolution`` m) every robot map is placed on by its own origin
    (robot maps whose size and origin differ and change: slam_toolbox's); None: the robot maps
    must share one grid."""
    width = read_number("~grid_width", 0.0, minimum=0.0)
    if width == 0:
        return None
    height = read_number("~grid_height", width, positive=True)
    resolution = read_number("~grid_resolution", 0.05, positive=True)
    origin = rospy.get_param("~grid_origin", [0.0, 0.0])
    if not (isinstance(origin, (list, tuple)) and len(origin) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in origin)):
        raise ValueError(f"~grid_origin must be [x, y] in metres, got {origin!r}")
    return GridGeometry(int(round(width / resolution)), int(round(height / resolution)),
                        float(resolution), (float(origin[0]), float(origin[1]), 0.0))


class MapMergeNode:
    """Subscribes ``<robot>/map`` for each of ``~robots``; publishes (latched) ``map``."""

    def __init__(self) -> None:
        self.names = robot_names_param(rospy.get_param("~robots", 1))
        self.frame_id = str(rospy.get_param("~global_frame", "")).lstrip("/")
        self.merger = MapMerger(self.names,
                                read_number("~robot_timeout", 3.0, positive=True),
                                read_number("~wait_timeout", 1.0, positive=True),
                                read_number("~publish_period", 0.0, minimum=0.0),
                                read_number("~republish_period", 0.0, minimum=0.0),
                                wait_for_param(self.names))
        self.place_geometry = placement_grid()
        if self.place_geometry is not None:
            if not self.frame_id:
                raise ValueError("~grid_width > 0 needs ~global_frame: the frame the robot maps "
                                 "are placed in")
            # the robot map frames hang off the team frame by static transforms (world_frames):
            # /tf_static only, not the 50 Hz /tf of every robot
            self.static_tf = tf2_ros.Buffer()
            self.tf_sub = rospy.Subscriber("/tf_static", TFMessage, self.on_static_tf,
                                           queue_size=10)
        self.lock = threading.Lock()
        self.grid_class = numpy_grid_class()
        self.frame = self.frame_id or "map"
        self.pub = rospy.Publisher("map", self.grid_class, queue_size=5, latch=True)
        self.subs = [rospy.Subscriber(f"{name}/map", self.grid_class,
                                      lambda msg, n=name: self.on_map(n, msg), queue_size=5)
                     for name in self.names]
        self.timer = threading.Thread(target=self.watch_timeouts, daemon=True,
                                      name="map_merge_timeouts")
        self.timer.start()
        rospy.loginfo("map_merge_node: merging %s into %s",
                      ", ".join(f"{n}/map" for n in self.names), self.pub.resolved_name)

    def on_static_tf(self, msg: TFMessage) -> None:
        for transform in msg.transforms:
            self.static_tf.set_transform_static(transform, "map_merge_node")

    def frame_pose(self, frame: str) -> Optional[Tuple[float, float, float]]:
        """``frame`` in ``~global_frame`` as (x, y, yaw), from the static tf; None if unknown."""
        if frame in ("", self.frame_id):
            return (0.0, 0.0, 0.0)
        try:
            t = self.static_tf.lookup_transform(self.frame_id, frame, rospy.Time(0)).transform
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException):
            return None
        return (t.translation.x, t.translation.y, yaw_of(t.rotation))

    def on_map(self, name: str, msg) -> None:
        wall = time.monotonic()
        try:
            grid = grid_of(msg)
            problems = []
        except ValueError as exc:
            grid, problems = None, [str(exc)]
        geometry = grid_geometry(msg)
        if grid is not None and self.place_geometry is not None:
            # a SLAM map (its own frame, size and origin, growing) read in the team's fixed grid
            pose = self.frame_pose(msg.header.frame_id.lstrip("/"))
            if pose is None:
                rospy.logerr_throttle(10.0, f"map_merge_node: dropping {name}/map: no static tf "
                                      f"{self.frame_id} -> {msg.header.frame_id!r} (world_frames "
                                      "publishes it from the robots' initial poses)")
                return
            grid = place_grid(grid, in_frame(geometry, pose), self.place_geometry)
            geometry = self.place_geometry
        with self.lock:
            if grid is not None:
                problems = self.merger.check_geometry(geometry)
            if problems:
                rospy.logerr_throttle(10.0, f"map_merge_node: rejected {name}/map: "
                                      + "; ".join(problems) + " (robot maps must share one grid)")
                due = self.merger.reject(name, wall)
            else:
                self.frame = self.frame_id or msg.header.frame_id.lstrip("/") or "map"
                due = self.merger.feed(name, grid, msg.header.stamp.to_nsec(), geometry, wall)
            self.publish(due)

    def watch_timeouts(self) -> None:
        # guarded: under a hostile /clock (past 2**32 s) a republication fails to serialise,
        # and the thread, which also publishes the merges that waited too long, must go on
        step = guarded(self.publish_waiting, "map_merge_node: timeouts and republication")
        while not rospy.is_shutdown():
            time.sleep(0.05)
            step()

    def publish_waiting(self) -> None:
        """The merges that waited ``~wait_timeout``, and the ``~republish_period``'s."""
        with self.lock:
            self.publish(self.merger.due(time.monotonic()))
            again = self.merger.republish(rospy.Time.now().to_nsec())
            if again is not None:
                self.publish([again])

    def publish(self, due) -> None:
        for name in self.merger.newly_silent:
            rospy.logwarn(f"map_merge_node: no {name}/map within {self.merger.wait_timeout:g} s "
                          "(wall); merging without waiting for it until it sends one again")
        self.merger.newly_silent.clear()
        g = self.merger.geometry
        for stamp_ns, grid in due:
            stamp = rospy.Time(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
            self.pub.publish(occupancy_grid(grid, g.resolution, g.origin, self.frame, stamp,
                                            self.grid_class))
        if due:
            self.merger.sent(rospy.Time.now().to_nsec())


def main() -> int:
    """Entry point of ``rosrun coexplore map_merge_node``."""
    return run_node("map_merge_node", MapMergeNode)
