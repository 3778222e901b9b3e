"""return_node: returning to report over ROS (issue 24, ``comm_return``; docs/communication.md).

Thin: one robot's own rule, :class:`coexplore.sim.returning.ReturnRule` (the engine's), run at
every exchange of ``comm_relay_node`` (``coexplore/comm_status``: whether this robot hears the
base station, whether the base station and the robot are alive) on what the robot's navigation
does (its ``move_base`` action's ``goal`` and ``result`` topics: the goals of any client, the
planners' and its own). An idle robot out of the base station's contact is sent back to the
base station through its ``move_base`` action; it is stopped (its goal home cancelled) at the
first exchange at which it hears the base again, and the planners take it from there: under
``centralised`` the base station's allocator assigns it again, under ``decentralised`` its own
allocator's next goal takes over. A way back that fails (ABORTED) is tried again
``RETRY_AFTER`` (30 s) later. ``coexplore/returned`` (latched) tells the observer whether the
robot hears the base station or its way back failed (a decentralised run is done only when
every live robot's is true, as the engine's). The planners' goal outcomes need no hand-over:
their action clients hold them (the base station's allocator until it hears the robot again).

Simulation only, as ``comm_relay_node`` is: the base station is the run's (``~sim_node``'s
parameters, ``comm_base``), and the contact is the relay's. The ROS API is in docs/ros_api.md.
"""
from __future__ import annotations

import json
import math
import threading
from typing import Optional, Tuple

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionGoal, MoveBaseActionResult
from std_msgs.msg import Bool, String

from coexplore.ros.conversions import move_base_goal
from coexplore.ros.node import run_node
from coexplore.ros.run_setup import episode_from_params
from coexplore.sim.frame import GridFrame
from coexplore.sim.returning import CANCEL, HOME, ReturnRule

__all__ = ["ReturnNode", "main"]

#: m: a goal this close to the base station is the way home.
HOME_TOLERANCE = 1e-6


class ReturnNode:
    """See the module docstring."""

    def __init__(self) -> None:
        sim_ns = str(rospy.get_param("~sim_node", "/sim_node"))
        episode = episode_from_params(sim_ns)
        robot = rospy.get_param("~robot", "")
        names = [f"robot_{i}" for i in range(episode.n_robots)]
        if robot not in names:
            raise ValueError(f"~robot must be one of the run's robots ({', '.join(names)}), "
                             f"got {robot!r}")
        self.robot = robot
        world = episode.world
        self.home: Tuple[float, float] = GridFrame(world.resolution, world.origin).to_map(
            *episode.base_xy)
        self.frame = str(rospy.get_param(f"{sim_ns}/global_frame", "map")).lstrip("/") or "map"
        self.rule = ReturnRule()
        self.lock = threading.Lock()
        #: the robot's latest goal (any client's): its id and position, whether it is still
        #: driven, and whether it ended ABORTED
        self.goal_id: Optional[str] = None
        self.goal_xy: Optional[Tuple[float, float]] = None
        self.active = False
        self.aborted = False
        self.handle = None   # our goal home
        self.returns = 0
        self.client = actionlib.ActionClient("move_base", MoveBaseAction)
        self.returned_pub = rospy.Publisher("coexplore/returned", Bool, queue_size=1, latch=True)
        self.subs = [
            rospy.Subscriber("move_base/goal", MoveBaseActionGoal, self.on_goal, queue_size=10),
            rospy.Subscriber("move_base/result", MoveBaseActionResult, self.on_result,
                             queue_size=10),
            rospy.Subscriber("coexplore/comm_status", String, self.on_status, queue_size=10)]
        rospy.loginfo("return_node: %s returns to the base station at (%.2f, %.2f) when idle "
                      "out of its contact", robot, *self.home)

    def on_goal(self, msg: MoveBaseActionGoal) -> None:
        position = msg.goal.target_pose.pose.position
        with self.lock:
            self.goal_id = msg.goal_id.id
            self.goal_xy = (float(position.x), float(position.y))
            self.active, self.aborted = True, False

    def on_result(self, msg: MoveBaseActionResult) -> None:
        with self.lock:
            if msg.status.goal_id.id != self.goal_id:
                return   # a goal replaced since
            self.active = False
            self.aborted = msg.status.status == GoalStatus.ABORTED

    def heading_home(self) -> bool:
        return self.goal_xy is not None and math.hypot(
            self.goal_xy[0] - self.home[0], self.goal_xy[1] - self.home[1]) <= HOME_TOLERANCE

    def on_status(self, msg: String) -> None:
        """An exchange of the relay: the rule's tick."""
        try:
            status = json.loads(msg.data)
            contact = self.robot in status["base_contact"]
            dead = self.robot in status["dead"]
            base_alive = bool(status.get("base_alive", True))
            now = float(status["t"])
        except (ValueError, KeyError, TypeError) as exc:
            rospy.logwarn_throttle_identical(
                10.0, f"return_node: dropping malformed coexplore/comm_status: {exc}")
            return
        with self.lock:
            if dead or not base_alive:
                self.rule.returning = False
                back = True   # nothing to come back to, or nobody to come back
                action = None
            else:
                action = self.rule.tick(now, contact, self.heading_home(), self.active,
                                        self.aborted)
                back = self.rule.back(contact)
            if action == CANCEL and self.handle is not None:
                self.handle.cancel()
                self.handle = None
            elif action == HOME:
                goal = move_base_goal(self.frame, rospy.Time.from_sec(now), *self.home)
                self.handle = self.client.send_goal(goal)
                self.goal_xy, self.active, self.aborted = self.home, True, False
                self.returns += 1
                rospy.loginfo(f"return_node: {self.robot} out of the base station's contact "
                              f"and idle at t = {now:.1f} s: back to report")
        self.returned_pub.publish(Bool(data=back))


def main() -> int:
    """Entry point of ``rosrun coexplore return_node``."""
    return run_node("return_node", ReturnNode)
