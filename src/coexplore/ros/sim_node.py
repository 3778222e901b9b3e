"""sim_node: the stage-like simulator of :mod:`coexplore.sim` on ROS (docs/ros_api.md).

Thin: one :class:`coexplore.sim.simulator.Simulator` (built exactly as ``coexplore run`` builds
it, see :mod:`coexplore.ros.run_setup`) is stepped by the node's main thread in fixed steps of
``time_step`` (0.1 s); after each step the node publishes ``/clock`` and the robots' tf, odometry,
ground truth, scans and (every ``~map_update_interval``) maps, and answers the ``move_base``
actions from the simulator's navigation. Every ROS callback (goals, cancels, ``cmd_vel``,
``kill``) only queues a request that the main thread applies between steps, so the simulator is
single-threaded and a run is reproducible.

Lockstep (``~lockstep: true``): at every planning tick (every ``planning_period`` = 2 s of sim
time, at the instants the in-process engine ticks) the node publishes tf and the robots' maps
for that instant (maps also come every ``~map_update_interval`` in between; map_merge_node's
``~publish_period`` keeps ``/map`` to one per tick) and holds ``/clock`` until the allocator's
``coexplore/assignment`` with that stamp has arrived and every goal it implies has reached its
robot's action server (topics are not ordered with respect to each other). The goals then take effect before the next step, as in
the engine, so a lockstep ROS run makes the decisions of ``coexplore run``. A wall-clock
``~lockstep_timeout`` logs and continues. The ROS API is documented in docs/ros_api.md.

Driver only (``~driver_only: true``, ``config/sim_driver.yaml``): the node is a robot driver
for a real navigation stack (SLAM and move_base from upstream): odometry, ground truth, tf
``robot_i/odom -> robot_i/base_link -> robot_i/base_laser_link``, scans every ``scan_period``
and ``/clock`` every step (``time_step`` <= 0.02 s: move_base's timers run on ROS time and
cannot fire more often than ``/clock`` advances), ``cmd_vel`` in; no move_base server, no maps,
no ``map -> odom`` tf.
"""
from __future__ import annotations

import collections
import math
import threading
import time
from typing import Deque, Dict, List, Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus as ActionStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import Odometry, Path
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger, TriggerResponse

from coexplore.msg import Assignment, SimStats
from coexplore.ros.conversions import (assignment_goals, grid_of, laser_scan, numpy_grid_class,
                                       numpy_scan_class, occupancy_grid, odometry, path_message,
                                       pose_stamped, transform_stamped, yaw_of)
from coexplore.ros.node import guarded, read_bool, read_int, read_number, run_node, steady_timer
from coexplore.ros.run_setup import episode_from_params
from coexplore.ros.message_checks import pose_problem
from coexplore.ros.senders import accept_from, resolve_node_name
from coexplore.ros.slam_like import MapGate, StuckRecovery, read_slam_like_params
from coexplore import _core
from coexplore.sim import GoalStatus, Simulator
from coexplore.sim.knowledge import NavigationMap

__all__ = ["SimNode", "main"]

#: Goal positions closer than this (m) are the same goal (they are copied, not computed).
SAME_GOAL = 1e-9
#: Goal states after which allocator_node keeps the goal as the robot's current one.
KEPT_STATES = ("ACTIVE", "SUCCEEDED")
#: Action goal states from which a goal may still be cancelled.
CANCELLABLE = (ActionStatus.PENDING, ActionStatus.ACTIVE, ActionStatus.PREEMPTING,
               ActionStatus.RECALLING)


def harden_action_server(server: actionlib.ActionServer) -> None:
    """Two faults of actionlib's ActionServer under a hostile ``/clock`` (found by the fuzz
    rostest): it publishes its goal status from a ``rospy.Timer`` without ``reset``, so ROS time
    going backwards (a foreign ``/clock``, a sim restarted) ends that thread and
    ``move_base/status`` with it: replaced by a :func:`~coexplore.ros.node.steady_timer`. And its
    result, feedback and status messages are stamped ``rospy.Time.now()``, which does not
    serialise past 2**32 s: the publish raised inside actionlib's own goal callback (a goal
    cancelled on arrival), a traceback in the log; now a throttled warning, and the goal's
    state is kept as actionlib set it."""
    for name in ("publish_result", "publish_feedback", "publish_status"):
        setattr(server, name, guarded(getattr(server, name), f"sim_node: {server.ns}/{name}"))
    timer = getattr(server, "status_timer", None)
    if timer is None:
        return
    timer.shutdown()
    server.status_timer = steady_timer(timer._period, server.publish_status_async,
                                       f"sim_node: {server.ns}/status")


#: /clock rate (Hz of sim time) a pure driver must at least give: move_base's control loop
#: (controller_frequency, 10-20 Hz) and its costmaps' update timers run on ROS time, and a
#: timer cannot fire more often than /clock advances (at 10 Hz it misses its 10 Hz loop).
MIN_DRIVER_CLOCK_RATE = 50.0


def check_driver_params(params, lockstep: bool) -> None:
    """``~driver_only`` needs a /clock move_base can run on, and no lockstep (the lockstep clock
    waits for assignments, which a real navigation stack does not keep pace with)."""
    rate = 1.0 / params.time_step
    if rate < MIN_DRIVER_CLOCK_RATE - 1e-9:
        raise ValueError(f"~driver_only: /clock would run at 1 / time_step = {rate:g} Hz; move_base "
                         f"needs at least {MIN_DRIVER_CLOCK_RATE:g} Hz: set ~time_step <= "
                         f"{1.0 / MIN_DRIVER_CLOCK_RATE:g} s (config/sim_driver.yaml: 0.02)")
    if lockstep:
        raise ValueError("~driver_only and ~lockstep exclude each other: a pure driver has no "
                         "move_base server whose goals a lockstep tick could wait for")


def check_lockstep_params(params) -> None:
    """What a lockstep run can reproduce of the engine (``ValueError`` naming the parameter):
    centralised at ``comm_range: inf``, and decentralised at ``comm_range: inf`` with the relay
    and without robot failures (each robot's allocator then plans at every tick on the same
    inputs as its teammates': docs/communication.md, *Over ROS*, Lockstep)."""
    p = params
    if p.limited_comm:
        raise ValueError(
            f"~lockstep needs comm_range inf (got {p.comm_range:g} m): under limited "
            "communication a lockstep run could not make the engine's decisions. The engine's "
            "decentralised groups share one planner that, when groups split or meet, is the "
            "lowest-index member's (forked or adopting the others': generator, goal ids, "
            "progress watches, failure streaks, gain fail-safe), which independent allocators "
            "exchanging reports do not hold; its centralised planner knows who is in contact "
            "from the tick's links, the base's allocator from report ages (~robot_timeout); "
            "set lockstep false")
    if p.coordination != "decentralised":
        return
    if not p.comm_relay:
        raise ValueError("~lockstep under coordination decentralised needs comm_relay true: "
                         "without the relay the engine plans every robot alone on a planner "
                         "forked at the first tick, which the allocators do not reproduce; set "
                         "lockstep false")
    if p.failures():
        raise ValueError(f"~lockstep under coordination decentralised needs robot_failures none "
                         f"(got {p.robot_failures!r}): over ROS a dead robot's teammates learn "
                         "of it by its silence (its reports age past ~robot_timeout), the "
                         "engine's planner drops it at once; set lockstep false")


class RobotIO:
    """One robot's topics, action server, services and the node's view of its goal."""

    def __init__(self, node: "SimNode", index: int) -> None:
        self.index = index
        self.name = f"robot_{index}"
        self.odom_frame = f"{self.name}/odom"
        self.base_frame = f"{self.name}/base_link"
        self.laser_frame = f"{self.name}/base_laser_link"
        self.dead = False
        self.active_handle = None              # the ServerGoalHandle being driven to
        self.active_id = ""
        self.last_goal_xy: Optional[Tuple[float, float]] = None   # latest accepted goal (map)
        self.last_goal_state = ""              # ACTIVE, SUCCEEDED, ABORTED, PREEMPTED
        self.window_goals: List[Tuple[float, float]] = []   # goals received this lockstep tick
        self.cmd_time: Optional[float] = None  # sim time of the last applied cmd_vel
        self.pending_cmd: Optional[Tuple[float, float, float]] = None
        self.cmd_serial = 0
        self.applied_cmd_serial = 0
        self.odom_pub = rospy.Publisher(f"{self.name}/odom", Odometry, queue_size=50)
        self.truth_pub = rospy.Publisher(f"{self.name}/base_pose_ground_truth", Odometry,
                                         queue_size=50)
        self.scan_pub = rospy.Publisher(f"{self.name}/base_scan", numpy_scan_class(),
                                        queue_size=10)
        if not node.driver_only:
            self.start_navigation_io(node)
        self.cmd_sub = rospy.Subscriber(f"{self.name}/cmd_vel", Twist, self.on_cmd_vel,
                                        queue_size=1)
        self.kill_srv = rospy.Service(f"{self.name}/kill", Trigger,
                                      lambda req: node.on_kill(index))
        self._node = node

    def start_navigation_io(self, node: "SimNode") -> None:
        """What the simulator offers beyond a robot driver: the robot's map, trajectory and plan,
        and its move_base action server (none of it under ``~driver_only``)."""
        index = self.index
        grid_class = numpy_grid_class()
        # a subscriber that lags (the recorder, on a loaded machine, while the headless run goes
        # as fast as it can) must not lose maps: coverage counts every stamp
        self.map_pub = rospy.Publisher(f"{self.name}/map", grid_class, queue_size=20, latch=True)
        self.trajectory_pub = rospy.Publisher(f"{self.name}/trajectory", Path, queue_size=1,
                                              latch=True)
        self.plan_pub = rospy.Publisher(f"{self.name}/move_base/plan", Path, queue_size=1,
                                        latch=True)
        self.server = actionlib.ActionServer(
            f"{self.name}/move_base", MoveBaseAction,
            goal_cb=lambda gh: node.request("goal", index, gh),
            cancel_cb=lambda gh: node.request("cancel", index, gh), auto_start=False)
        self.server_started = False
        if node.slam is None or node.slam.move_base_start_delay <= 0:
            self.start_move_base()

    def start_move_base(self) -> None:
        """Start the move_base action server (late under ``~move_base_start_delay``)."""
        self.server.start()
        harden_action_server(self.server)
        self.server_started = True

    def on_cmd_vel(self, msg: Twist) -> None:
        self.pending_cmd = (msg.linear.x, msg.linear.y, msg.angular.z)
        self.cmd_serial += 1
        self._node.wake()


class SimNode:
    """The simulator node (see the module docstring)."""

    def __init__(self) -> None:
        # first: the SLAM-like mode sets ~filter_teammates, which the episode reads
        self.slam = read_slam_like_params()
        self.episode = episode_from_params("~")
        self.params = self.episode.params
        p = self.params
        self.world = self.episode.world
        self.realtime_factor = read_number("~realtime_factor", 1.0, minimum=0.0)
        self.lockstep = read_bool("~lockstep", False)
        if self.lockstep:
            check_lockstep_params(p)
        #: decentralised: every robot's allocator (robot_i/allocator_node) answers each tick
        self.decentralised = p.coordination == "decentralised"
        #: scheduled failures (robot_failures): (robot, sim s), earliest first
        self.failures = list(self.episode.failures)
        self.driver_only = read_bool("~driver_only", False)
        if self.driver_only:
            check_driver_params(p, self.lockstep)
        self.lockstep_timeout = read_number("~lockstep_timeout", 30.0, positive=True)
        # Consecutive ticks without their assignment after which the graph counts as broken and
        # the run ends with a recorded failure (instead of ~lockstep_timeout per tick for hours).
        self.lockstep_max_missed = read_int("~lockstep_max_missed", 3, minimum=1)
        self.missed_ticks = 0
        self.run_failed = False
        # Only the allocator ends (and resumes) a run: exploration_done from anybody else is
        # ignored (see coexplore.ros.senders).
        self.allocator_name = resolve_node_name(rospy.get_param("~allocator_node",
                                                                "allocator_node"))
        self.lockstep_settle = read_number("~lockstep_settle", 0.003, minimum=0.0)
        self.startup_timeout = read_number("~startup_timeout", 30.0, minimum=0.0)
        self.startup_settle = read_number("~startup_settle", 1.0, minimum=0.0)
        self.watchdog = read_number("~base_watchdog_timeout", 0.2, positive=True)
        self.odom_at_start = read_bool("~odom_at_start", False)
        self.global_frame = str(rospy.get_param("~global_frame", "map")).lstrip("/") or "map"
        self.step_ns = int(round(p.time_step * 1e9))
        self.map_steps = p.steps(read_number("~map_update_interval", 1.0, positive=True),
                                 "~map_update_interval")
        self.tick_steps = p.steps(p.planning_period, "planning_period")
        self.scan_steps = p.steps(p.scan_period, "scan_period")
        self.feedback_steps = p.steps(read_number("~feedback_period", 0.5, positive=True),
                                      "~feedback_period")

        # a driver's scans come every scan_period whether or not the simulator's own mapping
        # integrates them (SLAM downstream consumes every scan)
        self.sim = Simulator(self.world, self.episode.starts, p, noise_seed=self.episode.seed,
                             always_scan=self.driver_only)
        self.map_gate, self.stuck = self.slam_like_parts()
        self.lidar = self.sim.lidar_info()
        self.grid_class = numpy_grid_class()
        self.scan_class = numpy_scan_class()

        self._requests: Deque[tuple] = collections.deque()
        self._wake = threading.Condition()
        self._assignments: Dict[int, Assignment] = {}
        self._results_since_tick = False

        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.static_tf_pub = tf2_ros.StaticTransformBroadcaster()
        self.robots = [RobotIO(self, i) for i in range(self.sim.n_robots)]
        self.index_by_name = {r.name: r.index for r in self.robots}
        #: limited communication: each robot's navigation plans on its own knowledge
        #: (``~navigation_maps``, e.g. ``{robot}/knowledge/map``), as the engine's robots do
        self.navigation_topic = str(rospy.get_param("~navigation_maps", "")).strip()
        if self.navigation_topic and "{robot}" not in self.navigation_topic:
            raise ValueError(f"~navigation_maps must be a topic pattern containing {{robot}} "
                             f"(empty: the team map), got {self.navigation_topic!r}")
        self.navigation_layers: List[Optional[object]] = [None] * self.sim.n_robots
        self.navigation_subs = [
            rospy.Subscriber(self.navigation_topic.replace("{robot}", r.name), self.grid_class,
                             lambda msg, i=r.index: self.request("navigation_map", i, msg),
                             queue_size=1)
            for r in self.robots] if self.navigation_topic else []
        # the planners: the one allocator_node, or (decentralised) every robot's own, in its
        # namespace (robot_i/allocator_node), each answering every tick for its robot
        planners = [r.name for r in self.robots] if self.decentralised else [""]
        self.planner_names = {name: resolve_node_name(f"{name}/allocator_node") if name
                              else self.allocator_name for name in planners}
        prefix = {name: f"{name}/" if name else "" for name in planners}
        self.assignment_subs = [
            rospy.Subscriber(f"{prefix[n]}coexplore/assignment", Assignment,
                             lambda msg, n=n: self.on_assignment(msg, n), queue_size=50)
            for n in planners]
        self.frontier_subs = [
            rospy.Subscriber(f"{prefix[n]}coexplore/frontiers", rospy.AnyMsg,
                             lambda _msg: None, queue_size=1) for n in planners]
        self.stats_pub = rospy.Publisher("coexplore/sim_stats", SimStats, queue_size=50)
        #: per planner: whether it declared exploration done
        self.done_by: Dict[str, bool] = {n: False for n in planners}
        self.done_subs = [
            rospy.Subscriber(f"{prefix[n]}coexplore/exploration_done", Bool,
                             lambda msg, n=n: self.on_done(msg, n), queue_size=1)
            for n in planners]
        self.failed_pub = rospy.Publisher("coexplore/run_failed", String, queue_size=1,
                                          latch=True)
        rospy.loginfo("sim_node: %s, %d robots, seed %d, %s, realtime_factor %g%s",
                      self.world.name, self.sim.n_robots, self.episode.seed,
                      f"driver only (/clock at {1.0 / p.time_step:g} Hz)" if self.driver_only
                      else "lockstep" if self.lockstep else "free-running", self.realtime_factor,
                      " (as fast as possible)" if self.realtime_factor == 0 else "")

    # ---- the SLAM-like mode (coexplore.ros.slam_like) ------------------------------------------

    def slam_like_parts(self) -> Tuple[Optional[MapGate], Optional[StuckRecovery]]:
        """``~slam_like``'s map gate and stuck robots (``None, None`` when off)."""
        if self.slam is None:
            return None, None
        if self.lockstep:
            raise ValueError("~slam_like and ~lockstep exclude each other: SLAM sends no map "
                             "for a tick while the robots stand still")
        if self.driver_only:
            raise ValueError("~slam_like and ~driver_only exclude each other: a driver has no "
                             "maps or move_base of its own to make SLAM-like")
        names = [f"robot_{i}" for i in range(self.sim.n_robots)]
        unknown = [r for r in self.slam.stuck_robots if r not in names]
        if unknown:
            raise ValueError(f"~stuck_robots: no robot named {', '.join(unknown)} (robots: "
                             f"{', '.join(names)})")
        rospy.loginfo("sim_node: SLAM-like: maps after %g m or %g rad of motion, teammates "
                      "%s, move_base after %g s%s", self.slam.min_travel, self.slam.min_heading,
                      "filtered" if self.params.filter_teammates else "mapped",
                      self.slam.move_base_start_delay,
                      f", stuck in recovery: {', '.join(self.slam.stuck_robots)}"
                      if self.slam.stuck_robots else "")
        return (MapGate(self.sim.n_robots, self.slam.min_travel, self.slam.min_heading),
                StuckRecovery(self.slam.stuck_robots, self.slam.stuck_abort_after))

    def slam_map_due(self, robot: RobotIO) -> bool:
        """Whether the robot's map goes out now (always, outside the SLAM-like mode)."""
        if self.map_gate is None:
            return True
        pose = self.sim.pose(robot.index)
        if not self.map_gate.due(robot.index, pose):
            return False
        self.map_gate.published(robot.index, pose)
        return True

    def slam_like_step(self) -> None:
        """After a step: start late move_base servers, abort the stuck robots' due goals."""
        if self.slam is None:
            return
        if self.sim.time >= self.slam.move_base_start_delay - 1e-9:
            for robot in self.robots:
                if not robot.server_started:
                    robot.start_move_base()
        for name, gh in self.stuck.due(self.sim.time):
            robot = self.robots[self.index_by_name[name]]
            if robot.dead or gh is not robot.active_handle:
                continue
            gh.set_aborted(MoveBaseResult(), "stuck: recovery behaviors failed (sim_node "
                           "~stuck_robots)")
            robot.active_handle, robot.active_id = None, ""
            robot.last_goal_state = "ABORTED"

    def drive_to(self, robot: RobotIO, gh, x: float, y: float, yaw: Optional[float]) -> None:
        """The navigation takes the accepted goal ``gh``; a stuck robot's stays where it is."""
        if self.stuck is not None and self.stuck.holds(robot.name):
            self.stuck.accept(robot.name, gh, self.sim.time)
            return
        self.sim.send_goal(robot.index, x, y, yaw)

    # ---- callbacks (other threads): queue only ------------------------------------------------

    def wake(self) -> None:
        with self._wake:
            self._wake.notify_all()

    def request(self, kind: str, index: int, payload) -> None:
        with self._wake:
            self._requests.append((kind, index, payload))
            self._wake.notify_all()

    def on_assignment(self, msg: Assignment, planner: str = "") -> None:
        topic = f"{planner}/coexplore/assignment" if planner else "coexplore/assignment"
        if not accept_from(msg, self.planner_names[planner], "sim_node", topic):
            return   # a lockstep tick waits for the allocator's
        with self._wake:
            self._assignments.setdefault(msg.header.stamp.to_nsec(), {})[planner] = msg
            self._wake.notify_all()

    def on_done(self, msg: Bool, planner: str = "") -> None:
        node = self.planner_names[planner]
        topic = f"{planner}/coexplore/exploration_done" if planner else \
            "coexplore/exploration_done"
        if not accept_from(msg, node, "sim_node", topic, f"only {node} ends a run"):
            return
        self.done_by[planner] = bool(msg.data)
        self.wake()

    @property
    def exploration_done(self) -> bool:
        """Whether the team is done: the allocator says so, or (decentralised) the allocator of
        every live robot (the engine: every group's planner at the same tick)."""
        if not self.decentralised:
            return self.done_by[""]
        live = [r.name for r in self.robots if not r.dead]
        return bool(live) and all(self.done_by[n] for n in live)

    def on_kill(self, index: int) -> TriggerResponse:
        reply = {"event": threading.Event()}
        self.request("kill", index, reply)
        if not reply["event"].wait(10.0):
            return TriggerResponse(success=False, message="sim_node is not stepping")
        ok, text = reply["result"]
        return TriggerResponse(success=ok, message=text)

    # ---- time ---------------------------------------------------------------------------------

    def stamp(self, step: Optional[int] = None) -> rospy.Time:
        """The ROS time of ``step`` (default: now), exact in nanoseconds."""
        ns = (self.sim.step_count if step is None else step) * self.step_ns
        return rospy.Time(ns // 1_000_000_000, ns % 1_000_000_000)

    # ---- the main loop ------------------------------------------------------------------------

    def run(self) -> None:
        """Steps and publishes until shutdown."""
        self.publish_static_transforms()
        self.clock_pub.publish(Clock(clock=self.stamp(0)))
        if self.lockstep:
            self.wait_for_pipeline()
        wall_ref, step_ref = time.monotonic(), 0
        while not rospy.is_shutdown():
            if self.lockstep and (self.exploration_done or self.run_failed):
                # the experiment is over: hold the clock (and the CPU) until told otherwise
                self.sleep_processing(0.05)
                wall_ref, step_ref = time.monotonic(), self.sim.step_count
                continue
            k = self.sim.step_count
            self.apply_failures()
            self.publish_state(k)
            if self.lockstep and k % self.tick_steps == 0:
                self.lockstep_tick(k)
                wall_ref, step_ref = time.monotonic(), k
            elif k % self.map_steps == 0 and not self.driver_only:
                self.publish_maps(self.stamp(k))
            self.process_requests()
            self.sim.step()
            self.report_goal_outcomes()
            self.slam_like_step()
            if self.realtime_factor > 0:
                target = wall_ref + (self.sim.step_count - step_ref) * self.params.time_step \
                    / self.realtime_factor
                delay = target - time.monotonic()
                if delay > 0:
                    self.sleep_processing(delay)
                elif delay < -1.0:   # far behind (a slow machine): do not try to catch up
                    wall_ref, step_ref = time.monotonic(), self.sim.step_count

    def sleep_processing(self, seconds: float) -> None:
        """Wall-clock sleep that applies requests as they come."""
        deadline = time.monotonic() + seconds
        while not rospy.is_shutdown():
            self.process_requests()
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return
            with self._wake:
                if not self._requests:
                    self._wake.wait(remaining)

    # ---- publishing ---------------------------------------------------------------------------

    def odom_pose(self, robot: RobotIO, pose) -> Tuple[float, float, float]:
        """A map-frame pose in the robot's odom frame."""
        if not self.odom_at_start:
            return pose
        sx, sy, syaw = self.episode.starts[robot.index]
        c, s = math.cos(syaw), math.sin(syaw)
        dx, dy = pose[0] - sx, pose[1] - sy
        return c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(pose[2] - syaw),
                                                             math.cos(pose[2] - syaw))

    def publish_static_transforms(self) -> None:
        stamp = self.stamp(0)
        transforms = []
        for robot in self.robots:
            start = self.episode.starts[robot.index] if self.odom_at_start else (0.0, 0.0, 0.0)
            if not self.driver_only:   # a driver's odom is tied to a map by SLAM, not by us
                transforms.append(transform_stamped(self.global_frame, robot.odom_frame, stamp,
                                                    *start))
            transforms.append(transform_stamped(robot.base_frame, robot.laser_frame, stamp,
                                                0.0, 0.0, 0.0))
        self.static_tf_pub.sendTransform(transforms)

    def publish_state(self, k: int) -> None:
        """/clock, tf, odometry, ground truth, scans and goal feedback of step ``k``."""
        stamp = self.stamp(k)
        self.clock_pub.publish(Clock(clock=stamp))
        scan_due = k % self.scan_steps == 0
        transforms = []
        for robot in self.robots:
            if robot.dead:
                continue
            i = robot.index
            pose = self.sim.pose(i)
            odom = self.odom_pose(robot, pose)
            twist = self.sim.velocity(i)
            transforms.append(transform_stamped(robot.odom_frame, robot.base_frame, stamp, *odom))
            if robot.odom_pub.get_num_connections():
                robot.odom_pub.publish(odometry(robot.odom_frame, robot.base_frame, stamp, odom,
                                                twist))
            if robot.truth_pub.get_num_connections():
                robot.truth_pub.publish(odometry(self.global_frame, robot.base_frame, stamp, pose,
                                                 twist))
            if scan_due and robot.scan_pub.get_num_connections():
                robot.scan_pub.publish(laser_scan(self.sim.scan(i), self.lidar, robot.laser_frame,
                                                  stamp, self.scan_class))
            if robot.active_handle is not None and k % self.feedback_steps == 0:
                feedback = MoveBaseFeedback(base_position=pose_stamped(self.global_frame, stamp,
                                                                       *pose))
                robot.active_handle.publish_feedback(feedback)
        if transforms:
            self.tf_pub.sendTransform(transforms)
        if self.stats_pub.get_num_connections():
            stats = self.sim.stats
            msg = SimStats(robot_steps=stats["robot_steps"], near_steps=stats["near_steps"],
                           robot_blocks=stats["robot_blocks"])
            msg.header.stamp = stamp
            self.stats_pub.publish(msg)

    def publish_maps(self, stamp: rospy.Time) -> None:
        """Each live robot's map (and, when someone listens, its trajectory and plan)."""
        world = self.world
        for robot in self.robots:
            if robot.dead or not self.slam_map_due(robot):
                continue
            i = robot.index
            grid = self.sim.robot_map(i) if self.sim.team_map.per_robot else self.sim.merged_map
            robot.map_pub.publish(occupancy_grid(grid, world.resolution, world.origin,
                                                 self.global_frame, stamp, self.grid_class))
            if robot.trajectory_pub.get_num_connections():
                robot.trajectory_pub.publish(path_message(self.global_frame, stamp,
                                                          self.sim.trajectory(i)))
            if robot.plan_pub.get_num_connections():
                path = self.sim.robots[i].navigator.path
                xy = np.zeros((0, 2)) if path is None or not self.sim.robots[i].navigator.active \
                    else np.column_stack(self.sim.frame.to_map(path[:, 0], path[:, 1]))
                robot.plan_pub.publish(path_message(self.global_frame, stamp, xy))

    # ---- requests (main thread) ---------------------------------------------------------------

    def process_requests(self) -> None:
        """Applies queued goals, cancels, kills and cmd_vel commands; runs the watchdog."""
        while True:
            try:
                kind, index, payload = self._requests.popleft()
            except IndexError:
                break
            robot = self.robots[index]
            if kind == "goal":
                try:
                    self.apply_goal(robot, payload)
                except Exception as exc:  # noqa: BLE001 - a goal must never end the simulation
                    rospy.logerr_throttle_identical(10.0, f"sim_node: {robot.name}/move_base goal "
                                                    f"aborted: {type(exc).__name__}: {exc}")
                    self.abort_quietly(payload, f"{type(exc).__name__}: {exc}")
            elif kind == "cancel":
                self.apply_cancel(robot, payload)
            elif kind == "kill":
                payload["result"] = self.apply_kill(robot)
                payload["event"].set()
            elif kind == "navigation_map":
                self.apply_navigation_map(robot, payload)
        now = self.sim.time
        for robot in self.robots:
            if robot.dead:
                continue
            if robot.cmd_serial != robot.applied_cmd_serial:
                robot.applied_cmd_serial = robot.cmd_serial
                try:
                    self.sim.set_cmd_vel(robot.index, robot.pending_cmd)
                    robot.cmd_time = now
                except ValueError as exc:
                    rospy.logwarn_throttle(5.0, f"sim_node: {robot.name}/cmd_vel ignored: {exc}")
            elif robot.cmd_time is not None and now - robot.cmd_time > self.watchdog + 1e-9:
                self.sim.set_cmd_vel(robot.index, None)   # watchdog: back to navigation
                robot.cmd_time = None

    @staticmethod
    def abort_quietly(gh, text: str) -> None:
        """End a goal that could not be applied (REJECTED while pending, else ABORTED)."""
        try:
            if gh.get_goal_status().status == ActionStatus.PENDING:
                gh.set_rejected(MoveBaseResult(), text)
            else:
                gh.set_aborted(MoveBaseResult(), text)
        except Exception:  # noqa: BLE001 - already terminal or the server is shutting down
            pass

    def apply_goal(self, robot: RobotIO, gh) -> None:
        target = gh.get_goal().target_pose
        x, y = float(target.pose.position.x), float(target.pose.position.y)
        robot.window_goals.append((x, y))
        if robot.dead:
            return   # a killed robot is silent: the goal stays PENDING
        frame = target.header.frame_id.lstrip("/")
        yaw = yaw_of(target.pose.orientation)
        if frame == robot.odom_frame and self.odom_at_start:
            sx, sy, syaw = self.episode.starts[robot.index]
            c, s = math.cos(syaw), math.sin(syaw)
            x, y = sx + c * x - s * y, sy + s * x + c * y
            yaw = yaw + syaw if math.isfinite(yaw) else yaw
        elif frame not in ("", self.global_frame, robot.odom_frame):
            gh.set_rejected(MoveBaseResult(), f"goal frame '{frame}' is not "
                            f"'{self.global_frame}' or '{robot.odom_frame}'")
            return
        if not (math.isfinite(x) and math.isfinite(y)):
            gh.set_rejected(MoveBaseResult(), f"goal position ({x}, {y}) is not finite")
            return
        problem = pose_problem(target.pose, "target_pose.pose")
        if problem is not None:   # absurd coordinates or orientation: nothing to drive to
            # per call site (the text carries the values); the goal's result says it in full
            rospy.logwarn_throttle(5.0, f"sim_node: {robot.name}/move_base goal rejected: "
                                   f"{problem}")
            gh.set_rejected(MoveBaseResult(), problem)
            return
        previous = robot.active_handle
        # preempt the old goal before accepting the new one (as move_base's SimpleActionServer
        # does), so robot_i/move_base/status never lists two ACTIVE goals
        if previous is not None and previous.get_goal_status().status in CANCELLABLE:
            previous.set_canceled(MoveBaseResult(), "preempted by a newer goal")
        gh.set_accepted("")
        self.drive_to(robot, gh, x, y, yaw if math.isfinite(yaw) else None)
        robot.active_handle, robot.active_id = gh, gh.get_goal_id().id
        robot.last_goal_xy, robot.last_goal_state = (x, y), "ACTIVE"

    def apply_cancel(self, robot: RobotIO, gh) -> None:
        if robot.dead:
            return
        if gh.get_goal_id().id == robot.active_id and robot.active_handle is not None:
            self.sim.cancel_goal(robot.index)
            robot.active_handle, robot.active_id = None, ""
            robot.last_goal_state = "PREEMPTED"
        if gh.get_goal_status().status in CANCELLABLE:
            gh.set_canceled(MoveBaseResult(), "cancelled")

    def apply_kill(self, robot: RobotIO) -> Tuple[bool, str]:
        if robot.dead:
            return False, f"{robot.name} was already killed"
        self.sim.kill(robot.index)
        robot.dead = True
        robot.active_handle, robot.active_id = None, ""   # silent: no result is ever sent
        rospy.logwarn(f"sim_node: {robot.name} killed at t = {self.sim.time:.1f} s; it no "
                      "longer moves, publishes or answers")
        return True, f"{robot.name} stopped and silenced at t = {self.sim.time:.3f} s"

    def apply_navigation_map(self, robot: RobotIO, msg) -> None:
        """The robot's knowledge map (``~navigation_maps``) becomes the map its navigation
        plans on (with an inflation layer of its own), until the next one; a map of another
        size than the world's is logged and dropped (the team map stays)."""
        try:
            grid = grid_of(msg)
        except ValueError as exc:
            grid, problem = None, str(exc)
        else:
            problem = None if grid.shape == self.sim.team_map.shape else \
                f"{grid.shape[1]} x {grid.shape[0]} cells, the world has " \
                f"{self.sim.team_map.shape[1]} x {self.sim.team_map.shape[0]}"
        if problem is not None:
            rospy.logwarn_throttle_identical(10.0, f"sim_node: dropping {robot.name}'s "
                                             f"navigation map: {problem}")
            return
        if robot.dead:
            return
        grid = np.ascontiguousarray(grid, dtype=np.int8).copy()
        layer = self.navigation_layers[robot.index]
        if layer is None:
            p, (height, width) = self.params, grid.shape
            res = self.sim.team_map.resolution
            layer = self.navigation_layers[robot.index] = _core.InflationLayer(
                height, width, p.robot_radius / res, p.inflation_radius / res)
        layer.rebuild(grid)
        self.sim.navigation_maps[robot.index] = NavigationMap(grid, layer)

    def apply_failures(self) -> None:
        """Scheduled failures (``robot_failures``) due now: the robot stops and its topics go
        quiet, as ``robot_i/kill`` does (the engine kills at the same instant)."""
        t = self.sim.time
        while self.failures and self.failures[0][1] <= t + 1e-9:
            robot, _ = self.failures.pop(0)
            self.apply_kill(self.robots[robot])

    def report_goal_outcomes(self) -> None:
        """SUCCEEDED / ABORTED results for goals the navigation finished in the last step."""
        for robot in self.robots:
            if robot.dead or robot.active_handle is None:
                continue
            status = self.sim.goal_status(robot.index)
            if status == GoalStatus.SUCCEEDED:
                robot.active_handle.set_succeeded(MoveBaseResult(), "goal reached")
                robot.last_goal_state = "SUCCEEDED"
            elif status == GoalStatus.ABORTED:
                reason = self.sim.robots[robot.index].navigator.abort_reason or "aborted"
                robot.active_handle.set_aborted(MoveBaseResult(), reason)
                robot.last_goal_state = "ABORTED"
            elif status == GoalStatus.PREEMPTED:
                robot.active_handle.set_canceled(MoveBaseResult(), "preempted")
                robot.last_goal_state = "PREEMPTED"
            else:
                continue
            robot.active_handle, robot.active_id = None, ""
            self._results_since_tick = True

    # ---- lockstep -----------------------------------------------------------------------------

    def wait_for_pipeline(self) -> None:
        """Before the first tick: wait (wall clock) until map merge, the recorder, frontier_node
        and the allocator (its action clients and assignment publisher) are connected."""
        deadline = time.monotonic() + self.startup_timeout
        next_log = time.monotonic() + 5.0
        missing: List[str] = []
        while not rospy.is_shutdown():
            missing = []
            for robot in self.robots:
                if not robot.map_pub.get_num_connections():
                    missing.append(f"a subscriber of {robot.name}/map (map_merge_node)")
                if not robot.truth_pub.get_num_connections():
                    missing.append(f"a subscriber of {robot.name}/base_pose_ground_truth "
                                   "(recorder_node)")
                server = robot.server   # an action client subscribes 3 topics, publishes 2
                if not all(t.get_num_connections() for t in (
                        server.goal_sub, server.cancel_sub, server.status_pub, server.result_pub,
                        server.feedback_pub)):
                    missing.append(f"a {robot.name}/move_base client (allocator_node)")
            for sub, name in zip(self.assignment_subs, self.planner_names):
                if not sub.get_num_connections():
                    missing.append(f"a {name}{'/' if name else ''}coexplore/assignment "
                                   "publisher (allocator_node)")
            for sub, name in zip(self.frontier_subs, self.planner_names):
                if not sub.get_num_connections():
                    missing.append(f"a {name}{'/' if name else ''}coexplore/frontiers "
                                   "publisher (frontier_node)")
            now = time.monotonic()
            if not missing or now >= deadline:
                break
            if now >= next_log:
                rospy.loginfo("sim_node: lockstep start waits for " + "; ".join(missing[:3]))
                next_log = now + 5.0
            time.sleep(0.05)
        if missing:
            rospy.logwarn(f"sim_node: starting after {self.startup_timeout:g} s without "
                          + "; ".join(missing))
        else:
            self.sleep_processing(self.startup_settle)   # let the connections finish both ways

    def lockstep_tick(self, k: int) -> None:
        """Publish the maps of tick ``k`` and hold the clock until its assignment is in."""
        stamp = self.stamp(k)
        for robot in self.robots:
            robot.window_goals.clear()
        if self.lockstep_settle > 0:
            # results, tf and /clock travel one hop to the allocator, the maps three: a few
            # milliseconds more head start (twice as long when results went out)
            time.sleep(self.lockstep_settle * (2 if self._results_since_tick else 1))
        self._results_since_tick = False
        self.publish_maps(stamp)
        deadline = time.monotonic() + self.lockstep_timeout
        while not rospy.is_shutdown():
            self.process_requests()
            missing = self.tick_missing(stamp)
            if missing is None:
                break
            now = time.monotonic()
            if now >= deadline:
                self.tick_timed_out(stamp, missing)
                break
            with self._wake:
                if not self._requests:
                    self._wake.wait(min(0.05, deadline - now))
        else:
            missing = "shutdown"
        if missing is None and self.missed_ticks:
            rospy.loginfo(f"sim_node: lockstep tick t = {stamp.to_sec():.1f} s complete again "
                          f"after {self.missed_ticks} tick(s) without")
            self.missed_ticks = 0
        with self._wake:
            for key in [s for s in self._assignments if s <= stamp.to_nsec()]:
                del self._assignments[key]

    def tick_timed_out(self, stamp: rospy.Time, missing: str) -> None:
        """A tick waited ``~lockstep_timeout`` for ``missing``: the tick goes on; the condition is
        reported once per streak, and ``~lockstep_max_missed`` ticks in a row end the run."""
        self.missed_ticks += 1
        if self.missed_ticks == 1:
            rospy.logwarn(f"sim_node: lockstep tick t = {stamp.to_sec():.1f} s: no {missing} "
                          f"after {self.lockstep_timeout:g} s (wall); continuing (reported once; "
                          f"{self.lockstep_max_missed} such ticks in a row end the run)")
        if self.missed_ticks >= self.lockstep_max_missed:
            reason = (f"lockstep: {self.missed_ticks} ticks in a row without their "
                      f"assignment (last: no {missing} at t = {stamp.to_sec():.1f} s); "
                      "map_merge_node, frontier_node or allocator_node is not working")
            rospy.logerr(f"sim_node: {reason}; the run ends")
            self.run_failed = True
            self.failed_pub.publish(String(data=reason))

    def tick_missing(self, stamp: rospy.Time) -> Optional[str]:
        """None when the assignment of ``stamp`` and every goal it implies are in, else what is
        missing. allocator_node sends a robot its assigned goal unless it already pursues (or
        reached) a goal within ``goal_change_tolerance`` of it."""
        with self._wake:
            by_planner = dict(self._assignments.get(stamp.to_nsec(), {}))
        if not self.decentralised:
            msg = by_planner.get("")
            if msg is None:
                return "coexplore/assignment"
            goals = assignment_goals(msg)
        else:   # each robot's allocator sends its own robot's goal
            goals = {}
            for robot in self.robots:
                msg = by_planner.get(robot.name)
                if robot.dead:
                    continue
                if msg is None:
                    return f"{robot.name}/coexplore/assignment"
                goals[robot.name] = assignment_goals(msg).get(robot.name)
            self.check_agreement(stamp, by_planner)
        tolerance = self.params.goal_change_tolerance + SAME_GOAL
        for name, goal in goals.items():
            index = self.index_by_name.get(name)
            if goal is None or index is None or self.robots[index].dead:
                continue
            robot = self.robots[index]
            if any(math.hypot(goal[0] - gx, goal[1] - gy) <= SAME_GOAL
                   for gx, gy in robot.window_goals):
                continue
            if robot.last_goal_xy is not None and robot.last_goal_state in KEPT_STATES and \
                    math.hypot(goal[0] - robot.last_goal_xy[0],
                               goal[1] - robot.last_goal_xy[1]) <= tolerance:
                continue
            return f"goal ({goal[0]:.2f}, {goal[1]:.2f}) at {name}/move_base"
        return None


    def check_agreement(self, stamp: rospy.Time, by_planner: Dict[str, Assignment]) -> None:
        """Decentralised lockstep: the allocators of one group compute one assignment; a tick at
        which two of them differ is logged (the run goes on, each robot on its own's)."""
        rows = {name: assignment_goals(msg) for name, msg in by_planner.items()}
        names = sorted(rows)
        differ = [n for n in names[1:] if rows[n] != rows[names[0]]]
        if differ:
            rospy.logwarn_throttle(10.0, f"sim_node: lockstep tick t = {stamp.to_sec():.1f} s: "
                                   f"the assignments of {names[0]} and {', '.join(differ)}'s "
                                   "allocators differ")


def main() -> int:
    """Entry point of ``rosrun coexplore sim_node``."""
    return run_node("sim_node", SimNode, lambda node: node.run())
