"""Hostile inputs of reliability round four (issue 23, docs/robustness.md "Round four").

Each case prepares files in a fresh directory, runs one ``coexplore`` command (or tool) as a
subprocess, and is judged by what a user sees:

- ``traceback``: a Python traceback on stderr;
- ``hang``: no exit within the case's time limit;
- ``loss``: an earlier output changed, or what the command computed is gone;
- ``wrong``: a result that is not true (a case's own check);
- ``exit0``: exit code 0 although the command failed;
- ``unclear``: a failure without one line naming the input (more than one stderr line, or the
  exit code is neither 2 nor, for a crash with its traceback saved, 70).

``python3 test/python/round_four_cases.py`` prints one line per case and the counts (the
"before" and "after" numbers of the round); test_round_four.py asserts every case is ``ok``.
"""
from __future__ import annotations

import hashlib
import os
import resource
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence

DATA = Path(__file__).resolve().parents[1] / "data"
REPO = Path(__file__).resolve().parents[2]
SYNTHETIC = "coexplore.evaluation.synthetic:synthetic_run"
OUTCOMES = ("traceback", "hang", "loss", "wrong", "exit0", "unclear")


@dataclass
class Result:
    """What one command did."""

    returncode: Optional[int]      # None: killed at the time limit
    stdout: str
    stderr: str
    seconds: float


@dataclass
class Case:
    """One hostile input: ``prepare(tmp)`` returns the argv (after ``coexplore``, or a full
    command starting with ``python:``) and writes what it needs; ``protected`` are files that must
    stay byte-identical; ``check(tmp, result)`` returns what is wrong or None."""

    name: str
    klass: str
    prepare: Callable[[Path], List[str]]
    protected: Sequence[str] = ()
    check: Optional[Callable[[Path, Result], Optional[str]]] = None
    fails: bool = True             # the command must fail (exit != 0)
    timeout: float = 40.0
    file_limit: Optional[int] = None   # RLIMIT_FSIZE in bytes (a full disk)
    kill_at_write: Optional[int] = None   # SIGKILL at the k-th file opened for writing
    code: int = 2                  # the exit code of this failure (summary_check: 1 = invalid)


def _digest(path: Path) -> Optional[str]:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


#: ``python3 -c KILLER K ARGV...``: the coexplore command, SIGKILLed when it opens its K-th file
#: for writing below the working directory (before that open happens).
KILLER = """
import os, signal, sys
limit, seen, here = int(sys.argv[1]), [0], os.getcwd() + os.sep
def hook(event, args):
    if event == "open" and isinstance(args[1], str) and any(c in args[1] for c in "wax+"):
        path = args[0]
    elif event == "os.open" and args[2] & (os.O_WRONLY | os.O_RDWR):
        path = args[0]
    else:
        return
    if not os.path.abspath(os.fsdecode(path) if not isinstance(path, int) else "/").startswith(here):
        return
    seen[0] += 1
    if seen[0] == limit:
        os.kill(os.getpid(), signal.SIGKILL)
sys.addaudithook(hook)
from coexplore.cli import main
sys.exit(main(sys.argv[2:]))
"""


def _limit(file_limit: Optional[int]):
    def apply() -> None:
        os.setsid()
        if file_limit is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # write() fails with EFBIG instead
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_limit, file_limit))
    return apply


def run_command(argv: Sequence[str], cwd: Path, timeout: float,
                file_limit: Optional[int] = None, kill_at_write: Optional[int] = None) -> Result:
    """Run ``coexplore ARGV`` (or ``python: ...``) in ``cwd``; killed at ``timeout``."""
    if argv and argv[0] == "python:":
        command = [sys.executable] + list(argv[1:])
    elif kill_at_write is not None:
        command = [sys.executable, "-c", KILLER, str(kill_at_write)] + list(argv)
    else:
        command = [sys.executable, "-m", "coexplore"] + list(argv)
    started = time.perf_counter()
    proc = subprocess.Popen(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=_limit(file_limit))
    try:
        out, err = proc.communicate(timeout=timeout)
        code: Optional[int] = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        code = None
    return Result(code, out, err, time.perf_counter() - started)


def judge(case: Case, tmp: Path, result: Result, before: Dict[str, Optional[str]]) -> List[str]:
    """The outcomes of one case (empty: ok)."""
    found = []
    if result.returncode is None:
        return ["hang"]
    if "Traceback (most recent call last)" in result.stderr:
        found.append("traceback")
    for name, digest in before.items():
        if _digest(tmp / name) != digest:
            found.append("loss")
            break
    if case.check is not None:
        problem = case.check(tmp, result)
        if problem:
            found.append(problem.split(":")[0] if problem.split(":")[0] in OUTCOMES else "wrong")
    if case.fails:
        if result.returncode == 0:
            found.append("exit0")
        elif "traceback" not in found:
            lines = [l for l in result.stderr.splitlines() if l.strip()
                     and not l.startswith("coexplore: ")]   # progress logs of 'run'
            crash_saved = result.returncode == 70 and "traceback saved" in result.stderr
            if result.returncode != case.code and not crash_saved or len(lines) != 1:
                found.append("unclear")
    return sorted(set(found))


def run_case(case: Case, tmp: Path) -> List[str]:
    """Prepare, run and judge one case in ``tmp``."""
    argv = case.prepare(tmp)
    before = {name: _digest(tmp / name) for name in case.protected}
    limit = case.file_limit
    if limit == -1:     # the size of the database the case prepared: it cannot grow
        limit = max(p.stat().st_size for p in tmp.glob("*.sqlite"))
    result = run_command(argv, tmp, case.timeout, limit, case.kill_at_write)
    run_case.last = result   # for the report of a failing test
    return judge(case, tmp, result, before)


# -- helpers for the cases ------------------------------------------------------------------------

def _tiny(tmp: Path, name: str = "world", **fields: str) -> str:
    shutil.copy(DATA / "tiny_world.pgm", tmp / "tiny_world.pgm")
    lines = {"image": "tiny_world.pgm", "resolution": "0.5", "origin": "[-1.0, 2.0, 0.0]",
             "starts": "[[-0.25, 2.75, 0.0]]"}
    lines.update(fields)
    (tmp / f"{name}.yaml").write_text("".join(f"{k}: {v}\n" for k, v in lines.items()))
    return f"{name}.yaml"


def _houseexpo(tmp: Path, verts: str, extra: str = "") -> str:
    (tmp / "plan.json").write_text('{"id": "p", "verts": ' + verts + extra + '}')
    return "plan.json"


def _sweep(tmp: Path, text: str = "", name: str = "sweep.yaml", worlds: str = "[maze]") -> str:
    robots = 2 if worlds == "[maze]" else 1
    (tmp / name).write_text(f"worlds: {worlds}\nstrategies: [coexplore, nearest]\nrobots: [{robots}]\n"
                            f"seeds: 2\n{text}")
    return name


def _stored_db(tmp: Path, worlds: str = "[maze]") -> None:
    _sweep(tmp, worlds=worlds)
    subprocess.run([sys.executable, "-m", "coexplore", "bench", "sweep.yaml", "--db", "r.sqlite",
                    "--engine", SYNTHETIC, "--workers", "1", "--no-progress"],
                   cwd=tmp, check=True, capture_output=True)


def _foreign_db(tmp: Path) -> str:
    con = sqlite3.connect(tmp / "foreign.sqlite")
    con.execute("CREATE TABLE users (id INTEGER)")
    con.commit()
    con.close()
    return "foreign.sqlite"


def _fifo(tmp: Path, name: str) -> str:
    os.mkfifo(tmp / name)
    return name


def _report(tmp: Path) -> List[str]:
    _stored_db(tmp)
    subprocess.run([sys.executable, "-m", "coexplore", "report", "--db", "r.sqlite", "--out",
                    "rep", "--no-plots", "--baseline", "nearest"], cwd=tmp, check=True,
                   capture_output=True)
    return ["report", "--db", "r.sqlite", "--out", "rep", "--no-plots", "--baseline", "nearest"]


def _summary_printed(tmp: Path, result: Result) -> Optional[str]:
    """The computed summary reaches stdout even when its files cannot be written."""
    for line in result.stdout.splitlines():
        if line.startswith("{") and '"t_complete"' in line:
            return None
    return "loss: the run's summary was not printed"


def _bound_printed(tmp: Path, result: Result) -> Optional[str]:
    for line in result.stdout.splitlines():
        if '"t_lb"' in line:
            return None
    return "loss: the computed bound was not printed"


def _no_partial(directory: str, keep: Sequence[str] = ()) -> Callable[[Path, Result], Optional[str]]:
    """No half-written or temporary file is left in ``directory`` beyond ``keep``."""
    def check(tmp: Path, result: Result) -> Optional[str]:
        d = tmp / directory
        left = sorted(p.name for p in d.iterdir() if p.name not in keep) if d.is_dir() else []
        return f"loss: left {left}" if left else None
    return check


def _dry_run_agrees(tmp: Path, result: Result) -> Optional[str]:
    """After an edit of the world file, the dry run must promise what the sweep then does."""
    promised = int(result.stdout.split("; ")[1].split()[0])
    ran = subprocess.run([sys.executable, "-m", "coexplore", "bench", "sweep.yaml", "--db",
                          "r.sqlite", "--engine", SYNTHETIC, "--workers", "1", "--no-progress"],
                         cwd=tmp, capture_output=True, text=True)
    skipped = int(ran.stderr.split(" already stored")[0].split()[-1]) if "already stored" in \
        ran.stderr else 0
    if 4 - skipped != promised:
        return f"wrong: the dry run promised {promised} runs, the sweep ran {4 - skipped}"
    return None


def _edited_world_dry_run(tmp: Path) -> List[str]:
    _tiny(tmp, "w")
    _stored_db(tmp, worlds="[w.yaml]")
    (tmp / "w.yaml").write_text((tmp / "w.yaml").read_text() + "negate: 0\n")
    return ["bench", "sweep.yaml", "--db", "r.sqlite", "--engine", SYNTHETIC, "--dry-run"]


def _tied_ranking(tmp: Path) -> List[str]:
    """Two strategies with identical results everywhere: no table may put one above the other."""
    from coexplore.evaluation.store import ResultStore
    from coexplore.evaluation.sweep import parse_sweep
    sweep = parse_sweep({"worlds": ["maze", "office"], "strategies": ["coexplore", "nearest"],
                         "robots": [2], "seeds": 2})
    with ResultStore(tmp / "r.sqlite") as store:
        for run in sweep.runs():
            summary = {"completed": True, "t_complete": 100.0 + run.seed,
                       "t_90": 80.0, "t_95": 90.0, "t_99": 95.0, "final_coverage": 1.0,
                       "sim_time": 100.0 + run.seed, "distance_total": 10.0,
                       "robots_distance": [5.0, 5.0]}
            store.record(run, summary=summary, samples=[], error=None, run_wall_time=0.1,
                         host="h", inputs="x")
        store.set_sweep(sweep.name, {r.key(): "x" for r in sweep.runs()})
    return ["rank", "--db", "r.sqlite", "--out", "rank", "--no-plots", "--baseline", "nearest",
            "--bootstrap", "100"]


def _ties_agree(tmp: Path, result: Result) -> Optional[str]:
    if result.returncode != 0:
        return f"wrong: rank failed: {result.stderr.strip()[-200:]}"
    ranking = (tmp / "rank" / "ranking.csv").read_text().splitlines()
    places = [line.split(",")[1] for line in ranking[1:] if line.startswith("all,")]
    if len(set(places)) != 1:
        return f"wrong: tied strategies get places {places} in ranking.csv"
    readme = (tmp / "rank" / "README.md").read_text()
    if "**coexplore**" in readme and "**nearest**" not in readme:
        return "wrong: README.md names one best strategy of two tied ones"
    return None


def _bitmap_source(tmp: Path) -> List[str]:
    (tmp / "src").mkdir()
    shutil.copy(DATA / "tiny_world.pgm", tmp / "src" / "w.pgm")
    (tmp / "src" / "w.yaml").write_text("image: w.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    shutil.copy(DATA / "tiny_world.pgm", tmp / "src" / "w.png")
    (tmp / "src" / "w.yaml").write_text("image: w.png\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return ["worlds", "import", "src/w.yaml", "--out", "src", "--starts", "0"]


def _bound_db_full(tmp: Path) -> List[str]:
    """A results database that exists and cannot grow (the file size limit is its size)."""
    argv = ["bound", "--world", _tiny(tmp), "--robots", "1", "--no-reference", "--no-cache",
            "--db", "b.sqlite"]
    subprocess.run([sys.executable, "-m", "coexplore"] + argv, cwd=tmp, check=True,
                   capture_output=True)
    return argv + ["--seed", "1"]


def _scheduler(address: str) -> Callable[[Path], List[str]]:
    def prepare(tmp: Path) -> List[str]:
        _sweep(tmp)
        return ["bench", "sweep.yaml", "--db", "r.sqlite", "--engine", SYNTHETIC,
                "--scheduler", address, "--no-progress"]
    return prepare


def _long(n: int = 300) -> str:
    return "x" * n


def _cases() -> List[Case]:
    c: List[Case] = []
    add = c.append
    run = ["run", "--robots", "1", "--max-time", "20", "--quiet"]
    # -- numbers that parse but do not fit ---------------------------------------------------
    add(Case("world resolution 1e-320", "numbers",
             lambda t: run + ["--world", _tiny(t, resolution="1.0e-320")]))
    add(Case("world resolution of 400 digits", "numbers",
             lambda t: run + ["--world", _tiny(t, resolution="1" + "0" * 400)]))
    add(Case("world origin of 400 digits", "numbers",
             lambda t: run + ["--world", _tiny(t, origin="[1" + "0" * 400 + ", 0, 0]")]))
    add(Case("world free_thresh 1e-320", "numbers",
             lambda t: run + ["--world", _tiny(t, free_thresh="1.0e-320",
                                               occupied_thresh="2.0e-320")],
             fails=False))
    add(Case("HouseExpo vertex of 400 digits", "numbers",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [1" + "0" * 400 + ", 0], "
                                                         "[5, 5]]"), "--out", "o"]))
    add(Case("HouseExpo resolution 1e-320", "numbers",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [5, 0], [5, 5], [0, 5]]"),
                        "--out", "o", "--resolution", "1e-320"]))
    add(Case("worlds import --robot-radius 1e300", "numbers",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [5, 0], [5, 5], [0, 5]]"),
                        "--out", "o", "--robot-radius", "1e300"]))
    add(Case("worlds import --seed 2**70", "numbers",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [5, 0], [5, 5], [0, 5]]"),
                        "--out", "o", "--seed", str(2**70)]))
    add(Case("run --seed 2**70", "numbers",
             lambda t: run + ["--world", _tiny(t), "--seed", str(2**70)]))
    add(Case("run --param max_speed=1e-320", "numbers",
             lambda t: run + ["--world", _tiny(t), "--param", "max_speed=1e-320"]))
    add(Case("run --param lidar_beams of 400 digits", "numbers",
             lambda t: run + ["--world", _tiny(t), "--param", "lidar_beams=1" + "0" * 400]))
    add(Case("run --param robot_radius=1e-320", "numbers",
             lambda t: run + ["--world", _tiny(t), "--param", "robot_radius=1e-320"]))
    add(Case("bound --seed 2**70", "numbers",
             lambda t: ["bound", "--world", _tiny(t), "--robots", "1", "--seed", str(2**70),
                        "--no-reference", "--no-cache"]))
    add(Case("bound --robots of 400 digits", "numbers",
             lambda t: ["bound", "--world", _tiny(t), "--robots", "9" * 400, "--no-cache"]))
    add(Case("rank --bootstrap 10**12", "numbers",
             lambda t: _report(t) and ["rank", "--db", "r.sqlite", "--out", "rk", "--no-plots",
                                       "--bootstrap", str(10**12)], timeout=60))
    add(Case("sweep seeds: [1e400]", "numbers",
             lambda t: ["bench", _write(t, "sweep.yaml", "worlds: [maze]\nstrategies: "
                                        "[coexplore]\nrobots: [2]\nseeds: [.inf]\n"),
                        "--dry-run"]))
    add(Case("stage size 1e-320", "numbers",
             lambda t: ["worlds", "import", _write(t, "s.world",
                        'floorplan ( bitmap "b.png" size [1.0e-320 1.0e-320 1] )\n',
                        copy=("stage_rooms.png", "b.png")), "--out", "o"]))
    # -- paths -------------------------------------------------------------------------------
    add(Case("run --world with a 300-character name", "paths",
             lambda t: run + ["--world", _long() + ".yaml"]))
    add(Case("run --strategy with a 300-character file name", "paths",
             lambda t: run + ["--world", _tiny(t), "--strategy", _long() + ".yaml"]))
    add(Case("bench sweep with a 300-character name", "paths",
             lambda t: ["bench", _long() + ".yaml", "--dry-run"]))
    add(Case("bench --db with a 300-character name", "paths",
             lambda t: ["bench", _sweep(t), "--db", _long(), "--engine", SYNTHETIC,
                        "--workers", "1", "--no-progress"]))
    add(Case("report --db with a 300-character name", "paths",
             lambda t: ["report", "--db", _long(), "--out", "rep"]))
    add(Case("report --out with a 300-character name", "paths",
             lambda t: _report(t) and ["report", "--db", "r.sqlite", "--out", _long(),
                                       "--no-plots"]))
    add(Case("worlds import --out with a 300-character name", "paths",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [5, 0], [5, 5], [0, 5]]"),
                        "--out", _long()]))
    add(Case("worlds import source with a 300-character name", "paths",
             lambda t: ["worlds", "import", _long() + ".json", "--out", "o"]))
    add(Case("sweep file is a FIFO", "paths",
             lambda t: ["bench", _fifo(t, "sweep.yaml"), "--dry-run"], timeout=20))
    add(Case("--strategy file is a FIFO", "paths",
             lambda t: run + ["--world", _tiny(t), "--strategy", _fifo(t, "s.yaml")],
             timeout=20))
    add(Case("world file is a FIFO", "paths",
             lambda t: run + ["--world", _fifo(t, "w.yaml")], timeout=20))
    add(Case("HouseExpo source is a FIFO", "paths",
             lambda t: ["worlds", "import", _fifo(t, "p.json"), "--out", "o"], timeout=20))
    add(Case("Stage include of a FIFO", "paths",
             lambda t: ["worlds", "import", _write(t, "s.world", 'include "defs.inc"\n') and
                        _fifo(t, "defs.inc") and "s.world", "--out", "o"], timeout=20))
    add(Case("Stage include of /dev/zero", "paths",
             lambda t: ["worlds", "import", _write(t, "s.world", 'include "/dev/zero"\n'),
                        "--out", "o"], timeout=20))
    add(Case("world image is /dev/zero", "paths",
             lambda t: run + ["--world", _tiny(t, image="/dev/zero")], timeout=20))
    add(Case("--plugin is a FIFO", "paths",
             lambda t: _report(t) and ["report", "--db", "r.sqlite", "--out", "rep2",
                                       "--plugin", _fifo(t, "p.py")], timeout=20))
    add(Case("worlds import over its own source bitmap", "paths", _bitmap_source,
             protected=("src/w.png", "src/w.yaml")))
    add(Case("run --out over its own world image", "paths",
             lambda t: _write(t, "d/w.yaml", "image: map.png\nresolution: 0.5\norigin: [-1.0, "
                              "2.0, 0.0]\nstarts: [[-0.25, 2.75, 0.0]]\n",
                              copy=("tiny_world.pgm", "d/map.png")) and
             run + ["--world", "d/w.yaml", "--out", "d"], protected=("d/map.png",)))
    add(Case("report --out over its own database", "paths",
             lambda t: _report(t) and _write(t, "rep/runs.csv", "") and
             shutil.copy(t / "r.sqlite", t / "rep" / "runs.csv") and
             ["report", "--db", "rep/runs.csv", "--out", "rep", "--no-plots"],
             protected=("rep/runs.csv",)))
    add(Case("report --out is the database", "paths",
             lambda t: _report(t) and ["report", "--db", "r.sqlite", "--out", "r.sqlite",
                                       "--no-plots"], protected=("r.sqlite",)))
    # -- stores that are not ours ------------------------------------------------------------
    add(Case("report --db foreign", "stores",
             lambda t: ["report", "--db", _foreign_db(t), "--out", "rep"],
             protected=("foreign.sqlite",)))
    add(Case("rank --db foreign", "stores",
             lambda t: ["rank", "--db", _foreign_db(t), "--out", "rep"],
             protected=("foreign.sqlite",)))
    add(Case("bound --db foreign", "stores",
             lambda t: ["bound", "--world", _tiny(t), "--robots", "1", "--no-reference",
                        "--no-cache", "--db", _foreign_db(t)], protected=("foreign.sqlite",)))
    add(Case("report --db a FIFO", "stores",
             lambda t: ["report", "--db", _fifo(t, "r.sqlite"), "--out", "rep"], timeout=20))
    add(Case("report --db garbage with a SQLite header", "stores",
             lambda t: ["report", "--db", _write(t, "r.sqlite", "SQLite format 3\0" + "x" * 5000),
                        "--out", "rep"]))
    add(Case("bound --db garbage with a SQLite header", "stores",
             lambda t: ["bound", "--world", _tiny(t), "--robots", "1", "--no-reference",
                        "--no-cache", "--db",
                        _write(t, "r.sqlite", "SQLite format 3\0" + "x" * 5000)]))
    # -- a full disk (RLIMIT_FSIZE) and a write cut short --------------------------------------
    add(Case("run --out on a full disk", "disk",
             lambda t: run + ["--world", _tiny(t), "--out", "o"], file_limit=2000,
             check=_summary_printed))
    add(Case("run --out on a full disk keeps the earlier outputs", "disk",
             lambda t: _write(t, "o/summary.json", "{\"earlier\": 1}\n") and
             run + ["--world", _tiny(t), "--out", "o"], file_limit=10,
             protected=("o/summary.json",)))
    add(Case("report on a full disk keeps the earlier report", "disk",
             lambda t: _report(t), file_limit=200,
             protected=("rep/summary.md", "rep/summary.csv", "rep/README.md")))
    add(Case("worlds import on a full disk leaves no partial world", "disk",
             lambda t: ["worlds", "import", _houseexpo(t, "[[0, 0], [30, 0], [30, 30], [0, 30]]"),
                        "--out", "o", "--starts", "0"], file_limit=500,
             check=_no_partial("o")))
    add(Case("worlds import on a full disk keeps the earlier world", "disk",
             lambda t: _write(t, "o/plan.yaml", "earlier\n") and _write(t, "o/plan.png", "x") and
             ["worlds", "import", _houseexpo(t, "[[0, 0], [30, 0], [30, 30], [0, 30]]"),
              "--out", "o", "--starts", "0"], file_limit=500,
             protected=("o/plan.yaml", "o/plan.png")))
    add(Case("bound --db on a full disk prints the bound", "disk", _bound_db_full,
             file_limit=-1, check=_bound_printed))
    for k in (1, 2, 3):
        add(Case(f"report SIGKILLed at write {k} keeps the earlier report", "disk",
                 lambda t: _report(t) + ["--metric", "T_90"], kill_at_write=k, fails=False,
                 protected=("rep/summary.md", "rep/summary.csv", "rep/README.md")))
        add(Case(f"run SIGKILLed at write {k} keeps the earlier outputs", "disk",
                 lambda t: _write(t, "o/summary.json", "{\"earlier\": 1}\n") and
                 _write(t, "o/series.csv", "earlier\n") and
                 run + ["--world", _tiny(t), "--out", "o"], kill_at_write=k, fails=False,
                 protected=("o/summary.json", "o/series.csv")))
    for k in (1, 2):
        add(Case(f"worlds import SIGKILLed at write {k} keeps the earlier world", "disk",
                 lambda t: _write(t, "o/plan.yaml", "earlier\n") and _write(t, "o/plan.png", "x")
                 and ["worlds", "import", _houseexpo(t, "[[0, 0], [30, 0], [30, 30], [0, 30]]"),
                      "--out", "o", "--starts", "0"], kill_at_write=k, fails=False,
                 protected=("o/plan.yaml", "o/plan.png")))
    # -- schedulers that are not there -------------------------------------------------------
    add(Case("bench --scheduler tcp://nohost.invalid:8786", "scheduler",
             _scheduler("tcp://nohost.invalid:8786"), timeout=30))
    add(Case("bench --scheduler tcp://127.0.0.1:1 (refused)", "scheduler",
             _scheduler("tcp://127.0.0.1:1"), timeout=30))
    add(Case("bench --scheduler tcp://", "scheduler", _scheduler("tcp://"), timeout=30))
    add(Case("bench --scheduler tcp://localhost:99999", "scheduler",
             _scheduler("tcp://localhost:99999"), timeout=30))
    add(Case("bench --scheduler tcp://10.255.255.1:8786 (black hole)", "scheduler",
             _scheduler("tcp://10.255.255.1:8786"), timeout=20))
    # -- one definition per concept ----------------------------------------------------------
    add(Case("dry run after a world edit", "pending", _edited_world_dry_run, fails=False,
             check=_dry_run_agrees))
    add(Case("ties in every ranking table", "ties", _tied_ranking, fails=False,
             check=_ties_agree))
    # -- tools -------------------------------------------------------------------------------
    add(Case("tools/floorplans.py --cache with a 300-character name", "paths",
             lambda t: ["python:", str(REPO / "tools" / "floorplans.py"), "--out", "o",
                        "--cache", _long(), "--mirror-root", _long()]))
    add(Case("summary_check of a FIFO", "paths",
             lambda t: ["python:", "-m", "coexplore.evaluation.summary_check",
                        _fifo(t, "summary.json")], timeout=20, code=1))
    return c


def _write(tmp: Path, name: str, text: str, copy: Optional[tuple] = None) -> str:
    path = tmp / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    if copy is not None:
        shutil.copy(DATA / copy[0], tmp / copy[1])
    return name


CASES = _cases()


def main(argv: Optional[List[str]] = None) -> int:
    """Run every case (or those whose name contains argv[0]) and print the counts."""
    import tempfile
    wanted = (argv or sys.argv[1:] or [""])[0]
    counts = {k: 0 for k in OUTCOMES}
    bad = 0
    for case in CASES:
        if wanted not in case.name and wanted != case.klass:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            try:
                found = run_case(case, Path(tmp))
            except Exception as exc:  # noqa: BLE001 - a probe that could not be prepared
                found = [f"probe error {exc}"]
        for k in found:
            if k in counts:
                counts[k] += 1
        bad += bool(found)
        last = getattr(run_case, "last", None)
        detail = "" if not found or last is None else \
            f"  [rc {last.returncode}] {(last.stderr.strip().splitlines() or [''])[-1][:150]}"
        print(f"{case.klass:9s} {case.name:55s} {','.join(found) or 'ok'}{detail}", flush=True)
    print(f"{bad} of {len(CASES)} misbehave: " +
          ", ".join(f"{v} {k}" for k, v in counts.items()))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
