"""The strategy registry: built-in names, lookup by name, dict spec or YAML file."""
from __future__ import annotations

import inspect
import os
from collections import OrderedDict
from typing import Any, Callable, List, Mapping, Union

from coexplore.allocation import baselines, weighted
from coexplore.allocation.spec import load_strategy_file, looks_like_path, strategy_from_spec
from coexplore.allocation.strategy import Strategy

StrategyFactory = Callable[..., Strategy]
StrategyLike = Union[str, "os.PathLike[str]", Mapping[str, Any], Strategy]

_FACTORIES: "OrderedDict[str, StrategyFactory]" = OrderedDict([
    ("coexplore", weighted.coexplore),
    ("co122", weighted.co122),
    ("co122_repo", weighted.co122_repo),
    ("nearest", baselines.NearestStrategy),
    ("minpos", baselines.MinPosStrategy),
    ("nextfrontier", baselines.NextFrontierStrategy),
    ("burgard", baselines.BurgardStrategy),
    ("greedy", weighted.greedy),
])


def strategy_names() -> List[str]:
    """Names of the registered strategies, in registration order (the paper's first)."""
    return list(_FACTORIES)


def register_strategy(name: str, factory: StrategyFactory, replace: bool = False) -> None:
    """Register ``factory`` (a callable returning a :class:`Strategy`) under ``name``."""
    if not isinstance(name, str) or not name.strip() or name != name.lower():
        raise ValueError(f"strategy name must be a non-empty lower-case string, got {name!r}")
    if name in _FACTORIES and not replace:
        raise ValueError(f"strategy {name!r} is already registered")
    _FACTORIES[name] = factory


def get_strategy(name_or_spec: StrategyLike, **params: Any) -> Strategy:
    """A strategy from a built-in name (case-insensitive; ``params`` go to its constructor), a
    dict spec, the path of a YAML spec file, or an existing :class:`Strategy` (returned as is).

    Unknown names raise ``ValueError`` listing the valid ones.
    """
    if isinstance(name_or_spec, Strategy):
        if params:
            raise ValueError("parameters can only be given with a strategy name")
        return name_or_spec
    if isinstance(name_or_spec, Mapping):
        if params:
            raise ValueError("parameters of a dict spec go in its 'params' mapping")
        return strategy_from_spec(name_or_spec)
    if isinstance(name_or_spec, os.PathLike):
        name_or_spec = os.fspath(name_or_spec)
    if not isinstance(name_or_spec, str):
        raise ValueError(f"a strategy is given by name, dict spec or YAML file path, got "
                         f"{type(name_or_spec).__name__}")
    key = name_or_spec.strip().lower()
    if key in _FACTORIES:
        return _construct(key, params)
    if looks_like_path(name_or_spec):
        if params:
            raise ValueError("parameters of a strategy file go in its 'params' mapping")
        return load_strategy_file(name_or_spec)
    raise ValueError(f"unknown strategy {name_or_spec!r}; valid: {', '.join(strategy_names())} "
                     "(or a dict spec / YAML file)")


def _construct(key: str, params: Mapping[str, Any]) -> Strategy:
    factory = _FACTORIES[key]
    accepted = [p for p in inspect.signature(factory).parameters.values()
                if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    names = [p.name for p in accepted]
    unknown = sorted(set(params) - set(names))
    if unknown:
        valid = ", ".join(names) if names else "none"
        raise ValueError(f"strategy {key!r}: unknown parameter(s) {', '.join(unknown)}; "
                         f"valid: {valid}")
    return factory(**params)
