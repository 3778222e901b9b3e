"""map_merge_node: ``/map`` as the cell-wise maximum of the robots' ``robot_i/map`` (DESIGN §7).

With known initial poses every robot map shares one grid (size, resolution, origin), so the merge
is ``numpy.maximum`` over the latest map of every robot: occupied (100) > free (0) > unknown (-1).
The first accepted map fixes the geometry; a map of another size, resolution or origin is
rejected with a (throttled) error and that robot is left out until it sends a matching one.

When to publish: once every robot that is *awaited* has sent a map since the last publication;
the merged map is stamped with the newest of those maps. A robot is awaited unless it is known to
be silent -- it has never sent a map and the node already gave up waiting for it, or its newest
map is more than ``~robot_timeout`` (sim time) older than the newest map of the team, or it
missed a publication by ``~wait_timeout`` (wall clock). A silent robot's last map stays in the
merge; it is awaited again as soon as it sends a map. So with the simulator, which publishes all
robot maps with one stamp, one ``/map`` is published per stamp (in lockstep: one per planning
tick, stamped with the tick), and late or killed robots cost at most one ``~wait_timeout``.
The ROS API is documented in ``docs/ros_nodes.md``.
"""
from __future__ import annotations

import threading
import time
from typing import Dict, List, Optional, Set

import numpy as np
import rospy

from coexplore.ros.conversions import (GridGeometry, grid_geometry, grid_of, numpy_grid_class,
                                       occupancy_grid)
from coexplore.ros.run_setup import read_number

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

    Stamps are integer nanoseconds (exact, like ROS times). ``feed`` returns the stamp to publish
    now, or None; ``due_by_timeout`` does the same for the wall-clock fallback. ``merged`` is the
    cell-wise max of every robot's map. ``robot_timeout`` is in seconds of sim time,
    ``wait_timeout`` in wall-clock seconds.
    """

    def __init__(self, names: List[str], robot_timeout: float, wait_timeout: float) -> None:
        self.names = list(names)
        self.robot_timeout_ns = int(round(float(robot_timeout) * 1e9))
        self.wait_timeout = float(wait_timeout)
        self.geometry: Optional[GridGeometry] = None
        self.grids: Dict[str, np.ndarray] = {}
        self.stamps: Dict[str, int] = {}
        self.fresh: Set[str] = set()
        self.silent: Set[str] = set()
        self.pending_since: Optional[float] = None   # wall time of the first fresh map

    def check_geometry(self, geometry: GridGeometry) -> List[str]:
        """What differs from the merge's geometry (the first accepted map's)."""
        if self.geometry is None:
            return []
        return geometry.differences(self.geometry)

    def feed(self, name: str, grid: np.ndarray, stamp: int, geometry: GridGeometry,
             wall: float) -> Optional[int]:
        """A map from robot ``name``; returns the stamp to publish or None."""
        if self.geometry is None:
            self.geometry = geometry
        self.grids[name] = grid
        self.stamps[name] = stamp
        self.fresh.add(name)
        self.silent.discard(name)
        if self.pending_since is None:
            self.pending_since = wall
        return self.stamp_if_complete()

    def reject(self, name: str) -> None:
        """Robot ``name`` sent a map that cannot be merged: do not wait for it."""
        self.silent.add(name)

    def awaited(self) -> List[str]:
        """Robots whose next map a publication waits for."""
        newest = max(self.stamps.values()) if self.stamps else 0
        out = []
        for name in self.names:
            if name in self.silent:
                continue
            stamp = self.stamps.get(name)
            if stamp is not None and stamp < newest - self.robot_timeout_ns:
                continue
            out.append(name)
        return out

    def stamp_if_complete(self) -> Optional[int]:
        if not self.fresh or any(n not in self.fresh for n in self.awaited()):
            return None
        return self.published()

    def due_by_timeout(self, wall: float) -> Optional[int]:
        """After ``wait_timeout`` of waiting: mark the missing robots silent and publish."""
        if self.pending_since is None or not self.fresh or \
                wall - self.pending_since < self.wait_timeout:
            return None
        for name in self.awaited():
            if name not in self.fresh:
                self.silent.add(name)
        return self.published()

    def missing(self) -> List[str]:
        return [n for n in self.awaited() if n not in self.fresh]

    def published(self) -> int:
        stamp = max(self.stamps[n] for n in self.fresh)
        self.fresh.clear()
        self.pending_since = None
        return stamp

    def merged(self) -> np.ndarray:
        grids = list(self.grids.values())
        if len(grids) == 1:
            return np.array(grids[0], dtype=np.int8)
        return np.maximum.reduce(grids)


class MapMergeNode:
    """Subscribes ``<robot>/map`` for each of ``~robots``; publishes (latched) ``map``."""

    def __init__(self) -> None:
        self.names = robot_names_param(rospy.get_param("~robots", 1))
        self.frame_id = str(rospy.get_param("~global_frame", "")).lstrip("/")
        self.merger = MapMerger(self.names,
                                read_number("~robot_timeout", 3.0, positive=True),
                                read_number("~wait_timeout", 1.0, positive=True))
        self.lock = threading.Lock()
        self.grid_class = numpy_grid_class()
        self.last_header = None
        self.warned: Set[str] = set()
        self.pub = rospy.Publisher("map", self.grid_class, queue_size=5, latch=True)
        self.subs = [rospy.Subscriber(f"{name}/map", self.grid_class,
                                      lambda msg, n=name: self.on_map(n, msg), queue_size=5)
                     for name in self.names]
        self.timer = threading.Thread(target=self.watch_timeouts, daemon=True,
                                      name="map_merge_timeouts")
        self.timer.start()
        rospy.loginfo("map_merge_node: merging %s into %s", ", ".join(f"{n}/map" for n in self.names),
                      self.pub.resolved_name)

    def on_map(self, name: str, msg) -> None:
        try:
            grid = grid_of(msg)
        except ValueError as exc:
            rospy.logerr_throttle(10.0, f"map_merge_node: rejected {name}/map: {exc}")
            with self.lock:
                self.merger.reject(name)
            return
        geometry = grid_geometry(msg)
        with self.lock:
            problems = self.merger.check_geometry(geometry)
            if problems:
                rospy.logerr_throttle(10.0, f"map_merge_node: rejected {name}/map: "
                                      + "; ".join(problems) + " (robot maps must share one grid)")
                self.merger.reject(name)
                stamp = self.merger.stamp_if_complete()
            else:
                self.last_header = msg.header
                stamp = self.merger.feed(name, grid, msg.header.stamp.to_nsec(), geometry,
                                         time.monotonic())
            if stamp is not None:
                self.publish(stamp)

    def watch_timeouts(self) -> None:
        while not rospy.is_shutdown():
            time.sleep(0.05)
            with self.lock:
                missing = self.merger.missing()
                stamp = self.merger.due_by_timeout(time.monotonic())
                if stamp is not None:
                    for name in missing:
                        rospy.logwarn(f"map_merge_node: {name}/map did not come within "
                                      f"{self.merger.wait_timeout:g} s (wall); merging without "
                                      "it until it sends a map again")
                    self.publish(stamp)

    def publish(self, stamp_ns: int) -> None:
        g = self.merger.geometry
        header = self.last_header
        frame = self.frame_id or (header.frame_id if header is not None else "map") or "map"
        stamp = rospy.Time(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
        msg = occupancy_grid(self.merger.merged(), g.resolution, g.origin, frame, stamp,
                             self.grid_class)
        self.pub.publish(msg)


def main() -> int:
    """Entry point of ``rosrun coexplore map_merge_node``."""
    rospy.init_node("map_merge_node")
    try:
        MapMergeNode()
    except ValueError as exc:
        rospy.logfatal(f"map_merge_node: {exc}")
        return 1
    rospy.spin()
    return 0
