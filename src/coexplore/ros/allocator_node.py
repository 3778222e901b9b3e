"""allocator_node: assigns frontiers to robots and sends the goals to their move_base actions.

Thin: reads parameters, converts ``coexplore/frontiers`` to arrays, hands them to a
:class:`coexplore.allocation.TeamPlanner` (which makes every decision: blacklist, progress,
done rule, goals) as its port (tf poses, actionlib goals and outcomes, log lines), and turns
its decisions into an ``coexplore/assignment`` message, markers and
``coexplore/exploration_done``. The ROS API is documented in docs/ros_api.md.
"""
from __future__ import annotations

import collections
import json
import math
import os
import threading
from dataclasses import dataclass
from typing import Deque, Dict, List, Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_ros
import yaml
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from std_msgs.msg import Bool, Header, String
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import MarkerArray

from coexplore.allocation import (NO_FRONTIER, Decision, FrontierSet, GoalEvent, GoalOutcome,
                                  PlannerRules, RobotObservation, SHARED_RULES, Strategy,
                                  TeamPlanner, get_strategy)
from coexplore.allocation.teammates import Teammates, own_report, tick_report
from coexplore.msg import Assignment, FrontierArray, TeamReport
from coexplore.ros.conversions import (FrontierArrayData, assignment_markers, assignment_message,
                                       frontier_array_to_data, grid_of, move_base_goal,
                                       numpy_grid_class, team_report_message, team_report_of)
from coexplore.ros.naming import robot_frames, robot_scoped
from coexplore.ros.node import read_bool, read_int, read_number, run_node, steady_timer
from coexplore.ros.senders import SenderClock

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
    switch_cost: float = 2.0
    progress_across_goals: bool = True
    drop_after: int = 3
    gain_timeout: float = 300.0
    failures_per_robot: bool = True
    arrival_tolerance: float = 0.3
    look_limit: int = 2
    look_settle: float = 10.0
    map_topic: str = "map"
    robot_base_frame: str = "base_link"
    robot_base_frames: Tuple[str, ...] = ()
    move_base_action: str = "move_base"
    global_frame: str = ""
    autostart: bool = True
    claim_timeout: float = 0.0
    own_robot: str = ""
    team_reports: str = ""
    team_report_topic: str = "coexplore/team_report"
    plan_teammates: bool = True
    tick_reports: bool = False
    fails_at: float = math.inf

    def rules(self) -> PlannerRules:
        """The TeamPlanner's rules from these parameters."""
        return PlannerRules(**{name: getattr(self, name) for name in SHARED_RULES},
                            robot_timeout=self.robot_timeout,
                            arrival_tolerance=self.arrival_tolerance,
                            look_limit=self.look_limit, look_settle=self.look_settle,
                            claim_timeout=self.claim_timeout)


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
    names from each FrontierArray); ``['']`` is one robot without namespace."""
    if isinstance(value, (list, tuple)) and list(value) == [""]:
        return ("",)
    if value in (None, "", [], 0):
        return ()
    if isinstance(value, bool):
        raise ValueError(f"~robots must be a list of names or a robot count, got {value!r}")
    if isinstance(value, (list, tuple)) and "" in value:
        raise ValueError(f"~robots: the empty namespace '' is only valid alone (one robot), "
                         f"got {list(value)}")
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


def _topic(name: str, default: str) -> str:
    value = rospy.get_param("~" + name, default)
    if not isinstance(value, str) or any(c.isspace() for c in value):
        raise ValueError(f"~{name} must be a topic name (empty: none), got {value!r}")
    return value


def read_params() -> AllocatorParams:
    """Read and validate the private parameters; ``ValueError`` names the bad one."""
    strategy = strategy_from_params(rospy.get_param("~strategy", "coexplore"),
                                    rospy.get_param("~strategy_spec", ""))
    seed = rospy.get_param("~seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"~seed must be an integer >= 0, got {seed!r}")
    robots = robot_names_from_param(rospy.get_param("~robots", []))
    base_frame = _frame("robot_base_frame", "base_link", allow_empty=False)
    explicit = rospy.get_param("~robot_base_frames", [])
    if explicit and not robots:
        raise ValueError("~robot_base_frames needs ~robots (the names, in the same order)")
    if explicit and not isinstance(explicit, list):
        raise ValueError(f"~robot_base_frames must be a list of frame names, got {explicit!r}")
    frames = robot_frames(robots, base_frame, explicit) if explicit else ()
    action = rospy.get_param("~move_base_action", "move_base")
    if not isinstance(action, str) or not action.strip("/"):
        raise ValueError(f"~move_base_action must be an action name, got {action!r}")
    own = rospy.get_param("~own_robot", "")
    if not isinstance(own, str) or (own and own not in robots):
        raise ValueError(f"~own_robot must be one of ~robots ({list(robots)}) or empty, "
                         f"got {own!r}")
    team_reports = _topic("team_reports", "")
    if team_reports and not robots:
        raise ValueError("~team_reports needs ~robots (the teammates whose reports it reads)")
    if own and not team_reports:
        raise ValueError("~own_robot needs ~team_reports (how the teammates are heard)")
    if team_reports and "{robot}" not in team_reports:
        raise ValueError(f"~team_reports must be a topic pattern containing {{robot}}, "
                         f"got {team_reports!r}")
    lockstep = read_bool("~lockstep", False)
    tick_reports = read_bool("~tick_reports", False)
    fails_at = rospy.get_param("~fails_at", math.inf)
    if isinstance(fails_at, str):   # roslaunch passes value="inf" as a string
        try:
            fails_at = float(fails_at.strip())
        except ValueError:
            pass
    if isinstance(fails_at, bool) or not isinstance(fails_at, (int, float)) or \
            math.isnan(fails_at) or fails_at < 0:
        raise ValueError(f"~fails_at must be a time in s >= 0 (inf: never), got {fails_at!r}")
    if tick_reports and not (lockstep and own):
        raise ValueError("~tick_reports needs ~lockstep and ~own_robot (a decentralised "
                         "allocator planning once per FrontierArray of the simulator's ticks)")
    return AllocatorParams(
        strategy=strategy,
        seed=seed,
        rate=read_number("~rate", 0.5, positive=True),
        lockstep=lockstep,
        robots=robots,
        goal_change_tolerance=read_number("~goal_change_tolerance", 0.5, minimum=0.0),
        progress_timeout=read_number("~progress_timeout", 30.0),
        blacklist_radius=read_number("~blacklist_radius", 0.5, minimum=0.0),
        blacklist_timeout=read_number("~blacklist_timeout", 60.0),
        robot_timeout=read_number("~robot_timeout", 5.0),
        switch_cost=read_number("~switch_cost", 2.0, minimum=0.0),
        progress_across_goals=read_bool("~progress_across_goals", True),
        drop_after=read_int("~drop_after", 3, minimum=0),
        gain_timeout=read_number("~gain_timeout", 300.0),
        failures_per_robot=read_bool("~failures_per_robot", True),
        arrival_tolerance=read_number("~arrival_tolerance", 0.3, minimum=0.0),
        look_limit=read_int("~look_limit", 2, minimum=0),
        look_settle=read_number("~look_settle", 10.0, minimum=0.0),
        map_topic=_topic("map_topic", "map"),
        robot_base_frame=base_frame,
        robot_base_frames=frames,
        move_base_action=action,
        global_frame=_frame("global_frame", "", allow_empty=True),
        autostart=read_bool("~autostart", True),
        claim_timeout=read_number("~claim_timeout", 0.0, minimum=0.0),
        own_robot=own,
        team_reports=team_reports,
        team_report_topic=_topic("team_report_topic", "coexplore/team_report"),
        plan_teammates=read_bool("~plan_teammates", True),
        tick_reports=tick_reports,
        fails_at=float(fails_at),
    )


class RobotState:
    """One robot's ``<robot>/move_base`` action client.

    A plain ``actionlib.ActionClient`` (not the SimpleActionClient, which logs an error for every
    transition of a goal it replaced): only the latest goal handle is kept, so replaced goals go
    quiet once their handle is dropped.
    """

    def __init__(self, name: str, action: str = "move_base") -> None:
        self.name = name
        self.action = robot_scoped(name, action)
        self.client = actionlib.ActionClient(self.action, MoveBaseAction)
        self.server_ready = threading.Event()
        # wait_for_server() loops on the ROS clock; in lockstep the clock may stand still while
        # the simulator waits for us, so wait in a thread instead of blocking a planning tick.
        threading.Thread(target=self._wait_for_server, daemon=True,
                         name=f"{name or 'robot'}_move_base_wait").start()
        self.goal_handle = None

    def _wait_for_server(self) -> None:
        if self.client.wait_for_server():
            self.server_ready.set()

    def send(self, goal, on_done) -> None:
        """Send ``goal``; ``on_done(status)`` is called once when it reaches a terminal state."""
        reported = []

        def transition(handle):
            if handle.get_comm_state() == actionlib.CommState.DONE and not reported:
                reported.append(True)
                on_done(handle.get_goal_status())

        self.goal_handle = self.client.send_goal(goal, transition_cb=transition)

    def cancel(self) -> None:
        if self.goal_handle is not None:
            self.goal_handle.cancel()
        self.goal_handle = None


class AllocatorNode:
    """Subscribes ``coexplore/frontiers``; plans every ``1/~rate`` s (or on every message with
    ``~lockstep``); sends goals via ``robot_i/move_base``; publishes ``coexplore/assignment``,
    ``coexplore/assignment_markers`` and (latched) ``coexplore/exploration_done``.

    Every decision is the :class:`~coexplore.allocation.TeamPlanner`'s; the node is its port
    (tf poses, actionlib goals and their outcomes, log lines) and turns its decisions into
    messages.
    """

    def __init__(self, params: Optional[AllocatorParams] = None) -> None:
        self.params = params or read_params()
        self.strategy = self.params.strategy
        self.lock = threading.RLock()
        self.robots: Dict[str, RobotState] = {}
        # (robot, goal id, status) from actionlib threads; handed to the planner at its ticks
        self._goal_queue: Deque[Tuple[str, int, int]] = collections.deque()
        self.latest: Optional[FrontierArrayData] = None
        self._data: Optional[FrontierArrayData] = None   # the message being planned on
        self.known_area: Optional[float] = None   # m² known in the latest ~map_topic grid
        #: limited communication (~team_reports): the teammates as their reports tell
        self.teammates: Optional[Teammates] = None
        self.planner = self.new_planner()
        #: running | paused | stopped (coexplore/start_exploration, pause_exploration, stop_exploration)
        self.state = "running" if self.params.autostart else "stopped"
        self.done_published = False
        self._failure_logged = False   # ~fails_at reached and said so
        self.generation = 0   # planners made so far - 1: a stopped planner's late goal events are dropped

        #: on sim time, the time of the graph's /clock publisher only (a foreign /clock must not
        #: fire every timeout at once); on wall time, rospy's
        self.sim_clock = SenderClock(None, "allocator_node") \
            if bool(rospy.get_param("/use_sim_time", False)) else None
        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.assignment_pub = rospy.Publisher("coexplore/assignment", Assignment, queue_size=10)
        self.marker_pub = rospy.Publisher("coexplore/assignment_markers", MarkerArray,
                                          queue_size=1, latch=True)
        self.done_pub = rospy.Publisher("coexplore/exploration_done", Bool, queue_size=1,
                                        latch=True)
        self.status_pub = rospy.Publisher("coexplore/exploration_status", String, queue_size=1,
                                          latch=True)
        self.map_sub = None
        if self.params.map_topic.strip() and self.params.gain_timeout > 0:
            self.map_sub = rospy.Subscriber(self.params.map_topic, numpy_grid_class(),
                                            self.on_map, queue_size=1)
        for name in self.params.robots:
            if self.drives(name):
                self.robot(name)
        self.report_pub = None
        self.report_subs = []
        if self.params.team_reports:
            if self.params.own_robot:
                self.report_pub = rospy.Publisher(self.params.team_report_topic, TeamReport,
                                                  queue_size=5)
            self.report_subs = [
                rospy.Subscriber(self.params.team_reports.replace("{robot}", name), TeamReport,
                                 self.on_team_report, queue_size=20)
                for name in self.params.robots if name != self.params.own_robot]
        #: ~tick_reports (lockstep, decentralised): the own robot's report at each tick before
        #: planning, the group of each exchange (comm_relay_node's coexplore/comm_status, by
        #: stamp in ns), and the FrontierArray waiting for its group's tick reports
        self.tick_report_pub = None
        self.status_sub = None
        self._groups: Dict[int, Tuple[str, ...]] = {}
        self._waiting: Optional[FrontierArrayData] = None
        self._tick_events: Optional[int] = None
        if self.params.tick_reports:
            self.tick_report_pub = rospy.Publisher("coexplore/tick_report", TeamReport,
                                                   queue_size=5, latch=True)
            self.status_sub = rospy.Subscriber("coexplore/comm_status", String,
                                               self.on_comm_status, queue_size=20)
        self.services = [rospy.Service("coexplore/start_exploration", Trigger, self.on_start),
                         rospy.Service("coexplore/pause_exploration", Trigger, self.on_pause),
                         rospy.Service("coexplore/stop_exploration", Trigger, self.on_stop)]
        self.frontier_sub = rospy.Subscriber("coexplore/frontiers", FrontierArray,
                                             self.on_frontiers,
                                             queue_size=10 if self.params.lockstep else 1)
        self.timer = None
        if not self.params.lockstep:
            # survives ROS time going backwards (a sim restarted, a foreign /clock), which
            # ended rospy's timer thread and the allocator's planning for good
            self.timer = steady_timer(rospy.Duration(1.0 / self.params.rate), self.on_timer,
                                      "allocator_node: planning tick")
        rospy.loginfo("allocator_node: strategy %s, seed %d, %s", self.strategy.to_spec(),
                      self.params.seed,
                      "lockstep (one assignment per FrontierArray)" if self.params.lockstep
                      else f"planning at {self.params.rate:g} Hz")

    def now(self) -> float:
        """The time the planner's timeouts are measured in (see ``sim_clock``)."""
        return self.sim_clock.now() if self.sim_clock is not None else rospy.get_time()

    def new_planner(self) -> TeamPlanner:
        """A fresh planner (and, with ~team_reports, a fresh record of the teammates' virtual
        goals, whose ids the new planner reuses; their reports are kept)."""
        if self.params.team_reports:
            reports = self.teammates.reports if self.teammates is not None else {}
            self.teammates = Teammates(self.params.robots, self.params.own_robot or None,
                                       self.params.goal_change_tolerance,
                                       self.params.plan_teammates,
                                       synchronous=self.params.tick_reports)
            self.teammates.reports.update(reports)
        return TeamPlanner(self.strategy, self, self.params.rules(), seed=self.params.seed)

    def drives(self, name: str) -> bool:
        """Whether this node sends ``name``'s goals (decentralised: its own robot only)."""
        return not self.params.own_robot or name == self.params.own_robot

    # ---- start / pause / stop (std_srvs/Trigger, as nav2d's exploration services) ----------

    def on_start(self, _req) -> TriggerResponse:
        with self.lock:
            if self.state == "running":
                return TriggerResponse(success=False, message="exploration is already running")
            was, self.state = self.state, "running"
        rospy.loginfo("allocator_node: exploration %s", "resumed" if was == "paused" else "started")
        return TriggerResponse(success=True, message=f"exploration started (was {was})")

    def on_pause(self, _req) -> TriggerResponse:
        """No more goals; the robots' goals are cancelled; blacklist and done state are kept."""
        return self._halt("paused")

    def on_stop(self, _req) -> TriggerResponse:
        """As pause, and the planner starts afresh on the next start (no blacklist, no goals,
        a fresh random generator); exploration_done goes back to false."""
        return self._halt("stopped")

    def _halt(self, state: str) -> TriggerResponse:
        with self.lock:
            if self.state == state:
                return TriggerResponse(success=False, message=f"exploration is already {state}")
            self.state = state
            for name in list(self.robots):
                # the dropped handle reports nothing more: tell the planner the goal is gone,
                # so that it sends one again after start
                goal_id = self.planner.pending_goal_id(name)
                self.cancel_goal(name)
                if goal_id is not None:
                    self.on_goal_done(name, goal_id, GoalStatus.PREEMPTED, self.generation)
            if state == "stopped":
                self.planner = self.new_planner()
                self.generation += 1
                self._goal_queue.clear()
                if self.done_published:
                    self.status_pub.publish(String(data="exploring"))
                    self.done_pub.publish(Bool(data=False))
                    self.done_published = False
            if self._data is not None:   # clear the assignment lines
                self.marker_pub.publish(assignment_markers(
                    Header(stamp=self._data.header.stamp, frame_id=self.frame(self._data)),
                    [], np.zeros((0, 2)), np.zeros((0, 2))))
        rospy.loginfo("allocator_node: exploration %s; goals cancelled", state)
        return TriggerResponse(success=True, message=f"exploration {state}, goals cancelled")

    # ---- inputs --------------------------------------------------------------------------

    def robot(self, name: str) -> RobotState:
        with self.lock:
            if name not in self.robots:
                self.robots[name] = RobotState(name, self.params.move_base_action)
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
            if self.params.lockstep and self.has_failed():
                # gone; the simulator still waits for one assignment per FrontierArray
                self.publish(assignment_message(msg.header, self.strategy.name, [],
                                                np.zeros((0, 2)), []))
            elif self.params.lockstep:
                if self.state == "running" and self.params.tick_reports:
                    self.start_tick(data)
                elif self.state == "running":
                    self.publish(self.plan_safely(data))
                else:   # the simulator still waits for one assignment per FrontierArray
                    self.publish(assignment_message(msg.header, self.strategy.name, [],
                                                    np.zeros((0, 2)), []))

    # ---- ~tick_reports: a decentralised group plans at the same tick on the same inputs ------

    def start_tick(self, data: FrontierArrayData) -> None:
        """Lockstep, decentralised (lock held): the tick of ``data`` begins. The own robot's
        tick report goes out first (its goal as step 1 will find it, with the navigation's
        outcomes queued now; later ones wait for the next tick, so the report and the plan
        agree), then the plan waits until the tick report of this stamp of every teammate of
        the own robot's group (comm_relay_node's exchange of the stamp) has come."""
        if self._waiting is not None:   # the last tick's reports never all came: plan anyway
            rospy.logwarn(f"{self.params.own_robot}/allocator_node: planning t = "
                          f"{self._waiting.header.stamp.to_sec():.1f} s without "
                          f"{', '.join(self.missing_tick_reports(self._waiting)) or 'its group'}"
                          " (a newer FrontierArray came)")
            self.plan_waiting(force=True)
        own = self.params.own_robot
        stamp = data.header.stamp.to_sec()
        pending = self.planner.pending_goal_id(own)
        outcome = None
        self._tick_events = len(self._goal_queue)
        for name, goal_id, status in list(self._goal_queue):
            if name == own and goal_id == pending:
                outcome = self.outcome_of(status)
        xy, _ = self.tf_pose(own, self.frame(data))
        self.tick_report_pub.publish(team_report_message(
            tick_report(self.planner, own, stamp, xy, outcome), self.frame(data)))
        self._waiting = data
        self.plan_waiting()

    def missing_tick_reports(self, data: FrontierArrayData) -> List[str]:
        """The teammates of the own robot's group at the tick of ``data`` whose tick report of
        that stamp has not come (``['the exchange']`` while the group is unknown)."""
        group = self._groups.get(data.header.stamp.to_nsec())
        if group is None:
            return ["the exchange (coexplore/comm_status)"]
        stamp = data.header.stamp.to_sec()
        reports = self.teammates.reports
        return [n for n in group if n != self.params.own_robot and
                (n not in reports or abs(reports[n].stamp - stamp) >= 1e-6)]

    def plan_waiting(self, force: bool = False) -> None:
        """Plan the waiting FrontierArray once its group's tick reports are in (lock held)."""
        data = self._waiting
        if data is None or (not force and self.missing_tick_reports(data)):
            return
        self._waiting = None
        if self.state == "running":
            self.publish(self.plan_safely(data))
        else:
            self.publish(assignment_message(data.header, self.strategy.name, [],
                                            np.zeros((0, 2)), []))
        self._tick_events = None
        for stamp in [s for s in self._groups if s <= data.header.stamp.to_nsec()]:
            del self._groups[stamp]

    def on_comm_status(self, msg: String) -> None:
        """comm_relay_node's account of an exchange: the own robot's group at its stamp."""
        try:
            status = json.loads(msg.data)
            stamp = int(status["stamp_ns"]) if "stamp_ns" in status else \
                rospy.Time.from_sec(float(status["t"])).to_nsec()
            group = next((tuple(g) for g in status["groups"] if self.params.own_robot in g), ())
        except (ValueError, KeyError, TypeError) as exc:
            rospy.logwarn_throttle_identical(
                10.0, f"allocator_node: dropping malformed coexplore/comm_status: {exc}")
            return
        with self.lock:
            self._groups[stamp] = group
            self.plan_waiting()

    @staticmethod
    def outcome_of(status: int) -> GoalOutcome:
        """A move_base goal's terminal state as the planner's outcome."""
        if status in FAILED_STATES:
            return GoalOutcome.FAILED
        return GoalOutcome.SUCCEEDED if status == GoalStatus.SUCCEEDED else GoalOutcome.CANCELLED

    def has_failed(self) -> bool:
        """``~fails_at`` (simulation, the base station's failure ``comm_base_failure``): from
        that time the planner is gone with the station it runs at: no plans, no goals, no
        cancels (the robots keep their last goals), no exploration_done; logged once."""
        if self.now() < self.params.fails_at - 1e-9:
            return False
        if not self._failure_logged:
            self._failure_logged = True
            rospy.logwarn(f"allocator_node: the station it runs at failed at t = "
                          f"{self.params.fails_at:g} s (~fails_at): it plans nothing more; "
                          "the robots keep their last goals")
        return True

    def on_timer(self, _event) -> None:
        """A planning tick on the latest FrontierArray, new or not. On the real stack frontier
        data can stop coming for long (SLAM publishes maps only after motion, so a team standing
        still gets one map): a goal that could not be sent then (move_base not up yet) or a
        robot that joined later would otherwise wait for a map that never comes."""
        with self.lock:
            if self.latest is None or self.state != "running" or self.has_failed():
                return
            self.publish(self.plan_safely(self.latest))

    def on_map(self, msg) -> None:
        """The known area of the team map, for the planner's ``~gain_timeout`` fail-safe."""
        try:
            grid = grid_of(msg)
        except ValueError as exc:
            rospy.logwarn_throttle_identical(
                10.0, f"allocator_node: dropping malformed {self.params.map_topic}: {exc}")
            return
        resolution = float(msg.info.resolution)
        if not (math.isfinite(resolution) and resolution > 0):
            rospy.logwarn_throttle_identical(
                10.0, f"allocator_node: dropping {self.params.map_topic} with resolution "
                f"{resolution!r} (expected > 0)")
            return
        self.known_area = float(np.count_nonzero(grid >= 0)) * resolution * resolution

    def on_team_report(self, msg: TeamReport) -> None:
        """A teammate's report as it reached us (limited communication); a malformed one is
        logged and dropped."""
        try:
            report = team_report_of(msg)
            with self.lock:
                self.teammates.receive(report)
                if self._waiting is not None:
                    self.plan_waiting()
        except ValueError as exc:
            rospy.logwarn_throttle_identical(
                10.0, f"allocator_node: dropping malformed coexplore/TeamReport: {exc}")

    def on_goal_done(self, name: str, goal_id: int, status: int, generation: int = 0) -> None:
        """actionlib done callback: only queue the event (no locks in actionlib's threads);
        outcomes of goals a stopped planner sent are dropped (the new one reuses goal ids)."""
        if generation == self.generation:
            self._goal_queue.append((name, goal_id, status))

    # ---- the planner's port --------------------------------------------------------------

    def observe(self, name: str) -> RobotObservation:
        """The pose the plan uses (the FrontierArray's, the one D was computed from, else tf),
        the live tf pose and its stamp; placed: listed in the FrontierArray with a finite pose
        (when poses are given). ``~robot_timeout <= 0`` needs no tf at all."""
        data = self._data
        if self.drives(name):
            self.robot(name)
        tf_xy, stamp = self.tf_pose(name, self.frame(data))
        rows = {n: i for i, n in enumerate(data.robot_names)}
        msg_xy = None
        placed = name in rows
        if placed and data.robot_xy is not None:
            msg_xy = data.robot_xy[rows[name]]
            placed = bool(np.isfinite(msg_xy).all())
            msg_xy = msg_xy if placed else None
        seen = RobotObservation(plan_xy=msg_xy if msg_xy is not None else tf_xy, live_xy=tf_xy,
                                stamp=stamp, placed=placed)
        if self.teammates is not None and self.teammates.heard(name):
            return self.teammates.observe(name, seen, data.header.stamp.to_sec())
        return seen

    def goal_events(self) -> List[GoalEvent]:
        """The queued actionlib outcomes, as the planner's events."""
        events = []
        held = []   # outcomes of robots out of contact: handled once they are heard again
        # ~tick_reports: only the outcomes the tick report told (later ones: the next tick's)
        count = len(self._goal_queue) if self._tick_events is None else self._tick_events
        for _ in range(min(count, len(self._goal_queue))):
            name, goal_id, status = self._goal_queue.popleft()
            if self.teammates is not None and not self.teammates.in_contact(
                    name, self.now(), self.params.robot_timeout):
                held.append((name, goal_id, status))
                continue
            events.append(GoalEvent(name, goal_id, self.outcome_of(status),
                                    FAILED_STATES.get(status, "")))
        self._goal_queue.extendleft(reversed(held))
        if self.teammates is not None and self.params.own_robot:
            events += self.teammates.virtual_goal_events(self.planner)
            # in the team's order, as one planner of the whole team handles them (the engine's)
            order = {name: k for k, name in enumerate(self.params.robots)}
            events.sort(key=lambda e: order.get(e.robot, len(order)))
        return events

    def send_goal(self, name: str, goal_id: int, x: float, y: float, yaw: float) -> bool:
        if not self.drives(name):   # a teammate's goal: its own allocator sends it the same
            self.teammates.sent_virtually(name, goal_id, self.now())
            return True
        state = self.robot(name)
        if not state.server_ready.is_set():
            rospy.logwarn_throttle(10.0, f"allocator_node: waiting for {state.action}")
            return False
        data = self._data
        generation = self.generation
        state.send(move_base_goal(self.frame(data), data.header.stamp, x, y, yaw),
                   lambda status: self.on_goal_done(name, goal_id, status, generation))
        return True

    def cancel_goal(self, name: str) -> None:
        if not self.drives(name):
            return   # a virtual goal: nothing was sent
        if self.teammates is not None and not self.teammates.in_contact(
                name, self.now(), self.params.robot_timeout):
            return   # out of contact: it cannot be told (it keeps its goal)
        self.robot(name).cancel()

    def report(self, level: str, message: str) -> None:
        who = f"{self.params.own_robot}/allocator_node" if self.params.own_robot \
            else "allocator_node"
        (rospy.logwarn if level == "warn" else rospy.loginfo)(f"{who}: {message}")

    # ---- robots --------------------------------------------------------------------------

    def robot_names(self, data: FrontierArrayData) -> Tuple[str, ...]:
        return self.params.robots or tuple(data.robot_names)

    def tf_pose(self, name: str, frame: str) -> Tuple[Optional[np.ndarray], Optional[float]]:
        """(x, y) and stamp (s) of the latest ``frame -> <name's base frame>`` transform."""
        try:
            t = self.tf_buffer.lookup_transform(frame, self.base_frame(name), rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException, tf2_ros.InvalidArgumentException):
            return None, None
        xy = np.array([t.transform.translation.x, t.transform.translation.y])
        return xy, t.header.stamp.to_sec()

    def base_frame(self, name: str) -> str:
        """``~robot_base_frames`` entry of ``name``, else the ``~robot_base_frame`` rule."""
        if self.params.robot_base_frames and name in self.params.robots:
            return self.params.robot_base_frames[self.params.robots.index(name)]
        return robot_scoped(name, self.params.robot_base_frame).lstrip("/")

    def frame(self, data: FrontierArrayData) -> str:
        return self.params.global_frame or data.header.frame_id or "map"

    # ---- planning ------------------------------------------------------------------------

    def frontier_set(self, data: FrontierArrayData) -> FrontierSet:
        stamp = data.header.stamp.to_sec()   # of the map the frontiers come from (0: unknown)
        return FrontierSet(data.goals, data.sizes, data.distances,
                           {n: i for i, n in enumerate(data.robot_names)}, self.known_area,
                           data.targets, stamp=stamp if stamp > 0 else None)

    def plan_safely(self, data: FrontierArrayData) -> Assignment:
        try:
            return self.plan(data)
        except Exception as exc:  # noqa: BLE001 - a planning bug must not kill the node
            rospy.logerr_throttle(10.0, f"allocator_node: planning failed: {exc!r}")
            names = self.robot_names(data)
            return assignment_message(data.header, self.strategy.name, names,
                                      np.full((len(names), 2), np.nan), [NO_FRONTIER] * len(names))

    def plan(self, data: FrontierArrayData) -> Assignment:
        """One planning tick on ``data``: returns the Assignment (and sends goals)."""
        self._data = data
        now = self.now()
        if self.teammates is not None and self.params.own_robot:
            try:
                self.teammates.merge_blacklists(self.planner)
            except ValueError as exc:
                rospy.logwarn_throttle_identical(10.0, f"allocator_node: {exc}; not merged")
        decision = self.planner.tick(self.robot_names(data), self.frontier_set(data), now)
        if self.report_pub is not None:
            own = decision.observations.get(self.params.own_robot)
            xy = None if own is None else own.live_xy if own.live_xy is not None else own.plan_xy
            self.report_pub.publish(team_report_message(
                own_report(self.planner, self.params.own_robot, now, xy), self.frame(data)))
        if decision.done_changed:   # the status first: a recorder ends the run on done
            self.status_pub.publish(String(data=f"{decision.outcome}: {decision.reason}"
                                           if decision.done else "exploring"))
            self.done_pub.publish(Bool(data=decision.done))
            self.done_published = decision.done
        return self.finish(data, decision)

    def finish(self, data: FrontierArrayData, decision: Decision) -> Assignment:
        names, indices = decision.robots, decision.frontier_indices
        goals_xy = np.full((len(names), 2), np.nan)
        ok = indices >= 0
        goals_xy[ok] = data.goals[indices[ok]]
        starts, ends, robot_ids = [], [], []
        for k, name in enumerate(names):
            obs = decision.observations[name]
            xy = obs.live_xy if obs.live_xy is not None else obs.plan_xy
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
    return run_node("allocator_node", AllocatorNode)
