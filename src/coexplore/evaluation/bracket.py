"""The bracket [t_lb, t_ref] of a run configuration, as ``coexplore bound`` prints it (issue 14).

A configuration is a world, a number of robots, a seed and parameter overrides; its start poses
are chosen exactly as ``coexplore run`` chooses them (:func:`coexplore.sim.engine.start_poses`).
:func:`configuration_bounds` computes :func:`~coexplore.evaluation.bounds.lower_bound` and
:func:`~coexplore.evaluation.reference.reference` and caches the result as JSON, keyed by a hash
of everything it depends on: the world's grid, resolution and origin, the start poses, every parameter,
the seed and the method version (``$COEXPLORE_CACHE_DIR/bounds``, default
``~/.cache/coexplore/bounds``). The lower bound is cached on its own as well (``lb-*.json``),
keyed by the grid, the starts and only the parameters it depends on
(:data:`~coexplore.evaluation.bounds.LOWER_BOUND_PARAMS`), so configurations that differ only
in fidelity or planner switches compute it once.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any, Dict, Mapping, Optional

import numpy as np

from coexplore.evaluation.bounds import BOUND_VERSION, lower_bound, lower_bound_params
from coexplore.evaluation.reference import reference
from coexplore.sim.engine import resolve_world, start_poses, with_message_resolution
from coexplore.sim.params import SimParams

__all__ = ["configuration_bounds", "cache_dir", "cache_key", "lower_bound_key"]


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


def lower_bound_key(world, starts, params: SimParams) -> str:
    """Hash of everything a configuration's lower bound depends on (no seed: the starts hold it)."""
    content = {"version": BOUND_VERSION, "what": "lower_bound",
               "grid": hashlib.sha256(np.ascontiguousarray(world.grid).tobytes()).hexdigest(),
               "shape": list(world.grid.shape), "resolution": world.resolution, "origin": list(world.origin),
               "starts": [list(map(float, s)) for s in starts],
               "params": lower_bound_params(params).as_dict()}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _read(path: Path) -> Optional[Dict[str, Any]]:
    try:
        return json.loads(path.read_text()) if path.is_file() else None
    except (OSError, ValueError):
        return None   # a broken cache file is recomputed


def _write(path: Path, data: Mapping[str, Any]) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(data))
        tmp.replace(path)
    except OSError:
        pass   # caching is an optimisation


def configuration_bounds(world, n_robots: int, seed: int,
                         overrides: Optional[Mapping[str, Any]] = None, *,
                         with_reference: bool = True, use_cache: bool = True,
                         cached_reference: bool = True) -> Dict[str, Any]:
    """``{world, n_robots, seed, params, starts, t_lb, t_lb_90, t_lb_95, t_lb_99, lb_curve,
    t_ref, t_ref_90, t_ref_95, t_ref_99, ref_coverage, ...}`` (seconds; None = never) for the
    configuration; from the cache when it holds it. ``cached_reference=False`` drives the
    reference again (after an engine change) but takes a cached lower bound, which depends on
    the world, starts and :data:`~coexplore.evaluation.bounds.LOWER_BOUND_PARAMS` only."""
    params = SimParams.from_overrides(dict(overrides or {}))
    w = with_message_resolution(resolve_world(world))
    starts = start_poses(w, int(n_robots), int(seed), params)
    key = cache_key(w, starts, params, seed, with_reference)
    path = cache_dir() / f"{key}.json"
    cached = _read(path) if use_cache and (cached_reference or not with_reference) else None
    if cached is not None:
        return cached
    begin = time.perf_counter()
    out: Dict[str, Any] = {"world": w.name, "n_robots": int(n_robots), "seed": int(seed),
                           "overrides": dict(overrides or {}),
                           "starts": [list(map(float, s)) for s in starts]}
    lb_path = cache_dir() / f"lb-{lower_bound_key(w, starts, params)}.json"
    lb = _read(lb_path) if use_cache else None
    if lb is None:
        lb = lower_bound(w, starts, params).summary()
        if use_cache:
            _write(lb_path, lb)
    out.update(lb)
    if with_reference:
        out.update(reference(w, starts, params, seed=int(seed)))
    out["bound_version"] = BOUND_VERSION
    out["bound_wall_time"] = time.perf_counter() - begin
    out["params"] = params.as_dict()
    if use_cache:
        _write(path, out)
    return out
