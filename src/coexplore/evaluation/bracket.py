"""The bracket [t_lb, t_ref] of a run configuration, as ``coexplore bound`` prints it (issue 14).

A configuration is a world, a number of robots, a seed and parameter overrides; its start poses
are chosen exactly as ``coexplore run`` chooses them (:func:`coexplore.sim.preparation.prepare_run`).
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
import math
import os
import time
from pathlib import Path
from typing import Any, Dict, Mapping, Optional

import numpy as np

from coexplore import atomic
from coexplore.evaluation.bounds import (BOUND_VERSION, lower_bound, lower_bound_params,
                                         segment_clearance, shifted, speed_limit)
from coexplore.evaluation.reference import reference
from coexplore.sim.preparation import explorable_area, prepare_run
from coexplore.sim.params import SimParams

__all__ = ["configuration_bounds", "cache_dir", "cache_key", "lower_bound_key"]


def cache_dir() -> Path:
    """Where bounds are cached."""
    base = os.environ.get("COEXPLORE_CACHE_DIR")
    return (Path(base) if base else Path.home() / ".cache" / "coexplore") / "bounds"


def cache_key(world, starts, params: SimParams, seed: int, with_reference: bool,
              team: bool = False) -> str:
    """Hash of everything a configuration's bounds depend on."""
    content = {"version": BOUND_VERSION, **({"team": True} if team else {}),
               "grid": hashlib.sha256(np.ascontiguousarray(world.grid).tobytes()).hexdigest(),
               "shape": list(world.grid.shape), "resolution": world.resolution, "origin": list(world.origin),
               "starts": [list(map(float, s)) for s in starts], "params": params.as_dict(),
               "seed": int(seed), "reference": bool(with_reference)}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def lower_bound_key(world, starts, params: SimParams, team: bool = False) -> str:
    """Hash of everything a configuration's lower bound depends on (no seed: the starts hold it)."""
    content = {"version": BOUND_VERSION, "what": "lower_bound", **({"team": True} if team else {}),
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
        atomic.write_text(path, json.dumps(data))
    except OSError:
        pass   # caching is an optimisation


#: How ``t_lb`` was obtained, stored with every entry (``nominal``: see :func:`_lower_bound`).
LB_METHOD = "nominal"


def _lower_bound(w, n_robots: int, seed: int, params: SimParams, starts, team: bool,
                 use_cache: bool) -> Dict[str, Any]:
    """The lower-bound summary of a configuration. With start jitter it is computed once from the
    unjittered (nominal) starts, the same for every seed, and lowered by the largest start move
    over ``speed_limit``: a robot could drive from its nominal start to its jittered one first
    (checked: a straight move the disc clears, and the same explorable area), so no path from the
    jittered start is shorter by more. Otherwise (or when a check fails) from the starts."""
    base = starts
    shift = 0.0
    if params.start_jitter > 0 or params.start_yaw_jitter > 0:
        nominal = prepare_run(w, n_robots, seed,
                              params.replace(start_jitter=0.0, start_yaw_jitter=0.0)).starts
        moves = [math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(nominal, starts)]
        same_area = np.array_equal(explorable_area(w, nominal)[0], explorable_area(w, starts)[0])
        clear = all(m == 0.0 or segment_clearance(w, a, b) >= params.robot_radius
                    for m, a, b in zip(moves, nominal, starts))
        if same_area and clear:
            base, shift = nominal, max(moves) / speed_limit(lower_bound_params(params))
    lb_path = cache_dir() / f"lb-{lower_bound_key(w, base, params, team)}.json"
    lb = _read(lb_path) if use_cache else None
    if lb is None:
        result = lower_bound(w, base, params)
        lb = result.summary()
        if team:
            from coexplore.evaluation.team_bound import combine, team_bound
            lb = combine(lb, team_bound(w, base, params, result.cell_times))
        if use_cache:
            _write(lb_path, lb)
    out = shifted(lb, shift) if base is not starts else dict(lb)
    out["lb_starts"] = [list(map(float, s)) for s in base]
    out["lb_method"] = LB_METHOD
    return out


def configuration_bounds(world, n_robots: int, seed: int,
                         overrides: Optional[Mapping[str, Any]] = None, *,
                         with_reference: bool = True, use_cache: bool = True,
                         cached_reference: bool = True, team: bool = False,
                         only_cached: bool = False) -> Optional[Dict[str, Any]]:
    """``{world, n_robots, seed, params, starts, t_lb, t_lb_90, t_lb_95, t_lb_99, lb_curve,
    t_ref, t_ref_90, t_ref_95, t_ref_99, ref_coverage, ...}`` (seconds; None = never) for the
    configuration; from the cache when it holds it. ``cached_reference=False`` drives the
    reference again (after an engine change) but takes a cached lower bound, which depends on
    the world, starts and :data:`~coexplore.evaluation.bounds.LOWER_BOUND_PARAMS` only.
    ``team=True`` adds the multi-robot bound (:mod:`coexplore.evaluation.team_bound`:
    ``t_lb_team``; ``t_lb`` and the full-coverage curve entry become the larger of the two,
    ``t_lb_single`` keeps the single-cell value). ``only_cached``: None unless the cache holds
    the reference (nothing is driven)."""
    params = SimParams.from_overrides(dict(overrides or {}))
    run = prepare_run(world, n_robots, seed, params)
    w, starts = run.world, run.starts
    key = cache_key(w, starts, params, seed, with_reference, team)
    path = cache_dir() / f"{key}.json"
    cached = _read(path) if use_cache and (cached_reference or not with_reference) else None
    if cached is not None and cached.get("lb_method") == LB_METHOD:
        return cached
    reused = cached      # an entry of an older lower-bound method: its reference still holds
    if only_cached and with_reference and reused is None:
        return None
    begin = time.perf_counter()
    out: Dict[str, Any] = {"world": w.name, "n_robots": int(n_robots), "seed": int(seed),
                           "overrides": dict(overrides or {}),
                           "starts": [list(map(float, s)) for s in starts]}
    out.update(_lower_bound(w, n_robots, seed, params, starts, team, use_cache))
    if with_reference and reused is not None:
        out.update({k: v for k, v in reused.items() if k.startswith(("t_ref", "ref_"))})
        with_reference = False
    if with_reference:
        out.update(reference(w, starts, params, seed=int(seed)))
    out["bound_version"] = BOUND_VERSION
    out["bound_wall_time"] = time.perf_counter() - begin
    out["params"] = params.as_dict()
    if use_cache:
        _write(path, out)
    return out
