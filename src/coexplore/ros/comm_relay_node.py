"""comm_relay_node: the radio between the robot namespaces of a simulated team (issue 24).

Thin: every ``planning_period`` of sim time it hands the robots' true positions (their
``robot_i/base_pose_ground_truth``) and their latest reports to :class:`coexplore.sim.relay.Radio`
(the engine's communication model and exchange rule decide who hears whom and what reaches whom)
and publishes what was delivered into each receiver's inbox:
``<receiver>/<~inbox>/robot_j/map`` (the robot's map as it was when the report was made) and
``<receiver>/<~inbox>/robot_j/coexplore/team_report``, for the receivers ``robot_i`` and the base
station (``~base_namespace``). A report of robot j is its map (``robot_j/map``) with, under
``coordination: decentralised``, its allocator's ``robot_j/coexplore/team_report`` (pose, goal,
blacklist, done; forwarded unchanged, so its stamp tells its allocator's age) and, under
``centralised``, a report the radio makes of the robot's true pose (the base station's planner
learns who is in contact). A robot whose ground truth stopped (killed, a scheduled failure) is
no node of the graph. ``coexplore/comm_status`` tells the groups and contacts of each exchange.

Lockstep (sim_node's ``~lockstep``; decentralised at ``comm_range: inf``): an exchange is
synchronous with the simulator's tick instead of a timer: it runs as soon as every live robot's
map of the tick's stamp (and its ground truth of that instant) is in, at that stamp, so each
robot's knowledge merge of the tick holds every map of the tick, as the engine's exchange does.
The allocators' tick reports (``robot_j/coexplore/tick_report``, made at the tick before
planning) are then passed on at once to the robots that hear robot j at that exchange
(``robot_i/<~inbox>/robot_j/coexplore/tick_report``).

On real robots there is no relay: the network decides, and a bridge (multimaster_fkie,
nimbro_network) carries the same topics (docs/communication.md, *Over ROS*).
"""
from __future__ import annotations

import json
import math
import threading
from typing import Dict, List, Optional, Tuple

import rospy
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from coexplore.allocation.teammates import TeamReport as Report
from coexplore.msg import TeamReport
from coexplore.ros.conversions import numpy_grid_class, team_report_message
from coexplore.ros.node import read_bool, read_number, run_node, steady_timer
from coexplore.ros.run_setup import episode_from_params
from coexplore.sim.frame import GridFrame
from coexplore.sim.knowledge import MAP_HEADER_BYTES, REPORT_BYTES
from coexplore.sim.relay import Radio, ground_truth_caster

__all__ = ["CommRelayNode", "main"]


def _namespace(name: str, default: str) -> str:
    value = rospy.get_param("~" + name, default)
    if not isinstance(value, str) or not value.strip("/") or any(c.isspace() for c in value):
        raise ValueError(f"~{name} must be a namespace name, got {value!r}")
    return value.strip("/")


class CommRelayNode:
    """See the module docstring; the ROS API is in docs/ros_api.md."""

    def __init__(self) -> None:
        sim_ns = str(rospy.get_param("~sim_node", "sim_node"))
        self.episode = episode_from_params(sim_ns)
        p = self.params = self.episode.params
        self.decentralised = p.coordination == "decentralised"
        self.base_ns = _namespace("base_namespace", "base_station")
        self.inbox = _namespace("inbox", "team")
        #: sim s behind the team's newest ground truth after which a robot counts as dead
        self.alive_timeout = read_number("~alive_timeout", 1.0, positive=True)
        world = self.episode.world
        self.frame = GridFrame(world.resolution, world.origin)
        self.global_frame = str(rospy.get_param(f"{sim_ns}/global_frame", "map")).lstrip("/") \
            or "map"
        caster = ground_truth_caster(world, p) if p.comm_model == "line_of_sight" else None
        n = self.episode.n_robots
        self.radio = Radio(n, p, self.episode.base_xy, caster)
        self.names = [f"robot_{i}" for i in range(n)]
        self.lock = threading.Lock()
        self.truth: List[Optional[Tuple[float, float, float]]] = [None] * n   # stamp, x, y
        self.truth_ns = [-1] * n
        self.maps: List[Optional[object]] = [None] * n
        self.reports: List[Optional[TeamReport]] = [None] * n
        self.receivers = self.names + [self.base_ns]
        grid_class = numpy_grid_class()
        #: (receiver, robot) -> publishers of the inbox, and the last map object sent there
        self.map_pubs: Dict[Tuple[int, int], rospy.Publisher] = {}
        self.report_pubs: Dict[Tuple[int, int], rospy.Publisher] = {}
        self.sent_maps: Dict[Tuple[int, int], object] = {}
        #: what was delivered, counted as the engine counts it (knowledge.TeamKnowledge)
        self.bytes_exchanged = 0
        for r, receiver in enumerate(self.receivers):
            for j, name in enumerate(self.names):
                if r == j:
                    continue
                prefix = f"{receiver}/{self.inbox}/{name}"
                self.map_pubs[r, j] = rospy.Publisher(f"{prefix}/map", grid_class,
                                                      queue_size=2, latch=True)
                self.report_pubs[r, j] = rospy.Publisher(f"{prefix}/coexplore/team_report",
                                                         TeamReport, queue_size=5, latch=True)
        self.status_pub = rospy.Publisher("coexplore/comm_status", String, queue_size=20,
                                          latch=True)
        self.lockstep = read_bool(f"{sim_ns}/lockstep", False)   # as sim_node reads it
        #: lockstep: the last exchange's stamp (ns), the tick reports waiting for their exchange
        self.exchanged_ns: Optional[int] = None
        self.tick_ns = int(round(p.planning_period * 1e9))
        self.exchange_lock = threading.Lock()
        self.tick_reports: Dict[int, List[TeamReport]] = {}
        self.tick_pubs: Dict[Tuple[int, int], rospy.Publisher] = {}
        if self.lockstep and self.decentralised:
            for i, receiver in enumerate(self.names):
                for j, name in enumerate(self.names):
                    if i != j:
                        self.tick_pubs[i, j] = rospy.Publisher(
                            f"{receiver}/{self.inbox}/{name}/coexplore/tick_report", TeamReport,
                            queue_size=5, latch=True)
        self.subs = []
        for j, name in enumerate(self.names):
            self.subs += [
                rospy.Subscriber(f"{name}/base_pose_ground_truth", Odometry,
                                 lambda msg, j=j: self.on_truth(j, msg), queue_size=1),
                rospy.Subscriber(f"{name}/map", grid_class,
                                 lambda msg, j=j: self.on_map(j, msg), queue_size=1)]
            if self.decentralised:
                self.subs.append(rospy.Subscriber(f"{name}/coexplore/team_report", TeamReport,
                                                  lambda msg, j=j: self.on_report(j, msg),
                                                  queue_size=5))
            if self.tick_pubs:
                self.subs.append(rospy.Subscriber(f"{name}/coexplore/tick_report", TeamReport,
                                                  lambda msg, j=j: self.on_tick_report(j, msg),
                                                  queue_size=5))
        self.timer = None if self.lockstep else \
            steady_timer(rospy.Duration(p.planning_period), self.on_tick,
                         "comm_relay_node: exchange")
        rospy.loginfo("comm_relay_node: %d robots, comm_range %g m, %s, relay %s, %s, base "
                      "station at (%.2f, %.2f)", n, p.comm_range, p.comm_model,
                      "on" if p.comm_relay else "off", p.coordination,
                      *self.frame.to_map(*self.episode.base_xy))

    # ---- inputs ------------------------------------------------------------------------------

    def on_truth(self, j: int, msg: Odometry) -> None:
        x, y = msg.pose.pose.position.x, msg.pose.pose.position.y
        if not (math.isfinite(x) and math.isfinite(y)):
            rospy.logwarn_throttle(10.0, f"comm_relay_node: {self.names[j]}/base_pose_ground_truth"
                                   f" dropped: position ({x}, {y}) is not finite")
            return
        with self.lock:
            self.truth[j] = (msg.header.stamp.to_sec(), x, y)
            self.truth_ns[j] = msg.header.stamp.to_nsec()
            stamps = [m.header.stamp.to_nsec() for m in self.maps if m is not None]
        if self.lockstep and stamps:   # the last ground truth of a tick may come after its maps
            self.exchange_when_complete(max(stamps))

    def on_map(self, j: int, msg) -> None:
        with self.lock:
            self.maps[j] = msg
        if self.lockstep:
            self.exchange_when_complete(msg.header.stamp.to_nsec())

    def exchange_when_complete(self, stamp_ns: int) -> None:
        """Lockstep: the exchange of the tick ``stamp_ns`` once every robot that is alive has
        sent its map and ground truth of that instant (a robot whose ground truth stopped more
        than ``~alive_timeout`` before is dead and not waited for)."""
        if stamp_ns % self.tick_ns:
            return   # a map between ticks (sim_node's ~map_update_interval): no exchange
        with self.exchange_lock:
            if self.exchanged_ns is not None and stamp_ns <= self.exchanged_ns:
                return
            with self.lock:
                for j in range(len(self.names)):
                    truth, grid = self.truth[j], self.maps[j]
                    if truth is not None and stamp_ns * 1e-9 - truth[0] > self.alive_timeout:
                        continue   # dead
                    if truth is None or grid is None or grid.header.stamp.to_nsec() != stamp_ns \
                            or self.truth_ns[j] < stamp_ns:
                        return   # not all in yet
            self.exchange(rospy.Time(0, stamp_ns).to_sec(), stamp_ns)
            self.exchanged_ns = stamp_ns
            for msg in self.tick_reports.pop(stamp_ns, []):
                self.forward_tick_report(msg)
            for old in [s for s in self.tick_reports if s < stamp_ns]:
                del self.tick_reports[old]

    def on_tick_report(self, j: int, msg: TeamReport) -> None:
        """Lockstep: robot j's allocator's tick report, passed on at once to the robots that
        hear j at the exchange of its stamp (kept until that exchange has run)."""
        if msg.robot != self.names[j]:
            rospy.logwarn_throttle_identical(
                10.0, f"comm_relay_node: {self.names[j]}/coexplore/tick_report dropped: it "
                f"reports robot {msg.robot!r}")
            return
        stamp_ns = msg.header.stamp.to_nsec()
        with self.exchange_lock:
            if self.exchanged_ns is not None and stamp_ns == self.exchanged_ns:
                self.forward_tick_report(msg)
            elif self.exchanged_ns is None or stamp_ns > self.exchanged_ns:
                self.tick_reports.setdefault(stamp_ns, []).append(msg)

    def forward_tick_report(self, msg: TeamReport) -> None:
        j = self.names.index(msg.robot)
        for node in self.radio.hearers.get(j, []):
            if node != j and (node, j) in self.tick_pubs:
                self.tick_pubs[node, j].publish(msg)

    def on_report(self, j: int, msg: TeamReport) -> None:
        if msg.robot != self.names[j]:
            rospy.logwarn_throttle_identical(
                10.0, f"comm_relay_node: {self.names[j]}/coexplore/team_report dropped: it "
                f"reports robot {msg.robot!r}")
            return
        with self.lock:
            self.reports[j] = msg

    # ---- the exchange ------------------------------------------------------------------------

    def positions(self) -> List[Optional[Tuple[float, float]]]:
        """Grid-frame positions of the live robots (None: dead or never seen)."""
        stamps = [t[0] for t in self.truth if t is not None]
        newest = max(stamps, default=0.0)
        out: List[Optional[Tuple[float, float]]] = []
        for t in self.truth:
            alive = t is not None and newest - t[0] <= self.alive_timeout
            out.append(self.frame.to_grid(t[1], t[2]) if alive else None)
        return out

    def payload(self, j: int, now: float):
        """Robot j's report for this exchange: (its map message, its team report message)."""
        if self.maps[j] is None:
            return None
        if self.decentralised:
            report = self.reports[j]
        else:   # the radio announces the robot: its pose, now (the base planner's contact)
            _, x, y = self.truth[j]
            report = team_report_message(Report(self.names[j], now, (x, y)), self.global_frame)
        return self.maps[j], report

    def on_tick(self, _event) -> None:
        self.exchange(rospy.get_time())

    def exchange(self, now: float, stamp_ns: Optional[int] = None) -> None:
        """One exchange at sim time ``now`` (lockstep: the tick's ``stamp_ns`` too)."""
        with self.lock:
            positions = self.positions()
            payloads = [self.payload(j, now) if positions[j] is not None else None
                        for j in range(len(self.names))]
        delivered = self.radio.exchange(now, positions, payloads)
        for node, robot, held in delivered:
            grid = held.payload[0]
            self.bytes_exchanged += REPORT_BYTES
            if self.sent_maps.get((node, robot)) is not grid:
                self.bytes_exchanged += int(grid.info.width) * int(grid.info.height) + \
                    MAP_HEADER_BYTES
        # the exchange's status first: who heard whom when what follows was delivered
        radio = self.radio
        status = {
            "t": now, "groups": [[self.names[i] for i in g] for g in radio.groups],
            "base_contact": [self.names[i] for i in range(len(self.names)) if radio.contact[i]],
            "linked_fraction": radio.linked_fraction,
            "dead": [self.names[i] for i, xy in enumerate(positions) if xy is None],
            "base_alive": bool(radio.base_alive),
            "bytes_exchanged": self.bytes_exchanged}
        if stamp_ns is not None:
            status["stamp_ns"] = stamp_ns
        self.status_pub.publish(String(data=json.dumps(status)))
        for node, robot, held in delivered:
            grid, report = held.payload
            key = (node, robot)
            if self.sent_maps.get(key) is not grid:
                self.map_pubs[key].publish(grid)
                self.sent_maps[key] = grid
            if report is not None:
                self.report_pubs[key].publish(report)


def main() -> int:
    """Entry point of ``rosrun coexplore comm_relay_node``."""
    return run_node("comm_relay_node", CommRelayNode)
