"""Hostile inputs (issue 11): files built to hurt (decompression bombs, oversized images, deeply
nested and recursive YAML, alias bombs, non-UTF-8), wrong types anywhere, parameter values the
C++ core cannot hold, generated start poses on any world, and the results store under
concurrency and change. Every bad input must give a one-line error (exit code 2 from the CLI) in
bounded time and memory; docs/robustness.md lists the cases with the observed messages."""
from __future__ import annotations

import math
import resource
import struct
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from coexplore import _core, safe_yaml
from coexplore.cli import main as cli_main
from coexplore.evaluation.sweep import SweepError, load_sweep
from coexplore.frontiers import find_frontiers, frontiers_with_distances, wavefront_distances
from coexplore.sim.preparation import start_poses
from coexplore.sim.params import SimParams
from coexplore.sim.world import MAX_WORLD_CELLS, World, WorldError
from coexplore.sim.importers import load_world

GOOD_WORLD = "resolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"


def _one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert err and len(err.splitlines()) == 1, err
    return err


def _run_cli(capsys, *argv) -> str:
    """Run ``coexplore ARGV`` in-process; asserts exit code 2 and a one-line error."""
    assert cli_main(list(argv)) == 2
    return _one_line_error(capsys)


def _png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _bomb_png(path: Path, width: int, height: int, body_rows: int) -> Path:
    """A greyscale PNG claiming ``width`` x ``height`` white pixels; ``body_rows`` rows of real
    (highly compressible) data follow, so the file is a few kB."""
    compressor = zlib.compressobj(9)
    row = b"\x00" + b"\xff" * width
    body = b"".join(compressor.compress(row) for _ in range(body_rows)) + compressor.flush()
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", header)
                     + _png_chunk(b"IDAT", body) + _png_chunk(b"IEND", b""))
    return path


def _world_file(tmp_path: Path, image: str, extra: str = "") -> Path:
    path = tmp_path / "w.yaml"
    path.write_text(f"image: {image}\n{GOOD_WORLD}{extra}")
    return path


# -- item 3: hostile files -----------------------------------------------------------------------

@pytest.mark.parametrize("width,height,rows", [
    (5000, 5000, 5000),           # a real bomb: 25 M white pixels in ~25 kB of PNG
    (100_000, 100_000, 2),        # a header claiming 10**10 pixels (PIL's own bomb error level)
    (MAX_WORLD_CELLS + 1, 1, 1),  # one pixel over the limit
])
def test_decompression_bombs_are_rejected_from_the_header(tmp_path, width, height, rows):
    _bomb_png(tmp_path / "bomb.png", width, height, rows)
    world = _world_file(tmp_path, "bomb.png")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    with pytest.raises(WorldError, match=r"field 'image': bomb.png.* more than the limit of "
                                         r"16000000 cells"):
        load_world(world)
    assert time.perf_counter() - start < 2.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000   # kB


def test_pgm_header_claiming_a_huge_image(tmp_path, capsys):
    (tmp_path / "huge.pgm").write_bytes(b"P5\n9000 8000\n255\n" + b"\xff" * 64)
    world = _world_file(tmp_path, "huge.pgm")
    err = _run_cli(capsys, "run", "--world", str(world), "--out", str(tmp_path / "o"))
    assert "huge.pgm is 9000x8000 pixels, more than the limit" in err


def test_truncated_image_is_a_world_error(tmp_path):
    noise = np.random.default_rng(0).integers(0, 256, (200, 200), dtype=np.uint8)
    Image.fromarray(noise).save(tmp_path / "full.png")
    data = (tmp_path / "full.png").read_bytes()
    (tmp_path / "cut.png").write_bytes(data[:len(data) // 2])
    with pytest.raises(WorldError, match="field 'image': cannot read"):
        load_world(_world_file(tmp_path, "cut.png"))


def test_image_at_the_limit_still_loads(tmp_path):
    Image.new("L", (40, 30), 255).save(tmp_path / "ok.png")
    world = load_world(_world_file(tmp_path, "ok.png"))
    assert world.grid.shape == (30, 40) and world.free_mask.all()


DEEP = "[" * 100_000 + "]" * 100_000
BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 10)}]\n" for i in range(8))


@pytest.mark.parametrize("text,message", [
    (DEEP, "nested deeper than 64 levels"),
    ("origin: " + "{a: " * 200 + "1" + "}" * 200, "nested deeper than 64 levels"),
    (BILLION_LAUGHS, "nodes once its aliases are expanded"),
    ("a: &a [1, *a]\n", "refers to a node that contains it"),
    ("a: &a {b: *a}\n", "refers to a node that contains it"),
    ("a: &x 1\nb: [" + ", ".join(["*x"] * 1001) + "]\n", "more than 1000 aliases"),
    ("# " + "x" * (5 * 1024 * 1024) + "\n", "larger than 4 MB"),
])
def test_yaml_limits(text, message):
    start = time.perf_counter()
    with pytest.raises(safe_yaml.YAMLLimitError, match=message):
        safe_yaml.load(text)
    # Not a speed test: an expanded bomb (10**9 nodes) would take hours; 60 s only catches that
    # and stays clear of a loaded CI machine (8 s seen at load average 25).
    assert time.perf_counter() - start < 60.0


def test_yaml_within_limits_is_plain_safe_load():
    text = "a: &a [1, 2, {b: 3.5}]\nc: *a\nd: {e: [x, y]}\n<<: {f: 1}\n"
    assert safe_yaml.load(text) == yaml.safe_load(text)
    assert safe_yaml.load("") is None


@pytest.mark.parametrize("content,message", [
    (DEEP, "nested deeper than 64 levels"),
    (BILLION_LAUGHS, "aliases are expanded"),
    ("image: &a [*a]\n", "refers to a node that contains it"),
    (b"image: \xff\xfe.pgm\n", r"not UTF-8 text \(byte 0xff at offset 7\)"),
    ("image: x.pgm\n" + "#" * (5 * 1024 * 1024), "larger than 4 MB"),
])
def test_hostile_world_files(tmp_path, capsys, content, message):
    path = tmp_path / "w.yaml"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(WorldError, match=message):
        load_world(path)
    err = _run_cli(capsys, "run", "--world", str(path), "--out", str(tmp_path / "o"))
    assert message.split(" (")[0].replace("\\", "") in err.replace("\\", "")


SWEEP = "worlds: [maze]\nrobots: [1]\nseeds: 1\nstrategies: [coexplore]\n"


@pytest.mark.parametrize("content,message", [
    (SWEEP + "params: " + "[" * 1000 + "]" * 1000 + "\n", "nested deeper than 64 levels"),
    (BILLION_LAUGHS.replace("a:", "params:", 1), "aliases are expanded"),
    (SWEEP + "params: &p {max_time: *p}\n", "refers to a node that contains it"),
    (SWEEP.encode() + b"description: caf\xe9\n", "not UTF-8 text"),
    (SWEEP + "params: {[a]: 1}\n", r"while constructing a mapping found unhashable key \(line 5"),
])
def test_hostile_sweep_files(tmp_path, capsys, content, message):
    path = tmp_path / "s.yaml"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(SweepError, match=message):
        load_sweep(path, check_worlds=False, check_strategies=False)
    err = _run_cli(capsys, "bench", str(path), "--dry-run", "--db", str(tmp_path / "r.db"))
    assert err.startswith("coexplore bench: error: ")


@pytest.mark.parametrize("content,message", [
    (b"name: x\nweights: {size: \xff}\n", "not UTF-8 text"),
    (("name: x\nweights: " + "{a: " * 100 + "1" + "}" * 100 + "\n").encode(), "nested deeper"),
    (b"name: &n [*n]\n", "refers to a node that contains it"),
])
def test_hostile_strategy_files(tmp_path, capsys, content, message):
    path = tmp_path / "strategy.yaml"
    path.write_bytes(content)
    err = _run_cli(capsys, "run", "--world", "maze", "--strategy", str(path),
                   "--out", str(tmp_path / "o"))
    assert message in err
    sweep = tmp_path / "s.yaml"
    sweep.write_text(SWEEP.replace("[coexplore]", f"[{path}]"))
    with pytest.raises(SweepError, match=message):
        load_sweep(sweep)


def test_hostile_inline_strategy_and_param(tmp_path, capsys):
    err = _run_cli(capsys, "run", "--world", "maze", "--out", str(tmp_path / "o"),
                   "--strategy", "{name: &a [*a]}")
    assert "refers to a node that contains it" in err
    err = _run_cli(capsys, "run", "--world", "maze", "--out", str(tmp_path / "o"),
                   "--param", "max_time=&a [*a]")
    assert "parameter max_time must be a positive number" in err


# -- item 3: wrong types anywhere ----------------------------------------------------------------

@pytest.mark.parametrize("extra,message", [
    ("image: [a.pgm]\n", "field 'image' is missing"),
    ("image: {a: 1}\n", "field 'image' is missing"),
    ("resolution: [0.1]\n", "field 'resolution' must be a number"),
    ("origin: {x: 1}\n", "field 'origin' must be"),
    ("origin: [0, [1], 0]\n", "field 'origin' must be"),
    ("negate: [0]\n", "field 'negate' must be 0 or 1"),
    ("mode: [trinary]\n", "field 'mode' must be one of"),
    ("mode: {a: 1}\n", "field 'mode' must be one of"),
    ("free_thresh: [0.1]\n", "field 'free_thresh' must be a number"),
    ("starts: {a: 1}\n", "field 'starts' must be a list"),
    ("starts: [[1, [2], 0]]\n", r"field 'starts\[0\]' must be"),
    ("starts: [a]\n", r"field 'starts\[0\]' must be"),
])
def test_world_fields_of_the_wrong_type(tmp_path, extra, message):
    Image.new("L", (40, 30), 255).save(tmp_path / "ok.png")
    lines = {line.split(":")[0]: line for line in
             f"image: ok.png\n{GOOD_WORLD}".splitlines()}
    lines[extra.split(":")[0]] = extra.strip()
    path = tmp_path / "w.yaml"
    path.write_text("\n".join(lines.values()) + "\n")
    with pytest.raises(WorldError, match=message):
        load_world(path)


@pytest.mark.parametrize("replace,message", [
    (("strategies: [coexplore]", "strategies: [{name: x, weights: {size: 1}, "
                                 "assignment: [hungarian]}]"), "unknown assignment"),
    (("strategies: [coexplore]", "strategies: [{name: x, weights: {size: 1}, "
                                 "distance: {a: 1}}]"), "unknown distance"),
    (("strategies: [coexplore]", "strategies: [[coexplore]]"), "must be a strategy name"),
    (("strategies: [coexplore]", "strategies: [{base: [coexplore]}]"), "strategy"),
    (("robots: [1]", "robots: {a: 1}"), "'robots' must be a list"),
    (("seeds: 1", "seeds: [[1]]"), r"'seeds\[0\]' must be"),
    (("worlds: [maze]", "worlds: [[maze]]"), r"'worlds\[0\]' must be"),
    (("seeds: 1", "seeds: 1\nname: {a: 1}"), "'name' must be a non-empty string"),
    (("seeds: 1", "seeds: 1\nparams: {max_time: [1]}"), "parameter max_time must be"),
    (("seeds: 1", "seeds: 1\nparams: {fidelity: {a: 1}}"), "parameter fidelity must be one of"),
])
def test_sweep_fields_of_the_wrong_type(tmp_path, capsys, replace, message):
    path = tmp_path / "s.yaml"
    path.write_text(SWEEP.replace(*replace))
    err = _run_cli(capsys, "bench", str(path), "--dry-run")
    assert message.replace("\\", "") in err.replace("\\", "") or __import__("re").search(message, err)


# -- item 6: values the C++ core cannot hold -----------------------------------------------------

@pytest.mark.parametrize("override,message", [
    ("inflated_cost_factor=3000000000", "inflated_cost_factor must be <= 81"),
    ("unknown_cost_factor=4294967296", "unknown_cost_factor must be <= 81"),
    ("inflated_cost_factor=50", "too large for the planner"),
    ("distance_downsample=99999999999", "distance_downsample must be <= 1024"),
    ("lidar_beams=2147483648", "lidar_beams must be <= 100000"),
    ("min_frontier_size=1e300", "min_frontier_size must be <= 10000 m"),
    ("robot_radius=1e300", "robot_radius must be <= 10000 m"),
    ("robot_radius=100", "span 2e+03 cells"),
    ("lookahead=1e300", "lookahead must be <= 10000 m"),
    ("lidar_range_max=1e300", "lidar_range_max must be <= 10000 m"),
    ("max_speed=1e300", "max_speed must be <= 1000 m/s"),
    ("stuck_timeout=1e300", "stuck_timeout must be <= 1e+09"),
    ("max_time=1e300", "max_time must be <= 1e+09"),
    ("range_noise=1e300", "range_noise must be <= 1000"),
])
def test_parameters_beyond_the_core(tmp_path, capsys, override, message):
    argv = ["run", "--world", "maze", "--robots", "1", "--out", str(tmp_path / "o"),
            "--param", override]
    if not override.startswith("max_time"):
        argv += ["--max-time", "4"]
    err = _run_cli(capsys, *argv)
    assert message in err and "TypeError" not in err and "Traceback" not in err


@pytest.mark.parametrize("call", [
    lambda g: find_frontiers(g, 2**64),
    lambda g: find_frontiers(g, 1, occupied_threshold=2**40),
    lambda g: wavefront_distances(g, [[1, 1]], [[2, 2]], downsample=2**40),
    lambda g: wavefront_distances(g, [[1, 1]], [[2, 2]], occupied_threshold=True),
    lambda g: frontiers_with_distances(g, [[1, 1]], min_size=-1),
    lambda g: frontiers_with_distances(g, [[1, 1]], min_size=1, downsample=0),
    lambda g: frontiers_with_distances(g, [[1, 1]], min_size=1, downsample=1.5),
    lambda g: wavefront_distances(g, [[2**40, 1]], [[2, 2]]),
])
def test_frontier_wrappers_check_before_the_core(call):
    grid = np.zeros((6, 6), dtype=np.int8)
    grid[0, :] = -1
    with pytest.raises(ValueError):
        call(grid)


# -- item 5: generated start poses always fit --------------------------------------------------

def _random_world(rng: np.random.Generator) -> World:
    height, width = int(rng.integers(3, 60)), int(rng.integers(3, 60))
    kind = rng.integers(4)
    if kind == 0:       # white to the edge
        grid = np.zeros((height, width), dtype=np.int8)
    elif kind == 1:     # random walls and unknown
        grid = rng.choice(np.array([0, 0, 0, 0, 100, -1], dtype=np.int8), size=(height, width))
    else:               # rooms: random rectangles of wall, some touching the edge
        grid = np.zeros((height, width), dtype=np.int8)
        for _ in range(int(rng.integers(0, 6))):
            r, c = int(rng.integers(height)), int(rng.integers(width))
            grid[r:r + int(rng.integers(1, 4)), c:c + int(rng.integers(1, 20))] = 100
    resolution = float(rng.choice([0.05, 0.07, 0.1, 0.25, 0.5]))
    origin = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), 0.0)
    return World(name="random", path=Path("random.yaml"), grid=grid, resolution=resolution,
                 origin=origin)


def test_generated_starts_fit_on_every_seed_and_world():
    """Property: for random worlds (incl. white to the edge), robot counts, radii and seeds,
    generated starts either do not exist (a WorldError naming why) or every robot's disc is
    inside the map, clear of solid cells and of every other robot."""
    rng = np.random.default_rng(11)
    placed = refused = 0
    for case in range(300):
        world = _random_world(rng)
        n_robots = int(rng.integers(1, 6))
        radius = float(rng.choice([0.05, 0.18, 0.3, 0.6]))
        params = SimParams(robot_radius=radius)
        seed = int(rng.integers(2**32))
        try:
            starts = start_poses(world, n_robots, seed, params)
        except WorldError as exc:
            assert "starts" in str(exc)
            refused += 1
            continue
        placed += 1
        checker = _core.FootprintChecker(np.ascontiguousarray(world.grid), world.resolution)
        for x, y, yaw in starts:
            gx, gy = x - world.origin[0], y - world.origin[1]
            assert not checker.collides(gx, gy, radius), (case, world.grid.shape, x, y, radius)
            assert math.isfinite(yaw)
        for i in range(n_robots):
            for j in range(i):
                assert math.dist(starts[i][:2], starts[j][:2]) >= 2 * radius, case
    assert placed > 100 and refused > 10     # both outcomes were exercised


def test_white_to_the_edge_map_every_seed(tmp_path):
    Image.new("L", (24, 24), 255).save(tmp_path / "white.png")      # 2.4 m square, no walls
    world = load_world(_world_file(tmp_path, "white.png"))
    checker = _core.FootprintChecker(np.ascontiguousarray(world.grid), world.resolution)
    for seed in range(200):
        for x, y, _ in start_poses(world, 1, seed, SimParams()):
            assert not checker.collides(x, y, 0.18), seed


# -- item 4: the results store under concurrency and change -------------------------------------

import hashlib  # noqa: E402
import os  # noqa: E402
import signal  # noqa: E402
import sqlite3  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

from coexplore.evaluation.cli import bench_main, report_main  # noqa: E402
from coexplore.evaluation.store import ResultStore, StoreError  # noqa: E402

SYNTHETIC = "coexplore.evaluation.synthetic:synthetic_run"
REPO = Path(__file__).resolve().parents[2]


def _sweep(tmp_path: Path, name: str, seeds: int = 4, worlds: str = "[maze, office]",
           sleep: float = 0.0, strategies: str = "[coexplore, nextfrontier]") -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nworlds: {worlds}\nstrategies: {strategies}\n"
                    f"robots: [2, 3]\nseeds: {seeds}\nparams: {{sleep: {sleep}}}\n")
    return path


def _bench(*argv) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "coexplore.cli", "bench", *map(str, argv),
                             "--engine", SYNTHETIC, "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _finish(proc: subprocess.Popen, timeout: float = 240):
    """``proc.communicate()``; kills it when it takes longer (no orphan keeps a test's files)."""
    try:
        return proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise


def _rows(db: Path):
    with ResultStore(db, readonly=True) as store:
        return store.runs(status=None)


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_concurrent_bench_processes_on_one_database(tmp_path):
    """Three bench processes (two of the same sweep, one of an overlapping one, local worker
    pools) at once: all succeed, every run stored once with its samples, nothing lost."""
    db = tmp_path / "r.sqlite"
    a = _sweep(tmp_path, "a", seeds=6, sleep=0.01)
    b = _sweep(tmp_path, "b", seeds=8, sleep=0.01)      # seeds 0..5 overlap with a
    procs = [_bench(a, "--db", db, "--workers", "2"), _bench(a, "--db", db, "--workers", "1"),
             _bench(b, "--db", db, "--workers", "2")]
    for proc in procs:
        out, err = proc.communicate(timeout=240)
        assert proc.returncode == 0, err
    rows = _rows(db)
    keys = [(r["world"], r["strategy"], r["n_robots"], r["seed"]) for r in rows]
    assert len(keys) == len(set(keys)) == 2 * 2 * 2 * 8          # b's runs, a's included
    assert all(r["status"] == "ok" for r in rows)
    with ResultStore(db, readonly=True) as store:
        assert len(store.runs(sweep="a")) == 2 * 2 * 2 * 6
        assert len(store.runs(sweep="b")) == 2 * 2 * 2 * 8
        samples = store.samples([r["id"] for r in rows])
        assert all(samples.get(r["id"]) for r in rows)
        assert store.conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"


@pytest.fixture
def dask_cluster():
    """A dask.distributed LocalCluster (2 worker processes) on localhost; its address."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None)
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def test_dask_cluster_and_bench_processes_on_one_database(tmp_path, dask_cluster):
    """Two sweeps through one dask cluster and two local bench processes, all at once, on one
    database; the sweeps overlap (a, c the same runs under two names, b a superset): every process
    exits 0, each run is stored once with its samples, no run is lost, every sweep reports."""
    db = tmp_path / "r.sqlite"
    a = _sweep(tmp_path, "a", seeds=5, sleep=0.02)
    b = _sweep(tmp_path, "b", seeds=7, sleep=0.02)      # seeds 0..4 are a's
    c = _sweep(tmp_path, "c", seeds=5, sleep=0.02)      # a's runs under another name
    procs = [_bench(a, "--db", db, "--scheduler", dask_cluster),
             _bench(b, "--db", db, "--scheduler", dask_cluster),
             _bench(b, "--db", db, "--workers", "2"),
             _bench(c, "--db", db, "--workers", "1")]
    for proc in procs:
        out, err = _finish(proc)
        assert proc.returncode == 0, err
        assert "0 failed" in err, err
    rows = _rows(db)
    keys = [(r["world"], r["strategy"], r["n_robots"], r["seed"]) for r in rows]
    assert len(keys) == len(set(keys)) == 2 * 2 * 2 * 7
    assert all(r["status"] == "ok" for r in rows)
    with ResultStore(db, readonly=True) as store:
        for name, seeds in (("a", 5), ("b", 7), ("c", 5)):
            members = store.runs(sweep=name)
            assert sorted((r["world"], r["strategy"], r["n_robots"], r["seed"]) for r in members) \
                == sorted(k for k in keys if k[3] < seeds), name
        samples = store.samples([r["id"] for r in rows])
        assert all(samples.get(r["id"]) for r in rows)
        assert store.conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        orphans = store.conn.execute(
            "SELECT COUNT(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)").fetchone()[0]
        assert orphans == 0
    for name in ("a", "b", "c"):
        assert report_main(["--db", str(db), "--out", str(tmp_path / f"report_{name}"),
                            "--sweep", name, "--no-plots"]) == 0
    # all stored now: a rerun through the cluster runs nothing
    proc = _bench(b, "--db", db, "--scheduler", dask_cluster)
    _, err = _finish(proc)
    assert proc.returncode == 0 and "56 already stored" in err, err


def test_killing_the_parent_releases_its_dask_tasks(tmp_path, dask_cluster):
    """``bench --scheduler`` SIGKILLed mid-sweep: the scheduler drops its queued runs (none is left
    to occupy the cluster for nobody) and what it had stored stays valid; a rerun completes."""
    from distributed import Client
    sweep = _sweep(tmp_path, "slow", seeds=3, worlds="[maze]", sleep=2.0)   # 12 runs x 2 s
    db = tmp_path / "r.sqlite"
    proc = _bench(sweep, "--db", db, "--scheduler", dask_cluster)
    with Client(dask_cluster, timeout=30, set_as_default=False) as client:
        def tasks() -> int:
            return client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))
        deadline = time.time() + 60
        while time.time() < deadline and tasks() < 6:
            time.sleep(0.1)
        assert tasks() >= 6
        time.sleep(2.5)                     # a few runs finish and are stored
        proc.kill()
        proc.wait(timeout=30)
        deadline = time.time() + 20
        while time.time() < deadline and tasks() > 0:
            time.sleep(0.2)
        assert tasks() == 0
    stored = _rows(db) if db.exists() else []
    assert len(stored) < 12 and all(r["status"] == "ok" for r in stored)
    proc = _bench(sweep, "--db", db, "--scheduler", dask_cluster)
    _, err = _finish(proc)
    assert proc.returncode == 0 and f"{len(stored)} already stored" in err, err
    assert len(_rows(db)) == 12


def test_run_key_is_the_content_of_its_inputs(tmp_path, capsys):
    """Edited world (image bytes, YAML) or strategy file: rerun and replaced; unchanged: skipped."""
    Image.new("L", (60, 60), 255).save(tmp_path / "room.png")
    world = tmp_path / "room.yaml"
    world.write_text("image: room.png\nresolution: 0.1\norigin: [0, 0, 0]\n")
    strategy = tmp_path / "mine.yaml"
    strategy.write_text("name: mine\nweights: {size: 1, rank: 1, dist: 1}\n")
    sweep = _sweep(tmp_path, "s", seeds=2, worlds=f"[{world}]",
                   strategies=f"[coexplore, {strategy}]")
    db = tmp_path / "r.sqlite"

    def bench() -> str:
        assert bench_main([str(sweep), "--db", str(db), "--engine", SYNTHETIC, "--workers", "1",
                           "--no-progress"]) == 0
        return capsys.readouterr().err

    assert "8 runs: 8 done, 0 failed, 0 already stored" in bench()
    assert "8 runs: 0 done, 0 failed, 8 already stored" in bench()
    image = Image.new("L", (60, 60), 255)
    image.putpixel((5, 5), 0)
    image.save(tmp_path / "room.png")                      # same path, new bytes
    assert "8 runs: 8 done, 0 failed, 0 already stored" in bench()
    world.write_text(world.read_text() + "negate: 0\n")     # the YAML changed
    assert "8 runs: 8 done" in bench()
    strategy.write_text("name: mine\nweights: {size: 2, rank: 1, dist: 1}\n")
    assert "8 runs: 4 done, 0 failed, 4 already stored" in bench()   # only 'mine' reruns
    assert "8 runs: 0 done, 0 failed, 8 already stored" in bench()
    assert len(_rows(db)) == 12     # worlds replaced in place; the old 'mine' spec is another key
    with ResultStore(db, readonly=True) as store:
        current = store.runs(sweep="s")
    assert len(current) == 8 and {r["strategy_spec"]["weights"]["size"] for r in current
                                  if r["strategy"] == "mine"} == {2}


def test_two_sweep_names_over_the_same_runs_both_report(tmp_path, capsys):
    db = tmp_path / "r.sqlite"
    for name in ("first", "second"):
        assert bench_main([str(_sweep(tmp_path, name, seeds=2)), "--db", str(db), "--engine",
                           SYNTHETIC, "--workers", "1", "--no-progress"]) == 0
    assert "16 already stored" in capsys.readouterr().err
    with ResultStore(db, readonly=True) as store:
        assert store.sweeps() == ["first", "second"]
        assert len(store.runs(sweep="first")) == len(store.runs(sweep="second")) == 16
    for name in ("first", "second"):
        assert report_main(["--db", str(db), "--out", str(tmp_path / name), "--sweep", name,
                            "--no-plots"]) == 0
        assert (tmp_path / name / "README.md").read_text().startswith(
            f"# Evaluation report: {name}\n")


def _foreign_db(path: Path) -> Path:
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE users (id INTEGER PRIMARY KEY, name TEXT)")
    conn.execute("INSERT INTO users (name) VALUES ('alice')")
    conn.commit()
    conn.close()
    return path


@pytest.mark.parametrize("command", ["bench", "dry-run", "report"])
def test_foreign_database_is_never_modified(tmp_path, capsys, command):
    db = _foreign_db(tmp_path / "theirs.sqlite")
    before = _sha(db)
    sweep = _sweep(tmp_path, "s", seeds=1)
    if command == "report":
        code = report_main(["--db", str(db), "--out", str(tmp_path / "rep")])
    else:
        code = bench_main([str(sweep), "--db", str(db), "--engine", SYNTHETIC, "--no-progress"]
                          + (["--dry-run"] if command == "dry-run" else []))
    assert code == 2
    err = _one_line_error(capsys)
    assert "not a coexplore results database (it holds the tables users)" in err
    assert _sha(db) == before


def test_newer_schema_is_refused(tmp_path):
    db = tmp_path / "r.sqlite"
    ResultStore(db).close()
    conn = sqlite3.connect(db)
    conn.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    conn.commit()
    conn.close()
    before = _sha(db)
    with pytest.raises(StoreError, match="schema 99, newer than"):
        ResultStore(db)
    assert _sha(db) == before


def test_schema_1_database_is_migrated_and_its_runs_rerun(tmp_path, capsys):
    from coexplore.evaluation import store as store_module
    db = tmp_path / "v1.sqlite"
    conn = sqlite3.connect(db)
    conn.executescript(store_module._SCHEMA)      # schema 1 is the base tables
    conn.execute("INSERT INTO meta VALUES ('schema_version', '1')")
    conn.commit()
    conn.close()
    sweep = _sweep(tmp_path, "s", seeds=1)
    assert bench_main([str(sweep), "--db", str(db), "--engine", SYNTHETIC, "--workers", "1",
                       "--no-progress"]) == 0
    assert "8 done" in capsys.readouterr().err
    with ResultStore(db, readonly=True) as store:
        assert store._meta("schema_version") == "2" and len(store.runs(sweep="s")) == 8


@pytest.mark.skipif(os.geteuid() != 0 or not Path("/usr/bin/setpriv").exists(),
                    reason="needs root to drop to another user (root ignores file modes)")
def test_read_only_database():
    import shutil
    import tempfile
    tmp_path = Path(tempfile.mkdtemp(prefix="coexplore-ro-", dir="/tmp"))  # readable by nobody
    try:
        _read_only_database(tmp_path)
    finally:
        shutil.rmtree(tmp_path)


def _read_only_database(tmp_path: Path):
    db = tmp_path / "r.sqlite"
    assert bench_main([str(_sweep(tmp_path, "s", seeds=1)), "--db", str(db), "--engine",
                       SYNTHETIC, "--workers", "1", "--no-progress"]) == 0
    before = _sha(db)
    os.chmod(tmp_path, 0o755)
    os.chmod(db, 0o444)
    more = _sweep(tmp_path, "more", seeds=2)
    os.chmod(more, 0o444)
    env = dict(os.environ, HOME="/tmp")
    proc = subprocess.run(["/usr/bin/setpriv", "--reuid=65534", "--regid=65534",
                           "--clear-groups", sys.executable, "-m", "coexplore.cli", "bench",
                           str(more), "--db", str(db), "--engine", SYNTHETIC, "--no-progress"],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "readonly database" in proc.stderr
    assert _sha(db) == before


def test_full_disk_is_a_one_line_error_and_keeps_what_was_stored(tmp_path, capsys, monkeypatch):
    from coexplore.evaluation import store as store_module
    original = store_module.ResultStore.__init__

    def small_disk(self, *args, **kwargs):
        original(self, *args, **kwargs)
        if not self.readonly:
            pages = self.conn.execute("PRAGMA page_count").fetchone()[0]
            self.conn.execute(f"PRAGMA max_page_count = {pages + 3}")
    monkeypatch.setattr(store_module.ResultStore, "__init__", small_disk)
    db = tmp_path / "r.sqlite"
    code = bench_main([str(_sweep(tmp_path, "s", seeds=30)), "--db", str(db), "--engine",
                       SYNTHETIC, "--workers", "1", "--no-progress"])
    assert code == 2
    err = _one_line_error(capsys)
    assert "cannot write the results: database or disk is full" in err
    monkeypatch.undo()
    with ResultStore(db, readonly=True) as store:
        stored = store.count()
        assert 0 < stored < 240
        assert store.conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        assert all(store.samples([r["id"] for r in store.runs()]).values())


def _children(pid: int):
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True,
                         text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_killing_the_parent_kills_its_workers(tmp_path, sig):
    proc = _bench(_sweep(tmp_path, "s", seeds=4, sleep=30), "--db", tmp_path / "r.sqlite",
                  "--workers", "2")
    deadline = time.time() + 60
    workers = []
    while time.time() < deadline and len(workers) < 2:
        workers = [p for p in _children(proc.pid) if _alive(p)]
        time.sleep(0.2)
    assert len(workers) >= 2
    time.sleep(1.0)
    proc.send_signal(sig)
    proc.wait(timeout=30)
    deadline = time.time() + 10
    while time.time() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.1)
    orphans = [p for p in workers if _alive(p)]
    for pid in orphans:      # do not leave them running when the test fails
        os.kill(pid, signal.SIGKILL)
    assert not orphans


# -- item 2: a summary that is the record of a run that ended as planned -------------------------

from coexplore.evaluation.summary_check import SUMMARY_KEYS, check_summary  # noqa: E402
from coexplore.evaluation.summary_check import main as summary_check_main  # noqa: E402


def _summary(**changes):
    summary = {key: None for key in SUMMARY_KEYS}
    summary.update(world="maze", completed=True, t_complete=100.0, final_coverage=0.99,
                   outcome="completed", end_reason="no reachable frontier")
    summary.update(changes)
    return summary


@pytest.mark.parametrize("content,message", [
    (None, "no summary"),
    ("{not json", "not valid JSON"),
    ("[1, 2]", "a summary is a JSON object"),
    ('{"world": "maze"}', "summary lacks strategy"),
    (_summary(completed=False, outcome="interrupted", end_reason="interrupted (signal-2)"),
     "did not end as planned: interrupted"),
    (_summary(completed=False, outcome="failed", end_reason="lockstep: 3 ticks in a row"),
     "did not end as planned: failed"),
    (_summary(t_complete=None), "completed without t_complete"),
])
def test_summary_check_rejects(tmp_path, capsys, content, message):
    import json
    if content is not None:
        (tmp_path / "summary.json").write_text(content if isinstance(content, str)
                                               else json.dumps(content))
    with pytest.raises(ValueError, match=message):
        check_summary(tmp_path)
    assert summary_check_main([str(tmp_path)]) == 1
    assert message.split(":")[0] in _one_line_error(capsys)


@pytest.mark.parametrize("changes", [{}, {"completed": False, "t_complete": None,
                                          "outcome": "max_time"}, {"outcome": "gave_up"},
                                     {"outcome": None}])
def test_summary_check_accepts(tmp_path, changes):
    import json
    (tmp_path / "summary.json").write_text(json.dumps(_summary(**changes)))
    assert check_summary(tmp_path / "summary.json")["world"] == "maze"
    assert summary_check_main([str(tmp_path)]) == 0


# -- item 1: the checks of incoming messages (the fuzz rostest runs them in the nodes) ----------

def _ros_messages():
    return pytest.importorskip("nav_msgs.msg"), pytest.importorskip("geometry_msgs.msg")


@pytest.mark.parametrize("width,height,data,resolution,x,message", [
    (2**31, 2**31, [0] * 4, 0.05, 0.0, "more than 64000000"),
    (2**32 - 1, 2**32 - 1, [], 0.05, 0.0, "more than 64000000"),
    (4, 4, [0] * 16, 1e308, 0.0, r"info.resolution must be in \[0.0001, 1000\]"),
    (4, 4, [0] * 16, 1e-300, 0.0, r"info.resolution must be in"),
    (4, 4, [0] * 16, 0.05, 1e308, "info.origin.position .* more than 1e\\+06 m"),
    (4, 4, [0] * 16, float("nan"), 0.0, "resolution must be a positive number"),
    (4, 4, [0] * 15, 0.05, 0.0, "data has 15 cells"),
])
def test_occupancy_grid_checks(width, height, data, resolution, x, message):
    nav_msgs, _ = _ros_messages()
    from coexplore.ros.conversions import grid_of
    msg = nav_msgs.OccupancyGrid()
    msg.info.width, msg.info.height, msg.info.resolution = width, height, resolution
    msg.info.origin.position.x, msg.info.origin.orientation.w = x, 1.0
    msg.data = data
    start = time.perf_counter()
    with pytest.raises(ValueError, match=message):
        grid_of(msg)
    assert time.perf_counter() - start < 0.5


def test_absurd_first_robot_map_does_not_fix_the_merge():
    nav_msgs, _ = _ros_messages()
    from coexplore.ros.conversions import grid_geometry, grid_of
    from coexplore.ros.map_merge_node import MapMerger
    merger = MapMerger(["robot_0"], 3.0, 1.0)

    def feed(resolution):
        msg = nav_msgs.OccupancyGrid()
        msg.info.width = msg.info.height = 4
        msg.info.resolution, msg.info.origin.orientation.w = resolution, 1.0
        msg.data = [0] * 16
        grid = grid_of(msg)        # the node drops what this rejects
        return merger.feed("robot_0", grid, 1, grid_geometry(msg), 0.0)

    with pytest.raises(ValueError):
        feed(1e308)
    assert list(feed(0.05))        # the first good map is merged


@pytest.mark.parametrize("x,qz,qw,message", [
    (1e308, 0.0, 1.0, r"position \(1e\+308, 0, 0\) is more than 1e\+06 m"),
    (float("nan"), 0.0, 1.0, "position .* is not finite"),
    (0.0, float("nan"), 1.0, "orientation .* is not finite"),
    (0.0, 1e308, 1e308, "orientation has components beyond"),
    (0.0, float("inf"), 0.0, "orientation .* is not finite"),
])
def test_goal_pose_checks(x, qz, qw, message):
    _, geometry_msgs = _ros_messages()
    from coexplore.ros.message_checks import pose_problem
    pose = geometry_msgs.Pose()
    pose.position.x, pose.orientation.z, pose.orientation.w = x, qz, qw
    assert __import__("re").search(message, pose_problem(pose, "target_pose.pose"))
    pose = geometry_msgs.Pose()
    pose.position.x, pose.orientation.w = 1e5, 1.0
    assert pose_problem(pose, "p") is None
    assert pose_problem(geometry_msgs.Pose(), "p") is None    # zero quaternion: no yaw, fine


def test_frontier_array_with_absurd_coordinates():
    pytest.importorskip("coexplore.msg")
    from geometry_msgs.msg import Point, Pose
    from coexplore.msg import Frontier, FrontierArray
    from coexplore.ros.conversions import frontier_array_to_data
    msg = FrontierArray(robot_names=["a", "b"], distances=[1.0, 2.0], frontiers=[
        Frontier(centroid=Point(1, 1, 0), goal=Point(1e308, 0, 0), size=3)])
    with pytest.raises(ValueError, match="must lie within 1e\\+06 m"):
        frontier_array_to_data(msg)
    msg.frontiers[0].goal = Point(1, 1, 0)
    far, lost = Pose(), Pose()
    far.position.x, lost.position.y = 1e308, float("nan")
    msg.robot_poses = [far, lost]
    assert np.isnan(frontier_array_to_data(msg).robot_xy).all()   # left out, not planned with
