"""How a robot's namespace turns into its names (frontier_node's C++ follows the same rules).

A robot is a namespace such as ``tb3_0``, or ``''`` for a single robot without one (explore_lite's
setup). Its tf base frame and its move_base action are

- the explicit name given for it (``~robot_base_frames``), else
- a pattern containing ``{robot}`` with the namespace put in (``{robot}_base_footprint``), else
- ``<robot>/<name>`` (``tb3_0/base_link``, ``tb3_0/move_base``), or ``<name>`` alone for ``''``.
"""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

ROBOT_KEY = "{robot}"


def robot_scoped(robot: str, name: str) -> str:
    """``name`` for ``robot`` by the rules above. A pattern may be absolute
    (``/{robot}/move_base``); otherwise the result is relative, so it moves with a namespace."""
    if ROBOT_KEY in name:
        return name.replace(ROBOT_KEY, robot).replace("//", "/")
    name = name.lstrip("/")
    return f"{robot}/{name}" if robot else name


def robot_frames(robots: Sequence[str], base_frame: str,
                 explicit: Optional[Sequence[str]] = None) -> Tuple[str, ...]:
    """Each robot's tf base frame; ``explicit`` (one per robot) wins."""
    if explicit:
        if len(explicit) != len(robots) or not all(isinstance(f, str) and f.strip("/")
                                                   for f in explicit):
            raise ValueError(f"~robot_base_frames must list one non-empty frame per robot "
                             f"({len(robots)}: {list(robots)}), got {list(explicit)!r}")
        return tuple(f.lstrip("/") for f in explicit)
    return tuple(robot_scoped(r, base_frame).lstrip("/") for r in robots)
