#!/usr/bin/python3
"""Bit-identity check of the in-process engine across code changes (issue 16 item 5).

Speed work on the engine must not change what a run does. This script runs a fixed set of
configurations (the three shipped worlds and the 90 x 70 m building of ``bench/sim_bench.py``,
several strategies, both ``fidelity`` profiles, 2-5 robots, paper-protocol randomness,
``map_mode=shared``, ``distance_downsample``, v1's behaviour) and records, per configuration, the
full summary (without ``wall_time`` and the cycle times), the 5 s series, every navigation goal
(time, robot, x, y, yaw) and digests of the final team map, the trajectories and the final
poses. ``--record`` writes them to a JSON file on the old code; ``--compare`` runs the new code
and exits 1 if anything differs (floats compared exactly, as ``repr``); keys the new code adds to
the summary or to its parameters are listed, not counted as differences (a new metric or a new
parameter whose default keeps today's behaviour: the series, goals, maps and trajectories say
whether it does).

    # on the old code (e.g. a clone of main before the change, built):
    nice /usr/bin/python3 test/slow/engine_identity.py --record /tmp/before.json
    # on the new code:
    nice /usr/bin/python3 test/slow/engine_identity.py --compare /tmp/before.json
    # or record both side by side (PYTHONPATH=<old build's dist-packages> for the old one), then
    /usr/bin/python3 test/slow/engine_identity.py --diff /tmp/before.json /tmp/after.json

``--only SUBSTRING`` restricts both to matching configuration names; ``--list`` prints them.
The whole set takes ~10 min of CPU on the development VM (the building runs dominate);
``--quick`` skips the building.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Tuple

import numpy as np

#: Summary keys that measure the machine, not the run.
TIMING_KEYS = ("wall_time", "cycle_ms_p50", "cycle_ms_p95")

PAPER = {"start_jitter": 0.3, "start_yaw_jitter": 0.5, "range_noise": 0.01}
V1 = {"fidelity": "ideal", "switch_cost": 0.0, "progress_across_goals": False, "drop_after": 0,
      "gain_timeout": 0.0, "footprint_reachability": False}

#: (name, world, strategy, robots, seed, params). "building" is bench/sim_bench.py's building.
CONFIGS: List[Tuple[str, str, str, int, int, Dict[str, Any]]] = [
    ("office-stage-coexplore-5", "office", "coexplore", 5, 0, {"fidelity": "stage"}),
    ("office-ideal-coexplore-5", "office", "coexplore", 5, 1, {"fidelity": "ideal"}),
    ("maze-stage-nearest-3", "maze", "nearest", 3, 0, {"fidelity": "stage"}),
    ("maze-ideal-co122-2", "maze", "co122", 2, 2, {"fidelity": "ideal"}),
    ("open-stage-minpos-4", "open", "minpos", 4, 1, {"fidelity": "stage"}),
    ("open-ideal-burgard-3", "open", "burgard", 3, 0, {"fidelity": "ideal"}),
    ("office-stage-greedy-2-paper", "office", "greedy", 2, 2, dict(PAPER, fidelity="stage")),
    ("maze-stage-nextfrontier-5-paper-shared", "maze", "nextfrontier", 5, 1,
     dict(PAPER, fidelity="stage", map_mode="shared")),
    ("open-ideal-co122_repo-4-paper", "open", "co122_repo", 4, 3, dict(PAPER, fidelity="ideal")),
    ("office-ideal-coexplore-4-downsample2", "office", "coexplore", 4, 3,
     {"fidelity": "ideal", "distance_downsample": 2}),
    ("maze-v1-coexplore-3", "maze", "coexplore", 3, 0, dict(V1)),
    ("open-stage-coexplore-2-paper", "open", "coexplore", 2, 4, dict(PAPER, fidelity="stage")),
    ("building-stage-coexplore-3", "building", "coexplore", 3, 0,
     {"fidelity": "stage", "max_time": 600.0}),
    ("building-ideal-nearest-3", "building", "nearest", 3, 0,
     {"fidelity": "ideal", "max_time": 400.0}),
    ("building-stage-coexplore-3-downsample4", "building", "coexplore", 3, 1,
     {"fidelity": "stage", "max_time": 300.0, "distance_downsample": 4}),
]


def building_world():
    """bench/sim_bench.py's big building: office_grid(1400, 1800, 0) at 0.05 m."""
    from coexplore.sim.procedural import office_grid
    from coexplore.sim.world import World
    return World(name="building90x70", path=Path("<office_grid(1400, 1800, 0)>"),
                 grid=office_grid(1400, 1800, 0), resolution=0.05)


def _digest(array: np.ndarray) -> str:
    array = np.ascontiguousarray(array)
    return hashlib.sha1(str(array.dtype).encode() + str(array.shape).encode()
                        + array.tobytes()).hexdigest()


def _exact(value):
    """Floats as repr (exact), recursively: JSON then compares bit for bit."""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, dict):
        return {str(k): _exact(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_exact(v) for v in value]
    if isinstance(value, np.generic):
        return _exact(value.item())
    return value


def run_config(world, strategy: str, robots: int, seed: int, params: Dict[str, Any]) -> Dict[str, Any]:
    """One configuration's full record (see the module docstring)."""
    from coexplore.sim import engine as engine_module
    from coexplore.sim.engine import Episode
    from coexplore.sim.simulator import Simulator
    goals: List[tuple] = []

    class LoggingSimulator(Simulator):
        def send_goal(self, index, x, y, yaw=None):
            goals.append((round(self.time, 9), int(index), float(x), float(y),
                          None if yaw is None else float(yaw)))
            return super().send_goal(index, x, y, yaw)

    engine_module.Simulator = LoggingSimulator
    try:
        result = Episode(world, strategy, robots, seed, **params).run()
    finally:
        engine_module.Simulator = Simulator
    summary = result.summary()
    for key in TIMING_KEYS:
        summary.pop(key, None)
    # Where the checkout lies is not part of the run.
    summary["world_file"] = Path(str(summary.get("world_file", ""))).name
    return _exact({
        "summary": summary, "series": result.series, "goals": goals,
        "merged_map": _digest(result.merged_map),
        "trajectories": [_digest(t) for t in result.trajectories],
        "final_poses": [list(p) for p in result.final_poses]})


#: Where the new code may add keys without changing the run: new summary fields (metrics) and new
#: parameters (whose defaults must keep today's behaviour, which the rest of the record checks).
ADDITIVE_PATHS = (".summary", ".summary.params")


def _first_difference(a, b, path: str = "", added: List[str] = None) -> str:
    """The first difference between an old record ``a`` and a new one ``b`` ("" if none); keys
    only in the new record under ``ADDITIVE_PATHS`` are appended to ``added`` instead."""
    if type(a) is not type(b):
        return f"{path}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a and path in ADDITIVE_PATHS and added is not None:
                added.append(f"{path}.{k}")
                continue
            if k not in a or k not in b:
                return f"{path}.{k}: only in {'old' if k in a else 'new'}"
            d = _first_difference(a[k], b[k], f"{path}.{k}", added)
            if d:
                return d
        return ""
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: length {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = _first_difference(x, y, f"{path}[{i}]", added)
            if d:
                return d
        return ""
    return "" if a == b else f"{path}: {a!r} vs {b!r}"


def _added(keys: List[str]) -> str:
    return f" (new keys: {', '.join(k.split('.')[-1] for k in keys)})" if keys else ""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--record", type=Path, help="write the records to this JSON file")
    mode.add_argument("--compare", type=Path, help="compare against this JSON file")
    mode.add_argument("--diff", type=Path, nargs=2, metavar=("OLD", "NEW"),
                      help="compare two record files (old and new code recorded side by side)")
    mode.add_argument("--list", action="store_true", help="print the configuration names")
    parser.add_argument("--only", default="", help="only configurations whose name contains this")
    parser.add_argument("--quick", action="store_true", help="skip the building configurations")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="an engine parameter added to every configuration (e.g. "
                             "coordination=decentralised: compared against a record without it, "
                             "a parameter that must not change today's runs); the record's "
                             "params then differ in it only")
    args = parser.parse_args()
    configs = [c for c in CONFIGS if args.only in c[0]
               and not (args.quick and c[1] == "building")]
    if args.list:
        for c in configs:
            print(c[0])
        return 0
    if args.diff:
        old_records, new_records = (json.loads(p.read_text()) for p in args.diff)
        for records in (old_records, new_records):   # records written before the basename rule
            for record in records.values():
                record["summary"]["world_file"] = Path(record["summary"]["world_file"]).name
        failures = 0
        for name in sorted(set(old_records) | set(new_records)):
            if name not in old_records or name not in new_records:
                print(f"{name}: only in {'old' if name in old_records else 'new'}")
                failures += 1
                continue
            added: List[str] = []
            diff = _first_difference(old_records[name], new_records[name], added=added)
            failures += bool(diff)
            print(f"{name}: {'DIFFERS: ' + diff if diff else 'identical'}{_added(added)}")
        print(f"{len(set(old_records) | set(new_records)) - failures} of "
              f"{len(set(old_records) | set(new_records))} configurations identical")
        return 1 if failures else 0
    reference = json.loads(args.compare.read_text()) if args.compare else None
    if reference is not None:
        configs = [c for c in configs if c[0] in reference]
        if not configs:
            print(f"no configuration of {args.compare} matches", file=sys.stderr)
            return 1
    from coexplore.sim.params import parse_param_overrides
    extra = parse_param_overrides(args.param)
    building = None
    records: Dict[str, Any] = {}
    failures = 0
    for name, world_name, strategy, robots, seed, params in configs:
        if world_name == "building":
            building = building or building_world()
            world = building
        else:
            world = world_name
        t0 = time.process_time()
        record = run_config(world, strategy, robots, seed, {**params, **extra})
        if extra and reference is not None:   # the added parameters are what is being tested
            old_params = reference[name]["summary"]["params"]
            for key in extra:
                if key in old_params:
                    record["summary"]["params"][key] = old_params[key]
        cpu = time.process_time() - t0
        s = record["summary"]
        sim_time = float(s["sim_time"])
        line = (f"{name}: sim {sim_time:.0f} s, {cpu:.1f} s CPU ({sim_time / max(cpu, 1e-9):.0f}x), "
                f"{len(record['goals'])} goals, outcome {s['outcome']}")
        if reference is not None:
            added = []
            diff = _first_difference(reference[name], record, added=added)
            if diff:
                failures += 1
                line += f"  DIFFERS: {diff}"
            else:
                line += "  identical" + _added(added)
        print(line, flush=True)
        records[name] = record
    if args.record:
        args.record.write_text(json.dumps(records, indent=0, sort_keys=True))
        print(f"wrote {len(records)} records to {args.record}")
    if reference is not None:
        print(f"{len(configs) - failures} of {len(configs)} configurations identical")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
