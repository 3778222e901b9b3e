"""World files -> Worlds: the shipped worlds, names and paths, every format ``load_world`` reads
(docs/worlds.md).

:func:`load_world` takes a shipped world's name (``maze``, ``office``, ``open``, found by
:func:`worlds_dir`) or a world file of any supported format. One module per format:

- ``map_server`` YAML (``.yaml`` / ``.yml``): the native format,
  :mod:`coexplore.sim.importers.map_server`;
- HouseExpo JSON (``.json``): :mod:`coexplore.sim.importers.houseexpo`;
- Stage worldfile (``.world``): :mod:`coexplore.sim.importers.stage`.

:func:`detect_format` tells them apart by extension, else by content; :func:`load_source` loads
any of them; :mod:`coexplore.sim.importers.export` writes any World back as map_server YAML +
image (+ starts), which is what ``coexplore worlds import`` does.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import List, Optional, Union

from coexplore import paths
from coexplore.sim.world import World, WorldError

__all__ = ["FORMATS", "detect_format", "load_source", "load_world", "resolve_world_file",
           "shipped_worlds", "worlds_dir"]

#: format name -> file extensions
FORMATS = {"map_server": (".yaml", ".yml"), "houseexpo": (".json",), "stage": (".world",)}
SNIFF_BYTES = 4096


def detect_format(path: Union[str, os.PathLike]) -> str:
    """``"map_server"``, ``"houseexpo"`` or ``"stage"`` for a world file: by extension, else by
    its first bytes (``{`` starts JSON; a ``key: value`` line naming ``image`` is a map_server
    YAML; a Stage entity ``name (`` or ``include "..."`` is a worldfile)."""
    path = Path(path)
    suffix = path.suffix.lower()
    for name, suffixes in FORMATS.items():
        if suffix in suffixes:
            return name
    try:
        paths.check_regular(path)
        with open(path, "rb") as handle:
            head = handle.read(SNIFF_BYTES).decode("utf-8", errors="replace")
    except OSError as exc:
        raise WorldError(f"{path}: cannot read world file: {exc.strerror or exc}") from None
    lines = [line.split("#", 1)[0].strip() for line in head.splitlines()]
    lines = [line for line in lines if line]
    if head.lstrip().startswith("{"):
        return "houseexpo"
    if any(line.startswith(("image:", "resolution:", "origin:")) for line in lines):
        return "map_server"
    if any(line.startswith(("include ", "floorplan", "define ")) or line.endswith("(")
           for line in lines):
        return "stage"
    raise WorldError(f"{path}: unknown world format (expected a map_server YAML "
                     f"{'/'.join(FORMATS['map_server'])}, a HouseExpo JSON .json or a Stage "
                     ".world file)")


def load_source(path: Union[str, os.PathLike], resolution: Optional[float] = None,
                wall_thickness: Optional[float] = None) -> World:
    """Load a world file of any supported format (see :func:`detect_format`)."""
    path = Path(path)
    kind = detect_format(path)
    if kind == "map_server":
        if resolution is not None or wall_thickness is not None:
            raise WorldError(f"{path}: a map_server map keeps its own resolution and walls; "
                             "resolution / wall thickness apply to HouseExpo and Stage sources")
        from coexplore.sim.importers.map_server import load_map_server
        return load_map_server(path)
    if kind == "houseexpo":
        from coexplore.sim.importers.houseexpo import load_houseexpo
        return load_houseexpo(path, resolution=resolution, wall_thickness=wall_thickness)
    from coexplore.sim.importers.stage import load_stage
    return load_stage(path, resolution=resolution, wall_thickness=wall_thickness)


# ---------------------------------------------------------------------------------------------
# names and paths

def worlds_dir() -> Path:
    """The directory holding the shipped worlds.

    ``$COEXPLORE_WORLDS_DIR`` if set, else the package's ``worlds/`` (the repository root is the
    catkin package, four levels above this file), else ``share/coexplore/worlds`` of an
    installed package found through rospkg (optional; rospkg is not rospy).
    """
    env = os.environ.get("COEXPLORE_WORLDS_DIR")
    if env:
        return Path(env)
    local = Path(__file__).resolve().parents[4] / "worlds"
    if local.is_dir():
        return local
    try:  # pragma: no cover - only in an install space
        import rospkg
        return Path(rospkg.RosPack().get_path("coexplore")) / "worlds"
    except Exception:  # noqa: BLE001 - any failure means "not installed"
        return local


def shipped_worlds() -> List[str]:
    """Names of the shipped worlds (YAML files in :func:`worlds_dir`)."""
    directory = worlds_dir()
    return sorted(p.stem for p in directory.glob("*.yaml")) if directory.is_dir() else []


def resolve_world_file(name_or_path: Union[str, os.PathLike]) -> Path:
    """The world file a name or path stands for: an existing file, else a shipped world's YAML;
    :class:`WorldError` naming the shipped worlds otherwise."""
    text = os.fspath(name_or_path)
    candidate = Path(text).expanduser()
    if paths.is_file(candidate):
        return candidate
    shipped = worlds_dir() / f"{text}.yaml"
    if os.sep not in text and not text.endswith((".yaml", ".yml")) and paths.is_file(shipped):
        return shipped
    if paths.exists(candidate) and candidate.is_dir() is False:
        try:     # a FIFO, a device: say so (reading it would block or never end)
            paths.check_regular(candidate)
        except OSError as exc:
            raise WorldError(f"{text}: {exc.strerror}") from None
    names = ", ".join(shipped_worlds()) or "none found"
    raise WorldError(f"unknown world {text!r}: not a shipped world ({names}) "
                     "and no such world file")


def load_world(name_or_path: Union[str, os.PathLike], *, resolution: Optional[float] = None,
               wall_thickness: Optional[float] = None) -> World:
    """Load a shipped world by name (``maze``, ``office``, ``open``) or a world file of any
    supported format: map_server YAML, HouseExpo JSON, Stage ``.world`` (docs/worlds.md;
    the format is told by the extension, else by the content, see :func:`detect_format`).

    ``resolution`` (m per cell, default 0.05) and ``wall_thickness`` (m, default one cell) apply
    to the formats that are rasterised on import (HouseExpo, Stage); a map_server map keeps its
    own resolution and passing them for one is an error. Raises :class:`WorldError` (a
    ``ValueError``) naming the file and field of anything malformed.
    """
    return load_source(resolve_world_file(name_or_path), resolution=resolution,
                       wall_thickness=wall_thickness)
