"""docs/ros_api.md against the nodes' code: every private parameter a node reads is documented in
its node's section, and every parameter documented there is read (issue 22).

The nodes are found from the package itself: every ``scripts/<node>`` that runs a module of
``coexplore.ros`` and every roscpp node of ``CMakeLists.txt``. What a node reads comes from its
source, statically:

- Python: the names passed to ``rospy.get_param`` / ``has_param`` / ``search_param``, also through
  helpers (``read_number("~rate", ...)``, ``_frame("robot_base_frame", ...)`` which reads
  ``"~" + name``, ``episode_from_params("~")`` which reads ``world``, ``robots``, ``seed`` and
  every engine parameter), followed through the functions of ``coexplore.ros``. Names in another
  namespace (``f"{sim_ns}/max_time"``: a parameter of another node) are not the node's own. A read
  whose name the scan cannot tell fails the test, so nothing is skipped silently.
- C++: ``readParam(pnh, "name", ...)`` and ``pnh.getParam/hasParam/param("name", ...)``.

What is documented: the backticked ``~name`` entries in the first column of the tables of the
section ``## <node> (...)`` of docs/ros_api.md (its sub-sections included).
"""
from __future__ import annotations

import ast
import re
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Set, Tuple

import pytest

from coexplore.sim.params import SimParams

REPO = Path(__file__).resolve().parents[2]
API = REPO / "docs" / "ros_api.md"
ROS_PACKAGE = REPO / "src" / "coexplore" / "ros"
READERS = ("get_param", "has_param", "search_param")
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

# -- name expressions ------------------------------------------------------------------------------
# A parameter name as the scan knows it: a tuple of parts, each ("const", text), ("arg", name) (an
# argument of the function being scanned), ("engine",) (every engine parameter) or ("opaque",).
Expr = Tuple[Tuple[str, ...], ...]
OPAQUE: Expr = (("opaque",),)


class Module:
    """The functions of one Python file of coexplore.ros, and what it imports from the others."""

    def __init__(self, path: Path, source: Optional[str] = None) -> None:
        self.path = path
        self.tree = ast.parse(source if source is not None else path.read_text(), filename=str(path))
        self.all_functions = [n for n in ast.walk(self.tree) if isinstance(n, ast.FunctionDef)]
        self.functions: Dict[str, ast.FunctionDef] = {}
        for fn in self.all_functions:
            self.functions.setdefault(fn.name, fn)
        self.top_level = {s.name: s for s in self.tree.body if isinstance(s, ast.FunctionDef)}
        #: local name -> (module stem, function name or None for the module itself)
        self.imports: Dict[str, Tuple[str, Optional[str]]] = {}
        for stmt in ast.walk(self.tree):
            if isinstance(stmt, ast.ImportFrom) and stmt.module == "coexplore.ros":
                for alias in stmt.names:
                    self.imports[alias.asname or alias.name] = (alias.name, None)
            elif isinstance(stmt, ast.ImportFrom) and (stmt.module or "").startswith("coexplore.ros."):
                for alias in stmt.names:
                    self.imports[alias.asname or alias.name] = (stmt.module.split(".")[-1], alias.name)


def _args(fn: ast.FunctionDef) -> List[str]:
    return [a.arg for a in fn.args.args]


def _defaults(fn: ast.FunctionDef) -> Dict[str, ast.expr]:
    names = _args(fn)
    return dict(zip(names[len(names) - len(fn.args.defaults):], fn.args.defaults))


def _local_values(fn: ast.FunctionDef) -> Dict[str, ast.AST]:
    """Local names bound once by ``name = expr`` or ``for name in SimParams.names()``."""
    out: Dict[str, ast.AST] = {}
    counts: Dict[str, int] = {}
    for node in ast.walk(fn):
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and \
                isinstance(node.targets[0], ast.Name):
            name = node.targets[0].id
            counts[name] = counts.get(name, 0) + 1
            out[name] = node.value
        elif isinstance(node, ast.For) and isinstance(node.target, ast.Name):
            counts[node.target.id] = counts.get(node.target.id, 0) + 1
            out[node.target.id] = node
    return {k: v for k, v in out.items() if counts[k] == 1}


def _callee(call: ast.Call) -> Optional[str]:
    if isinstance(call.func, ast.Name):
        return call.func.id
    if isinstance(call.func, ast.Attribute):
        return call.func.attr
    return None


class Scanner:
    """Parameter reads of functions, as name expressions in terms of their own arguments.

    A call is followed into the function it names: ``f(...)`` into the caller's module's ``f`` or
    the ``f`` it imports from coexplore.ros, ``module.f(...)`` into that module's, ``self.m(...)``
    into a function ``m`` of the caller's own module."""

    def __init__(self, modules: Iterable[Module]) -> None:
        self.modules = {m.path.stem: m for m in modules}
        self.module_of: Dict[int, Module] = {}
        for module in self.modules.values():
            for fn in module.all_functions:
                self.module_of[id(fn)] = module
        self.cache: Dict[int, List[Expr]] = {}

    def _imported(self, module: Module, name: str) -> Optional[ast.FunctionDef]:
        stem, fname = module.imports.get(name, (None, None))
        other = self.modules.get(stem) if stem else None
        return other.top_level.get(fname) if other is not None and fname else None

    def target(self, call: ast.Call, caller: ast.FunctionDef) -> Optional[ast.FunctionDef]:
        module = self.module_of.get(id(caller))
        if module is None:
            return None
        if isinstance(call.func, ast.Name):
            return module.top_level.get(call.func.id) or self._imported(module, call.func.id)
        if isinstance(call.func, ast.Attribute) and isinstance(call.func.value, ast.Name):
            owner = call.func.value.id
            if owner == "self":
                return module.functions.get(call.func.attr)
            stem, fname = module.imports.get(owner, (None, None))
            if stem and fname is None and stem in self.modules:
                return self.modules[stem].top_level.get(call.func.attr)
        return None

    def expr(self, node: ast.AST, fn: Optional[ast.FunctionDef],
             locals_: Dict[str, ast.AST], depth: int = 0) -> List[Expr]:
        """The names ``node`` may evaluate to (several for a conditional expression)."""
        if depth > 8:
            return [OPAQUE]
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            return [(("const", node.value),)]
        if isinstance(node, ast.Name):
            if fn is not None and node.id in _args(fn):
                return [(("arg", node.id),)]
            bound = locals_.get(node.id)
            if isinstance(bound, ast.For):
                it = bound.iter
                if isinstance(it, ast.Call) and _callee(it) == "names" and \
                        isinstance(it.func, ast.Attribute) and \
                        isinstance(it.func.value, ast.Name) and it.func.value.id == "SimParams":
                    return [(("engine",),)]
                return [OPAQUE]
            if bound is not None:
                return self.expr(bound, fn, locals_, depth + 1)
            return [OPAQUE]
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
            return [a + b for a in self.expr(node.left, fn, locals_, depth + 1)
                    for b in self.expr(node.right, fn, locals_, depth + 1)]
        if isinstance(node, ast.JoinedStr):
            out: List[Expr] = [()]
            for part in node.values:
                inner = part.value if isinstance(part, ast.FormattedValue) else part
                out = [a + b for a in out for b in self.expr(inner, fn, locals_, depth + 1)]
            return out
        if isinstance(node, ast.IfExp):
            return self.expr(node.body, fn, locals_, depth + 1) + \
                self.expr(node.orelse, fn, locals_, depth + 1)
        if isinstance(node, ast.Call) and _callee(node) == "_name" and len(node.args) == 2:
            # run_setup._name(namespace, key): "~key" for the private namespace, "ns/key" else
            return [a + (("sep",),) + b
                    for a in self.expr(node.args[0], fn, locals_, depth + 1)
                    for b in self.expr(node.args[1], fn, locals_, depth + 1)]
        return [OPAQUE]

    def reads(self, fn: ast.FunctionDef, stack: Tuple[int, ...] = ()) -> List[Expr]:
        """Every name ``fn`` reads, directly or through the functions it calls."""
        if id(fn) in self.cache:
            return self.cache[id(fn)]
        out: List[Expr] = []
        locals_ = _local_values(fn)
        for call in (n for n in ast.walk(fn) if isinstance(n, ast.Call)):
            name = _callee(call)
            if name in READERS and isinstance(call.func, ast.Attribute) and call.args:
                out += self.expr(call.args[0], fn, locals_)
                continue
            callee = self.target(call, fn)
            if callee is not None and id(callee) not in stack + (id(fn),):
                out += self.call_reads(call, callee, fn, locals_, stack + (id(fn),))
        self.cache[id(fn)] = out
        return out

    def call_reads(self, call: ast.Call, callee: ast.FunctionDef, fn: Optional[ast.FunctionDef],
                   locals_: Dict[str, ast.AST], stack: Tuple[int, ...]) -> List[Expr]:
        """The callee's reads with its arguments replaced by what the call passes."""
        params = _args(callee)
        if params and params[0] == "self":
            params = params[1:]
        bound: Dict[str, List[Expr]] = {}
        for name, value in _defaults(callee).items():
            bound[name] = self.expr(value, None, {})
        for name, value in zip(params, call.args):
            bound[name] = self.expr(value, fn, locals_)
        for kw in call.keywords:
            if kw.arg:
                bound[kw.arg] = self.expr(kw.value, fn, locals_)
        out: List[Expr] = []
        for read in self.reads(callee, stack):
            variants: List[Expr] = [()]
            for part in read:
                values = bound.get(part[1], [OPAQUE]) if part[0] == "arg" else [(part,)]
                variants = [v + w for v in variants for w in values]
            out += variants
        return out


def _normalise(expr: Expr) -> Expr:
    """Adjacent constants merged; a separator becomes "/" unless all before it is "~"."""
    out: List[Tuple[str, ...]] = []
    for part in expr:
        if part[0] == "sep":
            part = ("const", "" if out == [("const", "~")] else "/")
        if part[0] == "const" and out and out[-1][0] == "const":
            out[-1] = ("const", out[-1][1] + part[1])
        else:
            out.append(part)
    return tuple(out)


def _concrete(expr: Expr) -> Tuple[str, Set[str]]:
    """("own", names) for a private parameter, ("foreign", {}) for another namespace's,
    ("arg", {}) while it still depends on an argument, ("unknown", {}) when the scan cannot tell."""
    expr = _normalise(expr)
    if any(p[0] == "arg" for p in expr):
        return "arg", set()
    if expr and expr[0][0] == "opaque":
        # f"{other_node}/key": another node's parameter
        rest = expr[1] if len(expr) > 1 else ("opaque",)
        if rest[0] == "const" and rest[1].startswith("/"):
            return "foreign", set()
        return "unknown", set()
    if not expr or expr[0][0] != "const":
        return "unknown", set()
    head = expr[0][1]
    if not head.startswith("~"):
        return "foreign", set()
    tail = expr[1:]
    if tail == (("engine",),) and head == "~":
        return "own", set(SimParams.names())
    if not tail and NAME.match(head[1:]):
        return "own", {head[1:]}
    return "unknown", set()


def python_node_params(module_path: Path) -> Set[str]:
    modules = [Module(p) for p in sorted(ROS_PACKAGE.glob("*.py"))]
    node = next(m for m in modules if m.path == module_path)
    scanner = Scanner(modules)
    own: Set[str] = set()
    unknown: List[str] = []
    for fn in node.all_functions:
        for expr in scanner.reads(fn):
            kind, names = _concrete(expr)
            own |= names
            if kind == "unknown":
                unknown.append(f"{module_path.name}: {fn.name}() reads {expr}")
    # reads at module level (outside any function)
    for stmt in node.tree.body:
        if isinstance(stmt, (ast.FunctionDef, ast.ClassDef)):
            continue
        for call in (n for n in ast.walk(stmt) if isinstance(n, ast.Call)):
            if _callee(call) in READERS and call.args:
                for expr in scanner.expr(call.args[0], None, {}):
                    kind, names = _concrete(expr)
                    own |= names
                    if kind != "own" and kind != "foreign":
                        unknown.append(f"{module_path.name}: module level reads {expr}")
    assert not unknown, "parameter names the scan cannot tell (name them as literals):\n" + \
        "\n".join(unknown)
    return own


CPP_READ = re.compile(r'(?:readParam(?:<[^>]*>)?\(\s*pnh\s*,\s*|pnh\.(?:getParam|hasParam|param'
                      r'(?:<[^>]*>)?|searchParam)\(\s*)("?)([^,)\s]*)')


def cpp_node_params(sources: List[Path]) -> Set[str]:
    own: Set[str] = set()
    for path in sources:
        for quote, name in CPP_READ.findall(path.read_text()):
            if quote:
                own.add(name.rstrip('"'))
            else:
                # the body of readParam itself reads its argument
                assert name == "name", f"{path.name}: a parameter read with a computed name {name!r}"
    return own


# -- the nodes ---------------------------------------------------------------------------------------
def python_nodes() -> Dict[str, Path]:
    out = {}
    for script in sorted((REPO / "scripts").iterdir()):
        match = re.search(r"^from coexplore\.ros\.(\w+) import main", script.read_text(), re.M)
        if match:
            out[script.name] = ROS_PACKAGE / f"{match.group(1)}.py"
    return out


def cpp_nodes() -> Dict[str, List[Path]]:
    out = {}
    text = (REPO / "CMakeLists.txt").read_text()
    for name, files in re.findall(r"add_executable\((\w+)\s+([^)]*)\)", text):
        sources = [REPO / f for f in files.split() if f.endswith(".cpp")]
        if any("ros::" in p.read_text() for p in sources):
            out[name] = sources
    return out


def documented() -> Dict[str, Dict[str, List[str]]]:
    """{node: {param: [table rows' other cells]}} from docs/ros_api.md."""
    out: Dict[str, Dict[str, List[str]]] = {}
    node = None
    for line in API.read_text().splitlines():
        heading = re.match(r"^## (\w+) \((?:C\+\+|Python)\)", line)
        if heading:
            node = heading.group(1)
            out.setdefault(node, {})
            continue
        if line.startswith("## "):
            node = None
            continue
        if node and line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            for name in re.findall(r"`~(\w+)`", cells[0]):
                out[node][name] = cells[1:]
    return out


def all_nodes() -> Dict[str, Set[str]]:
    nodes = {name: python_node_params(path) for name, path in python_nodes().items()}
    nodes.update({name: cpp_node_params(srcs) for name, srcs in cpp_nodes().items()})
    return nodes


NODES = all_nodes()


def test_every_node_is_found_and_has_a_section():
    # the nodes of launch/sim.launch and launch/explore.launch at least
    assert {"sim_node", "allocator_node", "frontier_node", "map_merge_node", "recorder_node",
            "rviz_node", "world_frames"} <= set(NODES)
    missing = sorted(set(NODES) - set(documented()))
    assert not missing, f"docs/ros_api.md has no section '## <node> (...)' for {missing}"


@pytest.mark.parametrize("node", sorted(NODES))
def test_every_parameter_read_is_documented(node):
    undocumented = sorted(NODES[node] - set(documented().get(node, {})))
    assert not undocumented, (f"{node} reads ~{', ~'.join(undocumented)}, which docs/ros_api.md "
                              f"does not document in its section '## {node}' (a table row)")


@pytest.mark.parametrize("node", sorted(NODES))
def test_every_documented_parameter_is_read(node):
    unread = sorted(set(documented().get(node, {})) - NODES[node])
    assert not unread, f"docs/ros_api.md documents ~{', ~'.join(unread)} for {node}, which it does not read"


def _default_cell(cells: List[str]) -> str:
    # tables are | name | type | default | meaning | or | name | default | meaning |
    return cells[1] if len(cells) >= 3 else cells[0]


def test_engine_parameters_are_documented_with_their_defaults():
    docs = documented()["sim_node"]
    for name, value in SimParams.defaults().items():
        cell = _default_cell(docs[name])
        if isinstance(value, bool):
            assert cell == ("true" if value else "false"), (name, cell)
        elif isinstance(value, str):
            assert cell == f"`{value}`", (name, cell)
        else:
            shown = float(cell.split()[0])
            assert shown == pytest.approx(value, rel=1e-5), (name, cell, value)


# -- the scan itself ----------------------------------------------------------------------------------
def _scan(source: str) -> Set[str]:
    """The private parameters the functions of ``source`` (a module of coexplore.ros) read."""
    header = ("from coexplore.ros.node import read_number\n"
              "from coexplore.ros.run_setup import episode_from_params\n")
    probe = Module(ROS_PACKAGE / "_scan_probe.py", header + source)
    scanner = Scanner([Module(p) for p in sorted(ROS_PACKAGE.glob("*.py"))] + [probe])
    own: Set[str] = set()
    for fn in probe.all_functions:
        for expr in scanner.reads(fn):
            kind, names = _concrete(expr)
            if kind == "unknown":
                raise AssertionError(expr)
            own |= names
    return own


def test_scan_follows_helpers_and_ignores_other_namespaces():
    source = '''
def _frame(name, default):
    return rospy.get_param("~" + name, default)
def _fmt(name):
    return rospy.get_param(f"~{name}", 1)
def build():
    a = read_number("~rate", 0.5)
    b = _frame("global_frame", "")
    c = _fmt("fmt_param")
    d = rospy.get_param(f"{other}/max_time", 3)
    e = rospy.get_param("/use_sim_time", False)
    key = "local_param"
    f = rospy.get_param("~" + key, 0)
'''
    assert _scan(source) == {"rate", "global_frame", "fmt_param", "local_param"}
    engine = _scan('def build():\n    episode_from_params("~")\n')
    assert engine == {"world", "robots", "seed"} | set(SimParams.names())
    assert _scan('def build(ns):\n    episode_from_params(f"{ns}")\n') == set()


def test_scan_refuses_names_it_cannot_tell():
    with pytest.raises(AssertionError):
        _scan('def build():\n    rospy.get_param(compute(), 1)\n')


def test_cpp_scan_reads_literals():
    path = REPO / "src" / "frontier_node.cpp"
    names = cpp_node_params([path])
    assert {"robots", "robot_count", "robot_base_frame", "footprint_radius"} <= names
