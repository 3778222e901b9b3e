"""allocator_node: assigns frontiers to robots and sends the goals to their move_base actions.

Thin: reads parameters, converts ``coexplore/frontiers`` to arrays, calls a
:mod:`coexplore.allocation` strategy, and turns the result into actionlib goals, an
``coexplore/assignment`` message and markers. The ROS API is documented in
``docs/allocator_node.md``.
"""
from __future__ import annotations

import collections
import math
import os
import threading
from dataclasses import dataclass
from typing import Deque, Dict, Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_ros
import yaml
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from std_msgs.msg import Bool, Header
from visualization_msgs.msg import MarkerArray

from coexplore.allocation import NO_FRONTIER, Strategy, get_strategy
from coexplore.allocation.blacklist import Blacklist
from coexplore.allocation.progress import ProgressMonitor, progress_distance
from coexplore.msg import Assignment, FrontierArray
from coexplore.ros.conversions import (FrontierArrayData, assignment_markers, assignment_message,
                                       frontier_array_to_data, move_base_goal)
from coexplore.ros.run_setup import read_bool, read_number

#: Goal states that blacklist the goal (the robot gets a new one at the next tick).
FAILED_STATES = {GoalStatus.ABORTED: "ABORTED", GoalStatus.REJECTED: "REJECTED"}


@dataclass
class AllocatorParams:
    """The node's parameters (defaults: config/allocator.yaml)."""

    strategy: Strategy
    seed: int = 0
    rate: float = 0.5
    lockstep: bool = False
    robots: Tuple[str, ...] = ()
    goal_change_tolerance: float = 0.5
    progress_timeout: float = 30.0
    blacklist_radius: float = 0.5
    blacklist_timeout: float = 60.0
    robot_timeout: float = 5.0
    robot_base_frame: str = "base_link"
    global_frame: str = ""


def strategy_from_params(name, spec) -> Strategy:
    """``~strategy_spec`` (a mapping, a YAML file path or inline YAML text) wins over
    ``~strategy`` (a name or YAML file path) when it is non-empty."""
    if isinstance(spec, str) and spec.strip():
        text = spec.strip()
        if os.path.isfile(text) or text.endswith((".yaml", ".yml")):
            return get_strategy(text)
        try:
            spec = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ValueError(f"~strategy_spec is neither a file nor valid YAML: {exc}") from None
    if isinstance(spec, dict) and spec:
        return get_strategy(spec)
    if spec not in (None, "", {}) and not isinstance(spec, (dict, str)):
        raise ValueError(f"~strategy_spec must be a mapping or a YAML file path, got {spec!r}")
    return get_strategy(name)


#: Largest ``~robots`` count: each robot gets an action client and a waiting thread, and 100000
#: robots kept the node busy (deaf to SIGINT) for minutes.
MAX_ROBOTS = 1000


def robot_names_from_param(value) -> Tuple[str, ...]:
    """``~robots``: a list of names, a count N (robot_0 ... robot_{N-1}) or empty (take the
    names from each FrontierArray)."""
    if value in (None, "", [], 0):
        return ()
    if isinstance(value, bool):
        raise ValueError(f"~robots must be a list of names or a robot count, got {value!r}")
    if isinstance(value, int):
        if not 0 <= value <= MAX_ROBOTS:
            raise ValueError(f"~robots count must be in 0..{MAX_ROBOTS}, got {value}")
        return tuple(f"robot_{i}" for i in range(value))
    if isinstance(value, str):
        value = [v for v in value.replace(",", " ").split()]
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) and v for v in value):
        if len(set(value)) != len(value):
            raise ValueError(f"~robots has duplicate names: {list(value)}")
        return tuple(value)
    raise ValueError(f"~robots must be a list of names or a robot count, got {value!r}")


def _frame(name: str, default: str, allow_empty: bool) -> str:
    value = rospy.get_param("~" + name, default)
    if not isinstance(value, str) or (not allow_empty and not value.strip()):
        what = "a frame name" if allow_empty else "a non-empty frame name"
        raise ValueError(f"~{name} must be {what}, got {value!r}")
    return value


def read_params() -> AllocatorParams:
    """Read and validate the private parameters; ``ValueError`` names the bad one."""
    strategy = strategy_from_params(rospy.get_param("~strategy", "coexplore"),
                                    rospy.get_param("~strategy_spec", ""))
    seed = rospy.get_param("~seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"~seed must be an integer >= 0, got {seed!r}")
    return AllocatorParams(
        strategy=strategy,
        seed=seed,
        rate=read_number("~rate", 0.5, positive=True),
        lockstep=read_bool("~lockstep", False),
        robots=robot_names_from_param(rospy.get_param("~robots", [])),
        goal_change_tolerance=read_number("~goal_change_tolerance", 0.5, minimum=0.0),
        progress_timeout=read_number("~progress_timeout", 30.0),
        blacklist_radius=read_number("~blacklist_radius", 0.5, minimum=0.0),
        blacklist_timeout=read_number("~blacklist_timeout", 60.0),
        robot_timeout=read_number("~robot_timeout", 5.0),
        robot_base_frame=_frame("robot_base_frame", "base_link", allow_empty=False),
        global_frame=_frame("global_frame", "", allow_empty=True),
    )


class RobotState:
    """What the allocator knows about one robot, and its ``<robot>/move_base`` action client.

    A plain ``actionlib.ActionClient`` (not the SimpleActionClient, which logs an error for every
    transition of a goal it replaced): only the latest goal handle is kept, so replaced goals go
    quiet once their handle is dropped.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.client = actionlib.ActionClient(f"{name}/move_base", MoveBaseAction)
        self.server_ready = threading.Event()
        # wait_for_server() loops on the ROS clock; in lockstep the clock may stand still while
        # the simulator waits for us, so wait in a thread instead of blocking a planning tick.
        threading.Thread(target=self._wait_for_server, daemon=True,
                         name=f"{name}_move_base_wait").start()
        self.goal_handle = None
        self.goal_xy: Optional[np.ndarray] = None   # the goal being pursued (map frame, m)
        self.goal_serial = 0                        # increments per goal sent or cancelled
        self.active = False

    def _wait_for_server(self) -> None:
        if self.client.wait_for_server():
            self.server_ready.set()

    def send(self, goal, on_done) -> int:
        """Send ``goal``; ``on_done(status)`` is called once when it reaches a terminal state."""
        self.goal_serial += 1
        reported = []

        def transition(handle):
            if handle.get_comm_state() == actionlib.CommState.DONE and not reported:
                reported.append(True)
                on_done(handle.get_goal_status())

        self.goal_handle = self.client.send_goal(goal, transition_cb=transition)
        return self.goal_serial

    def cancel(self) -> None:
        if self.goal_handle is not None:
            self.goal_handle.cancel()

    def forget_goal(self) -> None:
        self.goal_handle = None
        self.goal_xy = None
        self.goal_serial += 1


class AllocatorNode:
    """Subscribes ``coexplore/frontiers``; plans every ``1/~rate`` s (or on every message with
    ``~lockstep``); sends goals via ``robot_i/move_base``; publishes ``coexplore/assignment``,
    ``coexplore/assignment_markers`` and (latched) ``coexplore/exploration_done``."""

    def __init__(self, params: Optional[AllocatorParams] = None) -> None:
        self.params = params or read_params()
        self.strategy = self.params.strategy
        self.rng = np.random.default_rng(self.params.seed)
        self.blacklist = Blacklist(self.params.blacklist_radius, self.params.blacklist_timeout)
        self.progress = ProgressMonitor(self.params.progress_timeout)
        self.lock = threading.RLock()
        self.robots: Dict[str, RobotState] = {}
        # (robot, goal serial, goal, status) from actionlib threads; handled in planning ticks
        self.goal_events: Deque[Tuple[str, int, np.ndarray, int]] = collections.deque()
        self.latest: Optional[FrontierArrayData] = None
        self.latest_serial = 0
        self.planned_serial = 0
        self.replan = False
        self.last_active: Tuple[str, ...] = ()
        self.seen_frontiers = False
        self.done = False

        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.assignment_pub = rospy.Publisher("coexplore/assignment", Assignment, queue_size=10)
        self.marker_pub = rospy.Publisher("coexplore/assignment_markers", MarkerArray,
                                          queue_size=1, latch=True)
        self.done_pub = rospy.Publisher("coexplore/exploration_done", Bool, queue_size=1,
                                        latch=True)
        for name in self.params.robots:
            self.robot(name)
        self.frontier_sub = rospy.Subscriber("coexplore/frontiers", FrontierArray,
                                             self.on_frontiers,
                                             queue_size=10 if self.params.lockstep else 1)
        self.timer = None
        if not self.params.lockstep:
            self.timer = rospy.Timer(rospy.Duration(1.0 / self.params.rate), self.on_timer)
        rospy.loginfo("allocator_node: strategy %s, seed %d, %s", self.strategy.to_spec(),
                      self.params.seed,
                      "lockstep (one assignment per FrontierArray)" if self.params.lockstep
                      else f"planning at {self.params.rate:g} Hz")

    # ---- inputs --------------------------------------------------------------------------

    def robot(self, name: str) -> RobotState:
        with self.lock:
            if name not in self.robots:
                self.robots[name] = RobotState(name)
            return self.robots[name]

    def on_frontiers(self, msg: FrontierArray) -> None:
        try:
            data = frontier_array_to_data(msg)
        except ValueError as exc:
            # throttled per message text, so a different fault is reported at once
            rospy.logwarn_throttle_identical(
                10.0, f"allocator_node: dropping malformed FrontierArray: {exc}")
            if self.params.lockstep:
                # the simulator waits for one assignment per FrontierArray: answer "no decision"
                self.assignment_pub.publish(assignment_message(msg.header, self.strategy.name,
                                                               [], np.zeros((0, 2)), []))
            return
        with self.lock:
            self.latest = data
            self.latest_serial += 1
            if self.params.lockstep:
                self.planned_serial = self.latest_serial
                self.publish(self.plan_safely(data))

    def on_timer(self, _event) -> None:
        with self.lock:
            if self.latest is None:
                return
            self.handle_goal_events()
            data = self.latest
            poses = self.positions(data, self.robot_names(data), self.frame(data))
            active = tuple(n for n, (_, _, fresh) in poses.items() if fresh)
            if self.latest_serial == self.planned_serial and not self.replan and \
                    active == self.last_active:
                # nothing new to plan on; still watch progress (it may blacklist a goal)
                self.check_progress(data, poses)
                if not self.replan:
                    return
            self.planned_serial = self.latest_serial
            self.publish(self.plan_safely(self.latest))

    def on_goal_done(self, name: str, serial: int, goal_xy: np.ndarray, status: int) -> None:
        """actionlib done callback: only queue the event (no locks in actionlib's threads)."""
        self.goal_events.append((name, serial, goal_xy, status))

    # ---- robots --------------------------------------------------------------------------

    def robot_names(self, data: FrontierArrayData) -> Tuple[str, ...]:
        return self.params.robots or tuple(data.robot_names)

    def tf_pose(self, name: str, frame: str) -> Tuple[Optional[np.ndarray], Optional[float]]:
        """(x, y) and stamp (s) of the latest ``frame -> name/base_link`` transform."""
        try:
            t = self.tf_buffer.lookup_transform(frame, f"{name}/{self.params.robot_base_frame}",
                                                rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException, tf2_ros.InvalidArgumentException):
            return None, None
        xy = np.array([t.transform.translation.x, t.transform.translation.y])
        return xy, t.header.stamp.to_sec()

    def frame(self, data: FrontierArrayData) -> str:
        return self.params.global_frame or data.header.frame_id or "map"

    # ---- planning ------------------------------------------------------------------------

    def plan_safely(self, data: FrontierArrayData) -> Assignment:
        try:
            return self.plan(data)
        except Exception as exc:  # noqa: BLE001 - a planning bug must not kill the node
            rospy.logerr_throttle(10.0, f"allocator_node: planning failed: {exc!r}")
            names = self.robot_names(data)
            return assignment_message(data.header, self.strategy.name, names,
                                      np.full((len(names), 2), np.nan), [NO_FRONTIER] * len(names))

    def handle_goal_events(self) -> None:
        now = rospy.get_time()
        while self.goal_events:
            name, serial, goal_xy, status = self.goal_events.popleft()
            state = self.robots.get(name)
            if state is None or serial != state.goal_serial:
                continue  # a goal we replaced or cancelled
            if status in FAILED_STATES:
                rospy.logwarn(f"allocator_node: {name}'s goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f}) "
                              f"came back {FAILED_STATES[status]}; blacklisted")
                self.blacklist.add(goal_xy, now)
                state.forget_goal()
                self.progress.clear(name)
                self.replan = True
            elif status != GoalStatus.SUCCEEDED:
                # preempted or recalled by someone else, or lost: send a goal again next tick
                state.forget_goal()
                self.progress.clear(name)
                self.replan = True

    def positions(self, data: FrontierArrayData, names, frame: str):
        """Per robot: (xy the plan uses, live tf xy, active?).

        Active: listed in the FrontierArray, placed by frontier_node (finite pose, when poses are
        given) and, unless ``~robot_timeout <= 0``, a ``frame -> robot/base_link`` transform newer
        than ``~robot_timeout``. The plan uses the message's pose (the one D was computed from),
        else tf.
        """
        rows = {n: i for i, n in enumerate(data.robot_names)}
        now = rospy.get_time()
        result = {}
        for name in names:
            tf_xy, stamp = self.tf_pose(name, frame)
            fresh = self.params.robot_timeout <= 0 or \
                (stamp is not None and now - stamp <= self.params.robot_timeout)
            msg_xy = None
            placed = name in rows
            if placed and data.robot_xy is not None:
                msg_xy = data.robot_xy[rows[name]]
                placed = bool(np.isfinite(msg_xy).all())
                msg_xy = msg_xy if placed else None
            result[name] = (msg_xy if msg_xy is not None else tf_xy, tf_xy, fresh and placed)
        return result

    def check_progress(self, data: FrontierArrayData, poses=None) -> None:
        """Blacklist goals that active robots stopped getting closer to."""
        frame = self.frame(data)
        poses = poses or self.positions(data, self.robot_names(data), frame)
        now = rospy.get_time()
        rows = {n: i for i, n in enumerate(data.robot_names)}
        no_paths = np.full(data.n_frontiers, np.inf)
        for name, (plan_xy, live_xy, fresh) in poses.items():
            state = self.robot(name)
            xy = live_xy if live_xy is not None else plan_xy
            if not fresh or state.goal_xy is None or xy is None:
                self.progress.clear(name)
                continue
            paths = data.distances[rows[name]] if name in rows else no_paths
            distance = progress_distance(xy, state.goal_xy, data.goals, paths,
                                         self.params.goal_change_tolerance)
            if not self.progress.tracking(name):
                self.progress.start(name, distance, now)
            elif self.progress.update(name, distance, now):
                rospy.logwarn(f"allocator_node: {name} made no progress towards "
                              f"({state.goal_xy[0]:.2f}, {state.goal_xy[1]:.2f}) for "
                              f"{self.params.progress_timeout:g} s; blacklisted")
                self.blacklist.add(state.goal_xy, now)
                state.cancel()
                state.forget_goal()
                self.progress.clear(name)
                self.replan = True

    def plan(self, data: FrontierArrayData) -> Assignment:
        """One planning tick on ``data``: returns the Assignment (and sends goals)."""
        self.replan = False
        self.handle_goal_events()
        frame = self.frame(data)
        names = self.robot_names(data)
        poses = self.positions(data, names, frame)
        rows = {n: i for i, n in enumerate(data.robot_names)}
        for name in names:
            state = self.robot(name)
            fresh = poses[name][2]
            if fresh != state.active:
                if fresh:
                    rospy.loginfo(f"allocator_node: {name} (re)joined the assignment")
                else:
                    rospy.logwarn(f"allocator_node: {name} left out: no pose newer than "
                                  f"{self.params.robot_timeout:g} s or not in coexplore/frontiers")
                state.active = fresh
        self.check_progress(data, poses)
        active = [n for n in names if self.robots[n].active]
        self.last_active = tuple(active)
        now = rospy.get_time()

        if data.n_frontiers:
            self.seen_frontiers = True
        open_columns = np.flatnonzero(~self.blacklist.mask(data.goals, now))
        active_rows = [rows[n] for n in active]
        D = data.distances[np.ix_(active_rows, open_columns)]

        indices = np.full(len(names), NO_FRONTIER, dtype=np.int64)
        # Done: every frontier blacklisted (or none at all) while a robot is active. Frontiers
        # that are merely unreachable right now (e.g. frontier_node lost a robot's tf) are not
        # the end of the exploration.
        if active and open_columns.size == 0:
            if self.seen_frontiers:
                self.declare_done()
            return self.finish(data, names, indices, poses)
        if self.done and open_columns.size:
            self.done = False
            rospy.loginfo("allocator_node: assignable frontiers again; exploration resumed")
            self.done_pub.publish(Bool(data=False))
        if not active:
            return self.finish(data, names, indices, poses)

        robot_xy = np.array([poses[n][0] if poses[n][0] is not None else (np.nan, np.nan)
                             for n in active], dtype=np.float64).reshape(-1, 2)
        goals = self.strategy.assign(D, data.sizes[open_columns], self.rng,
                                     robot_xy=robot_xy if np.isfinite(robot_xy).all() else None,
                                     frontier_xy=data.goals[open_columns])
        for name, goal in zip(active, goals):
            state = self.robots[name]
            if goal < 0:
                continue  # reaches no frontier now: keep its goal (move_base aborts if hopeless)
            column = int(open_columns[goal])
            indices[names.index(name)] = column
            self.send_if_moved(state, data, frame, data.goals[column], poses[name][0])
        return self.finish(data, names, indices, poses)

    def send_if_moved(self, state: RobotState, data: FrontierArrayData, frame: str,
                      goal_xy: np.ndarray, robot_xy: Optional[np.ndarray]) -> None:
        """Send ``goal_xy`` unless the robot already pursues a goal within the tolerance."""
        if state.goal_xy is not None and \
                float(np.hypot(*(goal_xy - state.goal_xy))) <= self.params.goal_change_tolerance:
            return
        if not state.server_ready.is_set():
            rospy.logwarn_throttle(10.0, f"allocator_node: waiting for {state.name}/move_base")
            return
        yaw = 0.0 if robot_xy is None else math.atan2(goal_xy[1] - robot_xy[1],
                                                      goal_xy[0] - robot_xy[0])
        goal_copy, name = np.array(goal_xy, dtype=float), state.name
        serial = state.goal_serial + 1
        state.send(move_base_goal(frame, data.header.stamp, goal_xy[0], goal_xy[1], yaw),
                   lambda status: self.on_goal_done(name, serial, goal_copy, status))
        state.goal_xy = goal_copy
        self.progress.clear(name)  # the next tick starts watching from the current distance

    def declare_done(self) -> None:
        if self.done:
            return
        self.done = True
        for state in self.robots.values():
            if state.goal_xy is not None:
                state.cancel()
            state.forget_goal()
            self.progress.clear(state.name)
        rospy.loginfo("allocator_node: no assignable frontier left; exploration done")
        self.done_pub.publish(Bool(data=True))

    def finish(self, data: FrontierArrayData, names, indices, poses) -> Assignment:
        goals_xy = np.full((len(names), 2), np.nan)
        ok = indices >= 0
        goals_xy[ok] = data.goals[indices[ok]]
        starts, ends, robot_ids = [], [], []
        for k, name in enumerate(names):
            xy = poses[name][1] if poses[name][1] is not None else poses[name][0]
            if ok[k] and xy is not None:
                starts.append(xy)
                ends.append(goals_xy[k])
                robot_ids.append(k)
        header = Header(stamp=data.header.stamp, frame_id=self.frame(data))
        self.marker_pub.publish(assignment_markers(header, robot_ids, np.array(starts),
                                                   np.array(ends)))
        return assignment_message(header, self.strategy.name, names, goals_xy, indices)

    def publish(self, assignment: Assignment) -> None:
        self.assignment_pub.publish(assignment)


def main() -> int:
    """Entry point of ``rosrun coexplore allocator_node``."""
    rospy.init_node("allocator_node")
    try:
        AllocatorNode()
    except ValueError as exc:
        rospy.logfatal(f"allocator_node: {exc}")
        return 1
    rospy.spin()
    return 0
