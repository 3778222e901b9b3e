"""The stage-like simulator and the in-process engine (no rospy).

- :class:`World`: ground-truth worlds; :func:`load_world` (:mod:`coexplore.sim.importers`) reads
  them from world files (map_server YAML + image + starts, HouseExpo, Stage);
  :mod:`coexplore.sim.preparation` prepares one for a run (resolution, starts, explorable area).
- :class:`Simulator`: robots, lidar ray casting, mapping with known poses, map merge and
  navigation, stepped at a fixed rate (what ``sim_node`` drives over ROS).
- :class:`Episode`: one exploration run composed of the same core functions as the ROS graph;
  ``Episode(world, strategy, n_robots, seed, **params).run()`` -> :class:`EpisodeResult`.
- :class:`SimParams`: every parameter with its default (``DEFAULT_PARAMS``).

The simulator and engine (which need the compiled ``coexplore._core``) are imported on first
use, so ``coexplore.sim.world`` and ``coexplore.sim.importers`` work on their own.
"""
from importlib import import_module

from coexplore.sim.params import SimParams
from coexplore.sim.world import World, WorldError
from coexplore.sim.importers import load_world, shipped_worlds

#: Every engine parameter with its default.
DEFAULT_PARAMS = SimParams.defaults()

_LAZY = {
    "Episode": "coexplore.sim.engine",
    "EpisodeResult": "coexplore.sim.engine",
    "Simulator": "coexplore.sim.simulator",
    "GoalStatus": "coexplore.sim.navigation",
    "Navigator": "coexplore.sim.navigation",
    "TeamMap": "coexplore.sim.mapping",
}

__all__ = ["World", "WorldError", "load_world", "shipped_worlds", "SimParams", "DEFAULT_PARAMS",
           *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'coexplore.sim' has no attribute {name!r}")
