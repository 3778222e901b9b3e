"""The run a simulated ROS graph performs, read from the parameter server.

``sim_node`` and ``recorder_node`` both need the same world, robot count, seed and engine
parameters (start poses and start jitter depend on all of them), so both build the run with
:func:`episode_from_params`: an :class:`coexplore.sim.Episode` that is never run, only asked for
its world, start poses and :class:`~coexplore.sim.params.SimParams` -- exactly what
``coexplore run`` would use for the same arguments.

Parameters (in the namespace given, ``~`` for the node's own):

- ``world`` (string, default ``office``): a shipped world's name or a world file path;
- ``robots`` (int, default 3): robots ``robot_0 ... robot_{N-1}``;
- ``seed`` (int, default 0);
- any engine parameter by its name (``coexplore run --list-params``), e.g. ``range_noise``.
"""
from __future__ import annotations

from typing import Any, Dict, Optional

import rospy

from coexplore.ros.node import read_bool, read_int, read_number
from coexplore.sim import SimParams

__all__ = ["engine_overrides", "episode_from_params", "read_int", "read_number", "read_bool"]


def _name(namespace: str, key: str) -> str:
    if namespace in ("", "~"):
        return namespace + key
    return namespace.rstrip("/") + "/" + key


def engine_overrides(namespace: str = "~") -> Dict[str, Any]:
    """Every :class:`SimParams` field set as a parameter in ``namespace``."""
    out = {}
    for key in SimParams.names():
        name = _name(namespace, key)
        if rospy.has_param(name):
            out[key] = rospy.get_param(name)
    return out


def episode_from_params(namespace: str = "~", strategy: Any = "coexplore",
                        extra_overrides: Optional[Dict[str, Any]] = None):
    """The :class:`~coexplore.sim.Episode` described by the parameters in ``namespace`` (see the
    module docstring); ``extra_overrides`` win over them. ``ValueError`` names a bad value."""
    from coexplore.sim import Episode
    world = rospy.get_param(_name(namespace, "world"), "office")
    if not isinstance(world, str) or not world.strip():
        raise ValueError(f"{_name(namespace, 'world')} must be a world name or file, got {world!r}")
    robots = read_int(_name(namespace, "robots"), 3, minimum=1)
    seed = read_int(_name(namespace, "seed"), 0, minimum=0)
    overrides = engine_overrides(namespace)
    overrides.update(extra_overrides or {})
    return Episode(world.strip(), strategy=strategy, n_robots=robots, seed=seed, **overrides)
