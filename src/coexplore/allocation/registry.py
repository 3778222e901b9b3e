"""The strategy registry: built-in and registered names and their factories.

A leaf module: :func:`coexplore.allocation.get_strategy` (in :mod:`coexplore.allocation.spec`)
turns names, dict specs and YAML files into strategies on top of it.
"""
from __future__ import annotations

import inspect
from collections import OrderedDict
from typing import Any, Callable, List, Mapping

from coexplore.allocation import baselines, weighted
from coexplore.allocation.strategy import Strategy

StrategyFactory = Callable[..., Strategy]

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


def is_registered(name: str) -> bool:
    """Whether ``name`` (any case, surrounding blanks ignored) is a registered strategy."""
    return name.strip().lower() in _FACTORIES


def construct(name: str, params: Mapping[str, Any]) -> Strategy:
    """The registered strategy ``name`` built with ``params``; ``ValueError`` names unknown
    parameters."""
    key = name.strip().lower()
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
