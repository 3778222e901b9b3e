#!/usr/bin/python3
"""World import benchmark (issue 15 item 3). Prints numbers; asserts nothing.

Times, in one process, best and median over repeats (ms, printed as best/median):
  - HouseExpo plans (comb houses of test/data/make_houseexpo_fixtures.py with 3, 8 and 24
    rooms, and any real HouseExpo JSON files given with --houseexpo) at 0.05 and 0.1 m:
    load_world (parse + rasterise) vs a simple reference rasteriser in the same process
    (matplotlib point-in-polygon + brute-force distance of every cell to every edge);
  - Stage worlds (test/data/stage_rooms.world, and any given with --stage) at 0.05 m;
  - the whole 'coexplore worlds import' of one plan (load + 8 seeded starts + YAML/PNG written).
Run: source build/ws/devel/setup.bash && /usr/bin/python3 bench/import_bench.py
     [--repeats 20] [--houseexpo F.json ...] [--stage W.world ...]
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Optional, Sequence

import numpy as np
from matplotlib.path import Path as MplPath

from coexplore.errors import main_of
from coexplore.sim.importers import load_world
from coexplore.sim.importers.cli import import_world
from coexplore.sim.importers.houseexpo import parse_houseexpo

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "test" / "data"
_spec = importlib.util.spec_from_file_location("fx", DATA / "make_houseexpo_fixtures.py")
fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fixtures)


def timed(fn, repeats: int) -> str:
    """``"best/median"`` ms over ``repeats`` calls (after one warm-up call): on a shared machine
    the best is the cost of the work, the median includes waiting for a core."""
    fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return f"{min(samples) * 1e3:.2f}/{statistics.median(samples) * 1e3:.1f}"


def best(text: str) -> float:
    return float(text.split("/")[0])


def reference_grid(path: Path, resolution: float) -> np.ndarray:
    """The HouseExpo conversion done the simple way: every cell centre against the polygon
    and against every edge."""
    plan = parse_houseexpo(path, path.read_text())
    verts = plan["verts"]
    pen = resolution / 2
    lo = np.floor(verts.min(axis=0) / resolution) - 1
    hi = np.ceil(verts.max(axis=0) / resolution) + 1
    w, h = int(hi[0] - lo[0]), int(hi[1] - lo[1])
    xs = lo[0] * resolution + (np.arange(w) + 0.5) * resolution
    ys = lo[1] * resolution + (np.arange(h) + 0.5) * resolution
    px, py = np.meshgrid(xs, ys)
    pts = np.column_stack([px.ravel(), py.ravel()])
    inside = MplPath(verts).contains_points(pts)
    dist = np.full(len(pts), np.inf)
    for a, b in zip(verts, np.roll(verts, -1, axis=0)):
        d = b - a
        if not d.any():
            continue
        t = np.clip(((pts - a) @ d) / (d @ d), 0, 1)
        dist = np.minimum(dist, np.hypot(*(pts - a - t[:, None] * d).T))
    return (inside & (dist >= pen - 1e-6 * resolution)).reshape(h, w)   # ties: free inside


def _main(argv: Sequence[str]) -> Optional[int]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--houseexpo", nargs="*", default=[], help="real HouseExpo JSON files")
    ap.add_argument("--stage", nargs="*", default=[], help="Stage .world files")
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="import_bench_"))
    plans = []
    for rooms in (3, 8, 24):
        path = tmp / f"comb{rooms}.json"
        path.write_text(json.dumps(fixtures.comb_house(rooms, doors=[0.37] * rooms)))
        plans.append((f"comb {rooms} rooms", path))
    plans += [(Path(p).name, Path(p)) for p in args.houseexpo]

    print("HouseExpo JSON -> grid (ms best/median over %d repeats; ratio of the bests)"
          % args.repeats)
    print(f"{'plan':28s} {'verts':>6s} {'res':>5s} {'cells':>9s} {'load_world':>12s} "
          f"{'reference':>14s} {'ratio':>6s} {'agree':>6s}")
    for label, path in plans:
        verts = len(json.loads(path.read_text())["verts"])
        for res in (0.05, 0.1):
            world = load_world(path, resolution=res)
            ours = timed(lambda: load_world(path, resolution=res), args.repeats)
            ref = timed(lambda: reference_grid(path, res), max(1, args.repeats // 10))
            agree = np.mean(reference_grid(path, res) == world.free_mask)
            print(f"{label:28s} {verts:6d} {res:5.2f} {world.grid.size:9d} {ours:>12s} "
                  f"{ref:>14s} {best(ref) / best(ours):5.0f}x {agree:6.4f}")

    print("\nStage .world -> grid at 0.05 m (ms best/median)")
    for path in [DATA / "stage_rooms.world"] + [Path(p) for p in args.stage]:
        world = load_world(path)
        ms = timed(lambda: load_world(path), args.repeats)
        print(f"{path.name:28s} cells {world.grid.size:9d}  robots {len(world.starts):4d}  "
              f"{ms:>14s}")

    print("\ncoexplore worlds import (load + 8 seeded starts + YAML/PNG), ms best/median")
    for label, path in plans[:2]:
        ms = timed(lambda: import_world(path, tmp / "out", seed=0), max(1, args.repeats // 2))
        print(f"{label:28s} {ms:>14s}")


main = main_of("bench/import_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
