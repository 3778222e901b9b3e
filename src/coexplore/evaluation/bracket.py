"""The bracket [t_lb, t_ref] of a run configuration, as ``coexplore bound`` prints it (issue 14).

A configuration is a world, a number of robots, a seed and parameter overrides; its start poses
are chosen exactly as ``coexplore run`` chooses them (:func:`coexplore.sim.engine.start_poses`).
:func:`configuration_bounds` computes :func:`~coexplore.evaluation.bounds.lower_bound` and
:func:`~coexplore.evaluation.reference.reference` and caches the result as JSON, keyed by a hash
of everything it depends on: the world's grid, resolution and origin, the start poses, every parameter,
the seed and the method version (``$COEXPLORE_CACHE_DIR/bounds``, default
``~/.cache/coexplore/bounds``).
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any, Dict, Mapping, Optional

import numpy as np

from coexplore.evaluation.bounds import BOUND_VERSION, lower_bound
from coexplore.evaluation.reference import reference
from coexplore.sim.engine import resolve_world, start_poses, with_message_resolution
from coexplore.sim.params import SimParams

__all__ = ["configuration_bounds", "cache_dir", "cache_key"]


def cache_dir() -> Path:
    """Where bounds are cached."""
    base = os.environ.get("COEXPLORE_CACHE_DIR")
    return (Path(base) if base else Path.home() / ".cache" / "coexplore") / "bounds"


def cache_key(world, starts, params: SimParams, seed: int, with_reference: bool) -> str:
    """Hash of everything a configuration's bounds depend on."""
    content = {"version": BOUND_VERSION,
               "grid": hashlib.sha256(np.ascontiguousarray(world.grid).tobytes()).hexdigest(),
               "shape": list(world.grid.shape), "resolution": world.resolution, "origin": list(world.origin),
               "starts": [list(map(float, s)) for s in starts], "params": params.as_dict(),
               "seed": int(seed), "reference": bool(with_reference)}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def configuration_bounds(world, n_robots: int, seed: int,
                         overrides: Optional[Mapping[str, Any]] = None, *,
                         with_reference: bool = True, use_cache: bool = True) -> Dict[str, Any]:
    """``{world, n_robots, seed, params, starts, t_lb, t_lb_90, t_lb_95, t_lb_99, lb_curve,
    t_ref, t_ref_90, t_ref_95, t_ref_99, ref_coverage, ...}`` (seconds; None = never) for the
    configuration; from the cache when it holds it."""
    params = SimParams.from_overrides(dict(overrides or {}))
    w = with_message_resolution(resolve_world(world))
    starts = start_poses(w, int(n_robots), int(seed), params)
    key = cache_key(w, starts, params, seed, with_reference)
    path = cache_dir() / f"{key}.json"
    if use_cache and path.is_file():
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):
            pass   # a broken cache file is recomputed
    begin = time.perf_counter()
    out: Dict[str, Any] = {"world": w.name, "n_robots": int(n_robots), "seed": int(seed),
                           "overrides": dict(overrides or {}),
                           "starts": [list(map(float, s)) for s in starts]}
    out.update(lower_bound(w, starts, params).summary())
    if with_reference:
        out.update(reference(w, starts, params, seed=int(seed)))
    out["bound_version"] = BOUND_VERSION
    out["bound_wall_time"] = time.perf_counter() - begin
    out["params"] = params.as_dict()
    if use_cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(out))
            tmp.replace(path)
        except OSError:
            pass   # caching is an optimisation
    return out
