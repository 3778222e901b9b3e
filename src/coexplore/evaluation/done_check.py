"""Whether a claimed end of exploration holds: the done check of a recorded run (issues 11, 22).

A run is recorded as complete on the allocator's word (``coexplore/exploration_done``) only when
the data agree. The allocator stops when no frontier is reachable, or when it has blacklisted
every reachable one (the tick's frontier data then still show reachable frontiers), or when it
gives up (``gave_up: <reason>``, e.g. no coverage gain for ``gain_timeout``: it stops with
frontiers open by design). If the frontier data of the done tick show no reachable frontier while
the team map merged from the robots' own maps has some, the allocator decided on frontier data
that were not the team's map (a foreign ``/map``, say), and the claim is refused.

Reachability is frontier_node's: the robot's disc (``footprint_radius``) and the viewpoint rule
(``view_distance``), so a frontier behind a gap narrower than the robot does not refuse a
legitimate done. :func:`check_done` is the whole decision; recorder_node only selects its inputs
(which merge of the robot maps, which frontier data) and acts on the verdict.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from coexplore.frontiers import frontiers_with_distances, min_size_cells

__all__ = ["DoneCheckRules", "DoneVerdict", "check_done"]


@dataclass(frozen=True)
class DoneCheckRules:
    """What decides a frontier and its reachability, as frontier_node decides them (metres)."""

    min_frontier_size: float      #: frontiers spanning fewer metres of cells are dropped
    distance_downsample: int      #: frontier_node's ``~distance_downsample`` (reachability exact)
    footprint_radius: float       #: frontier_node's ``~footprint_radius`` (0: v1, free cells)
    view_distance: float          #: frontier_node's ``~view_distance``


@dataclass(frozen=True)
class DoneVerdict:
    """The check's answer: ``confirmed`` or not, and why (one line). ``checked`` is False when
    the data could not be checked (e.g. a robot pose outside the map): the claim then stands, and
    ``reason`` says what stopped the check."""

    confirmed: bool
    reason: str
    checked: bool = True


def check_done(tick_reachable: int, status: str, team_map: Optional[np.ndarray],
               robot_poses: Sequence[Sequence[float]], world, rules: DoneCheckRules) -> DoneVerdict:
    """Whether the allocator's claim that exploration is done holds.

    ``tick_reachable``: the number of frontiers some robot reaches in the frontier data of the
    tick that declared it; ``status``: the allocator's latest ``exploration_status``;
    ``team_map``: the merge of the robots' own maps to check against (an ``int8`` grid of the
    world's geometry, -1 / 0 / 100), None when no robot map was recorded; ``robot_poses``: the
    robots' map-frame ``(x, y, ...)``; ``world``: its ``resolution`` and ``cell_of``.
    """
    if tick_reachable > 0:
        return DoneVerdict(True, f"the done tick's frontier data show {tick_reachable} reachable "
                                 "frontier(s): the allocator stopped with them blacklisted")
    if team_map is None:
        return DoneVerdict(True, "no robot map recorded: nothing to check against")
    if status.startswith("gave_up"):
        return DoneVerdict(True, f"the allocator gave up ({status}): frontiers stay open")
    res = world.resolution
    cells = [world.cell_of(p[0], p[1]) for p in robot_poses]
    try:
        _, distances = frontiers_with_distances(
            team_map, np.array(cells, dtype=np.int64).reshape(-1, 2),
            min_size=min_size_cells(rules.min_frontier_size, res),
            downsample=rules.distance_downsample,
            footprint_radius=rules.footprint_radius / res,
            view_distance=rules.view_distance / res)
    except ValueError as exc:   # e.g. a robot pose outside the grid: cannot tell
        return DoneVerdict(True, str(exc), checked=False)
    reachable = int(np.count_nonzero(np.isfinite(distances).any(axis=0))) if distances.size else 0
    if reachable == 0:
        return DoneVerdict(True, "no reachable frontier in the robots' merged map either")
    return DoneVerdict(False, f"{reachable} frontier(s) reachable in the robots' merged map, none "
                              "in the coexplore/frontiers the allocator decided on")
