"""rviz display configs for a team: generated for the run's robots (rviz configs cannot loop).

:func:`config` spells out, per robot, a group (named with the robot's colour) with its laser
scan, pose, trajectory and plan, and one "2D Nav Goal" tool per robot publishing
``<robot>/move_base_simple/goal`` (move_base's own simple-goal topic); every topic is relative, so
rviz started in a namespace shows that namespace's team. The view is fitted to the world's
extent and the window to the view, so a screenshot of the window has no dead margins. Colours are
those of the assignment lines (:data:`coexplore.ros.conversions.ROBOT_COLOURS`); the legend is
drawn by rviz_node as text markers (``coexplore/legend_markers``) beside the map.

Needs no ROS graph: rviz/generate_rviz.py and the tests use it offline.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

from coexplore.ros.conversions import ROBOT_COLOURS

#: Names of :data:`ROBOT_COLOURS` (the assignment lines' palette), for the legend and groups.
ROBOT_COLOUR_NAMES = ("red", "blue", "green", "orange", "purple", "cyan", "yellow", "grey")

#: Pixels of the window that are not render panel, measured on rviz 1.14 (Debian 12) under Xvfb
#: (docs/rviz.png): the Displays dock and splitter plus the hidden right dock's handle across,
#: the menu bar, toolbar and status bar down.
DOCK_WIDTH = 380
CHROME_HEIGHT = 92
#: Metres of map frame to the right of the world kept for the legend.
LEGEND_WIDTH_M = 3.5


@dataclass(frozen=True)
class Extent:
    """An axis-aligned box of the map frame (metres)."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        return self.y1 - self.y0


def robot_colour(index: int) -> Tuple[float, float, float]:
    return ROBOT_COLOURS[index % len(ROBOT_COLOURS)]


def robot_label(name: str, index: int) -> str:
    """``robot_0 (red)``; a robot without namespace is ``robot (red)``."""
    return f"{name or 'robot'} ({ROBOT_COLOUR_NAMES[index % len(ROBOT_COLOUR_NAMES)]})"


def robot_names(value) -> List[str]:
    """``robots`` as launch files give it: a count N (``robot_0 ... robot_{N-1}``) or a list of
    namespaces (``['']``: one robot without namespace)."""
    if isinstance(value, bool):
        raise ValueError(f"robots must be a robot count or a list of names, got {value!r}")
    if isinstance(value, int):
        if not 1 <= value <= 1000:
            raise ValueError(f"robots count must be in 1..1000, got {value}")
        return [f"robot_{i}" for i in range(value)]
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        names = [v.strip("/") for v in value]
        if len(set(names)) != len(names):
            raise ValueError(f"robots has duplicate names: {list(value)}")
        if "" in names and len(names) > 1:
            raise ValueError("robots: the empty namespace '' is only valid for a single robot")
        return names
    raise ValueError(f"robots must be a robot count >= 1 or a non-empty list of names, got {value!r}")


def _topic(robot: str, name: str) -> str:
    return f"{robot}/{name}" if robot else name


def _rgb255(c) -> str:
    return "; ".join(str(int(round(255 * v))) for v in c)


def robot_group(name: str, index: int) -> dict:
    colour = _rgb255(robot_colour(index))
    path = {"Alpha": 1, "Buffer Length": 1, "Pose Style": "None", "Queue Size": 10,
            "Unreliable": False, "Offset": {"X": 0, "Y": 0, "Z": 0}}
    return {
        "Class": "rviz/Group", "Name": robot_label(name, index), "Enabled": True,
        "Displays": [
            {"Class": "rviz/LaserScan", "Name": "scan", "Enabled": True,
             "Topic": _topic(name, "base_scan"), "Style": "Flat Squares", "Size (m)": 0.06,
             "Size (Pixels)": 3, "Color Transformer": "FlatColor", "Color": colour, "Alpha": 0.8,
             "Decay Time": 0, "Queue Size": 10, "Unreliable": False,
             "Position Transformer": "XYZ", "Use Fixed Frame": True, "Use rainbow": False},
            {"Class": "rviz/Odometry", "Name": "pose", "Enabled": True,
             "Topic": _topic(name, "odom"), "Keep": 1, "Position Tolerance": 0.1,
             "Angle Tolerance": 0.1, "Queue Size": 10, "Unreliable": False,
             "Shape": {"Value": "Arrow", "Color": colour, "Alpha": 1, "Shaft Length": 0.5,
                       "Shaft Radius": 0.08, "Head Length": 0.25, "Head Radius": 0.18},
             "Covariance": {"Value": False}},
            dict(path, Class="rviz/Path", Name="trajectory", Enabled=True,
                 Topic=_topic(name, "trajectory"), Color=colour, **{"Line Style": "Billboards",
                                                                    "Line Width": 0.05}),
            dict(path, Class="rviz/Path", Name="plan", Enabled=True,
                 Topic=_topic(name, "move_base/plan"), Color=colour, Alpha=0.5,
                 **{"Line Style": "Lines", "Line Width": 0.03}),
        ],
    }


def geometry(extent: Optional[Extent], render_height: int = 850) -> Tuple[int, int, float]:
    """``(window_width, window_height, scale px/m)``: the render panel shows the world and the
    legend strip beside it, filling the panel (no dead margins)."""
    if extent is None:
        extent = Extent(0.0, 0.0, 20.0, 20.0)
    view_w = extent.width + LEGEND_WIDTH_M
    # a little air around the map so its walls are not on the panel's edge
    scale = render_height / (extent.height * 1.04)
    render_width = int(round(view_w * 1.02 * scale))
    return DOCK_WIDTH + render_width, render_height + CHROME_HEIGHT, scale


def config(robots: Sequence[str], extent: Optional[Extent] = None, global_frame: str = "map",
           render_height: int = 850) -> dict:
    """The rviz config (a dict to dump as YAML) for ``robots`` viewing ``extent``."""
    width, height, scale = geometry(extent, render_height)
    ext = extent or Extent(0.0, 0.0, 20.0, 20.0)
    centre_x = ext.x0 + (ext.width + LEGEND_WIDTH_M) / 2.0
    centre_y = ext.y0 + ext.height / 2.0
    displays: List[Dict] = [
        {"Class": "rviz/Map", "Name": "merged map", "Enabled": True, "Topic": "map", "Alpha": 0.8,
         "Color Scheme": "map", "Draw Behind": True, "Unreliable": False, "Use Timestamp": False},
        {"Class": "rviz/MarkerArray", "Name": "frontiers", "Enabled": True,
         "Marker Topic": "coexplore/frontier_markers", "Queue Size": 10,
         "Namespaces": {"frontier_cells": True, "frontier_goals": True, "frontier_sizes": True}},
        {"Class": "rviz/MarkerArray", "Name": "assignment", "Enabled": True,
         "Marker Topic": "coexplore/assignment_markers", "Queue Size": 10,
         "Namespaces": {"assignment": True}},
        {"Class": "rviz/MarkerArray", "Name": "legend", "Enabled": True,
         "Marker Topic": "coexplore/legend_markers", "Queue Size": 10,
         "Namespaces": {"legend": True}},
    ] + [robot_group(name, i) for i, name in enumerate(robots)]
    tools = [{"Class": "rviz/Interact", "Hide Inactive Objects": True}, {"Class": "rviz/MoveCamera"},
             {"Class": "rviz/Select"}, {"Class": "rviz/FocusCamera"}, {"Class": "rviz/Measure"}]
    # One "2D Nav Goal" per robot, in the order of the legend: the tool's Topic (Tool Properties
    # panel) says which robot it drives.
    tools += [{"Class": "rviz/SetGoal", "Topic": _topic(name, "move_base_simple/goal")}
              for name in robots]
    return {
        "Panels": [
            {"Class": "rviz/Displays", "Name": "Displays", "Help Height": 0,
             "Tree Height": height - 120,
             "Property Tree Widget": {"Expanded": ["/Global Options1"], "Splitter Ratio": 0.5}},
        ],
        "Visualization Manager": {
            "Class": "", "Name": "root", "Enabled": True,
            "Displays": displays,
            "Global Options": {"Background Color": "48; 48; 48", "Default Light": True,
                               "Fixed Frame": global_frame, "Frame Rate": 15},
            "Tools": tools,
            "Value": True,
            "Views": {
                "Current": {"Class": "rviz/TopDownOrtho", "Name": "Current View",
                            "Target Frame": "<Fixed Frame>", "X": round(centre_x, 3),
                            "Y": round(centre_y, 3), "Angle": 0, "Scale": round(scale, 3),
                            "Near Clip Distance": 0.01, "Invert Z Axis": False,
                            "Value": "TopDownOrtho (rviz)",
                            "Enable Stereo Rendering": {"Value": False}},
                "Saved": None,
            },
        },
        "Window Geometry": {"Displays": {"collapsed": False}, "Height": height, "Width": width,
                            "Hide Left Dock": False, "Hide Right Dock": True, "X": 0, "Y": 0},
    }


def legend_entries(robots: Sequence[str], extent: Optional[Extent]) -> List[Tuple[str, Tuple[float, float, float], float, float]]:
    """``(text, rgb, x, y)`` of each legend line: the robot's name in its colour, in a column
    right of the world, top down."""
    ext = extent or Extent(0.0, 0.0, 20.0, 20.0)
    x = ext.x1 + LEGEND_WIDTH_M / 2.0
    step = min(0.9, (ext.height - 0.5) / max(len(robots), 1))
    return [(name or "robot", robot_colour(i), x, ext.y1 - 0.6 - i * step)
            for i, name in enumerate(robots)]


HEADER = "# Generated by coexplore.ros.rviz_config (rviz/generate_rviz.py); rerun it rather than edit.\n"


def dump(cfg: dict) -> str:
    import yaml

    return HEADER + yaml.safe_dump(cfg, sort_keys=False, default_flow_style=False)
