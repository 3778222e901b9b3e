#!/usr/bin/python3
"""Fetch and convert the real floor plans of the floor-plan suite (issue 15; bench/floorplans.yaml).

The plans are not committed (only a small sample, test/data/floorplans/); this script makes them
from their public sources, pinned by git commit, and writes for every plan a map_server world
(``<name>.yaml`` + ``<name>.png``, no ``starts``: the engine picks them by seed) and one row of
``manifest.csv`` (source repository, commit, path, blob id, licence, scale, the output's sha256).

Source (SOURCES below; docs/results/floorplans/README.md lists it with its licence):

- **HouseExpo** (Li et al., IROS 2020; 35,126 2D house layouts derived from SUNCG). Its JSON
  archive (TeaganLi/HouseExpo, HouseExpo/json.tar.gz) is not reachable from this project's
  machines, but the fork diesistdername/HouseExpo committed (commit c84d5eb, 2023-04-29) the
  renderings of the 100 plans of HouseExpo/map_id_100.txt by HouseExpo's own
  pseudoslam/viz/vis_maps.py: the plan polygon filled white on black, 100 px per metre
  (``meter2pixel = 100``), a 25 px black border, PNG (lossless, two grey levels). Those PNGs are
  what this script converts. With the JSON archive at hand, ``coexplore worlds import`` reads
  the same plans from their polygons (its own rasterisation, walls of a chosen thickness).

Conversion (``convert_plan``): pixels > 127 are free; the image is reduced to the suite's
resolution (0.05 m: blocks of 5 x 5 px) with a block free only when all its pixels are free
(walls stay closed, a wall 10 cm thick becomes 2-3 cells); only the largest 4-connected free
component stays free (HouseExpo plans are one polygon, so this drops at most slivers cut off
by the reduction); the image is cropped to that component plus a 5-cell solid border.

Where the sources come from: ``--mirror-root`` (default /work/.mirror, where this project's
machines keep bare mirrors as ``owner+name/repo``); otherwise the repository is cloned (bare)
into ``--cache`` from its GitHub URL. Elsewhere the same files are::

    git clone https://github.com/diesistdername/HouseExpo.git
    git -C HouseExpo show c84d5eb85c4cfb330a2af417a9ab86fb155312f7:png/<id>.png   # see manifest

Usage::

    /usr/bin/python3 tools/floorplans.py --out build/floorplans          # all 100 plans, ~10 s
    /usr/bin/python3 tools/floorplans.py --out /tmp/fp --limit 3

Exit code 0 when every plan was written, 1 when some were excluded (listed with the reason),
2 for a source that cannot be read.
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import io
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from PIL import Image
from scipy import ndimage

from coexplore import atomic

#: Output resolution of every converted plan (the shipped worlds' resolution).
RESOLUTION = 0.05
#: Solid cells around the plan's free space in the converted image.
BORDER_CELLS = 5
#: A plan whose free area is below this (m^2) is excluded (too small for 5 robots' starts).
MIN_FREE_AREA_M2 = 10.0


@dataclass(frozen=True)
class Source:
    """One pinned collection of floor-plan images in a public git repository."""

    name: str           # prefix of the world names
    repo: str           # owner/name on GitHub
    commit: str         # full commit id the files are read at
    directory: str      # folder of the plan images in that commit
    ids_file: str       # file listing the plan ids (one per line), in the same commit
    metres_per_pixel: float
    licence: str
    citation: str

    @property
    def url(self) -> str:
        return f"https://github.com/{self.repo}.git"


SOURCES: Tuple[Source, ...] = (
    Source(
        name="he",
        repo="diesistdername/HouseExpo",
        commit="c84d5eb85c4cfb330a2af417a9ab86fb155312f7",
        directory="png",
        ids_file="HouseExpo/map_id_100.txt",
        metres_per_pixel=0.01,
        licence="MIT (LICENSE of TeaganLi/HouseExpo, kept in the fork: Copyright (c) 2019 "
                "Tingguang Li); the layouts derive from SUNCG (Song et al. 2017)",
        citation="T. Li, D. Ho, C. Li, D. Zhu, C. Wang, M. Q.-H. Meng: HouseExpo: A Large-scale "
                 "2D Indoor Layout Dataset for Learning-based Algorithms on Mobile Robots, "
                 "IROS 2020 (arXiv:1903.09845)",
    ),
)

MANIFEST_FIELDS = ("name", "source_id", "status", "reason", "repo", "url", "commit", "path",
                   "blob", "licence", "metres_per_pixel", "resolution", "width_cells",
                   "height_cells", "free_area_m2", "png_sha256")


class SourceError(RuntimeError):
    """A source repository, commit or file cannot be read."""


class PlanError(ValueError):
    """A plan image cannot be converted (the message says why)."""


# ---------------------------------------------------------------------------------------------
# git access


class GitSource:
    """Read files of one repository at one commit (a bare mirror or a bare clone)."""

    def __init__(self, source: Source, mirror_root: Optional[Path], cache: Path) -> None:
        self.source = source
        self.git_dir = self._locate(mirror_root, cache)
        if self._git("cat-file", "-t", source.commit, check=False).strip() != b"commit":
            raise SourceError(f"{source.repo}: commit {source.commit} not in {self.git_dir}")

    def _locate(self, mirror_root: Optional[Path], cache: Path) -> Path:
        slug = self.source.repo.replace("/", "+")
        if mirror_root is not None:
            candidate = mirror_root / slug / "repo"
            if candidate.is_dir():
                return candidate
        target = cache / slug
        if not target.is_dir():
            cache.mkdir(parents=True, exist_ok=True)
            proc = subprocess.run(["git", "clone", "--bare", "--quiet", self.source.url,
                                   str(target)], capture_output=True)
            if proc.returncode != 0:
                raise SourceError(f"{self.source.repo}: git clone {self.source.url} failed: "
                                  f"{proc.stderr.decode(errors='replace').strip()}")
        return target

    def _git(self, *args: str, check: bool = True) -> bytes:
        proc = subprocess.run(["git", "--git-dir", str(self.git_dir), *args],
                              capture_output=True)
        if check and proc.returncode != 0:
            raise SourceError(f"{self.source.repo}: git {' '.join(args)}: "
                              f"{proc.stderr.decode(errors='replace').strip()}")
        return proc.stdout

    def blob_id(self, path: str) -> str:
        """The blob id of ``path`` at the pinned commit."""
        out = self._git("rev-parse", f"{self.source.commit}:{path}").decode().strip()
        return out

    def read(self, path: str) -> bytes:
        """The content of ``path`` at the pinned commit (a git blob; absent blobs raise)."""
        return self._git("show", f"{self.source.commit}:{path}")

    def plan_ids(self) -> List[str]:
        text = self.read(self.source.ids_file).decode()
        return [line.strip() for line in text.splitlines() if line.strip()]


# ---------------------------------------------------------------------------------------------
# conversion


def convert_plan(pixels: np.ndarray, metres_per_pixel: float,
                 resolution: float = RESOLUTION) -> np.ndarray:
    """A floor-plan raster (white = free) as a grid at ``resolution``: True = free.

    ``pixels``: 2D array of grey levels (rows top-down, as in the image). A cell of the output
    covers ``resolution / metres_per_pixel`` pixels per side (must be an integer >= 1) and is free
    only when all of them are (> 127), so thin walls never open. The largest 4-connected free
    component is kept (everything else becomes solid), cropped with ``BORDER_CELLS`` of solid
    border. Raises :class:`PlanError` for a non-2D array, a non-integer factor or no free cell.
    """
    if pixels.ndim != 2 or min(pixels.shape) == 0:
        raise PlanError(f"expected a 2D grey image, got shape {pixels.shape}")
    factor_f = resolution / metres_per_pixel
    factor = int(round(factor_f))
    if factor < 1 or abs(factor - factor_f) > 1e-6:
        raise PlanError(f"resolution {resolution} m is not a whole multiple of the image's "
                        f"{metres_per_pixel} m per pixel")
    free_px = pixels > 127
    rows, cols = free_px.shape[0] // factor, free_px.shape[1] // factor
    if rows == 0 or cols == 0:
        raise PlanError(f"image of {pixels.shape[1]} x {pixels.shape[0]} px is smaller than one "
                        f"cell of {factor} px")
    blocks = free_px[:rows * factor, :cols * factor].reshape(rows, factor, cols, factor)
    free = blocks.all(axis=(1, 3))
    labels, count = ndimage.label(free)   # 4-connectivity
    if count == 0:
        raise PlanError("no free cell after reducing to the grid")
    sizes = np.bincount(labels.ravel())[1:]
    keep = labels == (int(np.argmax(sizes)) + 1)
    r_idx, c_idx = np.nonzero(keep)
    r0, r1 = r_idx.min(), r_idx.max() + 1
    c0, c1 = c_idx.min(), c_idx.max() + 1
    return np.pad(keep[r0:r1, c0:c1], BORDER_CELLS, constant_values=False)


def png_bytes(free: np.ndarray) -> bytes:
    """The map_server image of a free mask: free 254, solid 0 (trinary reads 254 as free)."""
    image = Image.fromarray(np.where(free, 254, 0).astype(np.uint8), mode="L")
    buffer = io.BytesIO()
    image.save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def world_yaml(name: str, source: Source, path: str, blob: str, resolution: float) -> str:
    """The map_server YAML of a converted plan, its provenance in comments."""
    return (f"# {name}: a real floor plan converted by tools/floorplans.py (issue 15).\n"
            f"# Source: {source.url} commit {source.commit} path {path} (blob {blob}).\n"
            f"# Licence: {source.licence}.\n"
            f"# Cite: {source.citation}.\n"
            f"# No starts: the engine chooses them by seed (World.starts_for).\n"
            f"image: {name}.png\n"
            f"resolution: {resolution}\n"
            f"origin: [0.0, 0.0, 0.0]\n"
            f"negate: 0\n"
            f"occupied_thresh: 0.65\n"
            f"free_thresh: 0.196\n"
            f"mode: trinary\n")


def convert_source(git: GitSource, out: Path, resolution: float,
                   limit: Optional[int] = None) -> List[Dict[str, object]]:
    """Convert every plan of one source into ``out``; one manifest row per plan."""
    source = git.source
    rows: List[Dict[str, object]] = []
    ids = git.plan_ids()
    if limit is not None:
        ids = ids[:limit]
    names = set()
    for plan_id in ids:
        name = f"{source.name}_{plan_id[:8]}"
        if name in names:
            raise SourceError(f"{source.repo}: two plans named {name}; lengthen the prefix")
        names.add(name)
        path = f"{source.directory}/{plan_id}.png"
        row: Dict[str, object] = {
            "name": name, "source_id": plan_id, "repo": source.repo, "url": source.url,
            "commit": source.commit, "path": path, "licence": source.licence,
            "metres_per_pixel": source.metres_per_pixel, "resolution": resolution,
            "status": "ok", "reason": ""}
        try:
            row["blob"] = git.blob_id(path)
            with Image.open(io.BytesIO(git.read(path))) as image:
                pixels = np.asarray(image.convert("L"))
            free = convert_plan(pixels, source.metres_per_pixel, resolution)
            area = float(free.sum()) * resolution ** 2
            row.update(height_cells=free.shape[0], width_cells=free.shape[1],
                       free_area_m2=round(area, 2))
            if area < MIN_FREE_AREA_M2:
                raise PlanError(f"free area {area:.1f} m^2 < {MIN_FREE_AREA_M2} m^2")
        except (SourceError, PlanError, OSError) as exc:
            row.update(status="excluded", reason=str(exc))
            rows.append(row)
            continue
        data = png_bytes(free)
        atomic.write_bytes(out / f"{name}.png", data)
        atomic.write_text(out / f"{name}.yaml", world_yaml(name, source, path, row["blob"],
                                                              resolution))
        row["png_sha256"] = hashlib.sha256(data).hexdigest()
        rows.append(row)
    return rows


def write_manifest(rows: Sequence[Dict[str, object]], path: Path) -> None:
    with atomic.target(path) as temp, open(temp, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=MANIFEST_FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in MANIFEST_FIELDS})


def add_source_arguments(parser: argparse.ArgumentParser, cache_name: str) -> None:
    """``--mirror-root`` and ``--cache``: where a tool's pinned sources are read from."""
    parser.add_argument("--mirror-root", default="/work/.mirror",
                        help="directory of bare mirrors owner+name/repo (default: %(default)s; "
                             "used when present)")
    parser.add_argument("--cache", default=os.path.expanduser(f"~/.cache/coexplore/{cache_name}"),
                        help="where sources are cloned when no mirror has them "
                             "(default: %(default)s)")


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The tool behind the error boundary of every coexplore entry point (coexplore.errors)."""
    from coexplore.errors import boundary
    return boundary("floorplans", _main, list(sys.argv[1:] if argv is None else argv))


def _main(argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="build/floorplans",
                        help="output directory of the worlds and manifest.csv "
                             "(default: %(default)s)")
    add_source_arguments(parser, "floorplans")
    parser.add_argument("--resolution", type=float, default=RESOLUTION,
                        help="m per cell of the worlds (default: %(default)s)")
    parser.add_argument("--limit", type=int, default=None, help="plans per source (default: all)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    mirror_root = Path(args.mirror_root) if args.mirror_root else None
    rows: List[Dict[str, object]] = []
    try:
        for source in SOURCES:
            git = GitSource(source, mirror_root, Path(args.cache))
            rows.extend(convert_source(git, out, args.resolution, args.limit))
    except SourceError as exc:
        print(f"floorplans: {exc}", file=sys.stderr)
        return 2
    write_manifest(rows, out / "manifest.csv")
    excluded = [r for r in rows if r["status"] != "ok"]
    print(f"floorplans: {len(rows) - len(excluded)} plans written to {out} "
          f"({len(excluded)} excluded), manifest {out / 'manifest.csv'}")
    for row in excluded:
        print(f"  excluded {row['name']}: {row['reason']}", file=sys.stderr)
    return 1 if excluded else 0


if __name__ == "__main__":
    sys.exit(main())
