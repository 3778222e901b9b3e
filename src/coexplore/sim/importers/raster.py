"""Polygons -> grid cells, the geometry shared by the vector importers (HouseExpo, Stage blocks).

A grid here is ``(H, W)`` cells of side ``resolution`` whose cell ``(0, 0)`` has its lower-left
corner at ``(x0, y0)``; row ``r`` is at ``y0 + (r + 0.5) * resolution`` (the ``World`` convention:
row 0 at the origin's y). A cell belongs to a polygon when its *centre* does (even-odd rule), so a
plan rasterises the same way at every resolution, with no bias towards free or solid space.
"""
from __future__ import annotations

from typing import Iterable, Tuple

import numpy as np

__all__ = ["fill_polygons", "stroke_outline", "polygon_edges"]


def polygon_edges(polygons: Iterable[np.ndarray]) -> np.ndarray:
    """Closed polygons (each an ``(N, 2)`` array, last vertex joined to the first) -> ``(E, 4)``
    array of edges ``x_a, y_a, x_b, y_b``."""
    edges = []
    for poly in polygons:
        poly = np.asarray(poly, dtype=np.float64)
        if len(poly) >= 2:
            edges.append(np.hstack([poly, np.roll(poly, -1, axis=0)]))
    return np.vstack(edges) if edges else np.zeros((0, 4))


def fill_polygons(edges: np.ndarray, shape: Tuple[int, int], origin: Tuple[float, float],
                  resolution: float) -> np.ndarray:
    """Boolean ``shape`` mask of the cells whose centre lies inside the polygons (even-odd rule:
    a point is inside when a ray from it to -x crosses an odd number of edges).

    Scan-line parity, vectorised over all edges at once: each non-horizontal edge toggles, in
    every row whose centre line it crosses (half-open in y, so a vertex is counted once), all the
    cells right of the crossing; a running parity along the row gives the inside. O(edges x rows
    they span + cells).
    """
    height, width = int(shape[0]), int(shape[1])
    x0, y0 = float(origin[0]), float(origin[1])
    xa, ya, xb, yb = (edges[:, k] for k in range(4))
    keep = ya != yb
    xa, ya, xb, yb = xa[keep], ya[keep], xb[keep], yb[keep]
    lo, hi = np.minimum(ya, yb), np.maximum(ya, yb)
    # rows r with lo <= y0 + (r + 0.5) * res < hi
    r_first = np.clip(np.ceil((lo - y0) / resolution - 0.5).astype(np.int64), 0, height)
    r_end = np.clip(np.ceil((hi - y0) / resolution - 0.5).astype(np.int64), 0, height)
    counts = np.maximum(r_end - r_first, 0)
    toggles = np.zeros((height, width + 1), dtype=np.int32)
    if counts.sum() > 0:
        edge = np.repeat(np.arange(len(counts)), counts)
        starts = np.repeat(r_first, counts)
        offsets = np.arange(len(edge)) - np.repeat(np.cumsum(counts) - counts, counts)
        rows = starts + offsets
        yc = y0 + (rows + 0.5) * resolution
        t = (yc - ya[edge]) / (yb[edge] - ya[edge])
        xi = xa[edge] + t * (xb[edge] - xa[edge])
        # first column whose centre is right of the crossing: x0 + (c + 0.5) res > xi
        cols = np.floor((xi - x0) / resolution - 0.5).astype(np.int64) + 1
        np.add.at(toggles, (rows, np.clip(cols, 0, width)), 1)
    return (np.cumsum(toggles, axis=1)[:, :width] & 1).astype(bool)


def stroke_outline(edges: np.ndarray, shape: Tuple[int, int], origin: Tuple[float, float],
                   resolution: float, distance: float, chunk: int = 1 << 21) -> np.ndarray:
    """Boolean ``shape`` mask of the cells a pen of width ``2 * distance`` drawn along the edges
    covers: centre closer than ``distance`` to an edge, or exactly at ``distance`` (a tie, within
    1e-6 cells) beside the edge on its right-hand side. For a counter-clockwise outline the
    right-hand side is the outside, so the ties that grid-aligned edges produce cost no free cell,
    while a zero-width slit (walked once up, once down) still gets a cell on each side: with
    ``distance >= resolution / 2`` no wall of the outline can vanish.

    Each edge visits only the cells of its bounding box grown by ``distance``; all (edge, cell)
    pairs are evaluated at once, ``chunk`` pairs at a time.
    """
    height, width = int(shape[0]), int(shape[1])
    x0, y0 = float(origin[0]), float(origin[1])
    out = np.zeros((height, width), dtype=bool)
    edges = np.asarray(edges, dtype=np.float64)
    xa, ya, xb, yb = (edges[:, k] for k in range(4))
    keep = (xa != xb) | (ya != yb)
    xa, ya, xb, yb = xa[keep], ya[keep], xb[keep], yb[keep]
    if len(xa) == 0:
        return out
    c_lo = np.maximum(np.floor((np.minimum(xa, xb) - distance - x0) / resolution - 0.5), 0)
    c_hi = np.minimum(np.ceil((np.maximum(xa, xb) + distance - x0) / resolution - 0.5), width - 1)
    r_lo = np.maximum(np.floor((np.minimum(ya, yb) - distance - y0) / resolution - 0.5), 0)
    r_hi = np.minimum(np.ceil((np.maximum(ya, yb) + distance - y0) / resolution - 0.5), height - 1)
    n_cols = np.maximum(c_hi - c_lo + 1, 0).astype(np.int64)
    n_rows = np.maximum(r_hi - r_lo + 1, 0).astype(np.int64)
    c_lo, r_lo = c_lo.astype(np.int64), r_lo.astype(np.int64)
    counts = n_cols * n_rows
    eps = 1e-6 * resolution
    inner2, outer2 = max(distance - eps, 0.0) ** 2, (distance + eps) ** 2
    bounds = np.cumsum(counts)
    first = 0
    while first < len(counts):
        # edges [first, last) whose pairs fit in a chunk (at least one edge)
        last = int(np.searchsorted(bounds, bounds[first] - counts[first] + chunk, side="right"))
        last = max(last, first + 1)
        cnt = counts[first:last]
        edge = np.repeat(np.arange(first, last), cnt)
        k = np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        rows = r_lo[edge] + k // n_cols[edge]
        cols = c_lo[edge] + k % n_cols[edge]
        qx = x0 + (cols + 0.5) * resolution - xa[edge]
        qy = y0 + (rows + 0.5) * resolution - ya[edge]
        dx, dy = xb[edge] - xa[edge], yb[edge] - ya[edge]
        t_line = (qx * dx + qy * dy) / (dx * dx + dy * dy)
        t = np.clip(t_line, 0.0, 1.0)
        ex, ey = qx - t * dx, qy - t * dy
        d2 = ex * ex + ey * ey
        # ties count beside the edge only (not around its end points), on its right
        right = ((dx * qy - dy * qx) < 0) & (t_line >= 0.0) & (t_line <= 1.0)
        hit = (d2 < inner2) | ((d2 <= outer2) & right)
        out[rows[hit], cols[hit]] = True
        first = last
    return out
