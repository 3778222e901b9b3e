"""sim_node's SLAM-like mode (``~slam_like``): the real stack's timing and faults, without it.

The simulator's ROS side normally stands in for an ideal SLAM and move_base: every robot's map
every ``~map_update_interval``, teammates filtered out of the maps, move_base servers up from the
first instant. On the real stack (issue 21) none of that holds, and the graph failed in ways no
rostest saw. With ``~slam_like: true`` sim_node behaves as that stack does:

- **maps only after motion** (slam_toolbox's ``minimum_travel_distance`` / ``_heading``, gmapping's
  ``linearUpdate`` / ``angularUpdate``): a robot's map is published once at the start and then
  only when the robot moved ``~slam_min_travel`` or turned ``~slam_min_heading`` since its last
  published map. A team that stands still sends no maps.
- **teammates mapped**: ``filter_teammates`` is set false, so a robot's lidar maps its
  teammates as obstacles, as SLAM does.
- **move_base comes up late**: the ``move_base`` action servers start ``~move_base_start_delay``
  sim seconds after the first step (move_base waits for SLAM's map and tf).
- **a robot stuck in recovery** (``~stuck_robots``): its move_base accepts every goal, the robot
  does not move, and the goal is ABORTED ``~stuck_abort_after`` sim seconds later, for ever (as
  move_base after its recovery behaviours failed).

Goals preempted by newer ones come back PREEMPTED, and unreachable ones ABORTED, as in every mode
(sim_node's move_base stand-in). The classes here hold the rules without ROS I/O (tested in
``test/python/test_slam_like.py``); sim_node calls them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

__all__ = ["SlamLikeParams", "MapGate", "StuckRecovery", "read_slam_like_params"]


@dataclass(frozen=True)
class SlamLikeParams:
    """The mode's parameters (defaults: config/sim.yaml)."""

    min_travel: float = 0.5           #: m moved since the last published map: the next is due
    min_heading: float = 0.5          #: rad turned since the last published map: the next is due
    move_base_start_delay: float = 0.0  #: sim s before the move_base servers start
    stuck_robots: Tuple[str, ...] = ()  #: robots whose move_base is stuck in recovery
    stuck_abort_after: float = 5.0    #: sim s a stuck robot's goal stays ACTIVE before ABORTED


def read_slam_like_params() -> Optional[SlamLikeParams]:
    """The mode's ``~params``; ``None`` when ``~slam_like`` is false. With the mode on, sets
    ``~filter_teammates`` false (SLAM maps teammates) on the parameter server, so that sim_node's
    simulator and the recorder's summary agree. ``ValueError`` names a bad parameter."""
    import rospy

    from coexplore.ros.node import read_bool, read_number

    if not read_bool("~slam_like", False):
        return None
    if rospy.get_param("~filter_teammates", True) is not False:
        rospy.loginfo("sim_node: ~slam_like maps teammates: ~filter_teammates set false")
        rospy.set_param("~filter_teammates", False)
    stuck = rospy.get_param("~stuck_robots", [])
    if isinstance(stuck, str):
        stuck = stuck.replace(",", " ").split()
    if not isinstance(stuck, (list, tuple)) or not all(isinstance(s, str) and s for s in stuck):
        raise ValueError(f"~stuck_robots must be a list of robot names, got {stuck!r}")
    return SlamLikeParams(
        min_travel=read_number("~slam_min_travel", 0.5, minimum=0.0),
        min_heading=read_number("~slam_min_heading", 0.5, minimum=0.0),
        move_base_start_delay=read_number("~move_base_start_delay", 0.0, minimum=0.0),
        stuck_robots=tuple(stuck),
        stuck_abort_after=read_number("~stuck_abort_after", 5.0, minimum=0.0))


class MapGate:
    """When a robot's map is due under SLAM's update rule: its first map, then only after it
    moved ``min_travel`` (m) or turned ``min_heading`` (rad) since its last published one."""

    def __init__(self, n_robots: int, min_travel: float, min_heading: float) -> None:
        self.min_travel = float(min_travel)
        self.min_heading = float(min_heading)
        self._last: List[Optional[Tuple[float, float, float]]] = [None] * n_robots

    def due(self, index: int, pose: Sequence[float]) -> bool:
        """Whether robot ``index`` at ``pose`` (x, y, yaw) publishes a map now."""
        last = self._last[index]
        if last is None:
            return True
        x, y, yaw = (float(v) for v in pose)
        turned = abs(math.remainder(yaw - last[2], 2.0 * math.pi))
        return math.hypot(x - last[0], y - last[1]) >= self.min_travel or \
            turned >= self.min_heading

    def published(self, index: int, pose: Sequence[float]) -> None:
        """Robot ``index``'s map went out with the robot at ``pose``."""
        x, y, yaw = (float(v) for v in pose)
        self._last[index] = (x, y, yaw)


class StuckRecovery:
    """Goals of robots stuck in move_base recovery: accepted, never driven, ABORTED
    ``abort_after`` s (sim) after they came."""

    def __init__(self, robots: Sequence[str], abort_after: float) -> None:
        self.robots = frozenset(robots)
        self.abort_after = float(abort_after)
        self._goals: Dict[str, Tuple[object, float]] = {}   # robot -> (goal handle, abort time)

    def holds(self, robot: str) -> bool:
        """Whether ``robot`` is stuck."""
        return robot in self.robots

    def accept(self, robot: str, handle: object, now: float) -> None:
        """A goal of stuck ``robot`` came at sim time ``now`` (it replaces the previous one)."""
        self._goals[robot] = (handle, now + self.abort_after)

    def due(self, now: float) -> List[Tuple[str, object]]:
        """The (robot, goal handle) whose abort is due at sim time ``now``; forgotten."""
        out = [(r, h) for r, (h, at) in self._goals.items() if now >= at - 1e-9]
        for robot, _ in out:
            del self._goals[robot]
        return out
