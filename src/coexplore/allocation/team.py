"""The team planner: every decision of a planning tick, for the engine and the ROS node alike.

:class:`TeamPlanner` owns the rules that turn "frontiers with distances" and "what the robots
are doing" into goals; a driver (``coexplore.sim.allocator.TeamAllocator`` in the in-process
engine, ``coexplore.ros.allocator_node.AllocatorNode`` on ROS) only moves data in and out
through a :class:`TeamPort`. One :meth:`TeamPlanner.tick`:

1. **goal outcomes** since the last tick (:meth:`TeamPort.goal_events`): a FAILED goal (move_base
   ABORTED or REJECTED) is blacklisted and forgotten; a CANCELLED one (preempted, recalled,
   lost) is forgotten; a SUCCEEDED one stays the robot's current goal. Events of goals that were
   since replaced or cancelled are ignored (each goal has an id).
2. **who takes part**: a robot is live when the frontier data placed it and its pose is no
   older than ``robot_timeout`` (<= 0: age not checked); robots leaving or (re)joining are
   reported. A robot that is not live keeps its goal (it may come back) but gets no new one.
3. **progress**: a live robot with a goal that got no ``min_improvement`` (0.05 m) closer to it
   for ``progress_timeout`` seconds (:class:`ProgressMonitor` on :func:`progress_distance`: the
   path distance of the goal's frontier, else the straight line) has the goal blacklisted and
   cancelled. With ``progress_across_goals`` the watch survives reassignments: its clock only
   restarts when the robot gets closer to a goal than it ever was in the streak, reaches a goal,
   stalls or leaves, so a robot sent back and forth between goals is caught too (v1: every new
   goal restarted the watch).
4. **open frontiers**: those that are not seen (``look_limit`` > 0, issue 21: a visit's look,
   the reached goal and the point it faced, is judged on the first frontier data ``look_settle``
   s younger than the arrival (:attr:`FrontierSet.stamp`); the push of a reached viewpoint
   (step 7) is the same visit and renews its look. When a frontier whose goal and target lie
   within ``blacklist_radius`` of the visit's is still there, the look failed; a place with
   ``look_limit`` failed looks is seen: every frontier matching it is, unless it grew,
   :class:`coexplore.allocation.looks.LookMemory`) and whose goal lies farther than
   ``blacklist_radius`` from every live blacklist entry (entries expire after
   ``blacklist_timeout``, <= 0: never). The
   ``drop_after``-th blacklisting of the same place (within ``blacklist_radius`` of where it was
   first blacklisted) drops it for good: its entry never expires (0: never dropped, v1).
   Whose failure it is (``failures_per_robot``, issue 21): a failure blacklists the place for
   the robot that failed only; the place is blacklisted (and dropped) for the whole team once
   ``TEAM_FAILURE_ROBOTS`` (2) distinct robots failed it (every live robot, in a smaller team),
   and a robot's own ``drop_after`` failures of a place drop it for that robot only. A robot
   that failed ``drop_after`` goals in a row, reaching none, while another live robot does not,
   is the problem (stuck in recovery, say): its further failures count against it only, not
   towards any place of the team's, until it reaches a goal (when every robot fails, it is the
   frontiers: their failures count). So one stuck robot never ends the run while another can
   go on. Off (v1 and before issue 21): every failure is the team's.
5. **done / resume**: no frontier open to a live robot means exploration is done (once
   frontiers were seen at all, when ``require_frontiers_seen``): every goal is cancelled and
   forgotten. Frontiers that are all seen complete it (nothing more to see from where robots
   looked). With ``drop_after`` > 0 blacklisted frontiers only end it once they are dropped for
   good for every live robot (until then the robots wait for the entries to expire and
   retry). Open frontiers after that resume the exploration. Fail-safe: with ``gain_timeout``
   > 0 and the known area of the map given (:attr:`FrontierSet.known_area`), no gain of
   ``MIN_GAIN_M2`` over the largest known area so far for ``gain_timeout`` seconds ends it too
   (``gave_up``), until the area grows again. :attr:`Decision.outcome` and
   :attr:`Decision.reason` say how it ended.
6. **assignment**: the strategy assigns the live robots to the open frontiers (distances in
   metres, one ``numpy.random.default_rng(seed)`` for the planner's life). Hysteresis: a robot
   pursuing a goal pays ``switch_cost`` metres more for every frontier but its goal's, so it
   only switches to one that is clearly better (0: no hysteresis, v1). Claims (issue 24,
   ``claim_timeout`` > 0): the goal of a robot that is not live (out of contact: the driver
   tells its last heard goal, :attr:`RobotObservation.goal_xy`, else the planner's own record)
   counts as claimed while its pose is at most ``claim_timeout`` s old; frontiers within
   ``goal_change_tolerance`` of a claimed goal are assigned to nobody (they still count as open:
   the team is not done while a teammate explores them).
7. **goals**: a robot gets its frontier's goal only when it lies farther than
   ``goal_change_tolerance`` from the goal it already has, facing the frontier from the robot
   (yaw from the pose the distances were computed from; 0 when unknown). A robot assigned no
   frontier keeps its goal.

Timer-driven drivers tick on every period, on new frontier data or on the last (issue 21: on
the real stack frontier data can stop coming while goals are still to be sent).
"""
from __future__ import annotations

import copy
import enum
import math
from dataclasses import dataclass, field
from typing import Dict, Hashable, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from coexplore.allocation.assignment import NO_FRONTIER
from coexplore.allocation.blacklist import Blacklist
from coexplore.allocation.looks import Look, LookMemory
from coexplore.allocation.progress import ProgressMonitor, progress_distance
from coexplore.allocation.strategy import Strategy

try:  # Protocol is in typing from Python 3.8 on
    from typing import Protocol
except ImportError:  # pragma: no cover
    Protocol = object  # type: ignore[assignment,misc]

__all__ = ["TeamPlanner", "TeamPort", "PlannerRules", "RobotObservation", "GoalEvent",
           "GoalOutcome", "FrontierSet", "Decision", "SHARED_RULES", "MIN_GAIN_M2",
           "TEAM_FAILURE_ROBOTS"]

Robot = Hashable
#: Newly known area (m²) that counts as a coverage gain for ``gain_timeout`` (a 0.05 m map: 400
#: cells), so sensor noise at the edge of the known area does not keep a stuck team going.
MIN_GAIN_M2 = 1.0
#: Step 4 with ``failures_per_robot``: distinct robots whose failures of a place make it the team's.
TEAM_FAILURE_ROBOTS = 2
#: Step 7's push (``arrival_tolerance``): the robot is sent this far (m) short of the point it
#: stopped short of, and not pushed again once it is within twice this of it.
ARRIVAL_MARGIN_M = 0.01


class GoalOutcome(str, enum.Enum):
    """How a goal ended, as the planner cares: the driver maps its own states onto these."""

    SUCCEEDED = "SUCCEEDED"   #: reached: the goal stays the robot's current goal
    FAILED = "FAILED"         #: aborted or rejected: blacklisted
    CANCELLED = "CANCELLED"   #: preempted, recalled or lost: forgotten


@dataclass(frozen=True)
class GoalEvent:
    """A goal reached a terminal state. ``goal_id`` is the id :meth:`TeamPort.send_goal` got;
    ``status`` the driver's own name of the state (ABORTED, REJECTED, ...) for messages."""

    robot: Robot
    goal_id: int
    outcome: GoalOutcome
    status: str = ""


@dataclass(frozen=True)
class RobotObservation:
    """What the driver knows of one robot at a tick.

    ``plan_xy``: the position the frontier distances were computed from (the strategy's
    ``robot_xy`` and the goal's yaw use it); ``live_xy``: the current position (progress is
    watched on it; ``None``: use ``plan_xy``); ``stamp``: when the pose was last heard of
    (``None``: never); ``placed``: whether the frontier data has this robot (a row of finite
    distances computed from a known pose). ``goal_xy``: the goal the robot itself last said it
    pursues (a teammate out of contact: as last heard; ``None``: not told, the planner's own
    record stands), for step 6's claims. ``remote``: the robot's goals are another planner's
    (decentralised over ROS: its own robot's allocator sends them and watches its progress;
    its stalls reach this planner as blacklist entries), so step 3 does not watch it here.
    """

    plan_xy: Optional[np.ndarray]
    live_xy: Optional[np.ndarray]
    stamp: Optional[float]
    placed: bool
    goal_xy: Optional[np.ndarray] = None
    remote: bool = False


class TeamPort(Protocol):
    """What a driver implements for the planner: poses and freshness, goal events, goals."""

    def observe(self, robot: Robot) -> RobotObservation:
        """The robot's pose(s) and their freshness now."""

    def goal_events(self) -> Iterable[GoalEvent]:
        """The terminal goal states since the last call (each reported once)."""

    def send_goal(self, robot: Robot, goal_id: int, x: float, y: float, yaw: float) -> bool:
        """Send a navigation goal; ``False`` when it could not be sent (then nothing changes)."""

    def cancel_goal(self, robot: Robot) -> None:
        """Cancel the robot's current goal (its outcome is not wanted any more)."""

    def report(self, level: str, message: str) -> None:
        """A planner decision worth a log line; ``level`` is ``info`` or ``warn``."""


@dataclass(frozen=True)
class PlannerRules:
    """The planner's parameters (defaults: config/allocator.yaml and SimParams)."""

    goal_change_tolerance: float = 0.5  #: m: a goal is re-sent only if it moved farther
    progress_timeout: float = 30.0      #: s without 0.05 m closer: blacklisted (<= 0: off)
    blacklist_radius: float = 0.5       #: m: frontiers this near a blacklisted goal are skipped
    blacklist_timeout: float = 60.0     #: s until a blacklist entry expires (<= 0: never)
    robot_timeout: float = 5.0          #: s: older poses leave the robot out (<= 0: off)
    switch_cost: float = 2.0            #: m added to every frontier but a robot's goal (0: off)
    progress_across_goals: bool = True  #: the progress watch survives reassignments (v1: False)
    drop_after: int = 3                 #: blacklistings of a place that drop it for good (0: never)
    gain_timeout: float = 300.0         #: s without coverage gain: give up (<= 0: off)
    #: Step 4: a failure counts against the robot that failed; a place is the team's only once
    #: distinct robots failed it; a robot failing drop_after goals in a row is the problem
    #: (False: every failure is the team's, v1 and before issue 21).
    failures_per_robot: bool = True
    #: m: the navigation's goal tolerance (move_base's xy_goal_tolerance). A robot that reached
    #: its goal but is assigned the same frontier again is sent on to the goal's point (step 7);
    #: 0: off (v1, and the engine without footprint_reachability).
    arrival_tolerance: float = 0.0
    #: s: step 6's claims, how long the goal of a robot that is not live stays claimed after its
    #: pose was last heard (0: no claims, as before issue 24).
    claim_timeout: float = 0.0
    #: Declare done on "no open frontier" only after some tick had frontiers (a ROS allocator
    #: may get frontier data before any map exists); the engine's first tick already sees the
    #: start scans, so it ends on no frontier at all.
    require_frontiers_seen: bool = True
    #: Step 4's looks: failed looks from a place (a reached goal whose frontier is still there
    #: ``look_settle`` s later) after which its frontiers are seen (0: off, the engine's default
    #: and the planner before issue 21's maze fix).
    look_limit: int = 0
    #: s after reaching a goal at which its look is judged (the map's lag behind the scans).
    look_settle: float = 0.0

    @classmethod
    def from_mapping(cls, values: Mapping[str, object], **more: object) -> "PlannerRules":
        """The rules among ``values`` (e.g. ``SimParams.as_dict()``); other keys are ignored."""
        names = {f for f in cls.__dataclass_fields__}
        picked = {k: v for k, v in values.items() if k in names}
        picked.update(more)
        return cls(**picked)  # type: ignore[arg-type]


#: The rules that are also engine parameters (SimParams) and allocator_node ``~params`` of the
#: same name and default (config/allocator.yaml), recorded in every run summary.
SHARED_RULES = ("goal_change_tolerance", "progress_timeout", "blacklist_radius",
                "blacklist_timeout", "switch_cost", "progress_across_goals", "drop_after",
                "gain_timeout", "failures_per_robot")


@dataclass
class FrontierSet:
    """One tick's frontier data: ``goals`` (M, 2) m, ``sizes`` (M,) cells, ``distances`` (K, M)
    m (``inf`` unreachable) with ``rows[robot]`` the row of a robot (robots without a row reach
    nothing); ``known_area``: the known (free or occupied) area of the team map in m², for the
    ``gain_timeout`` fail-safe (``None``: not known, the fail-safe does not run)."""

    goals: np.ndarray
    sizes: np.ndarray
    distances: np.ndarray
    rows: Mapping[Robot, int]
    known_area: Optional[float] = None
    #: (M, 2) m: the point each goal looks at (a viewpoint's frontier cell); ``None``: the goals
    #: themselves (v1: the goal is the frontier cell).
    targets: Optional[np.ndarray] = None
    #: s: when the data were made (the map they come from), on the tick's clock; ``None``: now.
    stamp: Optional[float] = None

    @property
    def n_frontiers(self) -> int:
        return int(self.goals.shape[0])

    def row(self, robot: Robot) -> np.ndarray:
        """The robot's distances to every frontier (all ``inf`` without a row)."""
        k = self.rows.get(robot)
        return self.distances[k] if k is not None else np.full(self.n_frontiers, np.inf)


@dataclass
class Decision:
    """A tick's result: ``frontier_indices[k]`` the frontier of ``robots[k]`` (-1: none),
    ``observations`` per robot, whether exploration is ``done`` after it and whether that
    changed in this tick (``done_changed``); when done, ``outcome`` (``completed``: no frontier
    left; ``gave_up``: frontiers left but all blacklisted or dropped, or no coverage gain) and a
    one-line ``reason``."""

    robots: Tuple[Robot, ...]
    frontier_indices: np.ndarray
    observations: Dict[Robot, RobotObservation]
    done: bool
    done_changed: bool = False
    outcome: Optional[str] = None
    reason: str = ""


@dataclass
class _Goal:
    xy: np.ndarray
    goal_id: int
    pending: bool = True   #: no terminal event yet
    target: Optional[np.ndarray] = None   #: the point it faces (a viewpoint's frontier cell)
    visit_xy: Optional[np.ndarray] = None   #: the frontier's goal (``xy`` before a push)
    revisit: bool = False   #: the push of a reached viewpoint: the same visit as the goal before


@dataclass
class _RobotState:
    live: bool = False
    goal: Optional[_Goal] = None
    next_id: int = 0
    failures_in_row: int = 0   #: failed goals since it last reached one (failures_per_robot)
    failing: bool = False      #: failed drop_after in a row: its failures are its own only
    look: Optional[Look] = None   #: the look of its last visit (step 4)


class TeamPlanner:
    """The allocation state across the ticks of one exploration (see the module docstring)."""

    def __init__(self, strategy: Strategy, port: TeamPort, rules: Optional[PlannerRules] = None,
                 seed: int = 0) -> None:
        self.strategy = strategy
        self.port = port
        self.rules = rules or PlannerRules()
        self.rng = np.random.default_rng(seed)
        self.blacklist = Blacklist(self.rules.blacklist_radius, self.rules.blacklist_timeout,
                                   self.rules.drop_after)
        self.progress = ProgressMonitor(self.rules.progress_timeout,
                                        match_radius=self.rules.goal_change_tolerance)
        self.looks = LookMemory(self.rules.look_limit, self.rules.look_settle,
                                self.rules.blacklist_radius)
        self.seen_frontiers = False
        self.done = False
        self.outcome: Optional[str] = None   #: how exploration ended (while done)
        self.reason = ""
        self._best_area: Optional[float] = None   # gain_timeout: largest known area so far
        self._gain_since = 0.0
        self._no_gain = False
        self.goals_sent = 0
        self.blacklisted = 0
        self._robots: Dict[Robot, _RobotState] = {}
        self._last_live: Tuple[Robot, ...] = ()

    # -- queries -----------------------------------------------------------------------------------
    def goal_of(self, robot: Robot) -> Optional[np.ndarray]:
        """The goal the robot pursues (or reached last), ``None`` if it has none."""
        state = self._robots.get(robot)
        return None if state is None or state.goal is None else state.goal.xy.copy()

    def pending_goal_id(self, robot: Robot) -> Optional[int]:
        """The id of the robot's goal whose outcome is still awaited, else ``None``."""
        state = self._robots.get(robot)
        if state is None or state.goal is None or not state.goal.pending:
            return None
        return state.goal.goal_id

    def is_failing(self, robot: Robot) -> bool:
        """Whether the robot failed ``drop_after`` goals in a row, reaching none since
        (``failures_per_robot``): its failures count against it only."""
        state = self._robots.get(robot)
        return bool(state and state.failing)

    def is_live(self, robot: Robot) -> bool:
        """Whether the robot took part in the last tick's assignment."""
        state = self._robots.get(robot)
        return bool(state and state.live)

    # -- the tick ----------------------------------------------------------------------------------
    def tick(self, robots: Sequence[Robot], frontiers: FrontierSet, now: float) -> Decision:
        """One planning tick on ``frontiers`` for ``robots`` at time ``now`` (s)."""
        robots = tuple(robots)
        self.handle_goal_events(now)
        observations = self._observe(robots)
        for robot in robots:
            self._set_live(robot, self._is_fresh(observations[robot], now))
        self._watch_progress(observations, frontiers, now)
        live = [r for r in robots if self._robots[r].live]
        self._last_live = tuple(live)

        if frontiers.n_frontiers:
            self.seen_frontiers = True
        seen = self._judge_looks(frontiers, now)
        # per live robot: the frontiers blacklisted for it (the team's, and its own failures)
        blocked = {r: self.blacklist.mask(frontiers.goals, now, for_robot=r) | seen for r in live}
        open_mask = ~np.logical_and.reduce(list(blocked.values())) if live else \
            ~(self.blacklist.mask(frontiers.goals, now) | seen)
        open_columns = np.flatnonzero(open_mask)
        indices = np.full(len(robots), NO_FRONTIER, dtype=np.int64)
        was_done = self.done

        def decision() -> Decision:
            return Decision(robots, indices, observations, self.done, self.done != was_done,
                            self.outcome, self.reason)

        if self._watch_gain(frontiers.known_area, now):
            return decision()
        if live and open_columns.size == 0:
            if self.seen_frontiers or not self.rules.require_frontiers_seen:
                self._done_without_open_frontiers(frontiers, now, seen)
            return decision()
        if self.done and open_columns.size:
            self.done, self.outcome, self.reason = False, None, ""
            self.port.report("info", "assignable frontiers again; exploration resumed")
        if not live:
            return decision()

        claimed = self._claimed(robots, observations, frontiers.goals[open_columns], now)
        D = np.array([np.where(blocked[r][open_columns] | claimed, np.inf,
                               frontiers.row(r)[open_columns])
                      for r in live], dtype=np.float64).reshape(len(live), open_columns.size)
        self._add_switch_cost(D, live, frontiers.goals[open_columns])
        robot_xy = np.array([observations[r].plan_xy if observations[r].plan_xy is not None
                             else (np.nan, np.nan) for r in live],
                            dtype=np.float64).reshape(-1, 2)
        goals = self.strategy.assign(D, frontiers.sizes[open_columns], self.rng,
                                     robot_xy=robot_xy if np.isfinite(robot_xy).all() else None,
                                     frontier_xy=frontiers.goals[open_columns])
        for robot, goal in zip(live, goals):
            if goal < 0:
                continue  # reaches no frontier now: keeps its goal (navigation aborts if hopeless)
            column = int(open_columns[goal])
            indices[robots.index(robot)] = column
            facing = None if frontiers.targets is None else frontiers.targets[column]
            self._send_if_moved(robot, frontiers.goals[column], observations[robot].plan_xy,
                                facing)
        return decision()

    # -- groups of teammates (issue 24: decentralised coordination) --------------------------------
    def assume_goal(self, robot: Robot, xy: Sequence[float], pending: bool = True) -> int:
        """Take ``robot``'s goal as its own planner reported it (a teammate's allocator, over
        ROS: the planner that sent the goal holds its record right, as :meth:`adopt` has it):
        its record becomes ``xy``, still pursued (``pending``) or reached; returns the record's
        goal id (a new one)."""
        state = self._robots.setdefault(robot, _RobotState())
        state.next_id += 1
        state.goal = _Goal(np.array(xy, dtype=float), state.next_id, bool(pending))
        return state.next_id


    def fork(self, port: TeamPort) -> "TeamPlanner":
        """An independent copy of this planner's whole state (rules, blacklist, goals, progress,
        the generator's state) driven through ``port``; the strategy is shared (it keeps no
        state across ticks)."""
        return copy.deepcopy(self, memo={id(self.port): port, id(self.strategy): self.strategy})

    def adopt(self, other: "TeamPlanner", robots: Iterable[Robot]) -> None:
        """Teammates meet: take in what ``other`` (the planner of teammates that were apart from
        this one's) knows. Its blacklist is merged into this one's, and the records of
        ``robots`` (their goals and goal ids, failure streaks, progress watches), of which
        ``other`` was the planner, replace this one's."""
        self.blacklist.merge(other.blacklist)
        self.looks.merge(other.looks)
        self.seen_frontiers = self.seen_frontiers or other.seen_frontiers
        for robot in robots:
            state = other._robots.get(robot)
            if state is not None:
                self._robots[robot] = copy.deepcopy(state)
            self.progress.adopt(other.progress, robot)

    def _claimed(self, robots: Tuple[Robot, ...], observations: Dict[Robot, RobotObservation],
                 goals: np.ndarray, now: float) -> np.ndarray:
        """Step 6's claims: (M,) bool over ``goals``, within ``goal_change_tolerance`` of the
        goal of a robot that is not live, heard at most ``claim_timeout`` s ago."""
        claimed = np.zeros(goals.shape[0], dtype=bool)
        timeout = self.rules.claim_timeout
        if timeout <= 0 or goals.shape[0] == 0:
            return claimed
        for robot in robots:
            obs, state = observations[robot], self._robots[robot]
            if state.live or obs.stamp is None or now - obs.stamp > timeout:
                continue
            goal = obs.goal_xy if obs.goal_xy is not None else \
                (state.goal.xy if state.goal is not None and state.goal.pending else None)
            if goal is not None:
                claimed |= np.hypot(goals[:, 0] - goal[0], goals[:, 1] - goal[1]) \
                    <= self.rules.goal_change_tolerance
        return claimed

    # -- the rules ---------------------------------------------------------------------------------
    def handle_goal_events(self, now: float) -> None:
        """Step 1: apply the goal outcomes the port reports."""
        for event in self.port.goal_events():
            state = self._robots.get(event.robot)
            goal = state.goal if state is not None else None
            if goal is None or goal.goal_id != event.goal_id or not goal.pending:
                continue  # a goal we replaced or cancelled, or a repeated report
            if event.outcome == GoalOutcome.SUCCEEDED:
                goal.pending = False   # stays the robot's current goal
                self._look_from(state, goal, now)
                self._reached_goal(event.robot)
                if self.rules.progress_across_goals:
                    self.progress.clear(event.robot)   # progress made: the streak ends
                continue
            if event.outcome == GoalOutcome.FAILED:
                self.port.report("warn", f"{event.robot}'s goal ({goal.xy[0]:.2f}, "
                                 f"{goal.xy[1]:.2f}) came back {event.status or 'FAILED'}; "
                                 f"blacklisted{self._for_whom(event.robot)}")
                self._blacklist(goal.xy, now, event.robot)
            # preempted or recalled by someone else, or lost: a goal again next tick; across
            # goals, the progress watch goes on (the robot got nowhere with this one)
            self._forget(event.robot, keep_progress=self.rules.progress_across_goals)

    def _observe(self, robots: Tuple[Robot, ...]) -> Dict[Robot, RobotObservation]:
        for robot in robots:
            self._robots.setdefault(robot, _RobotState())
        return {robot: self.port.observe(robot) for robot in robots}

    def _is_fresh(self, obs: RobotObservation, now: float) -> bool:
        timeout = self.rules.robot_timeout
        fresh = timeout <= 0 or (obs.stamp is not None and now - obs.stamp <= timeout)
        return bool(fresh and obs.placed)

    def _set_live(self, robot: Robot, live: bool) -> None:
        state = self._robots[robot]
        if live == state.live:
            return
        if live:
            self.port.report("info", f"{robot} (re)joined the assignment")
        else:
            self.port.report("warn", f"{robot} left out: no pose newer than "
                             f"{self.rules.robot_timeout:g} s or not in the frontier data")
        state.live = live

    def _watch_progress(self, observations: Dict[Robot, RobotObservation],
                        frontiers: FrontierSet, now: float) -> None:
        """Step 3: blacklist and cancel goals that live robots stopped getting closer to."""
        for robot, obs in observations.items():
            state = self._robots[robot]
            if obs.remote:
                self.progress.clear(robot)   # its own planner watches it
                continue
            xy = obs.live_xy if obs.live_xy is not None else obs.plan_xy
            if state.goal is None and xy is not None and self._is_fresh(obs, now) and \
                    self.rules.progress_across_goals:
                self.progress.restart_clock(robot, now)   # idle time is no stall
                continue
            if not self._is_fresh(obs, now) or state.goal is None or xy is None:
                self.progress.clear(robot)
                continue
            distance = progress_distance(xy, state.goal.xy, frontiers.goals, frontiers.row(robot),
                                         self.rules.goal_change_tolerance)
            if self.progress.watch(robot, state.goal.xy, distance, now):
                goal = state.goal.xy
                whose = "its goals, lastly " if self.rules.progress_across_goals else ""
                # where it stalled: at the goal's doorstep (a viewpoint the navigation cannot
                # quite reach) or far away (a blocked way) tell different stories
                self.port.report("warn", f"{robot} made no progress towards {whose}"
                                 f"({goal[0]:.2f}, {goal[1]:.2f}) for "
                                 f"{self.rules.progress_timeout:g} s, standing at "
                                 f"({xy[0]:.2f}, {xy[1]:.2f}), "
                                 f"{float(np.hypot(*(goal - xy))):.2f} m from it; blacklisted"
                                 f"{self._for_whom(robot)}")
                self._blacklist(goal, now, robot)
                self.port.cancel_goal(robot)
                self._forget(robot)
    
    def _look_from(self, state: _RobotState, goal: _Goal, now: float) -> None:
        """Step 4: the robot reached ``goal``; the push of a reached viewpoint renews its visit's
        look (already judged: it stands)."""
        if goal.revisit:
            self.looks.renew(state.look, now)
            return
        state.look = self.looks.reached(goal.xy if goal.visit_xy is None else goal.visit_xy,
                                        goal.target, now)

    def _send_if_moved(self, robot: Robot, goal_xy: np.ndarray,
                       robot_xy: Optional[np.ndarray], facing: Optional[np.ndarray] = None) -> None:
        """Step 7: send ``goal_xy`` unless the robot pursues a goal within the tolerance. A
        *viewpoint* goal (``facing``, the frontier cell it looks at, is not the goal itself)
        faces that cell and may be pushed (:meth:`_push`); any other goal faces the goal from
        the robot."""
        state = self._robots[robot]
        frontier_goal, revisit = np.array(goal_xy, dtype=float), False
        viewpoint = facing is not None and float(np.hypot(*(facing - goal_xy))) > 1e-6
        if viewpoint:
            yaw = math.atan2(facing[1] - goal_xy[1], facing[0] - goal_xy[0])
        else:
            yaw = 0.0 if robot_xy is None else math.atan2(goal_xy[1] - robot_xy[1],
                                                          goal_xy[0] - robot_xy[0])
        if state.goal is not None and \
                float(np.hypot(*(goal_xy - state.goal.xy))) <= self.rules.goal_change_tolerance:
            pushed = None if state.goal.pending or not viewpoint else self._push(goal_xy, robot_xy)
            if pushed is None:
                return
            goal_xy, revisit = pushed, True
        elif viewpoint and robot_xy is not None and self.rules.arrival_tolerance > 0 and \
                float(np.hypot(*(goal_xy - robot_xy))) <= self.rules.arrival_tolerance:
            pushed = self._push(goal_xy, robot_xy)   # else it would stop where it stands
            goal_xy = goal_xy if pushed is None else pushed
        goal_id = state.next_id + 1
        if not self.port.send_goal(robot, goal_id, float(goal_xy[0]), float(goal_xy[1]), yaw):
            return
        state.next_id = goal_id
        state.goal = _Goal(np.array(goal_xy, dtype=float), goal_id,
                           target=None if facing is None else np.array(facing, dtype=float),
                           visit_xy=frontier_goal, revisit=revisit)
        self.goals_sent += 1
        if not self.rules.progress_across_goals:
            self.progress.clear(robot)  # the next tick starts watching from the current distance

    def _push(self, goal_xy: np.ndarray, robot_xy: Optional[np.ndarray]) -> Optional[np.ndarray]:
        """Step 7 for a robot that reached its goal and still has the goal's frontier: the
        navigation stopped it up to ``arrival_tolerance`` short of the point (a viewpoint, from
        where the frontier may be out of sight from the stop: a room seen through a gap), so it
        is sent to a point that far beyond along its line to the point, and stops at the point.
        ``None`` when off, or when the robot is there already."""
        tolerance = self.rules.arrival_tolerance
        if tolerance <= 0 or robot_xy is None:
            return None
        line = np.asarray(goal_xy, dtype=np.float64) - robot_xy
        length = float(np.hypot(line[0], line[1]))
        if length <= 2.0 * ARRIVAL_MARGIN_M:
            return None
        return goal_xy + line * (max(0.0, tolerance - ARRIVAL_MARGIN_M) / length)

    def _add_switch_cost(self, D: np.ndarray, live: List[Robot], goals: np.ndarray) -> None:
        """Step 6's hysteresis: ``switch_cost`` metres on every (reachable) open frontier but the
        one of the goal a live robot is still pursuing (the nearest within the tolerance). A
        strategy with its own ``switch_cost`` (a tuned one, issue 25) uses that instead."""
        own = getattr(self.strategy, "switch_cost", None)
        switch_cost = self.rules.switch_cost if own is None else own
        if switch_cost <= 0 or goals.shape[0] == 0:
            return
        for k, robot in enumerate(live):
            goal = self._robots[robot].goal
            if goal is None or not goal.pending:
                continue
            offsets = np.hypot(goals[:, 0] - goal.xy[0], goals[:, 1] - goal.xy[1])
            current = int(np.argmin(offsets))
            if offsets[current] > self.rules.goal_change_tolerance:
                continue   # its goal's frontier is gone: nothing to stay on
            others = np.ones(goals.shape[0], dtype=bool)
            others[current] = False
            D[k, others] += switch_cost   # inf stays inf

    def _watch_gain(self, known_area: Optional[float], now: float) -> bool:
        """Step 5's fail-safe; ``True`` while the team has given up for want of coverage gain."""
        if known_area is None or self.rules.gain_timeout <= 0:
            return False
        if self._best_area is None or known_area > self._best_area + MIN_GAIN_M2:
            self._best_area, self._gain_since = float(known_area), now
            if self._no_gain:
                self._no_gain = False
                self.done, self.outcome, self.reason = False, None, ""
                self.port.report("info", "the known area grows again; exploration resumed")
            return False
        if not self._no_gain and now - self._gain_since > self.rules.gain_timeout:
            self._no_gain = True
            self._declare_done("gave_up", f"no coverage gain for {self.rules.gain_timeout:g} s")
        return self._no_gain

    def _judge_looks(self, frontiers: FrontierSet, now: float) -> np.ndarray:
        """Step 4's looks: judge the due ones on this tick's frontiers; (M,) bool, the seen."""
        if self.looks.limit <= 0:   # off (the engine's default): nothing is ever seen
            return np.zeros(frontiers.n_frontiers, dtype=bool)
        stamp = now if frontiers.stamp is None else frontiers.stamp
        for place in self.looks.judge(frontiers.goals, frontiers.targets, frontiers.sizes, stamp):
            self.port.report("info", f"a frontier stayed after {self.looks.limit} look(s) from "
                             f"({place.x:.2f}, {place.y:.2f}) at ({place.tx:.2f}, {place.ty:.2f}): "
                             "seen, nothing more to see from there")
        return self.looks.seen_mask(frontiers.goals, frontiers.targets, frontiers.sizes)

    def _done_without_open_frontiers(self, frontiers: FrontierSet, now: float,
                                     seen: np.ndarray) -> None:
        """Step 5: no open frontier while a robot is live; ``seen``: step 4's seen frontiers."""
        m = frontiers.n_frontiers
        left = ~seen
        n_left = int(left.sum())
        also = f" ({m - n_left} more seen)" if n_left < m else ""
        if m == 0:
            self._declare_done("completed", "no frontier left")
        elif n_left == 0:
            self._declare_done("completed", f"the {m} frontier(s) left stayed after "
                               f"{self.looks.limit} look(s) from their viewpoints: seen")
        elif self.rules.drop_after <= 0:
            self._declare_done("gave_up", f"the {n_left} frontier(s) left are all blacklisted"
                               + also)
        elif all(self.blacklist.mask(frontiers.goals, now, permanent_only=True,
                                     for_robot=r)[left].all() for r in self._last_live):
            self._declare_done("gave_up", f"the {n_left} frontier(s) left failed "
                               f"{self.rules.drop_after} times and were dropped for good"
                               + (" for every robot" if self.rules.failures_per_robot else "")
                               + also)
        # else: some are only blacklisted for now; the robots wait for the entries to expire

    def _declare_done(self, outcome: str, reason: str) -> None:
        if self.done:
            return
        self.done, self.outcome, self.reason = True, outcome, reason
        for robot, state in self._robots.items():
            if state.goal is not None:
                self.port.cancel_goal(robot)
            self._forget(robot)
        self.port.report("info", f"exploration done ({outcome}: {reason})")

    def _for_whom(self, robot: Robot) -> str:
        alone = len(self._last_live) <= 1
        return " for it" if self.rules.failures_per_robot and not alone else ""

    def _blacklist(self, xy: np.ndarray, now: float, robot: Robot) -> None:
        """Step 4: a failure of ``robot`` at ``xy``."""
        per_robot = self.rules.failures_per_robot
        state = self._robots[robot]
        need = min(TEAM_FAILURE_ROBOTS, max(1, len(self._last_live))) if per_robot else 1
        if self.blacklist.add(xy, now, robot if per_robot else None, need,
                              counts=not (state.failing and self._others_fine(robot))):
            self.port.report("warn", f"({xy[0]:.2f}, {xy[1]:.2f}) failed "
                             f"{self.rules.drop_after} times"
                             + (" (by distinct robots)" if per_robot and need > 1 else "")
                             + ": dropped for good")
        self.blacklisted += 1
        if not per_robot:
            return
        state.failures_in_row += 1
        # alone it is no more the problem than the frontiers are: there is nobody to compare
        if not state.failing and need > 1 and 0 < self.rules.drop_after <= state.failures_in_row:
            state.failing = True
            if self._others_fine(robot):
                self.port.report("warn", f"{robot} failed {state.failures_in_row} goals in a "
                                 f"row: the problem is {robot}, not the frontiers; its failures "
                                 "count against it only until it reaches a goal")

    def _others_fine(self, robot: Robot) -> bool:
        """Whether another live robot is not failing: then ``robot``'s failing is its own
        problem (when every robot fails, it is the frontiers')."""
        return any(not self._robots[r].failing for r in self._last_live if r != robot)

    def _reached_goal(self, robot: Robot) -> None:
        state = self._robots[robot]
        state.failures_in_row = 0
        if state.failing:
            state.failing = False
            self.port.report("info", f"{robot} reached a goal again; its failures count for "
                             "the team again")

    def _forget(self, robot: Robot, keep_progress: bool = False) -> None:
        self._robots[robot].goal = None
        if not keep_progress:
            self.progress.clear(robot)
