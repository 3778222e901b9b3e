"""The stage-like simulator: holonomic disc robots with a 2D lidar in a ground-truth world.

:class:`Simulator` advances in fixed steps (``time_step``, 0.1 s). Each step, every live robot
takes a velocity (an external ``cmd_vel`` override if set, else its :class:`Navigator`), moves
without ever overlapping a solid ground-truth cell (the exact disc test of the C++ core), and at
the lidar rate (``scan_period``) casts a scan that the mapping integrates according to
``scan_integration``. A blocked step slides: it is projected onto directions up to 75 degrees off
the commanded one, the first free one wins. The map's edge is a wall for motion and for rays (a
beam reaching it returns a hit there, as Stage's ``boundary 1``).

Robots as bodies (``fidelity``): under ``stage`` every robot is a solid disc (``_core.DiscBodies``,
a spatial hash). Robots move one after the other in index order within a step, and a step (or a
slide candidate) that would make the robot's disc overlap another robot's, live or dead, is
blocked exactly as one into a wall: so no two discs ever overlap. A killed robot stays where it
died, as an obstacle. Each lidar scan intersects the other robots' discs exactly (besides the
grid), so teammates appear in each other's scans. The robot filter (``filter_teammates``, on by
default) keeps them out of the maps: a beam a live teammate returned is integrated as free space up
to it with no hit (docs/mapping.md); a dead robot is mapped like a wall. Under ``ideal`` (v1)
robots pass through each other and are invisible to each other's lidar.

Proximity statistics (both profiles, see :attr:`Simulator.stats`): after every step, each live
robot counts as *near* when another live robot's centre is within ``PROXIMITY_DISTANCE`` (1 m);
under ``stage`` a *robot block* is a run of consecutive steps in which a robot's commanded step
would have overlapped another robot's disc (counted once at its first step, whether or not the
robot then slid past).

Driving it from a ROS node: construct, then call :meth:`Simulator.step` at the node's rate;
read :meth:`pose`, :meth:`velocity`, :meth:`scan`, :meth:`robot_map` / :attr:`team_map`; send
goals with :meth:`send_goal`, poll :meth:`goal_status`, :meth:`cancel_goal`; override the
navigation with :meth:`set_cmd_vel`; stop a robot for good with :meth:`kill`. Poses and goals
at this API are in the map frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import numpy as np

from coexplore import _core
from coexplore.sim.frame import GridFrame, wrap_angle
from coexplore.sim.mapping import TeamMap
from coexplore.sim.navigation import GoalStatus, Navigator
from coexplore.sim.params import SimParams
from coexplore.sim.traffic import Traffic

__all__ = ["Robot", "Simulator", "Pose", "PROXIMITY_DISTANCE"]

Pose = Tuple[float, float, float]

#: A live robot whose centre is within this many metres of another live robot's is *near* a
#: teammate (the ``proximity_fraction`` summary key).
PROXIMITY_DISTANCE = 1.0

#: (cos, sin) of the turns tried, in order, when a step would overlap a wall: the step is
#: projected onto the turned direction (so a robot slides along a wall instead of sticking).
_SLIDE_DIRECTIONS = [(math.cos(a), math.sin(a)) for deg in (15, 30, 45, 60, 75)
                     for a in (math.radians(deg), -math.radians(deg))]


@dataclass
class Robot:
    """State of one simulated robot (pose in the grid frame)."""

    index: int
    name: str
    x: float
    y: float
    yaw: float
    navigator: Navigator
    alive: bool = True
    vx: float = 0.0            #: last velocity, grid frame (m/s)
    vy: float = 0.0
    wz: float = 0.0
    distance: float = 0.0      #: cumulative path length (m)
    cmd_vel: Optional[Tuple[float, float, float]] = None   #: body-frame override
    last_scan: Optional[np.ndarray] = None
    #: per beam of last_scan: returned by a live teammate's disc (stage's robot filter), or None
    last_unmapped: Optional[np.ndarray] = None
    last_scan_time: float = -math.inf
    scans_integrated: int = 0
    integrated_pose: Optional[Pose] = None
    blocked: bool = False      #: the last move was cut short by a wall (or a robot)
    robot_blocked: bool = False   #: the last commanded step would have overlapped a robot
    integrate_next: bool = False   #: integrate the next scan whatever the policy
    trajectory: List[Tuple[float, float]] = field(default_factory=list)
    actuation_rng: Optional[np.random.Generator] = None


class Simulator:
    """World + robots + lidar + mapping + navigation, stepped at a fixed rate.

    ``starts``: map-frame start poses, one per robot. ``noise_seed`` keys the range noise: the
    noise of robot i's k-th scan depends on (noise_seed, i, k) only, so it does not matter which
    scans a driver asks for. ``always_scan``: cast every scan even when mapping skips it (ROS
    publishes every scan; the engine needs only the integrated ones).
    """

    def __init__(self, world, starts: Sequence[Sequence[float]], params: Optional[SimParams] = None,
                 *, noise_seed: int = 0, always_scan: bool = False) -> None:
        self.world = world
        self.params = params or SimParams()
        p = self.params
        if len(starts) < 1:
            raise ValueError("starts: at least one robot start pose is needed")
        self.frame = GridFrame(world.resolution, world.origin)
        res = self.frame.resolution
        p.check_resolution(res)   # before any C++ object is sized by these numbers
        grid = np.ascontiguousarray(world.grid, dtype=np.int8)
        #: Robots are bodies (block each other, appear in each other's lidar).
        self.solid_robots = p.fidelity == "stage"
        self.robots_visible = self.solid_robots   #: other robots appear in the lidar
        #: ... but their returns are kept out of the maps (``filter_teammates``, docs/mapping.md)
        self.filter_teammates = self.robots_visible and p.filter_teammates
        self.caster = _core.RayCaster(grid, res, 0.0, 0.0, p.lidar_beams, p.lidar_fov,
                                      p.lidar_range_min, p.lidar_range_max,
                                      edge_is_wall=True)
        self.footprint = _core.FootprintChecker(grid, res, 0.0, 0.0)
        # Kept under both profiles (proximity statistics); collisions and scans use it in stage.
        self.bodies = _core.DiscBodies(grid.shape[0], grid.shape[1], res,
                                       bucket_size=max(PROXIMITY_DISTANCE, 2.0 * p.robot_radius))
        #: Cumulative statistics over the steps so far (see the module docstring).
        self.robot_steps = 0       #: live robot-steps
        self.near_steps = 0        #: live robot-steps near a teammate
        self.robot_blocks = 0      #: robot-robot block events
        # A robot pressed against a newly seen wall stands in an inscribed cell: the search may
        # start from any passable cell within the inflation radius (plus a cell) instead.
        self.planner = _core.PathPlanner(p.inflated_cost_factor, p.inflation_radius / res + 1.0,
                                         unknown_cost_factor=p.unknown_cost_factor)
        self.team_map = TeamMap(grid.shape, res, len(starts), p)
        #: Per robot, the map its navigation plans on (``NavigationMap``-like: ``merged``,
        #: ``inflation``, ``shape``); None: the team map. The engine sets a robot's own knowledge
        #: here under limited communication (docs/communication.md: Navigation).
        self.navigation_maps: List[Optional[object]] = [None] * len(starts)
        #: Teammates as obstacles and the yield protocol (stage only; ideal robots are ghosts).
        self.traffic = Traffic(p, res, self.caster) if p.fidelity == "stage" else None
        self.noise_seed = int(noise_seed)
        self.always_scan = bool(always_scan)
        self.step_count = 0
        self._scan_steps = p.steps(p.scan_period, "scan_period")
        self.robots: List[Robot] = []
        for i, start in enumerate(starts):
            if len(start) not in (2, 3):
                raise ValueError(f"starts[{i}] must be (x, y[, yaw]), got {start!r}")
            yaw = float(start[2]) if len(start) == 3 else 0.0
            gx, gy, gyaw = self.frame.pose_to_grid(float(start[0]), float(start[1]), yaw)
            if self.footprint.collides(gx, gy, p.robot_radius):
                raise ValueError(f"starts[{i}] = ({start[0]}, {start[1]}): the robot's disc "
                                 f"(radius {p.robot_radius} m) overlaps an obstacle or the map "
                                 "edge")
            body = self.bodies.add(gx, gy, p.robot_radius)
            other = self.bodies.first_overlap(body, gx, gy)
            if self.solid_robots and other >= 0:
                raise ValueError(f"starts[{i}] = ({start[0]}, {start[1]}): the robot's disc "
                                 f"(radius {p.robot_radius} m) overlaps robot {other}'s (fidelity "
                                 "stage: robots are solid)")
            rng = np.random.default_rng([self.noise_seed, i, 1]) if p.actuation_noise > 0 else None
            robot = Robot(index=i, name=f"robot_{i}", x=gx, y=gy, yaw=gyaw,
                          navigator=Navigator(p, res), actuation_rng=rng)
            robot.trajectory.append((gx, gy))
            self.robots.append(robot)
        for robot in self.robots:
            self._scan(robot)

    # -- time --------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time (s) since the start."""
        return self.step_count * self.params.time_step

    @property
    def n_robots(self) -> int:
        return len(self.robots)

    def step(self, dt: Optional[float] = None) -> None:
        """Advance by ``dt`` (default one ``time_step``; must be a multiple of it)."""
        n = 1 if dt is None else self.params.steps(dt, "dt")
        for _ in range(n):
            self._step_once()

    def _step_once(self) -> None:
        p = self.params
        dt = p.time_step
        now = self.time
        seen = bodies = None
        # Teammates matter only to robots that navigate (a goal, or giving way): with none, as
        # under cmd_vel everywhere, perception and the yield protocol are skipped.
        if self.traffic is not None and any(
                r.alive and r.cmd_vel is None
                and (r.navigator.active or r.navigator.yield_to is not None) for r in self.robots):
            seen = self.traffic.perceive(self.robots)
            bodies = [(r.index, r.x, r.y, p.robot_radius) for r in self.robots]
        for robot in self.robots:
            if not robot.alive:
                continue
            nav = robot.navigator
            if robot.cmd_vel is not None:
                bx, by, wz = robot.cmd_vel
                c, s = math.cos(robot.yaw), math.sin(robot.yaw)
                vx, vy = c * bx - s * by, s * bx + c * by
                turn = wz
            else:
                was_active = nav.active
                vx, vy, turn = nav.command(robot.x, robot.y, robot.yaw, now,
                                           self.navigation_map(robot.index), self.planner,
                                           None if seen is None else seen[robot.index], bodies)
                if was_active and nav.status == GoalStatus.SUCCEEDED \
                        and self.params.integrate_at_goal:
                    robot.integrate_next = True
            commanded, moved = self._move(robot, vx, vy, turn, dt)
            nav.report_motion(robot.x, robot.y, commanded, moved, now + dt)
        live = sum(1 for robot in self.robots if robot.alive)
        self.robot_steps += live
        if live > 1:
            self.near_steps += self.bodies.count_near(PROXIMITY_DISTANCE)
        if seen is not None:
            self.traffic.coordinate(self.robots, now + dt, self.team_map, self.planner, seen,
                                    self.navigation_map)
        self.step_count += 1
        if self.step_count % self._scan_steps == 0:
            for robot in self.robots:
                if robot.alive:
                    self._scan(robot)

    # -- kinematics --------------------------------------------------------------------------------
    def _move(self, robot: Robot, vx: float, vy: float, turn: Optional[float],
              dt: float) -> Tuple[float, float]:
        """Moves ``robot`` by the velocity for ``dt``; returns (commanded, moved) distances."""
        p = self.params
        speed = math.hypot(vx, vy)
        if speed > p.max_speed:
            vx, vy = vx * p.max_speed / speed, vy * p.max_speed / speed
            speed = p.max_speed
        if robot.actuation_rng is not None and speed > 0:
            noise = float(robot.actuation_rng.standard_normal())
            factor = max(0.0, 1.0 + p.actuation_noise * noise)
            vx, vy = vx * factor, vy * factor
        # Holonomic: translate freely, turn towards the direction of travel (or as commanded).
        if turn is None:
            turn = 0.0
            if speed > 1e-9:
                turn = wrap_angle(math.atan2(vy, vx) - robot.yaw) / dt
        turn = max(-p.max_turn, min(p.max_turn, turn))
        robot.yaw = wrap_angle(robot.yaw + turn * dt)
        dx, dy = vx * dt, vy * dt
        commanded = math.hypot(dx, dy)
        moved_x, moved_y = 0.0, 0.0
        robot_blocked = False
        if commanded > 0:
            collides = self.footprint.collides
            radius = p.robot_radius
            if self.solid_robots:
                overlaps, i = self.bodies.overlaps, robot.index
                robot_blocked = overlaps(i, robot.x + dx, robot.y + dy)

                def blocked(x: float, y: float) -> bool:
                    return collides(x, y, radius) or overlaps(i, x, y)
            else:
                def blocked(x: float, y: float) -> bool:
                    return collides(x, y, radius)
            if not robot_blocked and not collides(robot.x + dx, robot.y + dy, radius):
                moved_x, moved_y = dx, dy
            else:
                # Slide: the commanded step projected onto directions turned away from it.
                for c, s in _SLIDE_DIRECTIONS:
                    sx, sy = c * (c * dx - s * dy), c * (s * dx + c * dy)
                    if not blocked(robot.x + sx, robot.y + sy):
                        moved_x, moved_y = sx, sy
                        break
        if robot_blocked and not robot.robot_blocked:
            self.robot_blocks += 1
        robot.robot_blocked = robot_blocked
        robot.x += moved_x
        robot.y += moved_y
        if moved_x or moved_y:
            self.bodies.set_position(robot.index, robot.x, robot.y)
        moved = math.hypot(moved_x, moved_y)
        robot.vx, robot.vy, robot.wz = moved_x / dt, moved_y / dt, turn
        robot.blocked = commanded > 1e-9 and moved < 0.5 * commanded
        robot.distance += moved
        if moved > 0:
            robot.trajectory.append((robot.x, robot.y))
        return commanded, moved

    # -- lidar and mapping -------------------------------------------------------------------------
    def _integration_due(self, robot: Robot) -> bool:
        p = self.params
        if p.scan_integration == "every_scan" or robot.integrated_pose is None:
            return True
        if robot.integrate_next or (robot.blocked and p.integrate_when_blocked):
            return True
        if robot.navigator.waiting_for_path and p.integrate_when_blocked:
            return True      # no path (stage): see whether the way clears
        x0, y0, yaw0 = robot.integrated_pose
        return (math.hypot(robot.x - x0, robot.y - y0) >= p.integration_distance
                or abs(wrap_angle(robot.yaw - yaw0)) >= p.integration_angle)

    def _scan(self, robot: Robot) -> None:
        due = self._integration_due(robot)
        if not (due or self.always_scan):
            return
        ranges = self._cast(robot)
        robot.last_scan = ranges
        robot.last_scan_time = self.time
        if due:
            self.team_map.integrate(robot.index, robot.x, robot.y, robot.yaw, ranges,
                                    robot.last_unmapped)
            robot.integrated_pose = (robot.x, robot.y, robot.yaw)
            robot.scans_integrated += 1
            robot.integrate_next = False

    def _cast(self, robot: Robot) -> np.ndarray:
        """A scan from ``robot``'s pose: the grid, and under ``stage`` the other robots' discs.
        With the robot filter, ``robot.last_unmapped`` flags the beams live teammates returned."""
        if self.filter_teammates:
            ranges, sources = self.caster.scan_with_sources(robot.x, robot.y, robot.yaw,
                                                            self.bodies, robot.index)
            robot.last_unmapped = self._live_returns(sources)
        elif self.robots_visible:
            ranges = self.caster.scan(robot.x, robot.y, robot.yaw, self.bodies, robot.index)
        else:
            ranges = self.caster.scan(robot.x, robot.y, robot.yaw)
        if self.params.range_noise > 0:
            ranges = self._add_noise(robot, ranges)
        return ranges

    def _live_returns(self, sources: np.ndarray) -> Optional[np.ndarray]:
        """Per beam: returned by a live robot's disc (a dead robot stays in the maps, as a wall
        would: it no longer broadcasts a pose to filter by). None when no robot returned a beam."""
        hit = sources >= 0
        if not hit.any():
            return None
        if all(r.alive for r in self.robots):
            return hit
        alive = np.array([r.alive for r in self.robots], dtype=bool)
        return hit & alive[np.where(hit, sources, 0)]

    def _add_noise(self, robot: Robot, ranges: np.ndarray) -> np.ndarray:
        """Gaussian range noise on hits, keyed by (noise_seed, robot, scan index). A noisy hit
        stays a hit (clipped into [range_min, range_max)); beams without a return stay so."""
        p = self.params
        scan_index = self.step_count // self._scan_steps
        rng = np.random.Generator(np.random.Philox(key=[self.noise_seed & 0xFFFFFFFFFFFFFFFF,
                                                        robot.index], counter=scan_index))
        hits = ranges < p.lidar_range_max
        noisy = ranges + p.range_noise * rng.standard_normal(ranges.shape[0])
        noisy = np.clip(noisy, p.lidar_range_min, np.nextafter(p.lidar_range_max, 0.0))
        return np.where(hits, noisy, ranges)

    # -- driver API (map frame) ----------------------------------------------------------------
    def _robot(self, index: int) -> Robot:
        if not 0 <= int(index) < len(self.robots):
            raise ValueError(f"robot index {index} out of range 0..{len(self.robots) - 1}")
        return self.robots[int(index)]

    def pose(self, index: int) -> Pose:
        """Ground-truth pose ``(x, y, yaw)`` of robot ``index`` in the map frame."""
        r = self._robot(index)
        return self.frame.pose_to_map(r.x, r.y, r.yaw)

    def velocity(self, index: int) -> Tuple[float, float, float]:
        """Last velocity ``(vx, vy, wz)`` of robot ``index`` in its body frame (odometry twist)."""
        r = self._robot(index)
        c, s = math.cos(r.yaw), math.sin(r.yaw)
        return c * r.vx + s * r.vy, -s * r.vx + c * r.vy, r.wz

    def distance(self, index: int) -> float:
        """Cumulative distance travelled by robot ``index`` (m)."""
        return self._robot(index).distance

    def scan(self, index: int) -> Optional[np.ndarray]:
        """The latest scan of robot ``index``: float64 ranges in metres with LaserScan conventions
        (beam k at ``angle_min + k * angle_increment`` from the heading; ``range_max`` = no
        return). Cast on demand when the mapping skipped this step's scan."""
        r = self._robot(index)
        if r.alive and (r.last_scan is None or r.last_scan_time < self.time - 1e-9):
            r.last_scan, r.last_scan_time = self._cast(r), self.time
        return r.last_scan

    def lidar_info(self) -> dict:
        """LaserScan metadata: angle_min/max/increment, range_min/max, scan_time (s)."""
        c = self.caster
        return {"angle_min": c.angle_min,
                "angle_max": c.angle_min + c.angle_increment * (c.beam_count - 1),
                "angle_increment": c.angle_increment, "range_min": c.range_min,
                "range_max": c.range_max, "scan_time": self.params.scan_period}

    def robot_map(self, index: int) -> np.ndarray:
        """Robot ``index``'s own map (int8 grid of the world's geometry; ``per_robot`` mode)."""
        self._robot(index)
        return self.team_map.robot_map(index)

    def navigation_map(self, index: int):
        """The map robot ``index``'s navigation plans on: its entry of :attr:`navigation_maps`,
        or the team map (``TeamMap``: ``merged``, ``inflation``, ``shape``)."""
        own = self.navigation_maps[index]
        return self.team_map if own is None else own

    @property
    def merged_map(self) -> np.ndarray:
        """The team map: cell-wise max of the robots' maps (do not modify)."""
        return self.team_map.merged

    def send_goal(self, index: int, x: float, y: float, yaw: Optional[float] = None) -> None:
        """Navigate robot ``index`` to map-frame point (x, y), ending at map-frame ``yaw`` (None:
        facing the goal point); preempts a running goal. A dead robot's goal aborts at once."""
        r = self._robot(index)
        gx, gy = self.frame.to_grid(float(x), float(y))
        gyaw = None if yaw is None else wrap_angle(float(yaw) - self.frame.origin[2])
        r.navigator.send_goal(gx, gy, self.time, (r.x, r.y), gyaw)
        if not r.alive:
            r.navigator.abort("robot is dead")

    def goal_status(self, index: int) -> GoalStatus:
        """Navigation status of robot ``index``."""
        return self._robot(index).navigator.status

    def goal(self, index: int) -> Optional[Tuple[float, float]]:
        """Robot ``index``'s current (or last) goal in the map frame, None if it never had one."""
        g = self._robot(index).navigator.goal
        return None if g is None else self.frame.to_map(*g)

    def cancel_goal(self, index: int) -> None:
        """Stop robot ``index``'s navigation (status PREEMPTED)."""
        self._robot(index).navigator.cancel()

    def set_cmd_vel(self, index: int, cmd: Optional[Tuple[float, float, float]]) -> None:
        """Override navigation with a body-frame velocity ``(vx, vy, wz)`` until cleared with None
        (a ROS driver clears it after its ``~base_watchdog_timeout``)."""
        r = self._robot(index)
        if cmd is None:
            r.cmd_vel = None
            return
        vx, vy, wz = (float(v) for v in cmd)
        if not all(math.isfinite(v) for v in (vx, vy, wz)):
            raise ValueError(f"cmd_vel must be finite, got {cmd!r}")
        r.cmd_vel = (vx, vy, wz)

    def kill(self, index: int) -> None:
        """Stop robot ``index`` for good: it no longer moves, scans or maps; its goal aborts."""
        r = self._robot(index)
        r.alive = False
        self.bodies.set_alive(r.index, False)   # it stays where it died, as an obstacle
        r.vx = r.vy = r.wz = 0.0
        r.cmd_vel = None
        r.navigator.abort("robot was killed")

    def alive(self, index: int) -> bool:
        """Whether robot ``index`` is still running."""
        return self._robot(index).alive

    @property
    def stats(self) -> dict:
        """Cumulative robot-robot statistics: ``robot_steps`` (live robot-steps), ``near_steps``
        (of those, near a teammate), ``proximity_fraction`` (their ratio, 0 before any step) and
        ``robot_blocks`` (block events; 0 under ``ideal``)."""
        return {"robot_steps": self.robot_steps, "near_steps": self.near_steps,
                "proximity_fraction": self.near_steps / self.robot_steps if self.robot_steps else 0.0,
                "robot_blocks": self.robot_blocks}

    def robot_cell(self, index: int) -> Tuple[int, int]:
        """``(row, col)`` of the cell robot ``index`` stands in."""
        r = self._robot(index)
        return self.frame.cell(r.x, r.y)

    def trajectory(self, index: int) -> np.ndarray:
        """(K, 2) map-frame positions robot ``index`` has visited (one per step it moved)."""
        r = self._robot(index)
        pts = np.asarray(r.trajectory, dtype=np.float64).reshape(-1, 2)
        if self.frame.origin == (self.frame.origin[0], self.frame.origin[1], 0.0):
            return pts + np.asarray(self.frame.origin[:2])
        return np.array([self.frame.to_map(x, y) for x, y in pts]).reshape(-1, 2)
