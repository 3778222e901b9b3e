"""Write a World as a map_server map (YAML + PNG, + starts), the one format every tool reads.

The image is trinary: free 254, occupied 0, unknown 205 (map_server's own ``map_saver``
values), top row = the grid's last row; the YAML carries ``negate: 0`` and map_saver's
thresholds, so ``load_world`` (and map_server) read back exactly the grid that was written.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import yaml
from PIL import Image

from coexplore import atomic
from coexplore.paths import refuse_overwrite
from coexplore.sim.world import OCCUPIED_THRESHOLD, World, WorldError

__all__ = ["export_world", "FREE_PIXEL", "OCCUPIED_PIXEL", "UNKNOWN_PIXEL"]

FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL = 254, 0, 205


def world_image(world: World) -> np.ndarray:
    """``uint8`` image rows (top row first) of the world's grid."""
    grid = world.grid
    pixels = np.full(grid.shape, UNKNOWN_PIXEL, dtype=np.uint8)
    pixels[(grid >= 0) & (grid < OCCUPIED_THRESHOLD)] = FREE_PIXEL
    pixels[grid >= OCCUPIED_THRESHOLD] = OCCUPIED_PIXEL
    return np.ascontiguousarray(np.flipud(pixels))


def _plain(value: Any) -> Any:
    """numpy scalars / tuples / paths -> YAML-safe plain values."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value


def export_world(world: World, out_dir: Union[str, os.PathLike], name: Optional[str] = None,
                 starts: Optional[Sequence[Sequence[float]]] = None,
                 source: Optional[Dict[str, Any]] = None) -> Path:
    """Write ``<out_dir>/<name>.yaml`` and ``<name>.png``; returns the YAML's path.

    ``starts`` (default: the world's own) are written as ``starts: [[x, y, yaw], ...]``;
    ``source`` (default: ``world.meta``) as a ``source:`` mapping that map_server ignores and
    ``load_world`` keeps in ``World.meta``. The world's ``start_component`` is kept too.
    Both files are written together (:func:`coexplore.atomic.staged_directory`): a failed
    write leaves the earlier pair as it was. An output that is one of the files the world was
    read from (its YAML, image, includes) is refused.
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WorldError(f"{out}: cannot create the output directory: "
                         f"{exc.strerror or exc}") from None
    stem = name or world.name
    image_path, yaml_path = out / f"{stem}.png", out / f"{stem}.yaml"
    poses: List[List[float]] = []
    for x, y, yaw in (world.starts if starts is None else starts):
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise WorldError(f"{yaml_path}: start ({x}, {y}, {yaw}) is not finite")
        poses.append([float(x), float(y), float(yaw)])
    doc: Dict[str, Any] = {
        "image": image_path.name,
        "resolution": float(world.resolution),
        "origin": [float(v) for v in world.origin],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "mode": "trinary",
    }
    if world.start_component != "any":
        doc["start_component"] = world.start_component
    if poses:
        doc["starts"] = poses
    meta = world.meta if source is None else source
    if meta:
        doc["source"] = _plain(meta)
    sources = list(getattr(world, "inputs", None) or []) + \
        [p for p in (world.path, getattr(world, "image_path", None)) if p is not None]
    try:
        refuse_overwrite((image_path, yaml_path), sources)
    except ValueError as exc:
        raise WorldError(str(exc)) from None
    text = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)
    try:
        with atomic.staged_directory(out) as stage:
            Image.fromarray(world_image(world), mode="L").save(stage / image_path.name,
                                                               optimize=True)
            (stage / yaml_path.name).write_text(f"# {stem}: imported by 'coexplore worlds "
                                                "import' (docs/worlds.md)\n" + text)
    except OSError as exc:
        raise WorldError(f"{out}: cannot write the world: {exc.strerror or exc} (the files "
                         f"there before are kept)") from None
    return yaml_path
