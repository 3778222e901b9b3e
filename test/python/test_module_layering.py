"""The Python package's floors (docs/architecture.md): no module imports one that imports it
back, directly or through others, counting imports inside functions too (issue 22: world.py and
the importers imported each other); ``World`` is a plain type that imports no importer; the
cores import no rospy."""
from __future__ import annotations

import ast
from pathlib import Path
from typing import Dict, List, Set

SRC = Path(__file__).resolve().parents[2] / "src"
PACKAGE = SRC / "coexplore"


def _modules() -> Dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(SRC).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = _modules()


def imports_of(path: Path) -> Set[str]:
    """Every module (of any package) ``path`` imports, at module level or in a function."""
    out: Set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                out.add(full if full in MODULES else node.module)
    return out


def graph() -> Dict[str, Set[str]]:
    return {name: {m for m in imports_of(path) if m in MODULES and m != name}
            for name, path in MODULES.items()}


def cycles(edges: Dict[str, Set[str]]) -> List[List[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: Dict[str, int] = {}
    low: Dict[str, int] = {}
    stack: List[str] = []
    on_stack: Set[str] = set()
    found: List[List[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_the_cycle_finder_finds_a_cycle_through_three_modules():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_module_of_the_package_imports_itself_back():
    found = cycles(graph())
    assert not found, f"import cycles: {found}"


def test_world_is_a_plain_type_that_imports_no_importer():
    ours = {m for m in imports_of(MODULES["coexplore.sim.world"]) if m.startswith("coexplore")}
    assert not ours, f"coexplore/sim/world.py imports {sorted(ours)}"


def test_the_cores_import_no_rospy():
    for name, path in MODULES.items():
        if name.startswith(("coexplore.allocation", "coexplore.sim", "coexplore.evaluation")):
            bad = {m for m in imports_of(path) if m.split(".")[0] in ("rospy", "rosgraph", "actionlib")}
            assert not bad, f"{name} imports {sorted(bad)}"


def test_every_driver_prepares_its_run_in_one_module():
    """The engine, the recorder and the evaluation take world preparation from
    coexplore.sim.preparation, and nothing takes it from the engine any more."""
    users = {"coexplore.sim.engine", "coexplore.evaluation.bounds", "coexplore.evaluation.bracket",
             "coexplore.evaluation.reference", "coexplore.evaluation.team_bound"}
    for name in users:
        assert "coexplore.sim.preparation" in imports_of(MODULES[name]), name
    import coexplore.sim.engine as engine
    for moved in ("resolve_world", "with_message_resolution", "explorable_area", "start_poses",
                  "footprint_arguments", "coverage_of"):
        assert not hasattr(engine, moved) or getattr(engine, moved).__module__ == \
            "coexplore.sim.preparation", moved


def test_the_done_check_loads_no_other_part_of_the_evaluation():
    """recorder_node imports the done check at start: the package's public names are loaded on
    first use, so it does not pay for the report's plotting, the runner and the store."""
    import subprocess
    import sys
    code = ("import sys, coexplore.evaluation.done_check; "
            "print(sorted(m for m in sys.modules if m.startswith('coexplore.evaluation')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['coexplore.evaluation', 'coexplore.evaluation.done_check']"
    lazy = subprocess.run([sys.executable, "-c", "from coexplore.evaluation import run_sweep, "
                           "ResultStore, write_report; print(run_sweep.__module__)"],
                          capture_output=True, text=True, check=True)
    assert lazy.stdout.strip() == "coexplore.evaluation.runner"
