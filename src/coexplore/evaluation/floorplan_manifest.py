"""Reading tools/floorplans.py's ``manifest.csv`` (one row per converted floor plan: its source
repository, commit, licence, status, world name, building id and image digest), for the split of
the suite (splits.py) and the ranking report's sources (rank_report.py)."""
from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Dict, List, Sequence, Type, Union

__all__ = ["read_manifest_rows"]


def read_manifest_rows(path: Union[str, os.PathLike], columns: Sequence[str],
                       error: Type[Exception] = ValueError,
                       allow_empty: bool = False) -> List[Dict[str, str]]:
    """The rows of the manifest at ``path`` as dicts, checked to have ``columns``. An unreadable
    file, missing columns or (unless ``allow_empty``) no rows raise ``error`` with a message
    naming the file and what was expected."""
    path = Path(path)
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise error(f"{path}: cannot read the floor-plan manifest: {exc.strerror or exc}") \
            from None
    except (csv.Error, UnicodeDecodeError) as exc:
        raise error(f"{path}: not a CSV floor-plan manifest: {exc}") from None
    if (not rows and not allow_empty) or (rows and any(c not in rows[0] for c in columns)):
        raise error(f"{path}: a floor-plan manifest needs the columns {', '.join(columns)} "
                    "(tools/floorplans.py's manifest.csv)")
    return rows
