"""The communication model: who can talk to whom (issue 24, item 1; docs/communication.md).

The nodes of the graph are the live robots and the base station. Two nodes are *linked* when

- ``disc``: their distance is at most ``comm_range`` metres;
- ``line_of_sight``: besides, the segment between them crosses no solid cell of the ground truth
  (an occupied cell, or an unknown one: outside the building), walked cell by cell exactly as a
  lidar beam (``_core.RayCaster.cast_beam``).

Who hears whom: with ``comm_relay`` messages travel through linked teammates (multi-hop), so two
nodes hear each other when they are in the same connected component; without it only linked
nodes hear each other. ``comm_range = inf`` links every pair of nodes (today's team, in which
every map reaches one merged map).

Everything here is a pure function of node positions (grid-frame metres) and the ground truth's
ray caster; :class:`~coexplore.sim.knowledge.TeamKnowledge` applies it at each planning tick.
"""
from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["COMM_MODELS", "links", "components", "hears", "linked_pair_fraction",
           "parse_base_station", "BASE_AT_START"]

#: ``disc``: distance only; ``line_of_sight``: distance and no solid ground-truth cell between.
COMM_MODELS = ("disc", "line_of_sight")
#: ``comm_base`` value placing the base station at robot 0's start pose.
BASE_AT_START = "start"


def links(positions: np.ndarray, comm_range: float, model: str = "disc",
          caster=None) -> np.ndarray:
    """(K, K) bool adjacency of nodes at ``positions`` ((K, 2) grid-frame metres): pairs within
    ``comm_range`` (and, for ``line_of_sight``, seeing each other through ``caster``, the ground
    truth's ``_core.RayCaster``). The diagonal is False."""
    xy = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
    k = xy.shape[0]
    if model not in COMM_MODELS:
        raise ValueError(f"comm_model must be one of {', '.join(COMM_MODELS)}, got {model!r}")
    if math.isinf(comm_range):
        adjacency = np.ones((k, k), dtype=bool)
    else:
        d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
        adjacency = d <= comm_range
    np.fill_diagonal(adjacency, False)
    if model == "line_of_sight":
        if caster is None:
            raise ValueError("comm_model line_of_sight needs the ground truth's ray caster")
        for a in range(k):
            for b in range(a + 1, k):
                if adjacency[a, b]:
                    adjacency[a, b] = adjacency[b, a] = _in_sight(caster, xy[a], xy[b])
    return adjacency


def _in_sight(caster, a: np.ndarray, b: np.ndarray) -> bool:
    """No solid cell on the segment from ``a`` to ``b`` (the lower-index node casts)."""
    dx, dy = float(b[0] - a[0]), float(b[1] - a[1])
    length = math.hypot(dx, dy)
    if length == 0.0:
        return True   # one place (nodes never stand in a solid cell)
    return caster.cast_beam(float(a[0]), float(a[1]), math.atan2(dy, dx), length) >= length


def components(adjacency: np.ndarray) -> np.ndarray:
    """(K,) component label per node (the smallest node index of its component)."""
    adjacency = np.asarray(adjacency, dtype=bool)
    k = adjacency.shape[0]
    labels = np.full(k, -1, dtype=np.int64)
    for start in range(k):
        if labels[start] >= 0:
            continue
        labels[start] = start
        stack = [start]
        while stack:
            node = stack.pop()
            for other in np.flatnonzero(adjacency[node] & (labels < 0)):
                labels[other] = start
                stack.append(int(other))
    return labels


def hears(adjacency: np.ndarray, relay: bool) -> np.ndarray:
    """(K, K) bool: node a hears node b this tick (reflexive): the same component with
    ``relay``, a direct link without."""
    adjacency = np.asarray(adjacency, dtype=bool)
    if relay:
        labels = components(adjacency)
        return labels[:, None] == labels[None, :]
    return adjacency | np.eye(adjacency.shape[0], dtype=bool)


def linked_pair_fraction(adjacency: np.ndarray) -> Optional[float]:
    """Share of node pairs that are linked directly (``None`` with fewer than two nodes)."""
    k = adjacency.shape[0]
    if k < 2:
        return None
    return float(np.count_nonzero(np.triu(adjacency, 1))) / (k * (k - 1) / 2)


def parse_base_station(text) -> Optional[Tuple[float, float]]:
    """``comm_base``: ``"start"`` (robot 0's start: ``None``) or ``"x,y"`` (map-frame metres)."""
    if isinstance(text, str) and text.strip() == BASE_AT_START:
        return None
    parts: Sequence = text.split(",") if isinstance(text, str) else ()
    try:
        x, y = (float(p) for p in parts)
    except (TypeError, ValueError):
        x = y = math.nan
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"parameter comm_base must be '{BASE_AT_START}' or 'x,y' in map-frame "
                         f"metres, got {text!r}")
    return x, y


def nodes_of(robot_xy: List[Optional[Tuple[float, float]]],
             base_xy: Tuple[float, float]) -> Tuple[np.ndarray, List[int]]:
    """Positions of the live robots (``None``: dead, not a node) then the base station, and the
    robot index (or -1 for the base) of every node."""
    index = [i for i, xy in enumerate(robot_xy) if xy is not None] + [-1]
    xy = [robot_xy[i] for i in index[:-1]] + [base_xy]
    return np.asarray(xy, dtype=np.float64).reshape(-1, 2), index
