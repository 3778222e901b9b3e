#!/usr/bin/python3
"""Simulator and engine benchmark (issue 4). Prints numbers against the targets; asserts nothing.

1. Ray casting: wall time of one 683-beam, 240 degree, 10.6 m scan (``RayCaster.scan`` through
   the Python binding, i.e. including the call overhead) at random free poses of the shipped
   worlds, and of one scan integration.                                 target <= 0.25 ms/scan
2. Engine real-time factor on office with 5 robots, planning included (sim time / wall time of
   whole ``Episode.run()`` calls to completion, several seeds).          target >= 100x
2b. Mapping, fidelity stage vs ideal: one scan integrated through ``TeamMap.integrate`` (robot
   map, team-map merge and inflation layer updated) with 5 robots on office, log-odds
   (``stage``: MapMerge counts, clearable inflation, ever-known mask) against monotone
   (``ideal``), the same scans in the same process (whole runs under both profiles: 4.)
3. Scale: a generated 4000 x 4000-cell office (coexplore.sim.procedural.office_grid, 200 x 200 m)
   with 50 robots scattered over it, ``map_mode=shared`` (one team map instead of 50 copies) and
   ``distance_downsample=4`` (distances on a 4x coarser layer), run for ``--big-time``
   sim seconds in a child process whose peak RSS is read from getrusage.
                                                      target >= 1x real time, peak <= 1.5 GB
   The scale run uses the default profile, fidelity=stage (robots are solid discs).
4. Fidelity cost (issue 10): ``stage`` against ``ideal`` in one process, alternating, on office
   with 5 robots: (a) the simulator alone (5 robots wandering under seeded cmd_vel for 60 s of
   sim time: motion, collision, lidar, mapping), (b) whole episodes (planning included; as the
   two profiles explore differently, compared per simulated second), and (c) one scan that also
   sees 5 / 50 robots' discs against one that sees the grid only.       target stage <= 1.5x ideal
5. Big building (issue 16): a generated 90 x 70 m office (1400 x 1800 cells at 0.05 m,
   coexplore.sim.procedural.office_grid), 3 robots, a ``--building-time`` s episode (3600 by
   default) with the default parameters and with ``distance_downsample=4`` (``--building-downsample
   K ...`` for others), in child processes;
   sim time over wall time and over the child's CPU time (on a shared machine the CPU figure is
   the one to compare), the frontier cycle's CPU per phase, with ``--building-profile`` where the
   time goes (cProfile, top entries), with ``--reference DIR`` the same runs on an older build
   (alternating) and the CPU ratio old / new.
                                                                         target >= 50x real time

Run: source <ws>/devel/setup.bash && /usr/bin/python3 bench/sim_bench.py [--quick] [--skip-big]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from coexplore import _core
from coexplore.errors import main_of
from coexplore.sim import Episode, load_world

BIG_SIZE = 4000
BIG_ROBOTS = 50


def random_free_poses(world, n: int, rng: np.random.Generator) -> list:
    """``n`` random poses (x, y, yaw) where a 0.18 m robot fits in ``world``."""
    checker = _core.FootprintChecker(world.grid, world.resolution)
    free = np.argwhere(world.free_mask)
    poses = []
    while len(poses) < n:
        r, c = free[rng.integers(len(free))]
        x, y = (c + 0.5) * world.resolution, (r + 0.5) * world.resolution
        if not checker.collides(x, y, 0.18):
            poses.append((x, y, rng.uniform(-math.pi, math.pi)))
    return poses


def bench_ray_casting(scans: int) -> None:
    print("== ray casting (683 beams, 240 deg, 10.6 m) ==")
    for name in ("office", "maze", "open"):
        world = load_world(name)
        caster = _core.RayCaster(world.grid, world.resolution)
        integrator = _core.ScanIntegrator(world.resolution)
        poses = random_free_poses(world, 200, np.random.default_rng(0))
        for pose in poses[:20]:
            caster.scan(*pose)          # warm up
        # Median over blocks: the VM is shared, a median shrugs off other jobs' bursts.
        blocks = 5
        per_block = max(1, scans // blocks)
        cast_times, integrate_times, ranges = [], [], []
        grid = np.full(world.grid.shape, -1, dtype=np.int8)
        for b in range(blocks):
            t0 = time.perf_counter()
            block = [caster.scan(*poses[(b * per_block + k) % len(poses)]) for k in range(per_block)]
            cast_times.append((time.perf_counter() - t0) / per_block * 1e3)
            t0 = time.perf_counter()
            for k in range(per_block):
                integrator.integrate(grid, *poses[(b * per_block + k) % len(poses)], block[k])
            integrate_times.append((time.perf_counter() - t0) / per_block * 1e3)
            ranges.extend(block)
        cast_ms, integrate_ms = float(np.median(cast_times)), float(np.median(integrate_times))
        hits = float(np.mean([np.mean(r < 10.6) for r in ranges[:200]]))
        print(f"{name:7s} cast {cast_ms:.3f} ms/scan (median of {blocks} blocks, min "
              f"{min(cast_times):.3f}; target <= 0.25: {'ok' if cast_ms <= 0.25 else 'MISSED'}), "
              f"integrate {integrate_ms:.3f} ms/scan, {hits:.0%} of beams hit")


def bench_mapping(scans: int) -> None:
    from coexplore.sim import SimParams
    from coexplore.sim.mapping import TeamMap
    print("== mapping: TeamMap.integrate, office, 5 robots, stage (log-odds) vs ideal (monotone) ==")
    world = load_world("office")
    caster = _core.RayCaster(world.grid, world.resolution)
    poses = random_free_poses(world, 400, np.random.default_rng(1))
    ranges = [caster.scan(*p) for p in poses]
    per_scan = {}
    for fidelity in ("ideal", "stage"):
        times = []
        for b in range(5):   # median over fresh maps: early scans change many cells, later few
            tm = TeamMap(world.grid.shape, world.resolution, 5, SimParams(fidelity=fidelity))
            t0 = time.perf_counter()
            for k in range(scans):
                tm.integrate(k % 5, *poses[(b * 37 + k) % len(poses)], ranges[(b * 37 + k) % len(poses)])
            times.append((time.perf_counter() - t0) / scans * 1e3)
        per_scan[fidelity] = float(np.median(times))
    print(f"per scan: ideal {per_scan['ideal']:.3f} ms, stage {per_scan['stage']:.3f} ms "
          f"(ratio {per_scan['stage'] / per_scan['ideal']:.2f}; median of 5 sequences of {scans} scans)")


def bench_engine(seeds: int, repeats: int) -> None:
    print("== engine on office, 5 robots, coexplore, planning included ==")
    factors, best = [], []
    for seed in range(seeds):
        runs = [Episode("office", "coexplore", 5, seed, start_jitter=0.3).run().summary()
                for _ in range(repeats)]
        walls = [s["wall_time"] for s in runs]
        s = runs[int(np.argmin(walls))]
        factor = s["sim_time"] / float(np.median(walls))
        factors.append(factor)
        best.append(s["sim_time"] / min(walls))
        print(f"seed {seed}: {s['sim_time']:.0f} s sim in {np.median(walls):.2f} s wall "
              f"(median of {repeats}) = {factor:.0f}x real time, best {best[-1]:.0f}x "
              f"(completed {s['completed']}, coverage {s['final_coverage']:.3f}, planning cycle "
              f"p50 {s['cycle_ms_p50']:.1f} ms, p95 {s['cycle_ms_p95']:.1f} ms, "
              f"{s['plans']} path plans)")
    total = float(np.mean(factors))
    print(f"mean {total:.0f}x (best runs {np.mean(best):.0f}x), min {min(factors):.0f}x real time "
          f"(target >= 100x: {'ok' if total >= 100 else 'MISSED'})")


def _wander(fidelity: str, seed: int, sim_time: float) -> float:
    """CPU seconds of ``sim_time`` of 5 robots on office under seeded random cmd_vel (changed
    every second), no planner: the simulator's own cost (CPU time: the machine is shared)."""
    from coexplore.sim import SimParams
    from coexplore.sim.simulator import Simulator
    world = load_world("office")
    sim = Simulator(world, world.starts[:5], SimParams(fidelity=fidelity), noise_seed=seed)
    rng = np.random.default_rng(seed)
    t0 = time.process_time()
    for _ in range(int(round(sim_time))):
        for i in range(5):
            sim.set_cmd_vel(i, (float(rng.uniform(-0.2, 0.45)), float(rng.uniform(-0.2, 0.2)),
                                float(rng.uniform(-0.5, 0.5))))
        sim.step(1.0)
    return time.process_time() - t0


def bench_fidelity(seeds: int, repeats: int) -> None:
    print("== fidelity: stage vs ideal, office, 5 robots (same process, alternating) ==")
    walls = {"ideal": [], "stage": []}
    for seed in range(seeds):
        for _ in range(repeats):
            for fidelity in ("ideal", "stage"):
                walls[fidelity].append(_wander(fidelity, seed, 60.0))
    sim_ratio = float(np.median(walls["stage"]) / np.median(walls["ideal"]))
    print(f"(a) simulator alone, 60 s sim: ideal {np.median(walls['ideal']):.3f} s, stage "
          f"{np.median(walls['stage']):.3f} s CPU (medians of {len(walls['stage'])}) = "
          f"{sim_ratio:.2f}x (target <= 1.5x: {'ok' if sim_ratio <= 1.5 else 'MISSED'})")
    per_sim = {"ideal": [], "stage": []}
    for seed in range(seeds):
        for _ in range(repeats):
            for fidelity in ("ideal", "stage"):
                cpu0 = time.process_time()
                s = Episode("office", "coexplore", 5, seed, start_jitter=0.3,
                            fidelity=fidelity).run().summary()
                per_sim[fidelity].append((time.process_time() - cpu0) / s["sim_time"])
                last = s
        print(f"seed {seed}: stage {last['sim_time']:.0f} s sim, completed "
              f"{last['completed']}, coverage {last['final_coverage']:.3f}, proximity "
              f"{last['proximity_fraction']:.2f}, {last['robot_blocks']} robot blocks")
    ep_ratio = float(np.median(per_sim["stage"]) / np.median(per_sim["ideal"]))
    print(f"(b) episodes: ideal {1 / np.median(per_sim['ideal']):.0f}x, stage "
          f"{1 / np.median(per_sim['stage']):.0f}x real time per CPU second = stage costs "
          f"{ep_ratio:.2f}x ideal per sim second (target <= 1.5x: "
          f"{'ok' if ep_ratio <= 1.5 else 'MISSED'})")
    world = load_world("office")
    caster = _core.RayCaster(world.grid, world.resolution, edge_is_wall=True)
    checker = _core.FootprintChecker(world.grid, world.resolution)
    rng = np.random.default_rng(1)
    free = np.argwhere(world.free_mask)
    for n in (5, 50):
        bodies = _core.DiscBodies(*world.grid.shape, world.resolution)
        points = []
        while len(points) < n:   # robots scattered over the free space, not overlapping
            r, c = free[rng.integers(len(free))]
            x, y = (c + 0.5) * world.resolution, (r + 0.5) * world.resolution
            if not checker.collides(x, y, 0.18) and \
                    all(math.hypot(x - px, y - py) >= 0.36 for px, py in points):
                points.append((x, y))
                bodies.add(x, y, 0.18)
        poses = [(*points[k % n], float(rng.uniform(-math.pi, math.pi))) for k in range(200)]
        times = {"grid": [], "bodies": []}
        for _ in range(5):
            t0 = time.process_time()
            for pose in poses:
                caster.scan(*pose)
            times["grid"].append((time.process_time() - t0) / len(poses) * 1e3)
            t0 = time.process_time()
            for k, pose in enumerate(poses):
                caster.scan(*pose, bodies, k % n)
            times["bodies"].append((time.process_time() - t0) / len(poses) * 1e3)
        g, b = float(np.median(times["grid"])), float(np.median(times["bodies"]))
        print(f"(c) scan from a robot among {n}: grid only {g:.3f} ms, with the other robots' "
              f"discs {b:.3f} ms ({b / g:.2f}x)")


def big_child(sim_time: float) -> None:
    """Runs in a child process: the scale benchmark, printing one JSON line."""
    from coexplore.sim.procedural import office_grid
    from coexplore.sim.world import World
    t0 = time.perf_counter()
    grid = office_grid(BIG_SIZE, BIG_SIZE, 0)
    world = World(name=f"office{BIG_SIZE}", path=Path(f"<office_grid({BIG_SIZE}, {BIG_SIZE}, 0)>"),
                  grid=grid, resolution=0.05)
    checker = _core.FootprintChecker(grid, world.resolution)
    rng = np.random.default_rng(0)
    free = np.argwhere(grid == 0)
    starts = []
    while len(starts) < BIG_ROBOTS:
        r, c = free[rng.integers(len(free))]
        x, y = (c + 0.5) * world.resolution, (r + 0.5) * world.resolution
        apart = all(math.hypot(x - sx, y - sy) >= 1.0 for sx, sy, _ in starts)   # solid robots
        if apart and not checker.collides(x, y, 0.4):
            starts.append((float(x), float(y), float(rng.uniform(-math.pi, math.pi))))
    episode = Episode(world, "coexplore", BIG_ROBOTS, 0, starts=starts, max_time=sim_time,
                      map_mode="shared", distance_downsample=4)
    setup = time.perf_counter() - t0
    cpu0 = time.process_time()
    s = episode.run().summary()
    cpu = time.process_time() - cpu0
    assert s["params"]["fidelity"] == "stage"
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps({"setup_s": setup, "sim_time": s["sim_time"], "wall_time": s["wall_time"],
                      "coverage": s["final_coverage"], "completed": s["completed"],
                      "cycle_ms_p50": s["cycle_ms_p50"], "cycle_ms_p95": s["cycle_ms_p95"],
                      "plans": s["plans"], "peak_mb": peak_mb, "cpu_s": cpu,
                      "proximity_fraction": s["proximity_fraction"],
                      "robot_blocks": s["robot_blocks"]}))


def bench_big(sim_time: float) -> None:
    print(f"== scale: {BIG_SIZE} x {BIG_SIZE} cells, {BIG_ROBOTS} robots, map_mode=shared, "
          f"distance_downsample=4, {sim_time:.0f} s sim ==")
    proc = subprocess.run([sys.executable, __file__, "--big-child", str(sim_time)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        print("scale run failed:\n" + proc.stderr[-2000:])
        return
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    factor = r["sim_time"] / r["wall_time"]
    # On a shared machine the wall clock counts other jobs too; the run's own CPU time is what
    # one quiet core would take.
    cpu_factor = r["sim_time"] / r["cpu_s"]
    print(f"{r['sim_time']:.0f} s sim in {r['wall_time']:.1f} s wall = {factor:.2f}x real time "
          f"(target >= 1x: {'ok' if factor >= 1 else 'MISSED'}); {r['cpu_s']:.1f} s CPU = "
          f"{cpu_factor:.2f}x per CPU second; coverage {r['coverage']:.3f}; proximity "
          f"{r['proximity_fraction']:.3f}, {r['robot_blocks']} robot blocks; "
          f"planning cycle p50 {r['cycle_ms_p50']:.0f} ms, p95 {r['cycle_ms_p95']:.0f} ms; "
          f"{r['plans']} path plans; world set-up {r['setup_s']:.1f} s")
    print(f"peak memory {r['peak_mb']:.0f} MB (target <= 1536 MB: "
          f"{'ok' if r['peak_mb'] <= 1536 else 'MISSED'})")


def building_world():
    """The big building: office_grid(1400, 1800, 0) at 0.05 m (90 x 70 m, 2.5 M cells)."""
    from coexplore.sim.procedural import office_grid
    from coexplore.sim.world import World
    return World(name="building90x70", path=Path("<office_grid(1400, 1800, 0)>"),
                 grid=office_grid(1400, 1800, 0), resolution=0.05)


def building_child(sim_time: float, overrides: str, profile: bool) -> None:
    """Runs in a child process: the big-building case, printing one JSON line. Written against
    the engine API that old builds have too (``--reference`` runs it on one)."""
    import cProfile
    import io
    import pstats
    from coexplore.sim.params import parse_param_overrides
    params = parse_param_overrides([o for o in overrides.split(",") if o])
    episode = Episode(building_world(), "coexplore", 3, 0, max_time=sim_time, **params)
    profiler = cProfile.Profile() if profile else None
    cpu0 = time.process_time()
    if profiler:
        profiler.enable()
    s = episode.run().summary()
    if profiler:
        profiler.disable()
    cpu = time.process_time() - cpu0
    top = []
    if profiler:
        out = io.StringIO()
        pstats.Stats(profiler, stream=out).sort_stats("tottime").print_stats(10)
        top = [line.strip() for line in out.getvalue().splitlines()
               if line.strip() and line.strip()[0].isdigit()][:10]
    cycle = getattr(episode, "_cycle", None)
    phases = cycle.timings() if cycle is not None and hasattr(cycle, "timings") else {}
    print(json.dumps({"params": params, "sim_time": s["sim_time"], "wall_time": s["wall_time"],
                      "cpu_time": cpu, "completed": s["completed"],
                      "coverage": s["final_coverage"], "achievable": s["achievable_coverage"],
                      "cycle_ms_p50": s["cycle_ms_p50"], "cycle_ms_p95": s["cycle_ms_p95"],
                      "goals_sent": s["goals_sent"], "distance_total": s["distance_total"],
                      "phases": phases, "top": top}))


def reference_env(reference: str) -> Dict[str, str]:
    """The environment of a child that runs the older build at ``reference`` (its
    ``dist-packages`` directory): that first on PYTHONPATH, and its workspace's ``lib`` (where its
    libcoexplore_core.so is) first on LD_LIBRARY_PATH, which the loader searches before the
    module's own RUNPATH: with this build's library the old module would crash."""
    env = dict(os.environ)
    env["PYTHONPATH"] = reference + os.pathsep + env.get("PYTHONPATH", "")
    lib = Path(reference).resolve().parents[1]
    if (lib / "libcoexplore_core.so").exists():
        env["LD_LIBRARY_PATH"] = str(lib) + os.pathsep + env.get("LD_LIBRARY_PATH", "")
    return env


def office_child(seeds: int, fidelity: str) -> None:
    """Runs in a child process: office, 5 robots, coexplore, start jitter 0.3, seeds 0..seeds-1
    (one warm-up run first, outside the timing); prints sim and CPU seconds as one JSON line."""
    Episode("office", "coexplore", 5, 0, start_jitter=0.3, fidelity=fidelity).run()
    sim, cpu = 0.0, 0.0
    for seed in range(seeds):
        t0 = time.process_time()
        s = Episode("office", "coexplore", 5, seed, start_jitter=0.3, fidelity=fidelity).run().summary()
        cpu += time.process_time() - t0
        sim += s["sim_time"]
    print(json.dumps({"sim_time": sim, "cpu_time": cpu}))


def bench_office_reference(reference: str, repeats: int, seeds: int = 3) -> None:
    """The engine row (2.) per CPU second under both fidelities, this code against the older
    build at ``reference``, alternating child processes; the best of ``repeats`` each."""
    print(f"== engine on office, 5 robots, coexplore, seeds 0-{seeds - 1}, per CPU second, new vs "
          f"old code; load average {'/'.join(f'{x:.1f}' for x in os.getloadavg())} ==")
    for fidelity in ("stage", "ideal"):
        best: Dict[str, float] = {}
        for k in range(repeats):
            for name, path in ([("new", ""), ("old", reference)] if k % 2 == 0
                               else [("old", reference), ("new", "")]):
                env = reference_env(path) if path else dict(os.environ)
                proc = subprocess.run([sys.executable, __file__, "--office-child", str(seeds),
                                       "--office-fidelity", fidelity],
                                      capture_output=True, text=True, env=env)
                if proc.returncode != 0:
                    print(f"[{name}] office run failed:\n" + proc.stderr[-2000:])
                    continue
                r = json.loads(proc.stdout.strip().splitlines()[-1])
                factor = r["sim_time"] / r["cpu_time"]
                best[name] = max(best.get(name, 0.0), factor)
                print(f"[{fidelity}, {name} code] {r['sim_time']:.0f} s sim in {r['cpu_time']:.2f} s "
                      f"CPU = {factor:.0f}x real time", flush=True)
        if "new" in best and "old" in best:
            print(f"[{fidelity}] best new {best['new']:.0f}x, old {best['old']:.0f}x: "
                  f"{best['new'] / best['old']:.2f}x (target >= 100x: "
                  f"{'ok' if best['new'] >= 100 else 'MISSED'})", flush=True)


def bench_building(sim_time: float, reference: str = "", repeats: int = 1,
                   profile: bool = False, variants=("", "distance_downsample=4")) -> None:
    """Big building (5.): each variant in a child process, ``repeats`` times; with ``reference``
    (a directory whose ``coexplore`` package is an older build) the same runs of the old code
    alternate with the new ones, and the ratio of their CPU times is printed. The two must make
    the same run (coverage, goals, distance are compared)."""
    print(f"== big building: 90 x 70 m at 0.05 m (1400 x 1800 cells), 3 robots, {sim_time:.0f} s "
          f"sim{' (cProfile on: slower)' if profile else ''}; load average "
          f"{'/'.join(f'{x:.1f}' for x in os.getloadavg())} ==")
    codes = [("new", None)] + ([("old", reference)] if reference else [])
    for overrides in variants:
        cpu: Dict[str, List[float]] = {name: [] for name, _ in codes}
        runs: Dict[str, Dict[str, Any]] = {}
        for k in range(repeats):
            for name, path in (codes if k % 2 == 0 else codes[::-1]):
                env = reference_env(path) if path else dict(os.environ)
                argv = [sys.executable, __file__, "--building-child", str(sim_time),
                        "--building-params", overrides] + (["--building-profile"] if profile else [])
                proc = subprocess.run(argv, capture_output=True, text=True, env=env)
                if proc.returncode != 0:
                    print(f"[{name}] building run failed:\n" + proc.stderr[-2000:])
                    continue
                r = json.loads(proc.stdout.strip().splitlines()[-1])
                runs[name] = r
                cpu[name].append(r["cpu_time"])
                wall, per_cpu = r["sim_time"] / r["wall_time"], r["sim_time"] / r["cpu_time"]
                print(f"[{overrides or 'defaults'}, {name} code] {r['sim_time']:.0f} s sim in "
                      f"{r['wall_time']:.0f} s wall = {wall:.1f}x, {r['cpu_time']:.1f} s CPU = "
                      f"{per_cpu:.1f}x real time (target >= 50x: "
                      f"{'ok' if per_cpu >= 50 else 'MISSED'}); completed {r['completed']}, "
                      f"coverage {r['coverage']:.3f} of achievable {r['achievable']:.3f}; "
                      f"planning cycle p50 {r['cycle_ms_p50']:.0f} ms, p95 {r['cycle_ms_p95']:.0f} ms",
                      flush=True)
                if r.get("phases"):
                    ph = r["phases"]
                    print("    frontier cycle CPU s: " + ", ".join(
                        f"{key} {ph[key]:.2f}" for key in ("frontiers", "cspace", "coarse",
                                                           "viewpoints", "distances", "rest")
                        if key in ph))
                for line in r["top"]:
                    print("    " + line)
        if reference and cpu["new"] and cpu["old"]:
            same = all(runs["new"][key] == runs["old"][key]
                       for key in ("sim_time", "coverage", "goals_sent", "distance_total"))
            print(f"[{overrides or 'defaults'}] old / new CPU: best {min(cpu['old']):.1f} / "
                  f"{min(cpu['new']):.1f} s = {min(cpu['old']) / min(cpu['new']):.2f}x faster; "
                  f"same run (coverage, goals, distance): {same}", flush=True)


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer scans/seeds, short scale run")
    parser.add_argument("--skip-big", action="store_true", help="skip the 4000^2 scale run")
    parser.add_argument("--only-fidelity", action="store_true",
                        help="only the fidelity comparison (4.)")
    parser.add_argument("--big-time", type=float, default=None,
                        help="sim seconds of the scale run (default 300; 60 with --quick)")
    parser.add_argument("--big-child", type=float, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--skip-building", action="store_true", help="skip the 90 x 70 m building")
    parser.add_argument("--building-time", type=float, default=3600.0,
                        help="sim seconds of the big-building episode (default 3600)")
    parser.add_argument("--building-only", action="store_true", help="run only the building case")
    parser.add_argument("--building-child", type=float, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--building-params", default="", help=argparse.SUPPRESS)
    parser.add_argument("--building-profile", action="store_true",
                        help="run the building under cProfile and print the top entries")
    parser.add_argument("--building-repeats", type=int, default=1,
                        help="runs of each building variant (alternating with --reference)")
    parser.add_argument("--building-defaults-only", action="store_true",
                        help="only the default parameters (not distance_downsample=4)")
    parser.add_argument("--building-downsample", type=int, nargs="+", default=[4], metavar="K",
                        help="the distance_downsample variants run next to the defaults (default 4)")
    parser.add_argument("--office-reference-only", action="store_true",
                        help="only office / 5 robots per CPU second, new against --reference")
    parser.add_argument("--office-child", type=int, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--office-fidelity", default="stage", help=argparse.SUPPRESS)
    parser.add_argument("--reference", default="",
                        help="directory whose coexplore package is an older build: its building "
                             "runs alternate with this code's and the CPU ratio is printed")
    args = parser.parse_args(argv)
    if args.big_child is not None:
        big_child(args.big_child)
        return
    if args.building_child is not None:
        building_child(args.building_child, args.building_params, args.building_profile)
        return
    if args.office_child is not None:
        office_child(args.office_child, args.office_fidelity)
        return
    if args.office_reference_only:
        if not args.reference:
            parser.error("--office-reference-only needs --reference DIR")
        bench_office_reference(args.reference, args.building_repeats)
        return
    variants = ("",) + (() if args.building_defaults_only else
                        tuple(f"distance_downsample={k}" for k in args.building_downsample))
    if args.building_only:
        bench_building(args.building_time, args.reference, args.building_repeats,
                       args.building_profile, variants)
        return
    if args.only_fidelity:
        bench_fidelity(2 if args.quick else 3, 1 if args.quick else 2)
        return
    bench_ray_casting(500 if args.quick else 3000)
    bench_mapping(100 if args.quick else 400)
    bench_engine(1 if args.quick else 3, 1 if args.quick else 3)
    bench_fidelity(2 if args.quick else 3, 1 if args.quick else 2)
    if not args.skip_big:
        bench_big(args.big_time or (60.0 if args.quick else 300.0))
    if not args.skip_building:
        bench_building(300.0 if args.quick else args.building_time, args.reference,
                       args.building_repeats, args.building_profile, variants)


main = main_of("bench/sim_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
