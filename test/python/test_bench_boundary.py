"""Every benchmark script runs behind the error boundary of all entry points (coexplore.errors,
docs/robustness.md round four): bad input is one line and exit code 2, not a traceback."""
from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "bench"
SCRIPTS = sorted(p for p in BENCH.glob("*.py") if "__main__" in p.read_text())


def _main_assignment(tree: ast.Module):
    for node in tree.body:
        if isinstance(node, ast.Assign) and [getattr(t, "id", None) for t in node.targets] == ["main"]:
            return node.value
    return None


def test_there_are_benchmarks():
    assert len(SCRIPTS) >= 10


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_script_main_is_behind_the_boundary(script):
    tree = ast.parse(script.read_text(), filename=str(script))
    value = _main_assignment(tree)
    assert isinstance(value, ast.Call) and getattr(value.func, "id", None) == "main_of", \
        f"{script.name}: expected a module-level `main = main_of(\"bench/{script.name}\", _main)`"
    assert isinstance(value.args[0], ast.Constant) and value.args[0].value == f"bench/{script.name}"
    guard = [n for n in tree.body if isinstance(n, ast.If) and "__main__" in ast.unparse(n.test)]
    assert guard and ast.unparse(guard[0].body[0]).strip() == "sys.exit(main())", script.name


def _run(*argv: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, COEXPLORE_CRASH_DIR=os.environ.get("TMPDIR", "/tmp"))
    return subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=300,
                          env=env, cwd=ROOT)


def test_missing_input_file_is_one_line(tmp_path):
    missing = tmp_path / "no_such_plan.json"
    res = _run(str(BENCH / "import_bench.py"), "--repeats", "1", "--houseexpo", str(missing))
    assert res.returncode == 2, res.stderr
    assert res.stderr == f"bench/import_bench.py: error: {missing}: No such file or directory\n"


def test_exit_message_is_kept(tmp_path):
    res = _run(str(BENCH / "real_maps.py"), "--maps", str(tmp_path))
    assert res.returncode == 2
    assert res.stderr == f"bench/real_maps.py: error: no map_server YAML map with its image in " \
        f"{tmp_path}\n"
