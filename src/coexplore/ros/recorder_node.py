"""recorder_node: records a simulated ROS run like ``coexplore run`` does, then ends the launch.

It builds the run's :class:`coexplore.sim.Episode` from the simulator's parameters (``~sim_node``
namespace, see :mod:`coexplore.ros.run_setup`; allocator and frontier settings from
``~allocator_node`` / ``~frontier_node``), so it knows the world's ground truth, the start poses
and therefore the explorable cells. While the run goes it keeps time-stamped histories of:

- coverage (the engine's coverage function: known cells of the team map among the explorable
  cells) of every set of ``robot_i/map`` with one stamp, merged by cell-wise max as
  map_merge_node does (the robot maps come every second, while ``/map`` is one per planning tick
  in lockstep), which gives t_90 / t_95 / t_99 at the engine's 1 s resolution. Maps may clear
  (fidelity ``stage``), so coverage counts the cells the team map has ever known, as the engine's
  ever-known mask: a cell counts from the earliest stamp of any robot map that knew it
  (:class:`FirstKnown`; the same for any order the robots' maps arrive in, so a robot map that
  comes late, after its teammates' later maps, still counts at its own stamp);
- the frontier count of every ``coexplore/frontiers``;
- each robot's travelled distance and trajectory from ``robot_i/base_pose_ground_truth``;
- the goals sent on ``robot_i/move_base/goal`` and the planning cycle time (wall time from the
  last robot map of a stamp to the ``coexplore/assignment`` with that stamp: merge, frontiers
  and allocation).
- sim_node's robot-robot statistics on ``coexplore/sim_stats`` (the summary's
  ``proximity_fraction`` and ``robot_blocks``, counted by the simulator as in ``coexplore run``).

On ``coexplore/exploration_done`` (the run completes at the planning tick that declared it:
``t_complete``) or when sim time reaches ``~max_time`` it writes ``summary.json``,
``series.csv`` (the 5 s samples; the formats of ``coexplore run``), ``goals.csv`` and ``map.png``
into ``~results_dir`` (each written to a temporary file and renamed), prints the summary as one
JSON line, publishes ``coexplore/metrics`` one last time and exits; it is ``required`` in
``launch/sim.launch``, so the launch ends with it. ROS API: docs/ros_api.md.

A run survives its nodes (issue 11): ``goals.csv`` and ``series.csv`` grow while the run goes
(each goal as it is sent, each 5 s sample once its data is in), so a crash loses nothing recorded;
on SIGINT/SIGTERM (Ctrl-C, roslaunch ending because a required node died) and on
``coexplore/run_failed`` (sim_node: the lockstep graph is broken) the summary is written with
``completed: false``, ``outcome`` ``interrupted`` or ``failed`` and the reason in ``end_reason``.
Completion is not taken from whoever
publishes on ``coexplore/exploration_done``: only the allocator's message counts (its ROS node
name), confirmed by the allocator's assignment of that tick, which assigns no robot a goal.
"""
from __future__ import annotations

import bisect
import json
import math
import os
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Set, Tuple

import numpy as np
import rospy
from move_base_msgs.msg import MoveBaseActionGoal
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, String

from coexplore import atomic
from coexplore.allocation import SHARED_RULES
from coexplore.allocation.teammates import team_done
from coexplore.evaluation.done_check import DoneCheckRules, check_done
from coexplore.evaluation.false_done import FALSE_DONE_SHARE, is_false_done
from coexplore.frontiers import min_size_cells
from coexplore.msg import Assignment, FrontierArray, SimStats, TeamReport
from coexplore.ros.allocator_node import strategy_from_params
from coexplore.ros.conversions import (GridGeometry, assignment_goals, grid_geometry, grid_of,
                                       numpy_grid_class, place_grid, team_report_of, yaw_of)
from coexplore.ros.map_merge_node import MapMerger
from coexplore.ros.node import read_bool, read_number, run_node
from coexplore.ros.run_setup import episode_from_params
from coexplore.ros.message_checks import pose_problem
from coexplore.ros.senders import (SenderClock, accept_from, is_from, resolve_node_name,
                                  sender_of)
from coexplore.sim.engine import EpisodeResult
from coexplore.sim.relay import CommMeasures

__all__ = ["RecorderNode", "History", "main"]

#: allocator_node / frontier_node parameters that are also engine parameters (same names).
ALLOCATOR_KEYS = SHARED_RULES + ("look_limit", "look_settle")
FRONTIER_KEYS = ("min_frontier_size", "end_unknown_area", "end_view_distance", "distance_downsample")
#: How long (wall s) after exploration_done to wait for the assignment of the deciding tick.
DONE_GRACE = 2.0
#: A done claim is checked against the merge of its own tick's robot maps: it waits until every
#: robot that is not gone (map_merge_node's rule) has sent a map stamped at or after the tick,
#: however long a loaded machine takes. Only a robot that died within ``robot_timeout`` of the
#: tick (it never sends that map, and is not gone yet) is waited for this long (wall s) at most.
DONE_MAPS_WAIT = 60.0
#: A robot without ground truth for this long (wall s) is not waited for at the end (killed).
QUIET = 0.5
#: At most this long (wall s) the end waits for the robots' poses up to the end time.
CATCH_UP = 5.0
#: ``outcome`` of the runs that ended as planned (the engine's); a run that ended early is
#: ``interrupted`` (SIGINT/SIGTERM/shutdown) or ``failed`` (coexplore/run_failed, a refused done).
PLANNED_OUTCOMES = ("completed", "gave_up", "max_time", "idle")
INTERRUPTED, FAILED, IDLE = "interrupted", "failed", "idle"
#: metres a robot must move within ``~idle_timeout`` for the run not to count as idle
IDLE_MOTION = 0.1


class History:
    """Values with non-decreasing integer-nanosecond stamps; ``at(t)`` = the latest value stamped
    at or before ``t`` (``default`` before the first)."""

    def __init__(self, default: Any = None) -> None:
        self.stamps: List[int] = []
        self.values: List[Any] = []
        self.default = default

    def add(self, stamp_ns: int, value: Any) -> None:
        if self.stamps and stamp_ns < self.stamps[-1]:
            return   # out of order (a late duplicate): keep the history monotone
        if self.stamps and stamp_ns == self.stamps[-1]:
            self.values[-1] = value
            return
        self.stamps.append(stamp_ns)
        self.values.append(value)

    def at(self, stamp_ns: int) -> Any:
        k = bisect.bisect_right(self.stamps, stamp_ns)
        return self.values[k - 1] if k else self.default

    def last(self) -> Any:
        return self.values[-1] if self.values else self.default


def write_atomically(path: Path, write: Callable[[Path], Any]) -> Path:
    """``write(tmp)`` to a temporary file next to ``path`` (same suffix), fsync, rename
    (:func:`coexplore.atomic.target`)."""
    with atomic.target(path) as tmp:
        write(tmp)
    return path


def ns(t: float) -> int:
    """Seconds -> integer nanoseconds."""
    return int(round(t * 1e9))


class FirstKnown:
    """Per explorable cell, the earliest stamp (ns) at which a robot map knew it (free or
    occupied). The team map is the cell-wise max of the robot maps and a cell is known in the max
    iff it is known in one of them, so the cells that the merges of the stamps up to ``t`` have
    known are exactly those with a first stamp ``<= t``: coverage with an ever-known mask, computed
    from the robot maps in whatever order they arrive."""

    NEVER = np.iinfo(np.int64).max

    def __init__(self, explorable: np.ndarray) -> None:
        self.cells = np.flatnonzero(np.asarray(explorable, dtype=bool).reshape(-1))
        self.first = np.full(self.cells.size, self.NEVER, dtype=np.int64)
        self._sorted: Optional[np.ndarray] = None

    def add(self, stamp_ns: int, grid: np.ndarray) -> None:
        """A robot map stamped ``stamp_ns`` (the world's shape)."""
        known = grid.reshape(-1)[self.cells] >= 0
        np.minimum(self.first, np.where(known, np.int64(stamp_ns), self.NEVER), out=self.first)
        self._sorted = None

    def sorted(self) -> np.ndarray:
        if self._sorted is None:
            self._sorted = np.sort(self.first)
        return self._sorted

    def coverage_at(self, stamp_ns: int) -> float:
        """The fraction of explorable cells known by a robot map stamped at or before it."""
        if not self.cells.size:
            return 0.0
        return int(np.searchsorted(self.sorted(), stamp_ns, side="right")) / self.cells.size

    def reached(self, level: float) -> Optional[int]:
        """The first stamp at which coverage reaches ``level`` (1e-12 slack, as the engine);
        None when it never does."""
        n = self.cells.size
        if not n:
            return None
        need = max(1, math.ceil((level - 1e-12) * n))
        while need > 1 and (need - 1) / n >= level - 1e-12:
            need -= 1
        while need <= n and need / n < level - 1e-12:
            need += 1
        if need > n or self.sorted()[need - 1] == self.NEVER:
            return None
        return int(self.sorted()[need - 1])


class RobotTrack:
    """Distance travelled and trajectory of one robot from its ground-truth odometry."""

    def __init__(self, start) -> None:
        self.distance = History(0.0)
        self.total = 0.0
        self.last_xy = (float(start[0]), float(start[1]))
        self.pose = tuple(map(float, start))
        self.points: List[Tuple[float, float]] = [self.last_xy]
        self.last_wall = -math.inf

    def on_pose(self, stamp_ns: int, x: float, y: float, yaw: float) -> None:
        step = math.hypot(x - self.last_xy[0], y - self.last_xy[1])
        if step > 0:
            self.total += step
            self.last_xy = (x, y)
            self.points.append((x, y))
        self.pose = (x, y, yaw)
        self.distance.add(stamp_ns, self.total)
        self.last_wall = time.monotonic()

    def caught_up(self, stamp_ns: int, wall: float) -> bool:
        """Whether the pose of ``stamp_ns`` is in (or the robot went quiet: killed)."""
        stamps = self.distance.stamps
        return bool(stamps) and stamps[-1] >= stamp_ns or wall - self.last_wall > QUIET


def frontier_length(name: str, default: float) -> float:
    """A frontier_node length parameter (m) read as frontier_node reads it: an invalid value
    (not a non-negative finite number) is warned about and replaced by the default."""
    try:
        return read_number(name, default, minimum=0.0)
    except ValueError as exc:
        rospy.logwarn(f"recorder_node: {exc}; using {default} as frontier_node does")
        return default


class RecorderNode:
    """See the module docstring."""

    def __init__(self) -> None:
        sim_ns = str(rospy.get_param("~sim_node", "sim_node"))
        allocator_ns = str(rospy.get_param("~allocator_node", "allocator_node"))
        frontier_ns = str(rospy.get_param("~frontier_node", "frontier_node"))
        extra: Dict[str, Any] = {}
        for ns_name, keys in ((allocator_ns, ALLOCATOR_KEYS), (frontier_ns, FRONTIER_KEYS)):
            for key in keys:
                if rospy.has_param(f"{ns_name}/{key}"):
                    extra[key] = rospy.get_param(f"{ns_name}/{key}")
        strategy = strategy_from_params(rospy.get_param(f"{allocator_ns}/strategy", "coexplore"),
                                        rospy.get_param(f"{allocator_ns}/strategy_spec", ""))
        default_max_time = float(rospy.get_param(f"{sim_ns}/max_time", 1800.0))
        self.max_time = read_number("~max_time", default_max_time, positive=True)
        extra["max_time"] = self.max_time
        self.episode = episode_from_params(sim_ns, strategy=strategy, extra_overrides=extra)
        ep = self.episode
        self.params = ep.params
        self.world = ep.world
        #: frontier_node's configuration space (its parameters and defaults): the done check
        #: decides reachability as frontier_node does (robot disc, viewpoint rule), so a frontier
        #: the robots' disc cannot reach does not contradict a legitimate done
        self.footprint_radius = frontier_length(f"{frontier_ns}/footprint_radius", 0.18)
        self.view_distance = frontier_length(f"{frontier_ns}/view_distance", 2.0)
        self.lockstep = read_bool(f"{sim_ns}/lockstep", False)  # as sim_node reads it
        self.realtime_factor = float(rospy.get_param(f"{sim_ns}/realtime_factor", 1.0))
        #: ~strategy_name names an explorer that is not allocator_node (explore_lite)
        self.strategy_name = str(rospy.get_param("~strategy_name", "")).strip() or \
            ep.strategy.name or str(ep.strategy.to_spec().get("name", ""))
        # Checked now, not when the run is over: an unusable directory would lose the whole run.
        self.results_dir = prepare_results_dir(
            self.resolve_results_dir(str(rospy.get_param("~results_dir", ""))))
        # the run's explorable and achievable cells, prepared as the engine prepares them
        self.explorable, self.n_explorable = ep.prepared.explorable, ep.prepared.n_explorable
        self.n_achievable = ep.prepared.n_achievable
        self.world_geometry = GridGeometry(self.world.width, self.world.height,
                                           float(self.world.resolution),
                                           tuple(float(v) for v in self.world.origin))
        #: robot maps on another grid (SLAM's) are resampled onto the world's (their frame is
        #: taken to coincide with the world's: real_stack_sim.launch's frames)
        self.place_maps = read_bool("~place_maps", False)
        #: > 0: the run ends (outcome ``idle``) once neither the team's known area grew nor any
        #: robot moved 0.1 m for this long (sim s): a navigation stack's explorer that stopped
        #: (explore_lite ends so, with no message)
        self.idle_timeout = read_number("~idle_timeout", 0.0, minimum=0.0)
        #: a completed run below this share of its achievable coverage is a false done (the
        #: summary's ``false_done``: the team's declared end is not true of the world)
        self.false_done_share = read_number("~false_done_share", FALSE_DONE_SHARE, positive=True)
        if self.false_done_share > 1.0:
            raise ValueError(f"~false_done_share must be in (0, 1], got {self.false_done_share!r}")
        self.last_growth_ns = 0
        self.last_known = 0.0

        self.lock = threading.Lock()
        self.names = [f"robot_{i}" for i in range(ep.n_robots)]
        self.tracks = [RobotTrack(s) for s in ep.starts]
        self.first_known = FirstKnown(self.explorable)
        self.frontiers = History(0)
        self.sim_stats = History(None)     # (robot_steps, near_steps, robot_blocks)
        self.reachable = History(0)
        self.reachable_by_stamp: Dict[int, int] = {}
        #: the coverage of each merge as it was recorded (live; the final values are
        #: first_known's: a robot map may still come for an earlier stamp)
        self.coverage = History(0.0)
        self.map_wall: Dict[int, float] = {}
        self.cycle_ms: List[float] = []
        self.n_ticks = 0
        self.tick_stamps: Set[int] = set()   # decentralised: the ticks already counted
        self.goals: List[Tuple[int, str, float, float, float]] = []
        self.assignments: List[Tuple[int, bool, float]] = []   # stamp, no goals at all, wall
        self.last_grid: Optional[np.ndarray] = None
        self.merger = MapMerger(self.names, read_number("~robot_timeout", 3.0, positive=True),
                                read_number("~wait_timeout", 1.0, positive=True))
        self.done_wall: Optional[float] = None
        self.wall_start: Optional[float] = None
        self.finished = False
        self.status = ""   # the latest coexplore/exploration_status
        self.allocator_name = resolve_node_name(allocator_ns)
        self.sim_name = resolve_node_name(sim_ns)
        self.frontier_name = resolve_node_name(frontier_ns)
        #: sim time from sim_node's /clock only (a foreign /clock must not end the run)
        self.sim_clock = SenderClock(self.sim_name, "recorder_node")
        self.failure: Optional[str] = None          # coexplore/run_failed from sim_node
        self.shutdown_reason: Optional[str] = None  # SIGINT / SIGTERM / roslaunch ending
        rospy.core.add_preshutdown_hook(self.on_shutdown)
        self.live = LiveFiles(self.results_dir, ep.n_robots)
        self.samples_written = 0
        self.outcome: Optional[str] = None

        #: limited communication: the engine's communication measures (set below, before the
        #: subscribers that feed it; None until then: a robot map may come in between)
        self.comm: Optional[CommMeasures] = None
        self.metrics_pub = rospy.Publisher("coexplore/metrics", String, queue_size=10, latch=True)
        self.goal_subs = [
            rospy.Subscriber(f"{name}/move_base/goal", MoveBaseActionGoal,
                             lambda msg, n=name: self.on_goal(n, msg), queue_size=100)
            for name in self.names]
        self.subs = list(self.goal_subs)
        self.subs += [
            rospy.Subscriber("coexplore/assignment", Assignment, self.on_assignment,
                             queue_size=100),
            rospy.Subscriber("coexplore/frontiers", FrontierArray, self.on_frontiers,
                             queue_size=100),
            rospy.Subscriber("coexplore/exploration_done", Bool, self.on_done, queue_size=10),
            rospy.Subscriber("coexplore/sim_stats", SimStats, self.on_sim_stats, queue_size=100),
            rospy.Subscriber("coexplore/exploration_status", String, self.on_status,
                             queue_size=10),
            rospy.Subscriber("coexplore/run_failed", String, self.on_failed, queue_size=10),
        ]
        grid_class = numpy_grid_class()
        self.subs += [rospy.Subscriber(f"{name}/map", grid_class,
                                       lambda msg, n=name: self.on_robot_map(n, msg),
                                       queue_size=20)
                      for name in self.names]
        #: coordination decentralised: no central allocator; the run ends when every live
        #: robot's allocator that is still heard says it is done (teammates.team_done)
        self.decentralised = self.params.coordination == "decentralised"
        self.team_reports: Dict[str, Any] = {}
        self.team_timeout = read_number("~team_timeout", 3.0 * self.params.planning_period,
                                        positive=True)
        if self.decentralised:
            self.subs += [
                rospy.Subscriber(f"{name}/coexplore/team_report", TeamReport,
                                 lambda msg, n=name: self.on_team_report(n, msg), queue_size=20)
                for name in self.names]
            # the ticks: every robot's allocator plans each one (counted once per stamp); the
            # frontiers: the most any robot's frontier_node found at a tick (the engine: the
            # largest group's count)
            self.subs += [
                rospy.Subscriber(f"{name}/coexplore/assignment", Assignment,
                                 lambda msg, n=name: self.on_assignment(msg, n), queue_size=100)
                for name in self.names]
            self.subs += [
                rospy.Subscriber(f"{name}/coexplore/frontiers", FrontierArray,
                                 lambda msg, n=name: self.on_frontiers(msg, n), queue_size=100)
                for name in self.names]
        #: comm_return under decentralised (the engine's rule): the run is done only once every
        #: live robot hears the base station or its way back failed (robot_i/coexplore/returned
        #: of its return_node: the value, and since when, sim ns)
        self.returned: Optional[Dict[str, Tuple[bool, int]]] = None
        if self.decentralised and self.params.comm_return and self.params.limited_comm:
            self.returned = {}
            self.subs += [
                rospy.Subscriber(f"{name}/coexplore/returned", Bool,
                                 lambda msg, n=name: self.on_returned(n, msg), queue_size=10)
                for name in self.names]
        #: limited communication: the engine's communication measures (comm_relay_node's
        #: status, what reached the base station, each robot's own and knowledge maps)
        if self.params.limited_comm or self.decentralised:
            self.comm = CommMeasures(self.explorable, ep.n_robots)
            self.relay_name = resolve_node_name("comm_relay_node")
            self.subs.append(rospy.Subscriber("coexplore/comm_status", String,
                                              self.on_comm_status, queue_size=50))
            for k, name in enumerate(self.names):
                self.subs += [
                    rospy.Subscriber(f"base_station/team/{name}/map", grid_class,
                                     lambda msg, k=k: self.on_comm_map(k, msg, "base"),
                                     queue_size=5),
                    rospy.Subscriber(f"{name}/knowledge/map", grid_class,
                                     lambda msg, k=k: self.on_comm_map(k, msg, "knowledge"),
                                     queue_size=1)]
        # Last: sim_node's lockstep start waits for these subscribers (see sim_node); in
        # lockstep first for the goals' publishers, whose first goals would be lost otherwise
        if self.lockstep:
            self.wait_for_goal_publishers(read_number("~startup_timeout", 30.0, minimum=0.0))
        self.subs += [
            rospy.Subscriber(f"{name}/base_pose_ground_truth", Odometry,
                             lambda msg, k=k: self.on_truth(k, msg), queue_size=1000)
            for k, name in enumerate(self.names)]
        # matplotlib takes a second to import: do it while the run goes, not at its end
        threading.Thread(target=_import_matplotlib, daemon=True, name="warm_up").start()
        rospy.loginfo("recorder_node: %s, %s, %d robots, seed %d, max_time %g s -> %s",
                      self.world.name, self.strategy_name, ep.n_robots, ep.seed, self.max_time,
                      self.results_dir)

    def wait_for_goal_publishers(self, timeout: float) -> None:
        """Lockstep: until every ``robot_i/move_base/goal`` subscriber is connected to a
        publisher (the allocator driving that robot), at most ``timeout`` wall s. sim_node's
        first tick waits for the ground-truth subscribers made after this, so the goals of the
        first ticks reach goals.csv: the connection to the allocator's goal publisher is set
        up apart from sim_node's own (a lockstep run missed its first three goals in CI)."""
        deadline = time.monotonic() + timeout
        while not rospy.is_shutdown():
            missing = [n for n, sub in zip(self.names, self.goal_subs)
                       if not sub.get_num_connections()]
            if not missing:
                return
            if time.monotonic() >= deadline:
                rospy.logwarn(f"recorder_node: no publisher of {', '.join(missing)} move_base "
                              f"goals after {timeout:g} s; their goals until then are not "
                              "recorded")
                return
            time.sleep(0.02)

    def resolve_results_dir(self, text: str) -> Path:
        if text.strip():
            return Path(os.path.expanduser(text.strip()))
        home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
        ep = self.episode
        return Path(home) / "coexplore_results" / \
            f"{self.world.name}_{self.strategy_name}_{ep.n_robots}robots_seed{ep.seed}"

    # ---- inputs -------------------------------------------------------------------------------

    def on_truth(self, index: int, msg: Odometry) -> None:
        p = msg.pose.pose
        # distances and trajectories come from the simulator's ground truth only, and only
        # from usable poses (one pose at 1e308 made a distance of inf)
        problem = None if is_from(msg, self.sim_name) else \
            f"from {sender_of(msg) or 'an unknown node'} (not {self.sim_name})"
        problem = problem or pose_problem(p, "pose.pose")
        if problem is not None:
            # per call site: the texts carry the (random) values
            rospy.logwarn_throttle(10.0, f"recorder_node: ignoring {self.names[index]}/"
                                   f"base_pose_ground_truth: {problem}")
            return
        with self.lock:
            self.tracks[index].on_pose(msg.header.stamp.to_nsec(), p.position.x, p.position.y,
                                       yaw_of(p.orientation))

    def on_sim_stats(self, msg: SimStats) -> None:
        with self.lock:
            self.sim_stats.add(msg.header.stamp.to_nsec(),
                               (int(msg.robot_steps), int(msg.near_steps), int(msg.robot_blocks)))

    def on_robot_map(self, name: str, msg) -> None:
        wall = time.monotonic()
        try:
            grid = grid_of(msg)
        except ValueError as exc:
            rospy.logerr_throttle(10.0, f"recorder_node: dropping {name}/map: {exc}")
            return
        geometry = grid_geometry(msg)
        if geometry.differences(self.world_geometry):
            if not self.place_maps:
                rospy.logerr_throttle(10.0, f"recorder_node: {name}/map is not on the world's "
                                      "grid (" + "; ".join(geometry.differences(
                                          self.world_geometry)) + "); dropped (~place_maps: "
                                      "false)")
                return
            # a SLAM map (its own size and origin, in a frame that coincides with the world's)
            grid = place_grid(grid, geometry, self.world_geometry)
            geometry = self.world_geometry
        with self.lock:
            if self.comm is not None:
                self.comm.on_own_map(self.names.index(name), grid)
            self.first_known.add(msg.header.stamp.to_nsec(), grid)
            for stamp, merged in self.merger.feed(name, grid, msg.header.stamp.to_nsec(),
                                                  geometry, wall):
                self.record_coverage(stamp, merged, wall)

    def record_coverage(self, stamp: int, grid: np.ndarray, wall: float) -> None:
        """The team map of a stamp whose robot maps are in (lock held): live metrics, the last
        map, the cycle time. (The recorded coverage is :attr:`first_known`'s, final only at the
        end: a robot map may still come for this stamp.)"""
        value = self.first_known.coverage_at(stamp)
        if value > self.last_known:
            self.last_known, self.last_growth_ns = value, max(self.last_growth_ns, stamp)
        if self.wall_start is None:
            self.wall_start = wall
        self.map_wall[stamp] = wall
        for old in [s for s in self.map_wall if s < stamp - ns(30.0)]:
            del self.map_wall[old]   # stamps no assignment came for (maps between ticks)
        self.coverage.add(stamp, value)
        self.last_grid = grid
        distances = [float(t.distance.at(stamp)) for t in self.tracks]
        if not self.finished and not rospy.is_shutdown():
            self.metrics_pub.publish(String(data=json.dumps({
                "t": round(stamp * 1e-9, 9), "coverage": value,
                "n_frontiers": self.frontiers.at(stamp), "distance_total": float(sum(distances)),
                "distance_per_robot": distances})))

    def on_frontiers(self, msg: FrontierArray, planner: str = "") -> None:
        """frontier_node's FrontierArray (decentralised: robot ``planner``'s; the most of any
        robot's at a stamp count)."""
        node = resolve_node_name(f"{planner}/frontier_node") if planner else self.frontier_name
        if not accept_from(msg, node, "recorder_node",
                           f"{planner}/coexplore/frontiers" if planner else "coexplore/frontiers"):
            return
        n, m = len(msg.robot_names), len(msg.frontiers)
        reachable = 0
        if n * m and len(msg.distances) == n * m:
            # frontiers some robot reaches: > 0 at completion means the allocator had them all
            # blacklisted (its rule), so exploration ended with them open
            with np.errstate(invalid="ignore"):
                d = np.asarray(msg.distances, dtype=np.float64).reshape(n, m)
                reachable = int(np.count_nonzero((np.isfinite(d) & (d >= 0)).any(axis=0)))
        stamp = msg.header.stamp.to_nsec()
        with self.lock:
            if planner and self.frontiers.stamps and self.frontiers.stamps[-1] == stamp:
                m = max(m, self.frontiers.values[-1])
                reachable = max(reachable, self.reachable.values[-1])
            self.frontiers.add(stamp, m)
            self.reachable.add(stamp, reachable)
            # by exact stamp too: a completion is checked against the FrontierArray of its own
            # tick (History keeps no out-of-order stamps, and a foreign map may carry any stamp)
            self.reachable_by_stamp[stamp] = reachable
            if len(self.reachable_by_stamp) > 1000:
                del self.reachable_by_stamp[next(iter(self.reachable_by_stamp))]

    def on_assignment(self, msg: Assignment, planner: str = "") -> None:
        """An allocator's assignment: one planning tick (decentralised: ``planner``'s, each
        robot's allocator; a stamp counts once)."""
        wall = time.monotonic()
        stamp = msg.header.stamp.to_nsec()
        node = resolve_node_name(f"{planner}/allocator_node") if planner else self.allocator_name
        if not accept_from(msg, node, "recorder_node",
                           f"{planner}/coexplore/assignment" if planner else
                           "coexplore/assignment"):
            return
        if planner:
            with self.lock:
                if stamp in self.tick_stamps:
                    return
                self.tick_stamps.add(stamp)
        try:
            no_goals = all(g is None for g in assignment_goals(msg).values())
        except (ValueError, IndexError) as exc:
            rospy.logerr_throttle_identical(10.0, f"recorder_node: dropping a malformed "
                                            f"coexplore/assignment: {exc}")
            return
        with self.lock:
            self.n_ticks += 1
            self.assignments.append((stamp, no_goals, wall))
            start = self.map_wall.pop(stamp, None)
            if start is not None:
                self.cycle_ms.append((wall - start) * 1e3)

    def on_goal(self, name: str, msg: MoveBaseActionGoal) -> None:
        pose = msg.goal.target_pose
        goal = (pose.header.stamp.to_nsec(), name, float(pose.pose.position.x),
                float(pose.pose.position.y), yaw_of(pose.pose.orientation))
        with self.lock:
            self.goals.append(goal)
            if not self.finished:
                self.live.goal(goal)

    def on_done(self, msg: Bool) -> None:
        if not accept_from(msg, self.allocator_name, "recorder_node", "coexplore/exploration_done",
                           f"only {self.allocator_name} ends a run"):
            return
        with self.lock:
            if msg.data and self.done_wall is None:
                self.done_wall = time.monotonic()
            elif not msg.data:
                self.done_wall = None

    def on_returned(self, name: str, msg: Bool) -> None:
        """comm_return: robot ``name``'s return_node says whether it is back (hears the base
        station, or its way back failed)."""
        if not accept_from(msg, resolve_node_name(f"{name}/return_node"), "recorder_node",
                           f"{name}/coexplore/returned"):
            return
        with self.lock:
            held = self.returned.get(name)
            if held is None or held[0] != bool(msg.data):
                self.returned[name] = (bool(msg.data), ns(self.sim_clock.now()))

    def on_team_report(self, name: str, msg) -> None:
        """Decentralised: robot ``name``'s allocator's report (whether it is done)."""
        if not accept_from(msg, resolve_node_name(f"{name}/allocator_node"), "recorder_node",
                           f"{name}/coexplore/team_report"):
            return
        report = self.parsed(team_report_of, msg, f"{name}/coexplore/team_report")
        if report is not None:
            with self.lock:
                self.team_reports[name] = report

    @staticmethod
    def parsed(convert: Callable[[Any], Any], msg, what: str) -> Any:
        """``convert(msg)``, or None: a malformed message is logged (throttled, naming
        ``what``) and dropped."""
        try:
            return convert(msg)
        except (ValueError, KeyError, TypeError) as exc:
            rospy.logwarn_throttle_identical(10.0, f"recorder_node: dropping a malformed {what}: "
                                             f"{exc}")
            return None

    def on_comm_status(self, msg: String) -> None:
        """comm_relay_node's account of an exchange (limited communication)."""
        if not accept_from(msg, self.relay_name, "recorder_node", "coexplore/comm_status"):
            return
        def status(message):
            data = json.loads(message.data)
            return (data["linked_fraction"], [self.names.index(n) for n in data["dead"]],
                    int(data["bytes_exchanged"]))

        exchange = self.parsed(status, msg, "coexplore/comm_status")
        if exchange is not None:
            with self.lock:
                self.comm.on_status(*exchange)

    def on_comm_map(self, k: int, msg, kind: str) -> None:
        """A map delivered to the base station (``base``) or robot k's knowledge map."""
        grid = self.parsed(grid_of, msg, f"{kind} map of {self.names[k]}")
        if grid is None or grid.shape != self.explorable.shape:
            return   # not on the world's grid (the relay passes sim_node's maps on)
        with self.lock:
            if kind == "base":
                self.comm.on_base_map(self.sim_clock.now(), grid)
            else:
                self.comm.on_knowledge_map(k, grid)

    def team_completion(self) -> Optional[int]:
        """Decentralised (lock held): the stamp at which every live robot's allocator still
        heard is done (``teammates.team_done``), else None. Dead robots (their ground truth
        stopped) do not count."""
        newest = max((t.distance.stamps[-1] for t in self.tracks if t.distance.stamps),
                     default=0)
        live = [n for n, t in zip(self.names, self.tracks)
                if t.distance.stamps and newest - t.distance.stamps[-1] <= ns(1.0)]
        done = team_done(self.team_reports, live, self.sim_clock.now(), self.team_timeout)
        if done is None:
            return None
        back_since = ns(done.stamp)
        if self.returned is not None:   # comm_return: and every live robot is back
            held = [self.returned.get(n) for n in live]
            if not all(h is not None and h[0] for h in held):
                return None
            back_since = max([back_since] + [h[1] for h in held])
        heard = sorted(n for n in live if n in self.team_reports and
                       self.sim_clock.now() - self.team_reports[n].stamp <= self.team_timeout)
        self.status = (f"completed: every live robot's allocator heard is done "
                       f"({', '.join(heard)})" + (" and every live robot is back in the base "
                                                  "station's contact (comm_return)"
                                                  if self.returned is not None else ""))
        return back_since

    def on_status(self, msg: String) -> None:
        """allocator_node's ``<outcome>: <reason>`` (or ``exploring``), for the summary."""
        if not accept_from(msg, self.allocator_name, "recorder_node",
                           "coexplore/exploration_status"):
            return
        with self.lock:
            self.status = str(msg.data)

    def on_failed(self, msg: String) -> None:
        if not accept_from(msg, self.sim_name, "recorder_node", "coexplore/run_failed"):
            return
        with self.lock:
            self.failure = str(msg.data)[:500] or "run_failed"

    def on_shutdown(self, reason) -> None:
        """rospy pre-shutdown hook (SIGINT, SIGTERM, a shutdown request): spin() writes what was
        recorded, with the reason."""
        self.shutdown_reason = str(reason or "shutdown")

    def write_live_samples(self) -> None:
        """Appends the 5 s samples whose data is complete (lock held): coverage is known beyond
        the sample time and every robot's pose is in up to it."""
        if not self.coverage.stamps:
            return
        sample_ns = ns(self.params.sample_period)
        latest = self.coverage.stamps[-1]
        while True:
            t = self.samples_written * sample_ns
            if t >= latest or not all(track.distance.stamps and track.distance.stamps[-1] >= t
                                      for track in self.tracks):
                return
            distances = [float(track.distance.at(t)) for track in self.tracks]
            self.live.sample({"t": round(t * 1e-9, 9), "coverage": self.first_known.coverage_at(t),
                              "n_frontiers": int(self.frontiers.at(t)),
                              "distance_total": float(sum(distances)),
                              "distance_per_robot": distances})
            self.samples_written += 1

    # ---- the end ------------------------------------------------------------------------------

    def completion_stamp(self, wall: float) -> Optional[int]:
        """The stamp of the tick that declared exploration done: its assignment (published right
        after exploration_done) assigns nothing. None while it has not arrived yet, or when the
        recorded data contradicts the claim (see :meth:`done_contradicted`)."""
        stamp = None
        for tick, no_goals, arrived in self.assignments:
            if no_goals and arrived >= self.done_wall - 0.5:
                stamp = tick
                break
        if stamp is None and wall - self.done_wall > DONE_GRACE:
            stamp = self.frontiers.stamps[-1] if self.frontiers.stamps else ns(self.sim_clock.now())
        if stamp is not None and wall - self.done_wall <= DONE_MAPS_WAIT and \
                self.maps_missing(stamp, wall):
            # The done tick's robot maps are not all in yet: checking the claim against an older
            # map of a robot would find the frontiers that tick's scans closed (a loaded machine;
            # the merger's own merge of the stamp may have left a late robot out after its
            # wait_timeout of 1 wall s).
            return None
        if stamp is not None:
            problem = self.done_contradicted(stamp)
            if problem is not None:
                text = (f"exploration_done at t = {stamp * 1e-9:.1f} s not confirmed by the "
                        f"recorded data: {problem}")
                if self.lockstep:
                    # sim_node holds the clock on exploration_done: nothing would resume the run
                    self.failure = text
                else:
                    rospy.logwarn(f"recorder_node: {text}; the run goes on")
                self.done_wall = None
                return None
        return stamp

    def maps_missing(self, stamp: int, wall: float) -> List[str]:
        """Robots whose map of the done tick ``stamp`` has not come yet, and that are not gone:
        behind the team's newest map by ``robot_timeout`` of sim time and unheard of for
        ``wait_timeout`` of wall time (a killed robot). A robot merely late under load is
        waited for (the merger's ``silent`` does not count here)."""
        m = self.merger
        return [n for n in m.names   # (one that never sent a map will not send this one)
                if n in m.newest and m.newest[n] < stamp and not m.gone(n, wall)]

    def done_contradicted(self, stamp: int) -> Optional[str]:
        """Why the allocator's claim that exploration is done at the tick ``stamp`` does not hold
        (None: it holds), decided by :func:`coexplore.evaluation.done_check.check_done` on the
        tick's FrontierArray, the robots' merged map, their poses and frontier_node's rules.
        Which merge: in lockstep each robot's newest map at or before the tick is the /map the
        tick's frontiers came from (not the merger's last merge, which may lack a robot whose map
        came late); free-running, frontier_node may have used a newer /map than the tick's stamp,
        so only each robot's newest map can contradict the claim."""
        grid = None
        if self.last_grid is not None:
            try:
                grid = self.merger.merged(stamp if self.lockstep else None)
            except ValueError:   # no robot map at or before the tick left (pruned): the last
                grid = self.last_grid
        rules = DoneCheckRules(min_frontier_size=self.params.min_frontier_size,
                               distance_downsample=self.params.distance_downsample,
                               footprint_radius=self.footprint_radius,
                               view_distance=self.view_distance)
        verdict = check_done(self.reachable_by_stamp.get(stamp, 0), self.status, grid,
                             [t.pose for t in self.tracks], self.world, rules)
        if not verdict.checked:
            rospy.logwarn_throttle_identical(
                30.0, f"recorder_node: cannot check completion: {verdict.reason}")
        return None if verdict.confirmed else verdict.reason

    def spin(self) -> None:
        """Waits (wall clock) for the end of the run, then records it."""
        early: Optional[Tuple[str, str]] = None   # (outcome, end_reason)
        while not rospy.is_shutdown() and self.shutdown_reason is None:
            time.sleep(0.02)
            with self.lock:
                wall = time.monotonic()
                for stamp, merged in self.merger.due(wall):
                    self.record_coverage(stamp, merged, wall)
                self.write_live_samples()
                if self.failure is not None:
                    early = (FAILED, self.failure)
                    break
                if self.decentralised:
                    stamp = self.team_completion()
                    if stamp is not None:
                        break
                elif self.done_wall is not None:
                    stamp = self.completion_stamp(time.monotonic())
                    if stamp is not None:
                        break
                if self.sim_clock.now() >= self.max_time - 1e-9:
                    stamp = None
                    break
                idle = self.idle_reason()
                if idle is not None:
                    early = (IDLE, idle)
                    break
        else:
            early = (INTERRUPTED, f"interrupted ({self.shutdown_reason or 'shutdown'})")
        if early is not None:
            self.finish_early(*early)
            return
        end_ns = stamp if stamp is not None else ns(self.max_time)
        deadline = time.monotonic() + CATCH_UP
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:   # queued poses up to the end still count
                stats_in = bool(self.sim_stats.stamps) and self.sim_stats.stamps[-1] >= end_ns
                # decentralised, the end comes from the allocators' reports, which can overtake
                # the completing tick's assignment: n_ticks must count that tick too
                tick_in = stamp is None or not self.decentralised or \
                    any(s >= end_ns for s, _, _ in self.assignments[-4:])
                if stats_in and tick_in and \
                        all(t.caught_up(end_ns, time.monotonic()) for t in self.tracks):
                    break
            time.sleep(0.01)
        self.finish(stamp)

    def idle_reason(self) -> Optional[str]:
        """Why the run counts as idle (``~idle_timeout``; lock held), else None."""
        if self.idle_timeout <= 0:
            return None
        now_ns = ns(self.sim_clock.now())
        since_ns = now_ns - ns(self.idle_timeout)
        if since_ns < 0 or self.last_growth_ns > since_ns:
            return None
        if any(t.distance.at(now_ns) - t.distance.at(since_ns) >= IDLE_MOTION
               for t in self.tracks):
            return None
        return (f"idle: no new known cells since t = {self.last_growth_ns * 1e-9:.1f} s and no "
                f"robot moved {IDLE_MOTION:g} m in {self.idle_timeout:g} s (~idle_timeout)")

    def finish_early(self, outcome: str, reason: str) -> None:
        """The run ended before completion or max_time: write what was recorded up to the last
        sim time seen, with ``completed: false``, ``outcome`` and ``reason``."""
        rospy.logerr(f"recorder_node: the run ends early ({outcome}): {reason}; writing what was "
                     "recorded")
        end_ns = min(ns(self.max_time), max([ns(self.sim_clock.now())] + self.coverage.stamps[-1:]))
        self.finish(None, early=(outcome, reason), end_ns=end_ns)

    def finish(self, complete_ns: Optional[int], early: Optional[Tuple[str, str]] = None,
               end_ns: Optional[int] = None) -> Dict[str, Any]:
        """Writes the results; ``complete_ns``: the completing tick, None at max_time or when the
        run ended early (then ``early`` is its (outcome, end_reason), ``end_ns`` where it ended)."""
        with self.lock:
            completed = complete_ns is not None
            if end_ns is None:
                end_ns = complete_ns if completed else ns(self.max_time)
            summary, series = self.summarise(end_ns, completed)
            if early is not None:
                summary["outcome"], summary["end_reason"] = early
            summary.update(self.ground_truth_verdict(summary))
            self.outcome = summary.get("outcome")
            result = EpisodeResult(
                summary_data=summary, series=series,
                merged_map=self.last_grid if self.last_grid is not None
                else np.full(self.explorable.shape, -1, np.int8),
                trajectories=[np.array(t.points, dtype=np.float64).reshape(-1, 2)
                              for t in self.tracks],
                starts=list(self.episode.starts), final_poses=[t.pose for t in self.tracks],
                world=self.world)
            goals = list(self.goals)
            self.finished = True
        self.live.close()
        self.write(result, goals)
        line = json.dumps(result.summary())
        print(line, flush=True)
        self.write_picture(result)
        rospy.loginfo(f"recorder_node: {'complete' if completed else 'not complete'} at "
                      f"{summary['sim_time']:.0f} s sim time, coverage "
                      f"{summary['final_coverage']:.3f} ({summary['end_reason']}); results in "
                      f"{self.results_dir}")
        try:
            self.metrics_pub.publish(String(data=line))
        except rospy.ROSException:   # shutting down
            pass
        return summary

    def summarise(self, end_ns: int, completed: bool):
        """(summary, series) with the keys and samples of ``coexplore run``."""
        p = self.params
        end = round(end_ns * 1e-9, 9)
        sample_ns = ns(p.sample_period)
        times = list(range(0, end_ns + 1, sample_ns))
        if not times or times[-1] != end_ns:
            times.append(end_ns)
        series = []
        for t in times:
            distances = [float(track.distance.at(t)) for track in self.tracks]
            n_frontiers = 0 if (completed and t == end_ns) else int(self.frontiers.at(t))
            series.append({"t": round(t * 1e-9, 9), "coverage": self.first_known.coverage_at(t),
                           "n_frontiers": n_frontiers, "distance_total": float(sum(distances)),
                           "distance_per_robot": distances})
        final = series[-1]
        ep = self.episode
        wall = time.monotonic() - self.wall_start if self.wall_start is not None else 0.0
        summary = {
            "world": self.world.name,
            "strategy": self.strategy_name,
            "n_robots": ep.n_robots,
            "seed": ep.seed,
            "t_90": self.reached_by(0.90, end_ns),
            "t_95": self.reached_by(0.95, end_ns),
            "t_99": self.reached_by(0.99, end_ns),
            "t_complete": end if completed else None,
            "completed": bool(completed),
            "final_coverage": final["coverage"],
            "achievable_coverage": self.n_achievable / self.n_explorable,
            "distance_total": final["distance_total"],
            "distance_per_robot": final["distance_per_robot"],
            "sim_time": end,
            "wall_time": wall,
            "cycle_ms_p50": float(np.percentile(self.cycle_ms, 50)) if self.cycle_ms else None,
            "cycle_ms_p95": float(np.percentile(self.cycle_ms, 95)) if self.cycle_ms else None,
            "params": p.as_dict(),
            "strategy_spec": json.loads(json.dumps(ep.strategy.to_spec(), default=_plain)),
            "starts": [list(map(float, s)) for s in ep.starts],
            "world_file": str(getattr(self.world, "path", "")),
            "explorable_cells": int(self.n_explorable),
            "achievable_cells": int(self.n_achievable),
            "min_frontier_size_cells": int(min_size_cells(p.min_frontier_size,
                                                          self.world.resolution)),
            "n_ticks": sum(1 for s, _, _ in self.assignments if s <= end_ns),
            "goals_sent": sum(1 for g in self.goals if g[0] <= end_ns),
            **self.interaction_at(end_ns),
            **self.ending(completed),
            "frontiers_left": int(self.reachable.at(end_ns)),
            "driver": "ros",
            "lockstep": self.lockstep,
            "realtime_factor": self.realtime_factor,
        }
        if self.comm is not None:   # limited communication (docs/communication.md, Metrics)
            summary.update(self.comm.summary())
        return summary, series

    def ground_truth_verdict(self, summary: Dict[str, Any]) -> Dict[str, Any]:
        """``false_done``: whether the run's declared end (``completed``: no frontier left, or
        gave up) is false of the world's ground truth, by the evaluation's rule
        (:func:`coexplore.evaluation.false_done.is_false_done` at ``~false_done_share``), and
        the ``false_done_share`` it was decided with, for the summary."""
        return {"false_done": is_false_done(summary, self.false_done_share),
                "false_done_share": self.false_done_share}

    def interaction_at(self, end_ns: int) -> Dict[str, Any]:
        """``proximity_fraction`` and ``robot_blocks`` from sim_node's statistics of the step at
        ``end_ns`` (None when sim_node published none)."""
        stats = self.sim_stats.at(end_ns)
        if stats is None:
            return {"proximity_fraction": None, "robot_blocks": None}
        robot_steps, near_steps, blocks = stats
        return {"proximity_fraction": near_steps / robot_steps if robot_steps else 0.0,
                "robot_blocks": blocks}

    def ending(self, completed: bool) -> Dict[str, str]:
        """``outcome`` and ``end_reason`` as the engine records them."""
        if not completed:
            return {"outcome": "max_time", "end_reason": f"max_time ({self.max_time:g} s) reached"}
        outcome, _, reason = self.status.partition(": ")
        if outcome not in ("completed", "gave_up"):
            return {"outcome": "completed", "end_reason": "exploration_done (no status received)"}
        return {"outcome": outcome, "end_reason": reason}

    def reached_by(self, level: float, end_ns: int) -> Optional[float]:
        stamp = self.first_known.reached(level)
        return round(stamp * 1e-9, 9) if stamp is not None and stamp <= end_ns else None

    def write(self, result: EpisodeResult, goals) -> None:
        out = self.results_dir
        out.mkdir(parents=True, exist_ok=True)
        summary = result.summary()
        write_atomically(out / "summary.json",
                         lambda p: p.write_text(json.dumps(summary, indent=2) + "\n"))
        write_atomically(out / "series.csv", result.write_series_csv)

        def write_goals(path: Path) -> None:
            with path.open("w") as fh:
                fh.write("t,robot,x,y,yaw\n")
                for stamp, name, x, y, yaw in goals:
                    fh.write(f"{stamp * 1e-9:.9f},{name},{x!r},{y!r},{yaw!r}\n")

        write_atomically(out / "goals.csv", write_goals)

    def write_picture(self, result: EpisodeResult) -> None:
        try:
            write_atomically(self.results_dir / "map.png", result.plot)
        except Exception as exc:  # noqa: BLE001 - a plotting problem must not lose the results
            rospy.logerr(f"recorder_node: could not draw map.png: {exc!r}")


class LiveFiles:
    """``goals.csv`` and ``series.csv`` written while the run goes (appended and flushed line by
    line; the end rewrites both whole, atomically, in the same format)."""

    def __init__(self, directory: Path, n_robots: int) -> None:
        self.goals = (directory / "goals.csv").open("w")
        self.goals.write("t,robot,x,y,yaw\n")
        self.goals.flush()
        self.series = (directory / "series.csv").open("w")
        self.series.write(",".join(["t", "coverage", "n_frontiers", "distance_total"]
                                   + [f"distance_{i}" for i in range(n_robots)]) + "\n")
        self.series.flush()

    def goal(self, goal) -> None:
        stamp, name, x, y, yaw = goal
        self._line(self.goals, f"{stamp * 1e-9:.9f},{name},{x!r},{y!r},{yaw!r}")

    def sample(self, row) -> None:
        self._line(self.series, ",".join(
            [f"{row['t']:.1f}", f"{row['coverage']:.6f}", str(row["n_frontiers"]),
             f"{row['distance_total']:.4f}"] + [f"{d:.4f}" for d in row["distance_per_robot"]]))

    @staticmethod
    def _line(handle, text: str) -> None:
        if handle.closed:
            return
        try:
            handle.write(text + "\n")
            handle.flush()
        except OSError as exc:   # e.g. a full disk: the run goes on, the end tries again
            rospy.logerr_throttle_identical(30.0, f"recorder_node: cannot append to "
                                            f"{handle.name}: {exc}")

    def close(self) -> None:
        for handle in (self.goals, self.series):
            if not handle.closed:
                handle.close()


def _import_matplotlib() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def prepare_results_dir(path: Path) -> Path:
    """Creates ``path`` (and its parents) and checks that files can be written in it;
    ``ValueError`` naming ``~results_dir`` otherwise."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".write-test-"):
            pass
    except OSError as exc:
        raise ValueError(f"~results_dir {str(path)!r} cannot hold the results: {exc.strerror or exc}") from None
    return path


def main() -> int:
    """Entry point of ``rosrun coexplore recorder_node``."""
    return run_node("recorder_node", RecorderNode, _record)


def _record(node: "RecorderNode") -> int:
    """Run until the run is recorded (exit 0) or ROS shuts down first (1 unless asked to)."""
    node.spin()
    if node.finished:
        rospy.signal_shutdown("recorder_node: run recorded")
    # 0 only for a run that ended as planned (complete or at max_time)
    return 0 if node.outcome in PLANNED_OUTCOMES else 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
