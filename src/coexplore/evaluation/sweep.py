"""Sweep files: parsing and validation (docs/evaluation.md: Sweep files).

A sweep file is YAML::

    name: paper                     # optional label stored with every run (default: file stem)
    worlds: [maze, office, open]    # shipped world names or paths to world files
    strategies:                     # names, YAML strategy files, or inline specs (docs/strategies.md)
      - coexplore
      - nextfrontier
      - {name: mine, weights: {size: 1, rank: 0.5, dist: 2}}
    robots: [2, 3, 4, 5]            # robot counts (an int is one count)
    seeds: 15                       # a count (0..14) or an explicit list of seeds
    params: {max_time: 1200}        # optional overrides passed to every run
    variants:                       # optional: one more axis, overrides on top of params
      - {}                          #   (e.g. comm_range inf, the default)
      - {comm_range: 5, coordination: decentralised}

The runs are the product worlds x strategies x robots x seeds (x variants). Everything is checked before any
run starts: unknown keys, wrong types, unknown worlds or strategies (worlds are loaded, strategy
specs are built), more robots than a world has starts, unknown parameters (when the engine can
tell which it accepts), duplicate labels and an empty product all raise :class:`SweepError`.
Relative paths (worlds, strategy files) are resolved against the sweep file's directory first.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import yaml

from coexplore import safe_yaml

__all__ = ["SweepError", "RunSpec", "Sweep", "load_sweep", "parse_sweep", "canonical_json"]

TOP_LEVEL_KEYS = ("name", "description", "worlds", "strategies", "robots", "seeds", "params",
                  "variants")
REQUIRED_KEYS = ("worlds", "strategies", "robots", "seeds")
#: Upper bounds: a sweep's runs are listed in memory (``seeds: 10000000000`` was a MemoryError),
#: and seeds are stored as SQLite INTEGERs (signed 64 bit).
MAX_RUNS = 1_000_000
MAX_SEED = 2**63 - 1


class SweepError(ValueError):
    """A sweep file is invalid; the message names the file and the offending key."""


def canonical_json(value: Any) -> str:
    """Deterministic compact JSON (sorted keys): the form used in run keys."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=_json_default)


def _json_default(value: Any) -> Any:
    """JSON for numpy scalars/arrays and paths (used for summaries and params)."""
    try:
        import numpy as np
        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (set, frozenset, tuple)):
        return list(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep.

    ``world`` and ``strategy`` are the labels used in tables; ``world_ref`` is what
    :func:`coexplore.sim.world.load_world` is given (a shipped name or an absolute path) and
    ``strategy_spec`` what the engine is given (a name or a dict spec). ``params`` are the sweep's
    overrides (not the engine's defaults).
    """

    world: str
    world_ref: str
    strategy: str
    strategy_spec: Union[str, Dict[str, Any]]
    n_robots: int
    seed: int
    params: Dict[str, Any] = field(default_factory=dict)
    sweep: str = ""

    def key(self) -> Tuple[str, str, int, int, str]:
        """The unique key of the run: world, strategy, robots, seed and parameters."""
        return (self.world_ref, canonical_json(self.strategy_spec), int(self.n_robots),
                int(self.seed), canonical_json(self.params))

    def describe(self) -> str:
        """Short human-readable label, e.g. ``maze/coexplore/3 robots/seed 4``."""
        return f"{self.world}/{self.strategy}/{self.n_robots} robots/seed {self.seed}"


@dataclass
class Sweep:
    """A validated sweep: the axes and their product."""

    name: str
    worlds: List[Tuple[str, str]]                       # (label, world_ref)
    strategies: List[Tuple[str, Union[str, Dict[str, Any]]]]   # (label, spec)
    robots: List[int]
    seeds: List[int]
    params: Dict[str, Any]
    path: Optional[Path] = None
    description: str = ""
    #: overrides on top of ``params``, one more axis of the product (``[{}]``: none)
    variants: List[Dict[str, Any]] = field(default_factory=lambda: [{}])

    def runs(self) -> List[RunSpec]:
        """Every run of the product, seeds outermost so an interrupted sweep stays balanced."""
        return [RunSpec(world=w_label, world_ref=w_ref, strategy=s_label, strategy_spec=s_spec,
                        n_robots=n, seed=seed, params=dict(self.params, **variant),
                        sweep=self.name)
                for seed in self.seeds
                for w_label, w_ref in self.worlds
                for n in self.robots
                for variant in self.variants
                for s_label, s_spec in self.strategies]

    def __len__(self) -> int:
        return len(self.worlds) * len(self.strategies) * len(self.robots) * len(self.seeds) \
            * len(self.variants)


# ---------------------------------------------------------------------------------------------

def load_sweep(path: Union[str, os.PathLike], known_params: Optional[Iterable[str]] = None,
               check_worlds: bool = True, check_strategies: bool = True) -> Sweep:
    """Read and validate a sweep file; see the module docstring. Raises :class:`SweepError`."""
    path = Path(path)
    where = str(path)
    try:
        text = safe_yaml.read_text(path)
    except OSError as exc:
        raise SweepError(f"{where}: cannot read sweep file: {exc.strerror or exc}") from None
    except safe_yaml.YAMLLimitError as exc:
        raise SweepError(f"{where}: cannot read sweep file: {exc}") from None
    try:
        data = safe_yaml.load(text)
    except yaml.YAMLError as exc:
        raise SweepError(f"{where}: not valid YAML: {exc}") from None
    return parse_sweep(data, where=where, base_dir=path.parent, default_name=path.stem,
                       known_params=known_params, check_worlds=check_worlds,
                       check_strategies=check_strategies, path=path)


def parse_sweep(data: Any, where: str = "sweep", base_dir: Union[str, os.PathLike, None] = None,
                default_name: str = "sweep", known_params: Optional[Iterable[str]] = None,
                check_worlds: bool = True, check_strategies: bool = True,
                path: Optional[Path] = None) -> Sweep:
    """Validate an already-parsed sweep mapping (``where`` names it in errors)."""
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    if not isinstance(data, Mapping):
        raise SweepError(f"{where}: a sweep file must be a mapping with keys "
                         f"{', '.join(REQUIRED_KEYS)}, got {type(data).__name__}")
    unknown = sorted(set(map(str, data)) - set(TOP_LEVEL_KEYS))
    if unknown:
        raise SweepError(f"{where}: unknown key(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(TOP_LEVEL_KEYS)}")
    missing = [k for k in REQUIRED_KEYS if k not in data]
    if missing:
        raise SweepError(f"{where}: missing key(s) {', '.join(missing)}")

    name = data.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise SweepError(f"{where}: 'name' must be a non-empty string, got {name!r}")
    description = data.get("description", "") or ""
    if not isinstance(description, str):
        raise SweepError(f"{where}: 'description' must be a string")

    robots = _robot_counts(data["robots"], where)
    seeds = _seeds(data["seeds"], where)
    known_params = None if known_params is None else set(known_params)
    params = _overrides(data.get("params") or {}, "params", where, known_params)
    variants = [{}]
    if data.get("variants") is not None:
        entries = _non_empty_list(data["variants"], "variants", where)
        variants = [_overrides(v, f"variants[{i}]", where, known_params)
                    for i, v in enumerate(entries)]
        seen = [canonical_json(dict(params, **v)) for v in variants]
        for i, key in enumerate(seen):
            if key in seen[:i]:
                raise SweepError(f"{where}: 'variants[{i}]' repeats variants[{seen.index(key)}]")

    worlds = _worlds(data["worlds"], where, base, robots, check_worlds)
    strategies = _strategies(data["strategies"], where, base, check_strategies)
    sweep = Sweep(name=name, worlds=worlds, strategies=strategies, robots=robots, seeds=seeds,
                  params=params, path=path, description=description, variants=variants)
    if len(sweep) == 0:   # pragma: no cover - every axis is checked non-empty above
        raise SweepError(f"{where}: the sweep has no runs")
    if len(sweep) > MAX_RUNS:
        raise SweepError(f"{where}: the sweep has {len(sweep)} runs (worlds x strategies x robots "
                         f"x seeds x variants); at most {MAX_RUNS}")
    return sweep


def _overrides(value: Any, key: str, where: str,
               known_params: Optional[Iterable[str]]) -> Dict[str, Any]:
    """A mapping of engine parameter overrides (``params``, or one of ``variants``)."""
    if not isinstance(value, Mapping):
        raise SweepError(f"{where}: '{key}' must be a mapping of parameter overrides, "
                         f"got {type(value).__name__}")
    overrides = {str(k): v for k, v in value.items()}
    try:
        canonical_json(overrides)
    except (TypeError, ValueError) as exc:
        raise SweepError(f"{where}: '{key}' must hold plain values: {exc}") from None
    if known_params is not None:
        valid = set(known_params)
        bad = sorted(set(overrides) - valid)
        if bad:
            raise SweepError(f"{where}: '{key}': unknown parameter(s) {', '.join(bad)}; "
                             f"valid: {', '.join(sorted(valid))}")
    return overrides


def _non_empty_list(value: Any, key: str, where: str) -> List[Any]:
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence):
        raise SweepError(f"{where}: '{key}' must be a list, got {value!r}")
    if len(value) == 0:
        raise SweepError(f"{where}: '{key}' is empty, so the sweep has no runs")
    return list(value)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _robot_counts(value: Any, where: str) -> List[int]:
    values = [value] if _is_int(value) else _non_empty_list(value, "robots", where)
    for i, n in enumerate(values):
        if not _is_int(n) or n < 1:
            raise SweepError(f"{where}: 'robots[{i}]' must be a positive integer, got {n!r}")
    if len(set(values)) != len(values):
        raise SweepError(f"{where}: 'robots' lists a count twice: {values}")
    return [int(n) for n in values]


def _seeds(value: Any, where: str) -> List[int]:
    if _is_int(value):
        if not 1 <= value <= MAX_RUNS:
            raise SweepError(f"{where}: 'seeds' as a count must be >= 1 and <= {MAX_RUNS}, "
                             f"got {value}")
        return list(range(value))
    values = _non_empty_list(value, "seeds", where)
    for i, s in enumerate(values):
        if not _is_int(s) or not 0 <= s <= MAX_SEED:
            raise SweepError(f"{where}: 'seeds[{i}]' must be a non-negative integer below 2**63, "
                             f"got {s!r}")
    if len(set(values)) != len(values):
        raise SweepError(f"{where}: 'seeds' lists a seed twice: {values}")
    return [int(s) for s in values]


def _resolve_path(text: str, base: Path) -> Optional[Path]:
    candidate = Path(text).expanduser()
    for option in ([candidate] if candidate.is_absolute() else [base / candidate, candidate]):
        if option.is_file():
            return option.resolve()
    return None


def _looks_like_path(text: str) -> bool:
    return os.sep in text or text.endswith((".yaml", ".yml")) or text.startswith(".")


def _worlds(value: Any, where: str, base: Path, robots: List[int],
            check: bool) -> List[Tuple[str, str]]:
    from coexplore.sim.world import WorldError
    from coexplore.sim.importers import load_world, shipped_worlds

    entries = _non_empty_list(value, "worlds", where)
    worlds: List[Tuple[str, str]] = []
    shipped = shipped_worlds()
    for i, entry in enumerate(entries):
        if not isinstance(entry, str) or not entry.strip():
            raise SweepError(f"{where}: 'worlds[{i}]' must be a world name or path, "
                             f"got {entry!r}")
        if not _looks_like_path(entry) and entry in shipped:
            ref = entry
        else:
            resolved = _resolve_path(entry, base)
            if resolved is None:
                raise SweepError(f"{where}: 'worlds[{i}]': unknown world {entry!r} (shipped: "
                                 f"{', '.join(shipped) or 'none'}; or a path to a world YAML)")
            ref = str(resolved)
        label = ref if ref in shipped else Path(ref).stem
        if check:
            try:
                world = load_world(ref)
            except WorldError as exc:
                raise SweepError(f"{where}: 'worlds[{i}]': {exc}") from None
            if world.starts and max(robots) > len(world.starts):
                raise SweepError(f"{where}: 'robots': {max(robots)} robots but world "
                                 f"{label!r} has only {len(world.starts)} starts")
        worlds.append((label, ref))
    _unique_labels([label for label, _ in worlds], "worlds", where)
    return worlds


def _strategies(value: Any, where: str, base: Path,
                check: bool) -> List[Tuple[str, Union[str, Dict[str, Any]]]]:
    entries = _non_empty_list(value, "strategies", where)
    strategies: List[Tuple[str, Union[str, Dict[str, Any]]]] = []
    names: List[str] = []
    if check:
        from coexplore.allocation import get_strategy, strategy_names
        names = strategy_names()
    for i, entry in enumerate(entries):
        key = f"strategies[{i}]"
        if isinstance(entry, str):
            text = entry.strip()
            if check and text.lower() in names:
                spec: Union[str, Dict[str, Any]] = text.lower()
            elif _looks_like_path(text):
                resolved = _resolve_path(text, base)
                if resolved is None:
                    raise SweepError(f"{where}: '{key}': strategy file {text!r} not found")
                try:
                    spec = safe_yaml.load_file(resolved)
                except (OSError, yaml.YAMLError) as exc:
                    raise SweepError(f"{where}: '{key}': cannot read {resolved}: {exc}") \
                        from None
                if not isinstance(spec, Mapping):
                    raise SweepError(f"{where}: '{key}': {resolved} must hold a strategy "
                                     "mapping")
                spec = dict(spec)
            elif check:
                raise SweepError(f"{where}: '{key}': unknown strategy {text!r}; valid: "
                                 f"{', '.join(names)} (or an inline spec / YAML file)")
            else:
                spec = text
        elif isinstance(entry, Mapping):
            spec = dict(entry)
        else:
            raise SweepError(f"{where}: '{key}' must be a strategy name, file or mapping, "
                             f"got {entry!r}")
        try:
            canonical_json(spec)
        except (TypeError, ValueError) as exc:
            raise SweepError(f"{where}: '{key}': spec must hold plain values: {exc}") from None
        if check:
            try:
                label = get_strategy(spec).name
            except ValueError as exc:
                raise SweepError(f"{where}: '{key}': {exc}") from None
        else:
            label = spec if isinstance(spec, str) else str(spec.get("name", f"strategy{i}"))
        if isinstance(spec, dict) and isinstance(spec.get("name"), str):
            label = spec["name"]
        strategies.append((str(label), spec))
    _unique_labels([label for label, _ in strategies], "strategies", where)
    return strategies


def _unique_labels(labels: List[str], key: str, where: str) -> None:
    seen = set()
    for label in labels:
        if label in seen:
            raise SweepError(f"{where}: '{key}' has two entries labelled {label!r}; give them "
                             "distinct names")
        seen.add(label)

