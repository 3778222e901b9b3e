"""Reliability round four (issue 23, docs/robustness.md "Round four"): one error boundary, atomic
outputs, one definition per concept, failures that say so.

``test_hostile_case`` runs every case of round_four_cases.py (the "before" and "after" numbers
of the round come from the same cases); the rest are property tests of the helpers every entry
point shares (hypothesis), and unit tests of the boundary and the launch verdict.
"""
from __future__ import annotations

import errno
import json
import math
import os
import sqlite3
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
import round_four_cases  # noqa: E402

from coexplore import atomic, errors, paths, values  # noqa: E402
from coexplore.evaluation.ranking import best_of, places, tied  # noqa: E402
from coexplore.launcher import died, failure_reason  # noqa: E402

# A few cases take tens of seconds (a real episode, a TCP timeout): the fast ones always run.
SLOW: set = set()


@pytest.mark.parametrize("case", [c for c in round_four_cases.CASES if c.name not in SLOW],
                         ids=lambda c: c.name)
def test_hostile_case(case, tmp_path):
    found = round_four_cases.run_case(case, tmp_path)
    last = round_four_cases.run_case.last
    assert found == [], f"{found}: rc {last.returncode}, stderr {last.stderr[-600:]!r}"


# -- numbers: what enters is finite, in range and representable ---------------------------------

@given(st.one_of(st.integers(), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                 st.text(max_size=5), st.none()))
def test_real_accepts_exactly_the_representable_numbers(value):
    try:
        out = values.real(value, "x")
    except ValueError as exc:
        assert str(exc).startswith("x must be"), exc
        assert len(str(exc)) < 200      # an integer of many digits is not printed whole
        return
    assert isinstance(out, float) and math.isfinite(out)
    assert out == 0.0 or values.TINY <= abs(out) <= values.HUGE
    assert not isinstance(value, bool)
    assert np.float32(out) == np.float32(out)   # and a C++ float or double holds it


@given(st.integers(min_value=-(10**400), max_value=10**400))
def test_huge_integers_never_raise_anything_but_value_error(value):
    for check in (lambda: values.real(value, "x"), lambda: values.seed(value),
                  lambda: values.integer(value, "x", minimum=0, maximum=100)):
        try:
            check()
        except ValueError:
            pass
    try:
        convertible = math.isfinite(float(value))
    except OverflowError:
        convertible = False
    assert values.is_real(value) == convertible


@given(st.floats(min_value=-1e-300, max_value=1e-300))
def test_subnormal_and_tiny_values_are_refused_or_zero(value):
    assert values.is_real(value) == (value == 0.0 or abs(value) >= values.TINY)


@given(st.integers())
def test_seed_range_is_the_stores(value):
    ok = 0 <= value <= 2**63 - 1
    try:
        assert values.seed(value) == value and ok
    except ValueError:
        assert not ok


@settings(max_examples=60, suppress_health_check=[HealthCheck.function_scoped_fixture],
          deadline=None)
@given(resolution=st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                            st.integers(min_value=-(10**400), max_value=10**400)))
def test_world_resolution_property(tmp_path, resolution):
    """Any number YAML can hold as a resolution: a world, or a WorldError naming the field."""
    from coexplore.sim.importers import load_world
    from coexplore.sim.world import WorldError
    path = tmp_path / "w.yaml"
    round_four_cases._tiny(tmp_path, "w", resolution=repr(resolution) if not isinstance(
        resolution, float) or math.isfinite(resolution) else (".nan" if math.isnan(resolution)
                                                               else ".inf"),
        starts="[]")
    try:
        world = load_world(path)
        assert math.isfinite(world.resolution) and world.resolution >= values.TINY
    except WorldError as exc:
        assert "resolution" in str(exc) or "starts" in str(exc) or "cells" in str(exc), exc


# -- paths ---------------------------------------------------------------------------------------

@given(st.text(alphabet=st.characters(blacklist_characters="\0/"), min_size=1, max_size=400))
@settings(max_examples=80, deadline=None)
def test_path_helpers_never_raise_for_any_name(name):
    assert paths.is_file(name) in (True, False)
    assert paths.exists(name) in (True, False)
    try:
        paths.read_bytes(name)
    except (OSError, ValueError) as exc:    # ValueError: a lone surrogate cannot be a file name
        assert errors.is_input_error(exc)
        line = errors.describe(exc)
        assert "\n" not in line and len(line) < 400


def test_read_bytes_refuses_fifos_devices_and_directories(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    for path, kind in ((tmp_path / "fifo", "a FIFO"), ("/dev/zero", "a device"),
                       (tmp_path, "a directory")):
        with pytest.raises(OSError, match=kind):
            paths.read_bytes(path)
    (tmp_path / "big").write_bytes(b"x" * 101)
    with pytest.raises(OSError) as info:
        paths.read_bytes(tmp_path / "big", limit=100)
    assert info.value.errno == errno.EFBIG
    assert paths.read_bytes(tmp_path / "big", limit=101) == b"x" * 101


def test_refuse_overwrite_sees_through_links_and_relative_paths(tmp_path, monkeypatch):
    source = tmp_path / "w.png"
    source.write_bytes(b"png")
    os.symlink(source, tmp_path / "link.png")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match="would overwrite the input"):
        paths.refuse_overwrite([Path("link.png")], [source])
    paths.refuse_overwrite([tmp_path / "other.png"], [source])


# -- atomic outputs ------------------------------------------------------------------------------

@given(st.binary(max_size=5000), st.binary(max_size=5000))
@settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture],
          deadline=None)
def test_atomic_write_is_old_or_new_and_leaves_nothing_behind(tmp_path, old, new):
    target = tmp_path / "out.bin"
    target.write_bytes(old)
    atomic.write_bytes(target, new)
    assert target.read_bytes() == new
    with pytest.raises(RuntimeError):
        with atomic.target(target) as temp:
            temp.write_bytes(b"half")
            raise RuntimeError("the disk filled up")
    assert target.read_bytes() == new
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.bin"]


def test_staged_directory_moves_all_or_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.txt").write_text("old a")
    (out / "keep.txt").write_text("untouched")
    with pytest.raises(OSError):
        with atomic.staged_directory(out) as stage:
            (stage / "a.txt").write_text("new a")
            raise OSError(errno.ENOSPC, "No space left on device")
    assert (out / "a.txt").read_text() == "old a"
    with atomic.staged_directory(out) as stage:
        (stage / "a.txt").write_text("new a")
        (stage / "sub").mkdir()
        (stage / "sub" / "b.txt").write_text("b")
    assert (out / "a.txt").read_text() == "new a" and (out / "sub" / "b.txt").read_text() == "b"
    assert (out / "keep.txt").read_text() == "untouched"
    assert not [p for p in out.iterdir() if p.name.startswith(atomic.STAGE_PREFIX)]


def test_atomic_target_keeps_the_suffix_and_the_mode(tmp_path):
    path = tmp_path / "map.png"
    path.write_bytes(b"x")
    os.chmod(path, 0o640)
    with atomic.target(path) as temp:
        assert temp.suffix == ".png" and temp.parent == tmp_path
        temp.write_bytes(b"y")
    assert path.read_bytes() == b"y" and (path.stat().st_mode & 0o777) == 0o640


# -- the boundary --------------------------------------------------------------------------------

@pytest.mark.parametrize("exc, code, text", [
    (ValueError("F: field 'x' must be positive\nsecond line"), 2, "F: field 'x' must be positive"),
    (OSError(errno.ENAMETOOLONG, "File name too long", "x" * 400), 2, "File name too long"),
    (OSError(errno.ENOSPC, "No space left on device", "out/summary.json"), 2,
     "out/summary.json: No space left on device (the disk"),
    (sqlite3.DatabaseError("file is not a database"), 2, "results database: file is not a"),
    (RuntimeError("boom"), 70, "internal error (a bug): RuntimeError: boom; traceback saved to"),
    (KeyError("k"), 70, "internal error (a bug): KeyError"),
])
def test_boundary_sorts_what_escapes(exc, code, text, capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("COEXPLORE_CRASH_DIR", str(tmp_path))

    def body(argv):
        raise exc
    assert errors.boundary("prog", body, []) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and text in err and "Traceback" not in err
    if code == 70:
        saved = Path(err.rsplit("traceback saved to ", 1)[1].strip())
        assert saved.parent == tmp_path and "Traceback (most recent call last)" in \
            saved.read_text() and "def body" not in err


def test_boundary_passes_exit_codes_and_interrupts(capsys):
    assert errors.boundary("p", lambda argv: 3, []) == 3
    assert errors.boundary("p", lambda argv: None, []) == 0

    def interrupted(argv):
        raise KeyboardInterrupt
    assert errors.boundary("p", interrupted, []) == 130
    assert capsys.readouterr().err == "p: interrupted\n"


def test_boundary_prints_an_exit_message(capsys):
    def body(argv):
        sys.exit("no map in folder x\nsecond line")
    assert errors.boundary("p", body, []) == 2
    assert capsys.readouterr().err == "p: error: no map in folder x\n"

    def usage(argv):
        sys.exit(4)
    assert errors.boundary("p", usage, []) == 4 and capsys.readouterr().err == ""


def test_cli_crash_is_one_line_and_a_saved_traceback(tmp_path, capsys, monkeypatch):
    from coexplore import cli
    monkeypatch.setenv("COEXPLORE_CRASH_DIR", str(tmp_path))
    monkeypatch.setitem(cli.COMMANDS, "strategies", lambda argv: {}["missing"])
    assert cli.main(["strategies"]) == 70
    err = capsys.readouterr().err
    assert err.startswith("coexplore strategies: internal error (a bug): KeyError")
    assert len(list(tmp_path.glob("coexplore-crash-*.txt"))) == 1


# -- one definition of ties ----------------------------------------------------------------------

@given(st.lists(st.one_of(st.none(), st.floats(min_value=0, max_value=1e6)), max_size=8))
def test_best_of_and_places_agree(scores):
    best = best_of(scores)
    valid = [s for s in scores if s is not None]
    if not valid:
        assert best == []
        return
    assert all(tied(scores[i], min(valid)) for i in best)
    assert all(i in best for i, s in enumerate(scores) if s is not None and tied(s, min(valid)))
    shared = places(valid)
    assert min(shared) == 1
    assert [valid[i] for i, p in enumerate(shared) if p == 1] == \
        [valid[i] for i in best_of(valid)]


def test_ties_of_means_computed_in_different_orders():
    a = sum([0.1] * 10) / 10
    b = 0.1
    assert a != b and tied(a, b)
    assert places([a, b, 0.5]) == [1, 1, 3]


# -- the launch verdict --------------------------------------------------------------------------

def test_launch_reads_fatal_lines_and_deaths():
    line = "\x1b[31m[FATAL] [1797940821.226218, 0.000000]: sim_node: unknown world 'x'\x1b[0m"
    assert failure_reason(line) == "sim_node: unknown world 'x'"
    assert failure_reason("[ INFO] [1.0]: fine") is None
    assert died("\x1b[31m=====REQUIRED process [recorder_node-6] has died!") == "recorder_node"
    assert died("[rosbag_record-7] process has died [pid 1, exit code 1, cmd x]") == \
        "rosbag_record"
    assert died("[ INFO] [1.0]: recorder_node: wrote results") is None


def test_launch_verdict_writes_failed_summary(tmp_path, capsys):
    from coexplore.launcher import _verdict
    assert _verdict(tmp_path, [], ["recorder_node"], {"world": "maze"}, 0) == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["outcome"] == "failed" and summary["completed"] is False
    assert summary["end_reason"].startswith("recorder_node died")
    (tmp_path / "summary.json").write_text(json.dumps({"outcome": "interrupted", "world": "m"}))
    assert _verdict(tmp_path, ["allocator_node: unknown strategy 'x'"], [], {}, 0) == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["end_reason"] == "allocator_node: unknown strategy 'x'"
    assert summary["recorder_outcome"] == "interrupted" and summary["world"] == "m"
    assert "the run failed: allocator_node" in capsys.readouterr().err


# -- the nodes' boundary (run_node) -------------------------------------------------------------

@pytest.mark.parametrize("exc, code, text", [
    (ValueError("~robots must be an integer >= 1, got 0"), 2,
     "node_x: ~robots must be an integer >= 1, got 0"),
    (OSError(errno.EACCES, "Permission denied", "/results"), 2,
     "node_x: /results: Permission denied"),
    (KeyError("k"), 70, "node_x: internal error (a bug): KeyError: 'k'; traceback saved to"),
])
def test_run_node_is_the_nodes_boundary(exc, code, text, monkeypatch, tmp_path):
    rospy = pytest.importorskip("rospy")
    from coexplore.ros import node
    fatal = []
    monkeypatch.setattr(rospy, "init_node", lambda name: None)
    monkeypatch.setattr(rospy, "logfatal", fatal.append)
    monkeypatch.setattr(node, "_log_dir", lambda: tmp_path)

    def build():
        raise exc
    assert node.run_node("node_x", build) == code
    assert len(fatal) == 1 and fatal[0].startswith(text), fatal
    if code == 70:
        assert "Traceback" in Path(fatal[0].rsplit("saved to ", 1)[1]).read_text()
    assert node.run_node("node_x", lambda: "built", lambda built: 3) == 3


KILLED_WRITER = """
import os, signal, sys
from coexplore import atomic
out = sys.argv[1]
with atomic.staged_directory(out) as stage:
    (stage / "summary.json").write_text("{}")
    with atomic.target(os.path.join(out, "map.png")) as temp:
        temp.write_bytes(b"half")
        os.kill(os.getpid(), signal.SIGKILL)
"""


def test_what_a_killed_writer_leaves_is_removed_by_the_next_write_and_nothing_else(tmp_path):
    """SIGKILL in the middle of a multi-file write leaves a hidden staging directory and a
    temporary file; the next write into the directory removes them, but not a live writer's
    nor another host's (its process id means nothing here)."""
    import subprocess
    import sys
    out = tmp_path / "run"
    killed = subprocess.run([sys.executable, "-c", KILLED_WRITER, str(out)])
    assert killed.returncode == -9
    left = sorted(p.name for p in out.iterdir())
    assert any(n.startswith(atomic.STAGE_PREFIX) for n in left)
    assert any(n.startswith(atomic.TEMP_PREFIX) for n in left)
    live = out / f"{atomic.STAGE_PREFIX}{atomic._host_tag()}-{os.getpid()}-live"
    foreign = out / f"{atomic.STAGE_PREFIX}0badcafe-1-elsewhere"
    live.mkdir()
    foreign.mkdir()
    atomic.write_text(out / "summary.json", "{\"done\": true}")
    assert sorted(p.name for p in out.iterdir()) == sorted([live.name, foreign.name,
                                                            "summary.json"])
