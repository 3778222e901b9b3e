"""Strategy families a search can tune, with their tunable parameters (issue 25; docs/tuning.md).

One place declares, per family, which parameters ``coexplore tune`` searches, over which range
and grid, and how a point of that space becomes a strategy spec (docs/strategies.md). The
planner's hysteresis ``switch_cost`` (m; TeamPlanner step 6) is a parameter of the ``combined``
and ``burgard`` families: a spec's own ``switch_cost`` overrides the engine's for that strategy
only (``Strategy.switch_cost``), so a tuned strategy carries the hysteresis it was tuned with and
the baselines keep the engine's (2 m). The other planner rules are the same for every strategy.

- ``weighted``: coExplore's cost ``X = size·Rs + rank·Ra + 1·D`` (distance weight fixed at 1:
  a Hungarian or greedy assignment only depends on the ratios of the weights), and the
  assignment. coexplore is (1, 1), co122 (1, 0.5), co122_repo (0.5, 1).
- ``nextfrontier``: ``X = 1·D/Dmax + gain·(1 − S/Smax) + spread·(1 − C/Dmax)``; the default
  nextfrontier is (1, 1).
- ``combined``: both in one cost, ``X = size·Rs + rank·Ra + 1·D + gain·(1 − S/Smax) +
  spread·(1 − C/Dmax)``, the assignment and ``switch_cost``: every combination of the paper's
  criteria (size rank, robot rank, distance) with nextFrontier's (continuous gain, spread from
  the other robots). coexplore is (1, 1, 0, 0, Hungarian, 2 m), nextfrontier (0, 0, 1, 1,
  Hungarian, 2 m).
- ``burgard``: Burgard's distance factor β, the sensor range of the utility discount and
  ``switch_cost``.

A family's ``anchors`` are known strategies written as points of it; a search tries them
first (before its random start-up trials), so the best point is never worse on train than they.

Continuous parameters lie on a grid (``step``), so trials that land on the same point share their
runs in the results store.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Any, Callable, Dict, Mapping, Optional, Tuple

from coexplore.evaluation.sweep import canonical_json

__all__ = ["Param", "Family", "FAMILIES", "get_family", "family_names"]


@dataclass(frozen=True)
class Param:
    """One tunable parameter: a float in [low, high] on a grid of ``step`` (``log``: sampled on
    a log scale, then no grid), or one of ``choices``."""

    name: str
    low: float = 0.0
    high: float = 1.0
    step: Optional[float] = None
    log: bool = False
    choices: Tuple[str, ...] = ()
    meaning: str = ""

    def suggest(self, trial: Any) -> Any:
        """The value an Optuna trial proposes for this parameter."""
        if self.choices:
            return trial.suggest_categorical(self.name, list(self.choices))
        if self.log:
            return round(trial.suggest_float(self.name, self.low, self.high, log=True), 4)
        return round(trial.suggest_float(self.name, self.low, self.high, step=self.step), 6)

    def describe(self) -> str:
        """``name: range`` for docs and ``--help``."""
        if self.choices:
            return f"{self.name} in {{{', '.join(self.choices)}}}"
        grid = "log scale" if self.log else f"step {self.step:g}"
        return f"{self.name} in [{self.low:g}, {self.high:g}] ({grid})"


@dataclass(frozen=True)
class Family:
    """A strategy family: its parameters, ``spec(values)`` (the strategy spec of a point) and
    its ``anchors`` (named points a search tries first)."""

    name: str
    description: str
    params: Tuple[Param, ...]
    build: Callable[[Mapping[str, Any]], Dict[str, Any]]
    anchors: Tuple[Tuple[str, Mapping[str, Any]], ...] = ()

    def spec(self, values: Mapping[str, Any], name: Optional[str] = None) -> Dict[str, Any]:
        """The strategy spec of ``values`` (every parameter of the family), named ``name`` or,
        by default, ``<family>_<8 hex digits of the values>`` (the same point, the same name, so
        its runs are found in the store again)."""
        missing = [p.name for p in self.params if p.name not in values]
        extra = sorted(set(values) - {p.name for p in self.params})
        if missing or extra:
            raise ValueError(f"family {self.name!r}: values need exactly "
                             f"{', '.join(p.name for p in self.params)}; missing "
                             f"{missing or 'none'}, unknown {extra or 'none'}")
        spec = self.build(values)
        digest = hashlib.sha256(canonical_json({"family": self.name, "values": dict(values)})
                                .encode()).hexdigest()[:8]
        return {"name": name or f"{self.name}_{digest}", **spec}

    def suggest(self, trial: Any) -> Dict[str, Any]:
        """Every parameter's value proposed by an Optuna trial, in declaration order."""
        return {p.name: p.suggest(trial) for p in self.params}


def _weighted(values: Mapping[str, Any]) -> Dict[str, Any]:
    return {"weights": {"size": float(values["size"]), "rank": float(values["rank"]),
                        "dist": 1.0},
            "assignment": str(values["assignment"])}


def _nextfrontier(values: Mapping[str, Any]) -> Dict[str, Any]:
    return {"base": "nextfrontier",
            "params": {"w_dist": 1.0, "w_gain": float(values["gain"]),
                       "w_spread": float(values["spread"])}}


def _combined(values: Mapping[str, Any]) -> Dict[str, Any]:
    return {"weights": {"size": float(values["size"]), "rank": float(values["rank"]),
                        "dist": 1.0, "gain": float(values["gain"]),
                        "spread": float(values["spread"])},
            "assignment": str(values["assignment"]),
            "switch_cost": float(values["switch_cost"])}


def _burgard(values: Mapping[str, Any]) -> Dict[str, Any]:
    return {"base": "burgard", "params": {"beta": float(values["beta"]),
                                          "sensor_range": float(values["sensor_range"])},
            "switch_cost": float(values["switch_cost"])}


def _switch_cost() -> Param:
    return Param("switch_cost", 0.0, 6.0, step=0.5,
                 meaning="m a robot pursuing a goal pays for every other frontier (hysteresis; "
                         "the engine's default 2)")


def _weight(name: str, meaning: str) -> Param:
    return Param(name, 0.0, 4.0, step=0.05, meaning=meaning)


FAMILIES: Dict[str, Family] = {family.name: family for family in (
    Family("weighted", "coExplore's weighted ranks: size·Rs + rank·Ra + D, Hungarian or greedy",
           (_weight("size", "weight of the size rank Rs"),
            _weight("rank", "weight of the robot rank Ra"),
            Param("assignment", choices=("hungarian", "greedy"),
                  meaning="assignment of the cost matrix")),
           _weighted),
    Family("nextfrontier", "nextFrontier: D + gain·(1 − S/Smax) + spread·(1 − C/Dmax), Hungarian",
           (_weight("gain", "weight of the information gain term"),
            _weight("spread", "weight of the distance-from-other-robots term")),
           _nextfrontier),
    Family("combined", "coExplore's ranks and nextFrontier's terms in one cost: size·Rs + "
                       "rank·Ra + D + gain·(1 − S/Smax) + spread·(1 − C/Dmax), the assignment "
                       "and the switching cost",
           (_weight("size", "weight of the size rank Rs"),
            _weight("rank", "weight of the robot rank Ra"),
            _weight("gain", "weight of the information gain term 1 − S/Smax"),
            _weight("spread", "weight of the distance-from-other-robots term 1 − C/Dmax"),
            Param("assignment", choices=("hungarian", "greedy"),
                  meaning="assignment of the cost matrix"),
            _switch_cost()),
           _combined,
           anchors=(("coexplore", {"size": 1.0, "rank": 1.0, "gain": 0.0, "spread": 0.0,
                                   "assignment": "hungarian", "switch_cost": 2.0}),
                    ("nextfrontier w_gain 0.95 w_spread 3.25 (the nextfrontier search's best)",
                     {"size": 0.0, "rank": 0.0, "gain": 0.95, "spread": 3.25,
                      "assignment": "hungarian", "switch_cost": 2.0}))),
    Family("burgard", "Burgard et al.: utility − β·D/Dmax, utility discount within the sensor "
                      "range, and the switching cost",
           (Param("beta", 0.05, 8.0, log=True, meaning="distance factor β"),
            Param("sensor_range", 2.0, 20.0, step=0.2,
                  meaning="range (m) of the utility discount P(d)"),
            _switch_cost()),
           _burgard,
           anchors=(("burgard", {"beta": 1.0, "sensor_range": 10.6, "switch_cost": 2.0}),)),
)}


def family_names() -> Tuple[str, ...]:
    """The families ``coexplore tune --family`` accepts."""
    return tuple(FAMILIES)


def get_family(name: str) -> Family:
    """The family ``name``; ``ValueError`` lists the valid ones."""
    if name not in FAMILIES:
        raise ValueError(f"unknown strategy family {name!r}; valid: {', '.join(FAMILIES)}")
    return FAMILIES[name]
