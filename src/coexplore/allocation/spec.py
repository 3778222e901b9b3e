"""Strategies from names, dict specs and YAML files (docs/strategies.md): :func:`get_strategy`.

Two forms::

    # a weighted-rank strategy (weights not given are 0)
    {"name": "mine", "weights": {"size": 1, "rank": 0.5, "dist": 2},
     "assignment": "hungarian",      # hungarian | greedy | independent (default hungarian)
     "distance": "wavefront"}        # wavefront | euclidean (default wavefront)

    # a built-in strategy with other parameters
    {"name": "burgard_b2", "base": "burgard", "params": {"beta": 2.0}}

Either form may add ``"switch_cost": <m>``: the strategy's own hysteresis, overriding the
engine's / allocator_node's (``Strategy.switch_cost``).

A YAML file holds one such mapping.
"""
from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Union

import yaml

from coexplore import safe_yaml
from coexplore.allocation import registry, shipped
from coexplore.allocation.strategy import Strategy
from coexplore.allocation.validation import check_positive
from coexplore.allocation.weighted import ASSIGNMENTS, DISTANCES, WEIGHT_NAMES, \
    WeightedCostStrategy

WEIGHTED_KEYS = ("name", "weights", "assignment", "distance", "description", "switch_cost")
BASE_KEYS = ("name", "base", "params", "description", "switch_cost")

StrategyLike = Union[str, "os.PathLike[str]", Mapping[str, Any], Strategy]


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
    if registry.is_registered(name_or_spec):
        return registry.construct(name_or_spec, params)
    if looks_like_path(name_or_spec):
        if params:
            raise ValueError("parameters of a strategy file go in its 'params' mapping")
        return load_strategy_file(name_or_spec)
    raise ValueError(f"unknown strategy {name_or_spec!r}; valid: "
                     f"{', '.join(registry.strategy_names())} (or a dict spec / YAML file)")


def strategy_from_spec(spec: Mapping[str, Any], origin: str = "strategy spec",
                       registered_as: Optional[str] = None) -> Strategy:
    """Build a strategy from a dict spec; ``origin`` names the source in error messages.

    A spec named like a registered strategy is that strategy's own spec (as ``to_spec`` records
    it; it is built as the registered one) or refused. ``registered_as``: the spec is that of the
    registered strategy of this name being built (a shipped file, coexplore.allocation.shipped).
    """
    if not isinstance(spec, Mapping):
        raise ValueError(f"{origin}: a strategy spec must be a mapping, got {type(spec).__name__}")
    name = spec.get("name")
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise ValueError(f"{origin}: 'name' must be a non-empty string, got {name!r}")

    if "base" in spec:
        if "weights" in spec:
            raise ValueError(f"{origin}: give either 'weights' or 'base', not both")
        _reject_unknown_keys(spec, BASE_KEYS, origin)
        base = spec["base"]
        params = spec.get("params") or {}
        if not isinstance(params, Mapping):
            raise ValueError(f"{origin}: 'params' must be a mapping, got {params!r}")
        strategy = _own_rules(get_strategy(base, **dict(params)), spec, origin)
        if name is None:
            name = base if not params else \
                f"{base}({', '.join(f'{k}={v}' for k, v in sorted(params.items()))})"
        elif name.lower() in registry.strategy_names() and name.lower() != str(base).lower() \
                and name != registered_as:
            builtin = get_strategy(name)
            strategy.name = name
            if _settings(builtin.to_spec()) != _settings(strategy.to_spec()):
                raise ValueError(f"{origin}: name {name!r} is a built-in strategy with other "
                                 "settings; choose another name")
            return builtin
        strategy.name = name
        return strategy

    if "weights" not in spec:
        if name is not None and name.lower() in registry.strategy_names() and len(spec) == 1:
            return get_strategy(name)
        raise ValueError(f"{origin}: a spec needs 'weights' (a weighted-rank strategy) or 'base' "
                         f"(a built-in with parameters); built-ins: "
                         f"{', '.join(registry.strategy_names())}")
    _reject_unknown_keys(spec, WEIGHTED_KEYS, origin)
    if name is None:
        raise ValueError(f"{origin}: a weighted spec needs a 'name'")
    weights = spec["weights"]
    if not isinstance(weights, Mapping):
        raise ValueError(f"{origin}: 'weights' must be a mapping with keys "
                         f"{', '.join(WEIGHT_NAMES)}, got {weights!r}")
    unknown = sorted(set(map(str, weights)) - set(WEIGHT_NAMES))
    if unknown:
        raise ValueError(f"{origin}: unknown weight(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(WEIGHT_NAMES)}")
    assignment = spec.get("assignment", "hungarian")
    distance = spec.get("distance", "wavefront")
    if not isinstance(assignment, str) or assignment not in ASSIGNMENTS:
        raise ValueError(f"{origin}: unknown assignment {assignment!r}; "
                         f"valid: {', '.join(ASSIGNMENTS)}")
    if not isinstance(distance, str) or distance not in DISTANCES:
        raise ValueError(f"{origin}: unknown distance {distance!r}; valid: {', '.join(DISTANCES)}")
    try:
        strategy = WeightedCostStrategy(name, w_size=weights.get("size", 0.0),
                                        w_rank=weights.get("rank", 0.0),
                                        w_dist=weights.get("dist", 0.0), assignment=assignment,
                                        distance=distance,
                                        description=str(spec.get("description", "")),
                                        w_gain=weights.get("gain", 0.0),
                                        w_spread=weights.get("spread", 0.0))
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None
    _own_rules(strategy, spec, origin)
    if name.lower() in registry.strategy_names() and name != registered_as:
        # A built-in's own spec (as recorded by to_spec) round-trips; anything else would make
        # results under a built-in name mean something different.
        builtin = get_strategy(name)
        if _settings(builtin.to_spec()) != _settings(strategy.to_spec()):
            raise ValueError(f"{origin}: name {name!r} is a built-in strategy with other "
                             "settings; choose another name")
        return builtin
    return strategy


def _own_rules(strategy: Strategy, spec: Mapping[str, Any], origin: str) -> Strategy:
    """``strategy`` with the spec's own ``switch_cost`` (m, >= 0), if it gives one."""
    if "switch_cost" in spec:
        try:
            strategy.switch_cost = check_positive(spec["switch_cost"], "switch_cost",
                                                  allow_zero=True)
        except ValueError as exc:
            raise ValueError(f"{origin}: {exc}") from None
    return strategy


def _settings(spec: Mapping[str, Any]) -> dict:
    return {k: v for k, v in spec.items() if k not in ("name", "description")}


def load_strategy_file(path: str) -> Strategy:
    """Build a strategy from a YAML file holding one spec mapping."""
    if not os.path.isfile(path):
        raise ValueError(f"strategy file {path!r} does not exist")
    try:
        spec = safe_yaml.load_file(path)
    except OSError as exc:
        raise ValueError(f"strategy file {path!r} cannot be read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise ValueError(f"strategy file {path!r} is not valid YAML: {exc}") from None
    return strategy_from_spec(spec, origin=f"strategy file {path!r}")


def looks_like_path(text: str) -> bool:
    """Whether a strategy argument names a file rather than a built-in."""
    return text.endswith((".yaml", ".yml")) or os.sep in text or os.path.isfile(text)


def _reject_unknown_keys(spec: Mapping[str, Any], allowed, origin: str) -> None:
    unknown = sorted(set(map(str, spec)) - set(allowed))
    if unknown:
        raise ValueError(f"{origin}: unknown key(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(allowed)}")


def _shipped_factory(name: str):
    """A registry factory building the shipped strategy ``name`` from its file
    (:mod:`coexplore.allocation.shipped`; read on each call, so an edited file is what runs; its
    ``name`` must be ``name``)."""
    def build() -> Strategy:
        path = shipped.strategy_file(name)
        origin = f"shipped strategy file {str(path)!r}"
        try:
            spec = safe_yaml.load_file(path)
        except OSError as exc:
            raise ValueError(f"{origin} cannot be read: {exc.strerror or exc}") from None
        except yaml.YAMLError as exc:   # safe_yaml.YAMLLimitError too
            raise ValueError(f"{origin} is not valid YAML: {exc}") from None
        if not isinstance(spec, Mapping) or spec.get("name") != name:
            raise ValueError(f"{origin} must hold a strategy spec named {name!r}")
        strategy = strategy_from_spec(spec, origin=origin, registered_as=name)
        strategy.description = str(spec.get("description", ""))
        return strategy
    build.__name__ = name
    build.__doc__ = f"The shipped strategy {name} (config/strategies/{name}.yaml)."
    return build


for _name in shipped.SHIPPED:
    registry.register_strategy(_name, _shipped_factory(_name))
