#!/usr/bin/python3
"""Fetch the real SLAM maps of docs/results/real_maps.md (issue 16; bench/real_maps.py).

Six public map_server maps made by SLAM: Willow Garage's building (a real one, at 0.05 and 0.1 m),
the TurtleBot3 world and two AWS RoboMaker worlds (SLAM in Gazebo), roomba_stage's arena; pinned
by git commit and checked by the sha256 of their images. They are not
committed (two small ones are test fixtures, test/data/real/); this script writes, for each,
``<name>.pgm`` (the image, byte for byte) and ``<name>.yaml`` (the source's map_server YAML with
its ``image:`` renamed, or, where the source has none, one made from the Stage world file that
loads the image: the resolution is its ``size`` over the image's width, origin 0), plus
``SOURCES.md`` (source, licence) and ``manifest.csv`` (repository, commit, path, blob id,
licence, sha256).

Where the sources come from: ``--mirror-root`` (default /work/.mirror, bare mirrors as
``owner+name/repo``), otherwise a bare clone into ``--cache`` from GitHub (as
tools/floorplans.py does). Elsewhere the same files are, e.g.::

    git clone https://github.com/ros-planning/navigation_tutorials.git
    git -C navigation_tutorials show 115e46ec9e65d49756b5d2155326ad2c1694d1e6:roomba_stage/maps/lse_arena.pgm

Usage::

    /usr/bin/python3 tools/real_maps.py --out build/real_maps        # ~1 s
    nice -n 10 /usr/bin/python3 bench/real_maps.py --maps build/real_maps --out docs/results/real_maps.md

Exit code 0 when every map was written, 2 for a source that cannot be read or an image whose
sha256 is not the pinned one (the message names the map and both digests).
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence

sys.path.insert(0, str(Path(__file__).resolve().parent))
from floorplans import GitSource, SourceError, add_source_arguments  # noqa: E402  (shared git access)
from coexplore import atomic  # noqa: E402


@dataclass(frozen=True)
class RealMap:
    """One map image (and its map_server YAML, when the source has one) at a pinned commit."""

    name: str
    repo: str                  # owner/name on GitHub
    commit: str
    image: str                 # path of the image in the repository
    sha256: str                # of the image
    licence: str
    yaml: Optional[str] = None          # path of the source's map_server YAML
    resolution: Optional[float] = None  # without a YAML: m per pixel (from the Stage world)
    note: str = ""

    @property
    def url(self) -> str:
        return f"https://github.com/{self.repo}.git"


NAV_TUTORIALS = ("ros-planning/navigation_tutorials", "115e46ec9e65d49756b5d2155326ad2c1694d1e6")

MAPS = (
    RealMap("aws_bookstore", "aws-robotics/aws-robomaker-bookstore-world",
            "ed542eb41809d5c5f1c67f32d4ba24e0e90886b3", "maps/turtlebot3_waffle_pi/map.pgm",
            "33789315d0dcbfdb4a1677cc029f87df2cdbdab6cfbdfe52ec9c2f7a953f1481",
            "MIT-0 (LICENSE: \"Permission is hereby granted, free of charge\", no attribution "
            "clause), Amazon.com, Inc.", yaml="maps/turtlebot3_waffle_pi/map.yaml",
            note="SLAM map (TurtleBot3 Waffle Pi in Gazebo) of the AWS RoboMaker bookstore world"),
    RealMap("aws_small-house", "aws-robotics/aws-robomaker-small-house-world",
            "dd44be6205b2e6577bf641300dacc1699cb2ca81", "maps/turtlebot3_waffle_pi/map.pgm",
            "4406c72e26c2ef743c8976406495bebc975327f3e322b57c8344f9076a2fe41c",
            "MIT-0 (as aws_bookstore), Amazon.com, Inc.", yaml="maps/turtlebot3_waffle_pi/map.yaml",
            note="SLAM map (TurtleBot3 Waffle Pi in Gazebo) of the AWS RoboMaker small house world"),
    RealMap("lse_arena", *NAV_TUTORIALS, "roomba_stage/maps/lse_arena.pgm",
            "0b2b639da59f2b301af41bcdb67330d6f41ae8fb2a9bf2faab071e9887cea986",
            "BSD (roomba_stage/package.xml)", yaml="roomba_stage/maps/lse_arena.yaml",
            note="roomba_stage's arena map; also test/data/real/"),
    RealMap("tb3_world", "ROBOTIS-GIT/turtlebot3", "da785b7201d317e6e2a662e41bb3d3fd50ebd503",
            "turtlebot3_navigation2/map/map.pgm",
            "57eaad9291fcf02e068cbcd1874990694838a74a3304755bae1bd7b726c4522f",
            "Apache-2.0 (LICENSE), Copyright ROBOTIS", yaml="turtlebot3_navigation2/map/map.yaml",
            note="the TurtleBot3 world's map (turtlebot3_navigation2); also test/data/real/"),
    RealMap("willow05", *NAV_TUTORIALS, "navigation_stage/stage_config/maps/willow-full-0.05.pgm",
            "8e8bf27511e14157f7dc36adc4105630a547a517f595bba546ca3db0f95dca42",
            "BSD (navigation_stage/package.xml)", resolution=0.05,
            note="Willow Garage's building (navigation_stage); resolution from stage_config/worlds/"
                 "willow-pr2-5cm.world (size 58.25 m over 1165 px)"),
    RealMap("willow10", *NAV_TUTORIALS, "navigation_stage/stage_config/maps/willow-full.pgm",
            "d34c9ab9789841d96dd549d26a7164069c4c6cbfe03f18709f0812a367fa84ca",
            "BSD (navigation_stage/package.xml)", resolution=0.1,
            note="the same building at 0.1 m; resolution from stage_config/worlds/willow-pr2.world "
                 "(size 58.4 m over 584 px)"),
)

MANIFEST_FIELDS = ("name", "repo", "url", "commit", "image", "blob", "yaml", "licence",
                   "sha256", "note")


def map_yaml(spec: RealMap, source_yaml: Optional[bytes]) -> str:
    """The map_server YAML written next to ``<name>.pgm``."""
    if source_yaml is not None:
        lines = source_yaml.decode("utf-8").splitlines()
        renamed = [f"image: {spec.name}.pgm" if line.startswith("image:") else line
                   for line in lines]
        if not any(line.startswith("image:") for line in lines):
            raise SourceError(f"{spec.repo}: {spec.yaml} has no 'image:' line")
        return "\n".join(renamed) + "\n"
    if spec.resolution is None:
        raise SourceError(f"{spec.name}: neither a source YAML nor a resolution")
    return (f"image: {spec.name}.pgm\nresolution: {spec.resolution}\norigin: [0.0, 0.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")


def fetch_map(spec: RealMap, out: Path, mirror_root: Optional[Path], cache: Path) -> Dict[str, str]:
    """Writes ``<name>.pgm`` and ``<name>.yaml`` into ``out``; returns the manifest row.
    Raises :class:`SourceError` for an unreadable source or a wrong image digest."""
    git = GitSource(spec, mirror_root, cache)
    image = git.read(spec.image)
    digest = hashlib.sha256(image).hexdigest()
    if digest != spec.sha256:
        raise SourceError(f"{spec.name}: {spec.repo}:{spec.image} at {spec.commit[:12]} has "
                          f"sha256 {digest}, expected {spec.sha256}")
    text = map_yaml(spec, git.read(spec.yaml) if spec.yaml else None)
    atomic.write_bytes(out / f"{spec.name}.pgm", image)
    atomic.write_text(out / f"{spec.name}.yaml", text)
    return {"name": spec.name, "repo": spec.repo, "url": spec.url, "commit": spec.commit,
            "image": spec.image, "blob": git.blob_id(spec.image), "yaml": spec.yaml or "",
            "licence": spec.licence, "sha256": digest, "note": spec.note}


def write_sources(rows: Sequence[Dict[str, str]], path: Path) -> None:
    lines = ["# Real SLAM maps: sources and licences (written by tools/real_maps.py)", "",
             "| map | source (repository @ commit, path) | licence | what it is |",
             "|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['name']} | [{r['repo']}](https://github.com/{r['repo']}) @ "
                     f"{r['commit'][:12]}, `{r['image']}` | {r['licence']} | {r['note']} |")
    lines += ["", "Images byte for byte (sha256 in manifest.csv); each YAML is the source's with "
              "its `image:` renamed, or, for the willow maps (no YAML upstream), made from the "
              "Stage world that loads the image (resolution = its size over the image width, "
              "origin 0)."]
    atomic.write_text(path, "\n".join(lines) + "\n")


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The tool behind the error boundary of every coexplore entry point (coexplore.errors)."""
    from coexplore.errors import boundary
    return boundary("real_maps", _main, list(sys.argv[1:] if argv is None else argv))


def _main(argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="build/real_maps",
                        help="output directory (default: %(default)s)")
    add_source_arguments(parser, "real_maps")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    mirror_root = Path(args.mirror_root) if args.mirror_root else None
    rows: List[Dict[str, str]] = []
    try:
        for spec in MAPS:
            rows.append(fetch_map(spec, out, mirror_root, Path(args.cache)))
    except SourceError as exc:
        print(f"real_maps: {exc}", file=sys.stderr)
        return 2
    with atomic.target(out / "manifest.csv") as temp, open(temp, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=MANIFEST_FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    write_sources(rows, out / "SOURCES.md")
    print(f"real_maps: {len(rows)} maps written to {out} (SOURCES.md, manifest.csv)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
