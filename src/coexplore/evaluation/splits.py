"""Train / validation / test splits of a world suite by building (issue 25).

A search that picks a strategy on some buildings and is scored on the same ones measures how well
it fits them, not how it does on a new building. The split is therefore by *building*: every
world of one building (its ``source_id`` in tools/floorplans.py's manifest; one HouseExpo plan is
one house) lands in one split, never in two. It is fixed by a seed and written to a manifest
(``bench/splits.yaml``) that is committed, so the split a result was tuned on is on record:

- buildings are ordered by ``sha256("coexplore-split:<seed>:<building>")`` and cut in that order
  into ``test``, ``validation`` and ``train`` (``round(n * fraction)`` buildings each for test and
  validation, the rest train): the same seed and suite always give the same split;
- ``final_test`` holds the shipped worlds (``worlds/``) and the real SLAM maps of
  tools/real_maps.py: never in the suite, listed so that ``coexplore tune`` refuses them;
- every suite world keeps the sha256 of its image from the suite manifest, so a world file is
  checked to be the building the manifest says (a renamed copy of a held-out building is refused).

``coexplore split`` writes the manifest; :func:`load_split` reads and checks it.
"""
from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Union

import yaml

from coexplore import atomic, safe_yaml
from coexplore.evaluation.floorplan_manifest import read_manifest_rows

__all__ = ["SplitError", "SplitManifest", "SPLITS", "FINAL_TEST", "DEFAULT_FRACTIONS",
           "REAL_MAPS", "make_split", "read_suite_manifest", "build_split", "load_split",
           "write_split", "image_sha256"]

SPLITS = ("train", "validation", "test")
FINAL_TEST = "final_test"
DEFAULT_FRACTIONS: Dict[str, float] = {"train": 0.6, "validation": 0.2, "test": 0.2}
#: The real SLAM maps of tools/real_maps.py (docs/results/real_maps.md): a final test set.
REAL_MAPS = ("aws_bookstore", "aws_small-house", "lse_arena", "tb3_world", "willow05", "willow10")
MANIFEST_KEYS = ("seed", "fractions", "suite", "suite_sha256", "final_test", "worlds")


class SplitError(ValueError):
    """A split cannot be made or a manifest is invalid; the message names the file and key."""


@dataclass(frozen=True)
class SplitManifest:
    """A split of a suite: ``worlds`` maps each suite world to its building, split and image
    digest; ``final_test`` lists held-out worlds by source (``shipped``, ``real_maps``)."""

    seed: int
    fractions: Dict[str, float]
    suite: str
    suite_sha256: str
    worlds: Dict[str, Dict[str, str]]
    final_test: Dict[str, List[str]] = field(default_factory=dict)
    path: Optional[Path] = None

    def names(self, split: str) -> List[str]:
        """The worlds of ``split`` (one of :data:`SPLITS` or ``final_test``), sorted."""
        if split == FINAL_TEST:
            return sorted(n for names in self.final_test.values() for n in names)
        if split not in SPLITS:
            raise SplitError(f"unknown split {split!r}; valid: {', '.join(SPLITS + (FINAL_TEST,))}")
        return sorted(w for w, row in self.worlds.items() if row["split"] == split)

    def split_of(self, world: str) -> Optional[str]:
        """The split holding ``world`` (a name), ``final_test`` or ``None`` when not listed."""
        if world in self.worlds:
            return self.worlds[world]["split"]
        if world in self.names(FINAL_TEST):
            return FINAL_TEST
        return None

    def buildings(self, split: str) -> List[str]:
        """The distinct buildings of a suite split."""
        return sorted({self.worlds[w]["building"] for w in self.names(split)})

    def check_world(self, name: str, path: Optional[Union[str, os.PathLike]], allowed: Sequence[str],
                    what: str = "world") -> None:
        """Raise :class:`SplitError` unless world ``name`` belongs to one of the ``allowed``
        splits and (given its file ``path``) its image is the one the manifest records; a file
        whose image is that of a world of another split is named as that world."""
        split = self.split_of(name)
        if split not in allowed:
            where = f"in the {split!r} split" if split else "not in the split manifest"
            raise SplitError(f"{what} {name!r} is {where} ({self._label()}); only "
                             f"{' / '.join(allowed)} worlds may be used here")
        if path is None or name not in self.worlds:
            return
        digest = image_sha256(path)
        expected = self.worlds[name].get("png_sha256")
        if expected and digest != expected:
            other = next((w for w, row in self.worlds.items()
                          if row.get("png_sha256") == digest), None)
            also = f"; it is the image of {other!r} ({self.worlds[other]['split']})" if other else ""
            raise SplitError(f"{what} {name!r}: the image of {path} has sha256 {digest}, the "
                             f"split manifest records {expected}{also}")

    def _label(self) -> str:
        return str(self.path) if self.path else f"split seed {self.seed}"


def _building_order_key(seed: int, building: str) -> str:
    return hashlib.sha256(f"coexplore-split:{seed}:{building}".encode()).hexdigest()


def _counts(n: int, fractions: Mapping[str, float]) -> Dict[str, int]:
    test = int(round(n * fractions["test"]))
    validation = int(round(n * fractions["validation"]))
    return {"test": test, "validation": validation, "train": n - test - validation}


def _check_fractions(fractions: Mapping[str, float], where: str) -> Dict[str, float]:
    if set(fractions) != set(SPLITS):
        raise SplitError(f"{where}: 'fractions' must give {', '.join(SPLITS)}, got "
                         f"{', '.join(map(str, fractions)) or 'none'}")
    out = {}
    for name in SPLITS:
        value = fractions[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or not 0 < value < 1:
            raise SplitError(f"{where}: 'fractions.{name}' must be a number in (0, 1), "
                             f"got {value!r}")
        out[name] = float(value)
    if abs(sum(out.values()) - 1.0) > 1e-9:
        raise SplitError(f"{where}: 'fractions' must sum to 1, got {sum(out.values()):g}")
    return out


def make_split(buildings_of: Mapping[str, str], seed: int,
               fractions: Mapping[str, float] = DEFAULT_FRACTIONS) -> Dict[str, str]:
    """world -> split for the worlds of ``buildings_of`` (world -> building): buildings in the
    seed's hash order, cut into test, validation, train; every split gets at least one building.
    """
    fractions = _check_fractions(fractions, "split")
    buildings = sorted(set(buildings_of.values()), key=lambda b: _building_order_key(seed, b))
    counts = _counts(len(buildings), fractions)
    empty = [name for name in SPLITS if counts[name] < 1]
    if empty:
        raise SplitError(f"{len(buildings)} buildings give no building to "
                         f"{', '.join(empty)} at fractions {fractions}; need more buildings")
    split_of_building: Dict[str, str] = {}
    start = 0
    for name in ("test", "validation", "train"):
        for building in buildings[start:start + counts[name]]:
            split_of_building[building] = name
        start += counts[name]
    return {world: split_of_building[b] for world, b in buildings_of.items()}


def _file_sha256(path: Union[str, os.PathLike]) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def image_sha256(world_path: Union[str, os.PathLike]) -> str:
    """sha256 of the image a map_server world YAML names (relative to the YAML)."""
    world_path = Path(world_path)
    try:
        data = safe_yaml.load_file(world_path)
    except (OSError, yaml.YAMLError) as exc:
        raise SplitError(f"world {world_path}: cannot read: {exc}") from None
    image = data.get("image") if isinstance(data, Mapping) else None
    if not isinstance(image, str):
        raise SplitError(f"world {world_path}: no 'image' to check against the split manifest")
    try:
        return _file_sha256(world_path.parent / image)
    except OSError as exc:
        raise SplitError(f"world {world_path}: cannot read its image {image}: "
                         f"{exc.strerror or exc}") from None


def read_suite_manifest(path: Union[str, os.PathLike]) -> Dict[str, Dict[str, str]]:
    """tools/floorplans.py's ``manifest.csv`` -> {world: {building, png_sha256}} for its rows
    with status ``ok``."""
    path = Path(path)
    rows = read_manifest_rows(path, ("name", "source_id", "status", "png_sha256"), SplitError)
    out: Dict[str, Dict[str, str]] = {}
    for i, row in enumerate(rows, start=2):
        if row["status"] != "ok":
            continue
        if not row["name"] or not row["source_id"]:
            raise SplitError(f"{path}:{i}: empty name or source_id")
        if row["name"] in out:
            raise SplitError(f"{path}:{i}: world {row['name']!r} listed twice")
        out[row["name"]] = {"building": row["source_id"], "png_sha256": row["png_sha256"]}
    if not out:
        raise SplitError(f"{path}: no world with status ok")
    return out


def build_split(suite_manifest: Union[str, os.PathLike], seed: int,
                fractions: Mapping[str, float] = DEFAULT_FRACTIONS,
                final_test: Optional[Mapping[str, Iterable[str]]] = None) -> SplitManifest:
    """The split of the suite of ``suite_manifest`` for ``seed``. ``final_test`` defaults to the
    shipped worlds and :data:`REAL_MAPS`; a suite world with a final-test name is refused."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SplitError(f"split seed must be a non-negative integer, got {seed!r}")
    suite = read_suite_manifest(suite_manifest)
    if final_test is None:
        from coexplore.sim.importers import shipped_worlds
        final_test = {"shipped": shipped_worlds(), "real_maps": list(REAL_MAPS)}
    held = {source: sorted(set(names)) for source, names in final_test.items()}
    clash = sorted(set(suite) & {n for names in held.values() for n in names})
    if clash:
        raise SplitError(f"{suite_manifest}: suite world(s) {', '.join(clash)} have the names "
                         "of final-test worlds")
    assignment = make_split({w: row["building"] for w, row in suite.items()}, seed, fractions)
    worlds = {w: {"building": suite[w]["building"], "split": assignment[w],
                  "png_sha256": suite[w]["png_sha256"]} for w in sorted(suite)}
    return SplitManifest(seed=seed, fractions=dict(_check_fractions(fractions, "split")),
                         suite=str(suite_manifest), suite_sha256=_file_sha256(suite_manifest),
                         worlds=worlds, final_test=held)


def write_split(manifest: SplitManifest, path: Union[str, os.PathLike], command: str = "") -> Path:
    """Write ``manifest`` as YAML to ``path`` (atomically: a temporary file renamed)."""
    path = Path(path)
    counts = {s: len(manifest.names(s)) for s in SPLITS}
    header = ["# Train / validation / test split of a world suite by building (issue 25;",
              "# docs/tuning.md, coexplore.evaluation.splits). Generated; do not edit by hand."]
    if command:
        header.append(f"# Written by: {command}")
    header.append("# Worlds: " + ", ".join(f"{counts[s]} {s}" for s in SPLITS)
                  + f"; final test (never searched): {len(manifest.names(FINAL_TEST))}.")
    body = {"seed": manifest.seed, "fractions": manifest.fractions, "suite": manifest.suite,
            "suite_sha256": manifest.suite_sha256, "final_test": manifest.final_test,
            "worlds": manifest.worlds}
    text = "\n".join(header) + "\n" + yaml.safe_dump(body, sort_keys=False, width=100)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic.write_text(path, text)


def load_split(path: Union[str, os.PathLike]) -> SplitManifest:
    """Read and check a split manifest: keys, fractions, every world in one split of
    :data:`SPLITS`, every building in one split only, final-test names outside the suite."""
    path = Path(path)
    where = str(path)
    try:
        data = safe_yaml.load_file(path)
    except OSError as exc:
        raise SplitError(f"{where}: cannot read the split manifest: {exc.strerror or exc}") \
            from None
    except yaml.YAMLError as exc:
        raise SplitError(f"{where}: not valid YAML: {exc}") from None
    if not isinstance(data, Mapping):
        raise SplitError(f"{where}: a split manifest is a mapping with keys "
                         f"{', '.join(MANIFEST_KEYS)}")
    unknown = sorted(set(map(str, data)) - set(MANIFEST_KEYS))
    missing = [k for k in MANIFEST_KEYS if k not in data]
    if unknown or missing:
        raise SplitError(f"{where}: " + "; ".join(
            ([f"unknown key(s) {', '.join(unknown)}"] if unknown else [])
            + ([f"missing key(s) {', '.join(missing)}"] if missing else [])))
    seed = data["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SplitError(f"{where}: 'seed' must be a non-negative integer, got {seed!r}")
    if not isinstance(data["fractions"], Mapping):
        raise SplitError(f"{where}: 'fractions' must be a mapping")
    fractions = _check_fractions(data["fractions"], where)
    worlds_in = data["worlds"]
    if not isinstance(worlds_in, Mapping) or not worlds_in:
        raise SplitError(f"{where}: 'worlds' must be a non-empty mapping world -> "
                         "{building, split, png_sha256}")
    worlds: Dict[str, Dict[str, str]] = {}
    split_of_building: Dict[str, str] = {}
    for name, row in worlds_in.items():
        key = f"worlds.{name}"
        if not isinstance(row, Mapping) or not isinstance(row.get("building"), str) \
                or row.get("split") not in SPLITS:
            raise SplitError(f"{where}: '{key}' must hold a building (string) and a split "
                             f"({', '.join(SPLITS)}), got {row!r}")
        building, split = row["building"], row["split"]
        if split_of_building.setdefault(building, split) != split:
            raise SplitError(f"{where}: '{key}': building {building!r} is in both "
                             f"{split_of_building[building]!r} and {split!r}")
        worlds[str(name)] = {"building": building, "split": split,
                             "png_sha256": str(row.get("png_sha256", ""))}
    final_in = data["final_test"]
    if not isinstance(final_in, Mapping):
        raise SplitError(f"{where}: 'final_test' must map a source to a list of world names")
    final_test: Dict[str, List[str]] = {}
    for source, names in final_in.items():
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise SplitError(f"{where}: 'final_test.{source}' must be a list of world names")
        clash = sorted(set(names) & set(worlds))
        if clash:
            raise SplitError(f"{where}: 'final_test.{source}': {', '.join(clash)} also in "
                             "'worlds'")
        final_test[str(source)] = list(names)
    return SplitManifest(seed=seed, fractions=fractions, suite=str(data["suite"]),
                         suite_sha256=str(data["suite_sha256"]), worlds=worlds,
                         final_test=final_test, path=path)

