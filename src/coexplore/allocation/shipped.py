"""Strategies shipped as spec files (``config/strategies/<name>.yaml``), registered by name.

``coexplore_tuned`` is the best point of a ``coexplore tune`` search (issue 25, docs/tuning.md):
its file says the command that reproduces it, and the search.yaml of that command's --out
(docs/results/tuned/<family>/) records the search. A shipped file is an ordinary strategy spec
(docs/strategies.md) whose ``name`` is the registered name; :mod:`coexplore.allocation.spec` builds and registers them.
"""
from __future__ import annotations

import os
from pathlib import Path
__all__ = ["SHIPPED", "strategies_dir", "strategy_file"]

#: Registered names of the shipped strategy files.
SHIPPED = ("coexplore_tuned",)


def strategies_dir() -> Path:
    """``$COEXPLORE_STRATEGIES_DIR`` if set, else the package's ``config/strategies`` (the
    repository root is the catkin package, three levels above this file), else that of the
    installed package (rospkg, optional)."""
    env = os.environ.get("COEXPLORE_STRATEGIES_DIR")
    if env:
        return Path(env)
    local = Path(__file__).resolve().parents[3] / "config" / "strategies"
    if local.is_dir():
        return local
    try:  # pragma: no cover - only in an install space
        import rospkg
        return Path(rospkg.RosPack().get_path("coexplore")) / "config" / "strategies"
    except Exception:  # noqa: BLE001 - any failure means "not installed"
        return local


def strategy_file(name: str) -> Path:
    """The spec file of the shipped strategy ``name``."""
    return strategies_dir() / f"{name}.yaml"
