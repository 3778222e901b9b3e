"""Simulation and episode parameters: defaults (the paper's robot and sensor), validation and overrides.

Every parameter of a run lives in :class:`SimParams`; a run's summary records all of them
(``SimParams.as_dict()``), so a result can always be reproduced. Overrides come as keyword
arguments (``Episode(..., range_noise=0.01)``) or as ``key=value`` strings from the CLI
(``--param range_noise=0.01``), whose values are parsed as YAML scalars.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Dict, Iterable, Mapping, Optional, Tuple

import yaml

from coexplore import safe_yaml, values

__all__ = ["SimParams", "SCAN_INTEGRATION_POLICIES", "MAP_MODES", "FIDELITY_PROFILES", "COORDINATIONS",
           "V1_BEHAVIOUR", "DIGEST_NEUTRAL_DEFAULTS", "parse_param_overrides"]

#: ``travel``: like the paper's slam_toolbox settings, a scan is integrated when the robot moved
#: at least ``integration_distance`` or turned at least ``integration_angle`` since the last
#: integrated scan (the first scan always is). ``every_scan``: every scan (10 Hz) is integrated.
SCAN_INTEGRATION_POLICIES = ("travel", "every_scan")
#: ``per_robot``: each robot keeps its own map (as ``robot_i/map`` in ROS) and every change is
#: merged into the team map at once (cell-wise max). ``shared``: robots integrate straight into
#: the team map and keep no map of their own (for very large worlds and teams). Under fidelity
#: ``ideal`` map updates are monotone (see ``include/coexplore/scan_integration.h``), so both give
#: the identical team map and ``shared`` only saves memory and time. Under ``stage`` (log-odds)
#: ``shared`` is one log-odds grid that every robot's scans update (a centralised mapper fusing
#: all scans), while ``per_robot`` merges thresholded robot maps (occupied over free): the
#: shared map clears a cell as soon as the team's combined evidence says free, the per-robot
#: merge only once every robot that saw it occupied has seen it free (see
#: ``src/coexplore/sim/mapping.py``).
MAP_MODES = ("per_robot", "shared")
#: Physical fidelity. ``stage``: robots are solid discs that block each other and appear
#: in each other's lidar, maps are probabilistic (log-odds, so a teammate seen as an obstacle is
#: cleared later) and navigation avoids teammates, as in Stage and Gazebo. ``ideal``: the first
#: version's behaviour, bit for bit (robots pass through each other, are invisible to each other's
#: lidar, maps are monotone), kept so that old results stay comparable.
FIDELITY_PROFILES = ("stage", "ideal")
#: Who plans under limited communication (docs/communication.md). ``centralised``: one planner at
#: the base station, on what reached it. ``decentralised``: every connected group of robots plans
#: on the knowledge its members share, with the same planner state. The same run under
#: ``comm_range: inf``.
COORDINATIONS = ("centralised", "decentralised")
#: The parameter values under which the engine reproduces v1's runs bit for bit (the paper-protocol
#: sweep in docs/results/runs.csv, engine 5e553cb; test/python/test_v1_reproduction.py checks a
#: sample). Every change of behaviour comes with a parameter whose v1 value is added here, so old
#: databases stay comparable: ``coexplore run ... --param fidelity=ideal ...`` with these values.
V1_BEHAVIOUR: Dict[str, Any] = {"fidelity": "ideal", "switch_cost": 0.0,
                                 "progress_across_goals": False, "drop_after": 0,
                                 "gain_timeout": 0.0, "footprint_reachability": False,
                                 "enter_goal_cell": False, "failures_per_robot": False,
                                 "end_unknown_area": math.inf, "end_view_distance": 0.0}
#: Parameters added after results stores existed whose defaults leave every run exactly as it was
#: before them (issue 24's communication model: ``comm_range: inf`` links every pair, so the other
#: communication values and the claims never act; no scheduled failure). The run inputs digest
#: (``coexplore.evaluation.runner.inputs_digest``) leaves each one out while it has its default, so
#: a store made before the parameter existed stays current; any other value is in the digest. A
#: new parameter whose default changes no run goes here, one that changes runs does not.
DIGEST_NEUTRAL_DEFAULTS: Tuple[str, ...] = ("comm_range", "comm_model", "comm_relay",
                                            "coordination", "claim_timeout", "comm_base",
                                            "robot_failures", "comm_base_failure",
                                            "comm_return", "look_limit", "look_settle")
#: Bounds that keep a run finite: a sub-millisecond step makes an episode take hours of wall
#: time per simulated second, and the ray caster allocates per beam (1e9 beams: ~24 GB).
MIN_TIME_STEP = 1e-3
MAX_LIDAR_BEAMS = 100_000
#: Upper bounds of the other numbers (issue 11, item 6): every value reaches the C++ core as an
#: ``int`` or a ``double`` that is turned into cell counts, and a value the core cannot hold
#: (``inflated_cost_factor=3000000000``) used to surface as a pybind11 TypeError, an absurd one
#: (``lookahead=1e300``) as an OverflowError. The bounds are far beyond any sensible setting.
MAX_LENGTH_M = 1e4           #: any length (m): radius, ranges, tolerances, jitter, frontier size
MAX_SPEED = 1e3              #: m/s and rad/s
MAX_DURATION_S = 1e9         #: any time (s): periods, timeouts, max_time
MAX_AREA_M2 = 1e8            #: any area (m²)
MAX_NOISE = 1e3              #: range noise (m) / actuation noise (fraction)
MAX_DETOUR = 1e3             #: teammate_detour (a factor)
MAX_DOWNSAMPLE = 1024        #: coarse wavefront blocks are at most this many cells wide
MAX_DROP_AFTER = 1_000_000   #: blacklistings before a place is dropped for good
#: The planner's step cost is 99 * max(inflated_cost_factor, 10) * max(unknown_cost_factor, 1)
#: and must stay below its bucket queue of 8192 (include/coexplore/path_planner.h).
MAX_PLANNER_COST_PRODUCT = (8192 - 99 - 1) // 99
#: Footprint and inflation discs (robot_radius + inflation_margin) in cells of the world: the
#: inflation layer stamps a disc of that radius around every wall cell.
MAX_FOOTPRINT_CELLS = 250
#: A frontier's viewpoint search casts rays this many cells long at most (its cost grows with
#: the square of the view distance in cells).
MAX_VIEW_CELLS = 2000
_LENGTHS = ("robot_radius", "lidar_range_min", "lidar_range_max", "integration_distance",
            "goal_tolerance", "inflation_margin", "lookahead", "min_frontier_size",
            "goal_change_tolerance", "blacklist_radius", "start_jitter", "obstacle_range",
            "teammate_margin", "yield_radius", "switch_cost", "view_distance", "end_view_distance")
_DURATIONS = ("time_step", "planning_period", "sample_period", "coverage_period", "max_time",
              "scan_period", "replan_period", "stuck_timeout", "progress_timeout",
              "blacklist_timeout", "gain_timeout", "integration_angle", "goal_yaw_tolerance",
              "start_yaw_jitter", "yield_timeout", "claim_timeout", "look_settle")


@dataclass(frozen=True)
class SimParams:
    """All parameters of the simulator and the in-process engine (SI units: m, s, rad)."""

    #: One of FIDELITY_PROFILES: ``stage`` (robots are bodies) or ``ideal`` (v1's ghosts).
    fidelity: str = "stage"
    # -- time ------------------------------------------------------------------------------------
    time_step: float = 0.1            #: fixed simulation step (s)
    planning_period: float = 2.0      #: frontier extraction + allocation every ... (s), 0.5 Hz
    sample_period: float = 5.0        #: series sample every ... (s)
    coverage_period: float = 1.0      #: coverage (for t_90/t_95/t_99) evaluated every ... (s)
    max_time: float = 1800.0          #: the episode stops here when not complete (s)
    # -- robot (Robotino-like holonomic disc) ----------------------------------------------------
    robot_radius: float = 0.18
    max_speed: float = 0.45           #: translational speed limit (m/s), any direction
    max_turn: float = 1.0             #: yaw rate limit (rad/s)
    actuation_noise: float = 0.0      #: std of the multiplicative speed error per step (fraction)
    # -- lidar -----------------------------------------------------------------------------------
    lidar_beams: int = 683
    lidar_fov: float = math.radians(240.0)
    lidar_range_min: float = 0.03
    lidar_range_max: float = 10.6
    scan_period: float = 0.1          #: 10 Hz
    range_noise: float = 0.0          #: std of Gaussian noise added to hit ranges (m)
    # -- mapping (SLAM stand-in with known poses) ------------------------------------------------
    scan_integration: str = "travel"  #: one of SCAN_INTEGRATION_POLICIES
    integration_distance: float = 0.5  #: travel policy: metres moved since the last integration
    integration_angle: float = 0.5     #: travel policy: radians turned since the last integration
    map_mode: str = "per_robot"        #: one of MAP_MODES
    #: A robot whose move was cut short by a wall integrates its next scan whatever the policy
    #: (what move_base's live obstacle layer would show it).
    integrate_when_blocked: bool = True
    #: A robot that reached its goal integrates its next scan whatever the policy, so what it
    #: sees on arrival is mapped (slam_toolbox would wait for the next 0.5 m / 0.5 rad).
    integrate_at_goal: bool = True
    # Probabilistic mapping (fidelity ``stage``; ``ideal`` maps are monotone and ignore these):
    # per-cell log-odds of occupancy, updated once per integrated scan, clamped, thresholded into
    # -1/0/100. Defaults: octomap's sensor model (p_hit 0.7, p_miss 0.4, clamping 0.12..0.97).
    # Stored in fixed point (multiples of 0.001, within +-32.767).
    map_log_odds_hit: float = 0.85    #: added to the cell a beam ends in (> 0)
    map_log_odds_miss: float = -0.4   #: added to each cell beams only cross (< 0)
    map_log_odds_min: float = -2.0    #: lower clamp (<= map_free_threshold): how free a cell can get
    map_log_odds_max: float = 3.5     #: upper clamp (>= map_occupied_threshold): how sticky an obstacle is
    #: A cell is free (0) at or below this log-odds (< 0; one miss on an unseen cell must reach it
    #: for a single scan to map free space, as the monotone mapping does) ...
    map_free_threshold: float = -0.1
    #: ... occupied (100) at or above this one (> 0), unknown (-1) in between.
    map_occupied_threshold: float = 0.1
    #: The robot filter (fidelity ``stage``): a beam returned by a live teammate's disc is mapped
    #: free up to the teammate and leaves no hit, so teammates never enter the maps (navigation
    #: sees them live, coexplore.sim.traffic) and cannot leave stale obstacles behind; a dead
    #: robot is mapped like a wall. False: teammates are mapped as obstacles (engine 6174ab7).
    filter_teammates: bool = True
    # -- navigation (move_base stand-in) ---------------------------------------------------------
    goal_tolerance: float = 0.3
    goal_yaw_tolerance: float = 0.5    #: at the goal the robot turns to face it within this (rad)
    replan_period: float = 1.0         #: global replanning at least every ... (s)
    inflation_margin: float = 0.1      #: penalised band beyond the robot radius (m)
    inflated_cost_factor: int = 3      #: step cost multiplier inside that band
    #: Step cost multiplier through unknown cells (move_base's allow_unknown); 0 = impassable.
    unknown_cost_factor: int = 2
    lookahead: float = 0.3             #: path-following carrot distance (m)
    stuck_timeout: float = 5.0         #: ABORTED after this long without 0.1 m of progress (s)
    #: A robot whose own cell lies in the goal region (its centre within goal_tolerance of the
    #: goal) while the robot itself does not drives to the cell's centre; False (v1): its path is
    #: only its own position, it stands still and the goal is ABORTED after stuck_timeout.
    enter_goal_cell: bool = True
    # -- teammates in navigation (fidelity "stage"; see coexplore.sim.traffic) --------------------
    #: Teammates whose disc is this close (m) and in line of sight are obstacles (costmap_2d's
    #: obstacle_range).
    obstacle_range: float = 2.5
    #: Planning keeps robot centres r_i + r_j + this apart (m).
    teammate_margin: float = 0.05
    #: A detour around teammates is taken if it costs at most this times the direct path (plus
    #: 3 m); otherwise the robot waits for the teammate, or asks it to yield.
    teammate_detour: float = 2.0
    #: A robot asked to yield looks for a free cell within this radius (m).
    yield_radius: float = 2.0
    #: A robot yields at most this long per request (s), then resumes its goal.
    yield_timeout: float = 10.0
    # -- frontiers and allocation ----------------------------------------------------------------
    min_frontier_size: float = 0.5     #: frontiers shorter than this many metres of cells dropped
    #: The end of an exploration (include/coexplore/frontier_cycle.h): when no frontier of
    #: min_frontier_size is left, a smaller one that a robot reaches and sees past is still
    #: explored when at least this much *open unknown* (m²: unknown cells more than 2 cells from
    #: every wall cell of the map, connected to the frontier's unknown side) lies behind it: a
    #: doorway seen at a grazing angle, not a wall cell no beam hit. inf: off, done as soon as
    #: no frontier of min_frontier_size is left (v1, and the engine before issue 25's fix).
    #: frontier_node's ~end_unknown_area.
    end_unknown_area: float = 1.0
    distance_downsample: int = 1       #: distances on a k-times coarser layer, exact reachability (big maps)
    #: Frontier reachability, distances and goals in the robot's configuration space (the cells
    #: where its disc fits, as the navigation plans): goals are viewpoints. False: v1 (free cells,
    #: goal = the frontier cell). frontier_node's ~footprint_radius (0 = off).
    footprint_reachability: bool = True
    #: Farthest a frontier's viewpoint may be from the unknown cell it looks at (m).
    view_distance: float = 2.0
    #: The end of an exploration's viewpoints (include/coexplore/frontier_cycle.h): a frontier of
    #: the end pass (end_unknown_area) without a viewpoint at its sampled cells within
    #: view_distance is tried on every one of its cells, within view_distance and then within
    #: this (m, used as view_distance is: the viewpoint at most this far from the frontier cell,
    #: the unknown it reveals at most this far beyond; default half of lidar_range_max's
    #: default, so what it reveals lies within the lidar's range, as the achievable coverage
    #: counts) before it is dropped: a strip of free cells the beams left through a doorway has
    #: viewpoints only by the doorway or far in front of it. 0: no retry (the engine before
    #: issue 25's second fix). frontier_node's ~end_view_distance.
    end_view_distance: float = 5.3
    # allocator_node's rules (config/allocator.yaml): see coexplore.sim.allocator
    goal_change_tolerance: float = 0.5  #: a goal is re-sent only if it moved farther than this (m)
    progress_timeout: float = 30.0      #: no 0.05 m closer for this long: goal blacklisted (<= 0 off)
    blacklist_radius: float = 0.5       #: frontiers within this of a blacklisted goal are skipped (m)
    blacklist_timeout: float = 60.0     #: blacklist entries expire after this (s; <= 0 never)
    #: hysteresis (m): a robot pursuing a goal pays this much more for every other frontier
    switch_cost: float = 2.0
    #: the progress watch survives reassignments (a robot switching goals without getting
    #: closer to any is caught); False: every new goal restarts it (v1)
    progress_across_goals: bool = True
    drop_after: int = 3                 #: the k-th blacklisting of a place drops it for good (0 never)
    gain_timeout: float = 300.0         #: no coverage gain for this long: the run gives up (s; <= 0 off)
    #: a failure counts against the robot that failed; a place is the team's (blacklisted,
    #: dropped) once distinct robots failed it; a robot failing drop_after goals in a row is the
    #: problem, not the frontiers (coexplore.allocation.team, step 4); False: every failure is
    #: the team's (v1, and engine runs before issue 21)
    failures_per_robot: bool = True
    #: failed looks from a place (a reached goal whose frontier is still there look_settle s
    #: later) after which its frontiers are seen: assigned to nobody, not keeping the team from
    #: done (coexplore.allocation.team, step 4; 0: off, as the engine ran before issue 21's maze
    #: fix). allocator_node's ~look_limit (2 on the real stack: SLAM leaves gaps in mapped walls)
    look_limit: int = 0
    #: s after reaching a goal at which its look is judged (the engine's frontiers are current)
    look_settle: float = 0.0
    # -- starts ----------------------------------------------------------------------------------
    start_jitter: float = 0.0          #: seeded uniform offset of each start within this radius (m)
    start_yaw_jitter: float = 0.0      #: seeded uniform yaw offset within +- this (rad)
    # -- communication and failures (issue 24; coexplore.sim.comm, docs/communication.md) ---------
    #: Nodes (live robots, the base station) farther apart than this (m) are not linked; ``inf``:
    #: every pair is (every map reaches the planner at once, as before issue 24). In the results
    #: store an ``inf`` is ``null`` (JSON has no infinity); ``None`` is read back as ``inf``.
    comm_range: float = math.inf
    #: One of COMM_MODELS: ``disc`` (distance only) or ``line_of_sight`` (and no solid cell of
    #: the ground truth on the segment between the two nodes).
    comm_model: str = "disc"
    #: Messages travel through linked teammates (multi-hop); False: direct links only.
    comm_relay: bool = True
    #: One of COORDINATIONS: ``centralised`` (one planner at the base station, on what reached
    #: it) or ``decentralised`` (every connected group of robots plans on its shared knowledge;
    #: without ``comm_relay`` every robot is a group of its own).
    coordination: str = "centralised"
    #: The goal of a robot out of contact stays claimed (assigned to nobody else) for this long
    #: after it was last heard (s; 0: no claims). TeamPlanner's step 6.
    claim_timeout: float = 60.0
    #: Where the base station (the planner's node) stands: ``start`` (robot 0's start) or
    #: ``"x,y"`` (map frame, m).
    comm_base: str = "start"
    #: Robots that die during the run: ``"k@t"`` items, comma-separated (robot k stops for good
    #: at t s, as ``Simulator.kill``); ``none``: no failures.
    robot_failures: str = "none"
    #: The base station stops for good at this time (s; ``inf``: never): it then neither
    #: listens, relays nor (``centralised``) plans; what it knew stays what it knew.
    comm_base_failure: float = math.inf
    #: Regain contact (docs/communication.md: Returning to report): a live robot with no goal
    #: that is out of contact with the base station drives back towards it until it hears it
    #: again; ``decentralised`` runs then end only once every live robot is back in contact (or
    #: has no way back). False: robots out of contact stay where their last goal left them.
    comm_return: bool = False

    def __post_init__(self) -> None:
        self.validate()

    # -- construction ----------------------------------------------------------------------------
    @classmethod
    def names(cls) -> Tuple[str, ...]:
        """Every parameter name, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def defaults(cls) -> Dict[str, Any]:
        """``{name: default}`` for every parameter."""
        return cls().as_dict()

    @classmethod
    def from_overrides(cls, overrides: Mapping[str, Any] = None, **more: Any) -> "SimParams":
        """Defaults with ``overrides`` applied; unknown names or bad values raise ValueError."""
        values = dict(overrides or {})
        values.update(more)
        known = set(cls.names())
        unknown = sorted(k for k in values if k not in known)
        if unknown:
            raise ValueError(f"unknown parameter{'s' if len(unknown) > 1 else ''} "
                             f"{', '.join(repr(u) for u in unknown)}; known parameters: "
                             f"{', '.join(sorted(known))}")
        coerced = {k: _coerce(cls, k, v) for k, v in values.items()}
        return cls(**coerced)

    def replace(self, **changes: Any) -> "SimParams":
        """A copy with ``changes`` applied (validated)."""
        return SimParams.from_overrides({**self.as_dict(), **changes})

    def as_dict(self) -> Dict[str, Any]:
        """``{name: value}`` of every parameter (JSON-safe)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def digest_dict(self) -> Dict[str, Any]:
        """:meth:`as_dict` without the :data:`DIGEST_NEUTRAL_DEFAULTS` that have their default:
        what the run inputs digest holds of the parameters."""
        return {name: value for name, value in self.as_dict().items()
                if not (name in _DEFAULTS_OF_NEUTRAL and
                        _same_value(value, _DEFAULTS_OF_NEUTRAL[name]))}

    # -- derived values --------------------------------------------------------------------------
    def steps(self, period: float, name: str) -> int:
        """``period`` as a whole number of time steps (validated to be one)."""
        n = period / self.time_step
        k = int(round(n))
        if k < 1 or abs(n - k) > 1e-6 * max(1.0, n):
            raise ValueError(f"{name} ({period} s) must be a positive multiple of time_step "
                             f"({self.time_step} s)")
        return k

    def end_unknown_cells(self, resolution: float) -> Optional[int]:
        """``end_unknown_area`` in cells at ``resolution`` (the frontier core's
        ``end_open_unknown``), or None when it is off (inf)."""
        if math.isinf(self.end_unknown_area):
            return None
        return int(math.ceil(self.end_unknown_area / (resolution * resolution) - 1e-9))

    @property
    def inflation_radius(self) -> float:
        """Radius (m) of the penalised band around obstacles."""
        return self.robot_radius + self.inflation_margin

    # -- validation ------------------------------------------------------------------------------
    def validate(self) -> None:
        """Raise ValueError naming the first bad parameter."""
        positive = ("time_step", "planning_period", "sample_period", "coverage_period", "max_time",
                    "robot_radius", "max_speed", "max_turn", "lidar_range_max", "scan_period",
                    "goal_tolerance", "goal_yaw_tolerance", "replan_period", "lookahead",
                    "stuck_timeout", "obstacle_range", "yield_radius", "yield_timeout")
        for name in positive:
            value = getattr(self, name)
            # values.is_real: finite, and not subnormal (1e-320 is no speed, radius or time)
            if not (values.is_real(value) and value > 0):
                raise ValueError(f"parameter {name} must be a positive number, got {value!r}")
        non_negative = ("actuation_noise", "range_noise", "lidar_range_min", "integration_distance",
                        "integration_angle", "inflation_margin", "min_frontier_size",
                        "start_jitter", "start_yaw_jitter", "goal_change_tolerance",
                        "blacklist_radius", "teammate_margin", "switch_cost", "view_distance",
                        "end_view_distance")
        for name in non_negative:
            value = getattr(self, name)
            if not (values.is_real(value) and value >= 0):
                raise ValueError(f"parameter {name} must be a number >= 0, got {value!r}")
        value = self.end_unknown_area
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
                or value < 0 or (math.isfinite(value) and value > MAX_AREA_M2):
            raise ValueError(f"parameter end_unknown_area must be an area in m² in "
                             f"0..{MAX_AREA_M2:g}, or inf (off), got {value!r}")
        for name in ("progress_timeout", "blacklist_timeout", "gain_timeout"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"parameter {name} must be a finite number (<= 0: off), got {value!r}")
        self._validate_log_odds()
        if not (isinstance(self.teammate_detour, (int, float)) and math.isfinite(self.teammate_detour)
                and self.teammate_detour >= 1):
            raise ValueError(f"parameter teammate_detour must be a number >= 1, got "
                             f"{self.teammate_detour!r}")
        if self.time_step < MIN_TIME_STEP:
            raise ValueError(f"parameter time_step must be >= {MIN_TIME_STEP} s, got "
                             f"{self.time_step!r}")
        if not 0 < self.lidar_fov <= 2 * math.pi:
            raise ValueError(f"parameter lidar_fov must be in (0, 2 pi] radians, got {self.lidar_fov!r}")
        if self.lidar_range_min >= self.lidar_range_max:
            raise ValueError("parameter lidar_range_min must be below lidar_range_max, got "
                             f"{self.lidar_range_min} >= {self.lidar_range_max}")
        for name in ("lidar_beams", "inflated_cost_factor", "distance_downsample"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"parameter {name} must be an integer >= 1, got {value!r}")
        self._check_upper_bounds()
        if self.lidar_beams > MAX_LIDAR_BEAMS:
            raise ValueError(f"parameter lidar_beams must be <= {MAX_LIDAR_BEAMS}, got "
                             f"{self.lidar_beams!r}")
        if isinstance(self.unknown_cost_factor, bool) or not isinstance(self.unknown_cost_factor, int) \
                or self.unknown_cost_factor < 0:
            raise ValueError("parameter unknown_cost_factor must be an integer >= 0 (0: unknown is "
                             f"impassable), got {self.unknown_cost_factor!r}")
        if isinstance(self.look_limit, bool) or not isinstance(self.look_limit, int) or \
                not 0 <= self.look_limit <= MAX_DROP_AFTER:
            raise ValueError(f"parameter look_limit must be an integer in 0..{MAX_DROP_AFTER} (0: "
                             f"off), got {self.look_limit!r}")
        if not (values.is_real(self.look_settle) and self.look_settle >= 0):
            raise ValueError(f"parameter look_settle must be a number of seconds >= 0, got "
                             f"{self.look_settle!r}")
        if isinstance(self.drop_after, bool) or not isinstance(self.drop_after, int) or \
                not 0 <= self.drop_after <= MAX_DROP_AFTER:
            raise ValueError(f"parameter drop_after must be an integer in 0..{MAX_DROP_AFTER} (0: "
                             f"never), got {self.drop_after!r}")
        for name in ("integrate_when_blocked", "integrate_at_goal", "progress_across_goals",
                     "footprint_reachability", "filter_teammates", "enter_goal_cell",
                     "failures_per_robot"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"parameter {name} must be true or false, got "
                                 f"{getattr(self, name)!r}")
        if self.scan_integration not in SCAN_INTEGRATION_POLICIES:
            raise ValueError(f"parameter scan_integration must be one of "
                             f"{', '.join(SCAN_INTEGRATION_POLICIES)}, got {self.scan_integration!r}")
        if self.fidelity not in FIDELITY_PROFILES:
            raise ValueError(f"parameter fidelity must be one of {', '.join(FIDELITY_PROFILES)}, "
                             f"got {self.fidelity!r}")
        if self.map_mode not in MAP_MODES:
            raise ValueError(f"parameter map_mode must be one of {', '.join(MAP_MODES)}, "
                             f"got {self.map_mode!r}")
        for name in ("planning_period", "sample_period", "coverage_period", "scan_period",
                     "replan_period"):
            self.steps(getattr(self, name), name)
        self._validate_comm()

    def _validate_comm(self) -> None:
        from coexplore.sim.comm import COMM_MODELS, parse_base_station
        value = self.comm_range
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
                or value < 0:
            raise ValueError(f"parameter comm_range must be a number of metres >= 0 (inf: "
                             f"unlimited), got {value!r}")
        if self.coordination not in COORDINATIONS:
            raise ValueError(f"parameter coordination must be one of {', '.join(COORDINATIONS)}, "
                             f"got {self.coordination!r}")
        if not (values.is_real(self.claim_timeout) and self.claim_timeout >= 0):
            raise ValueError(f"parameter claim_timeout must be a number of seconds >= 0 (0: no "
                             f"claims), got {self.claim_timeout!r}")
        if self.comm_model not in COMM_MODELS:
            raise ValueError(f"parameter comm_model must be one of {', '.join(COMM_MODELS)}, "
                             f"got {self.comm_model!r}")
        if not isinstance(self.comm_relay, bool):
            raise ValueError(f"parameter comm_relay must be true or false, got "
                             f"{self.comm_relay!r}")
        parse_base_station(self.comm_base)
        self.failures()
        value = self.comm_base_failure
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
                or value < 0:
            raise ValueError(f"parameter comm_base_failure must be a time in s >= 0 (inf: "
                             f"never), got {value!r}")
        if not isinstance(self.comm_return, bool):
            raise ValueError(f"parameter comm_return must be true or false, got "
                             f"{self.comm_return!r}")

    @property
    def limited_comm(self) -> bool:
        """Whether some pair of nodes may be out of contact (``comm_range`` < inf)."""
        return not math.isinf(self.comm_range)

    def failures(self) -> Tuple[Tuple[int, float], ...]:
        """``robot_failures`` as ``((robot, time), ...)`` sorted by time, then robot."""
        text = self.robot_failures
        if not isinstance(text, str):
            raise ValueError(f"parameter robot_failures must be a string of 'k@t' items "
                             f"(robot k dies at t s), comma-separated, got {text!r}")
        out = []
        items = () if text.strip() == "none" else (part.strip() for part in text.split(","))
        for item in filter(None, items):
            robot, sep, when = item.partition("@")
            try:
                k, t = int(robot), float(when)
            except ValueError:
                k, t = -1, math.nan
            if not sep or k < 0 or not (math.isfinite(t) and 0 <= t <= MAX_DURATION_S):
                raise ValueError(f"parameter robot_failures: item {item!r} must be 'k@t' with a "
                                 f"robot index k >= 0 and a time t >= 0 (s), e.g. '1@300'")
            out.append((k, t))
        return tuple(sorted(out, key=lambda f: (f[1], f[0])))

    def _check_upper_bounds(self) -> None:
        """The bounds above (the lower ones and the types are checked by :meth:`validate`)."""
        limits = [(name, MAX_LENGTH_M, "m") for name in _LENGTHS]
        limits += [(name, MAX_DURATION_S, "") for name in _DURATIONS]
        limits += [("max_speed", MAX_SPEED, "m/s"), ("max_turn", MAX_SPEED, "rad/s"),
                   ("range_noise", MAX_NOISE, "m"), ("actuation_noise", MAX_NOISE, ""),
                   ("distance_downsample", MAX_DOWNSAMPLE, "cells"),
                   ("inflated_cost_factor", MAX_PLANNER_COST_PRODUCT, ""),
                   ("teammate_detour", MAX_DETOUR, ""),
                   ("unknown_cost_factor", MAX_PLANNER_COST_PRODUCT, "")]
        for name, limit, unit in limits:
            value = getattr(self, name)
            if abs(value) > limit:
                raise ValueError(f"parameter {name} must be <= {limit:g}{' ' + unit if unit else ''}"
                                 f", got {value!r}")
        product = max(self.inflated_cost_factor, 10) * max(self.unknown_cost_factor, 1)
        if product > MAX_PLANNER_COST_PRODUCT:
            raise ValueError("parameters inflated_cost_factor and unknown_cost_factor are too large "
                             f"for the planner: max(inflated_cost_factor, 10) x "
                             f"max(unknown_cost_factor, 1) must be <= {MAX_PLANNER_COST_PRODUCT}, "
                             f"got {product}")

    def check_resolution(self, resolution: float) -> None:
        """Raise ValueError when these parameters cannot run on a grid of ``resolution`` m/cell:
        the robot's disc plus its inflation band must span at most ``MAX_FOOTPRINT_CELLS`` cells
        (else the inflation layer and the footprint checks grow without bound)."""
        cells = (self.robot_radius + self.inflation_margin) / resolution
        if not cells <= MAX_FOOTPRINT_CELLS:
            raise ValueError(f"parameters robot_radius + inflation_margin ({self.inflation_radius:g} m)"
                             f" span {cells:.3g} cells of {resolution:g} m; at most "
                             f"{MAX_FOOTPRINT_CELLS} (use a coarser world or a smaller robot)")
        for name in ("view_distance", "end_view_distance"):
            view = getattr(self, name) / resolution
            if not view <= MAX_VIEW_CELLS:
                raise ValueError(f"parameter {name} ({getattr(self, name):g} m) spans {view:.3g} "
                                 f"cells of {resolution:g} m; at most {MAX_VIEW_CELLS}")

    def _validate_log_odds(self) -> None:
        names = ("map_log_odds_hit", "map_log_odds_miss", "map_log_odds_min", "map_log_odds_max",
                 "map_free_threshold", "map_occupied_threshold")
        for name in names:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or abs(value) > 32.767:
                raise ValueError(f"parameter {name} must be a finite log-odds within +-32.767, "
                                 f"got {value!r}")
        rules = ((self.map_log_odds_hit > 0, "map_log_odds_hit must be > 0"),
                 (self.map_log_odds_miss < 0, "map_log_odds_miss must be < 0"),
                 (self.map_free_threshold < 0, "map_free_threshold must be < 0 (unseen cells, at "
                  "log-odds 0, are unknown)"),
                 (self.map_occupied_threshold > 0, "map_occupied_threshold must be > 0 (unseen "
                  "cells, at log-odds 0, are unknown)"),
                 (self.map_log_odds_min <= self.map_free_threshold,
                  "map_log_odds_min must be <= map_free_threshold (else no cell is ever free)"),
                 (self.map_log_odds_max >= self.map_occupied_threshold,
                  "map_log_odds_max must be >= map_occupied_threshold (else no cell is ever "
                  "occupied)"))
        for ok, message in rules:
            if not ok:
                raise ValueError(f"parameter {message}, got " + ", ".join(
                    f"{n}={getattr(self, n)!r}" for n in names))

    @property
    def log_odds_model(self) -> Tuple[float, float, float, float, float, float]:
        """``(hit, miss, min, max, free_threshold, occupied_threshold)`` for ``_core.LogOddsModel``."""
        return (self.map_log_odds_hit, self.map_log_odds_miss, self.map_log_odds_min,
                self.map_log_odds_max, self.map_free_threshold, self.map_occupied_threshold)


def _coerce(cls, name: str, value: Any) -> Any:
    """Ints given for float parameters become floats; floats with integral value for ints.

    Numeric strings become numbers first: PyYAML (YAML 1.1) reads exponents without a dot or
    sign, such as ``1e3`` in a sweep file or ``--param max_time=1e3``, as strings.
    """
    kind = {f.name: f.type for f in dataclasses.fields(cls)}[name]
    if name in ("comm_range", "comm_base_failure", "end_unknown_area") and value is None:
        # a stored inf (JSON null)
        return math.inf
    if kind in (float, "float", int, "int") and isinstance(value, str):
        try:
            value = float(value.strip())
        except ValueError:
            return value
    if kind in (float, "float") and isinstance(value, int) and not isinstance(value, bool):
        try:
            return float(value)
        except OverflowError:       # an integer of hundreds of digits: rejected as inf
            return math.inf
    if kind in (int, "int") and isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def parse_param_overrides(items: Iterable[str]) -> Dict[str, Any]:
    """``["key=value", ...]`` -> ``{key: value}`` with YAML scalar values (``0.1``, ``true``, ``shared``)."""
    out: Dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ValueError(f"parameter override {item!r} must look like key=value")
        try:
            value = safe_yaml.load(text) if text.strip() else ""
        except yaml.YAMLError:
            value = text
        out[key] = value
    return out


def _same_value(value: Any, default: Any) -> bool:
    """``value == default``, with a bool never equal to a number (``True == 1`` in Python)."""
    return type(value) is type(default) and value == default


#: The declared defaults, read off the fields (building a SimParams here would validate one at
#: every import of this module).
_DEFAULTS_OF_NEUTRAL: Dict[str, Any] = {f.name: f.default for f in dataclasses.fields(SimParams)
                                        if f.name in DIGEST_NEUTRAL_DEFAULTS}
