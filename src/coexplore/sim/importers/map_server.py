"""map_server map YAML -> World: the native world format (docs/simulation.md: World files; docs/worlds.md).

A world file is a map_server map YAML (``image`` PGM/PNG/..., ``resolution``, ``origin``,
``negate``, ``occupied_thresh``, ``free_thresh``, optional ``mode``) plus optional
``starts: [[x, y, yaw], ...]`` (metres/radians in the map frame), ``start_component``
(``any`` / ``largest``, where generated starts go) and ``source`` (what an importer recorded,
kept in ``World.meta``); map_server ignores the extra keys.

Pixels follow map_server's image_loader exactly (``negate``, thresholds, modes); cells that come
out unknown, e.g. the grey "unknown" pixels of a SLAM map (map_saver writes 205), are kept as
``-1`` and count as solid for the simulator and coverage: a robot never drives into, and a beam
never passes through, what the mapping robot never saw.
"""
from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Optional, Union

import numpy as np
import yaml
from PIL import Image, UnidentifiedImageError

from coexplore import safe_yaml, values
from coexplore.sim.world import (FREE, MAX_ORIGIN_M, MAX_WORLD_CELLS, MODES, OCCUPIED,
                                 OCCUPIED_THRESHOLD, START_COMPONENTS, UNKNOWN, Pose, World,
                                 WorldError)

__all__ = ["load_map_server"]


def _yaml_number(value):
    """A string that reads as a number becomes that number: PyYAML (YAML 1.1) loads exponents
    without a dot or sign, such as ``1e-3`` or ``1.0e6``, as strings, where map_server's yaml-cpp
    reads numbers (also quoted ones)."""
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return value
    return value


def _number(path: Path, meta: dict, key: str, default=None, positive: bool = False) -> float:
    if key not in meta or meta[key] is None:
        if default is None:
            raise WorldError(f"{path}: field '{key}' is missing")
        return float(default)
    try:   # finite, not of hundreds of digits, not subnormal (coexplore.values)
        return values.real(_yaml_number(meta[key]), f"{path}: field '{key}'", positive=positive)
    except ValueError as exc:
        raise WorldError(str(exc)) from None


def _pose_list(path: Path, value, key: str, index: Optional[int] = None) -> Pose:
    where = f"'{key}'" if index is None else f"'{key}[{index}]'"
    if isinstance(value, (list, tuple)):
        value = [_yaml_number(v) for v in value]
    if (not isinstance(value, (list, tuple)) or len(value) not in (2, 3)
            or not all(values.is_real(v) for v in value)):
        raise WorldError(f"{path}: field {where} must be [x, y, yaw] (numbers), "
                         f"got {values.shown(value)}")
    x, y = float(value[0]), float(value[1])
    yaw = float(value[2]) if len(value) == 3 else 0.0
    return x, y, yaw


def _read_image(path: Path, image_path: Path) -> np.ndarray:
    """Image -> (H, W, C) float array of 0..255 channel values, C in {1, 2, 3, 4}."""
    if not image_path.is_file():
        raise WorldError(f"{path}: field 'image': file {image_path} not found")
    try:
        with warnings.catch_warnings(), Image.open(image_path) as img:
            # PIL warns from 89 M pixels; our own, lower limit below reports it properly.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            width, height = img.size
            if width * height > MAX_WORLD_CELLS:
                raise WorldError(f"{path}: field 'image': {image_path.name} is {width}x{height} "
                                 f"pixels, more than the limit of {MAX_WORLD_CELLS} cells")
            img.load()
            if img.mode in ("I;16", "I;16B", "I;16L", "I"):
                # 16-bit greyscale (e.g. PGM with maxval 65535): scale to 8 bits.
                data = np.asarray(img, dtype=np.float64)
                peak = 65535.0 if data.max() > 255 else 255.0
                return (data * (255.0 / peak))[:, :, None]
            if img.mode == "F":
                return np.asarray(img, dtype=np.float64)[:, :, None]
            if img.mode not in ("L", "LA", "RGB", "RGBA"):
                img = img.convert("RGBA" if "A" in img.getbands() or "transparency" in img.info
                                  else "RGB")
            data = np.asarray(img, dtype=np.float64)
    except WorldError:
        raise
    except Image.DecompressionBombError as exc:   # PIL's own limit, checked in Image.open
        raise WorldError(f"{path}: field 'image': {image_path.name}: more than the limit of "
                         f"{MAX_WORLD_CELLS} cells ({exc})") from None
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError, MemoryError) as exc:
        raise WorldError(f"{path}: field 'image': cannot read {image_path}: {exc}") from None
    if data.ndim == 2:
        data = data[:, :, None]
    return data


def _occupancy(pixels: np.ndarray, mode: str, negate: bool, occupied_thresh: float,
               free_thresh: float) -> np.ndarray:
    """map_server's image_loader rules -> int8 grid in image row order (top row first)."""
    channels = pixels.shape[2]
    has_alpha = channels in (2, 4)
    colour = pixels[:, :, :channels - 1] if has_alpha else pixels
    mean = colour.mean(axis=2)
    alpha = pixels[:, :, -1] if has_alpha else np.full(mean.shape, 255.0)
    if negate:
        mean = 255.0 - mean
    if mode == "raw":
        # raw: the pixel value is the occupancy; values above 100 have no meaning -> unknown.
        values = np.where(mean > 100, UNKNOWN, np.round(mean))
    else:
        occ = (255.0 - mean) / 255.0
        values = np.full(mean.shape, UNKNOWN, dtype=np.float64)
        values[occ > occupied_thresh] = OCCUPIED
        values[occ < free_thresh] = FREE
        if mode == "scale":
            between = (occ <= occupied_thresh) & (occ >= free_thresh) & (alpha >= 1.0)
            ratio = (occ - free_thresh) / max(occupied_thresh - free_thresh, 1e-12)
            values[between] = np.floor(1 + 98 * ratio[between])
    # Project-wide classification: ground truth is -1 / 0 / 100.
    out = np.full(values.shape, UNKNOWN, dtype=np.int8)
    out[(values >= 0) & (values < OCCUPIED_THRESHOLD)] = FREE
    out[values >= OCCUPIED_THRESHOLD] = OCCUPIED
    return out


def load_map_server(path: Union[str, os.PathLike]) -> World:
    """Load a map_server map YAML (+ optional ``starts`` and ``start_component``).

    Raises :class:`WorldError` (a ``ValueError``) naming the file and field for: a missing or
    unreadable image, missing or non-positive resolution, an invalid origin / thresholds / mode,
    malformed starts, a start outside the map or inside an obstacle, and a map without free space.
    ``negate``, ``occupied_thresh``, ``free_thresh`` and ``mode`` default to map_server's usual
    0, 0.65, 0.196 and ``trinary``.
    """
    path = Path(path)
    try:
        meta = safe_yaml.load_file(path)
    except OSError as exc:
        raise WorldError(f"{path}: cannot read world file: {exc.strerror or exc}") from None
    except safe_yaml.YAMLLimitError as exc:
        raise WorldError(f"{path}: cannot read world file: {exc}") from None
    except yaml.YAMLError as exc:
        raise WorldError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(meta, dict):
        raise WorldError(f"{path}: expected a map_server YAML mapping with 'image', "
                         "'resolution' and 'origin'")

    image = meta.get("image")
    if not isinstance(image, str) or not image.strip():
        raise WorldError(f"{path}: field 'image' is missing (expected an image file name)")
    resolution = _number(path, meta, "resolution", positive=True)
    if "origin" not in meta:
        raise WorldError(f"{path}: field 'origin' is missing (expected [x, y, yaw])")
    origin = _pose_list(path, meta["origin"], "origin")
    if max(abs(origin[0]), abs(origin[1])) > MAX_ORIGIN_M:
        # beyond this a cell's offset (resolution) is lost in the origin's float precision
        raise WorldError(f"{path}: field 'origin' must lie within {MAX_ORIGIN_M:g} m of 0, "
                         f"got {list(origin)}")
    negate = meta.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise WorldError(f"{path}: field 'negate' must be 0 or 1, got {negate!r}")
    occupied_thresh = _number(path, meta, "occupied_thresh", default=0.65)
    free_thresh = _number(path, meta, "free_thresh", default=0.196)
    if not 0.0 <= free_thresh <= occupied_thresh <= 1.0:
        raise WorldError(f"{path}: fields 'free_thresh'/'occupied_thresh' must satisfy "
                         f"0 <= free_thresh <= occupied_thresh <= 1, got {free_thresh}, "
                         f"{occupied_thresh}")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise WorldError(f"{path}: field 'mode' must be one of {', '.join(MODES)}, "
                         f"got {mode!r}")

    image_path = Path(image).expanduser()
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    pixels = _read_image(path, image_path)
    grid = np.ascontiguousarray(np.flipud(
        _occupancy(pixels, mode, bool(negate), occupied_thresh, free_thresh)))

    start_component = meta.get("start_component", "any")
    if start_component not in START_COMPONENTS:
        raise WorldError(f"{path}: field 'start_component' must be one of "
                         f"{', '.join(START_COMPONENTS)}, got {start_component!r}")
    source = meta.get("source")
    world = World(name=path.stem, path=path, grid=grid, resolution=resolution,
                  origin=origin, starts=[], image_path=image_path,
                  start_component=start_component,
                  meta=dict(source) if isinstance(source, dict) else {})
    if not world.free_mask.any():
        raise WorldError(f"{path}: field 'image': {image_path.name} has no free space")

    raw_starts = meta.get("starts")
    if raw_starts is not None:
        if not isinstance(raw_starts, (list, tuple)):
            raise WorldError(f"{path}: field 'starts' must be a list of [x, y, yaw], "
                             f"got {raw_starts!r}")
        for index, entry in enumerate(raw_starts):
            x, y, yaw = _pose_list(path, entry, "starts", index)
            row, col = world.cell_of(x, y)
            if not world.in_bounds(row, col):
                w, h = world.size_m
                raise WorldError(f"{path}: field 'starts[{index}]': ({x}, {y}) is outside the "
                                 f"map ({w:g} x {h:g} m from origin {origin[0]:g}, "
                                 f"{origin[1]:g})")
            if not world.free_mask[row, col]:
                what = "an obstacle" if world.grid[row, col] > 0 else "unknown space"
                raise WorldError(f"{path}: field 'starts[{index}]': ({x}, {y}) is inside "
                                 f"{what}")
            world.starts.append((x, y, yaw))
    return world

