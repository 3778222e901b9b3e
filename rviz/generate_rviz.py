#!/usr/bin/python3
"""Writes rviz/coexplore.rviz: merged map, frontier and assignment markers, and per robot its
laser scan, pose (odometry arrow) and trajectory. rviz configs cannot loop over robots, so this
script spells out robot_0 ... robot_{N-1}; rerun it with --robots N for larger teams."""
from __future__ import annotations

import argparse
from pathlib import Path

import yaml

# One colour per robot (R, G, B), shared with the assignment lines' palette order.
PALETTE = [(228, 26, 28), (55, 126, 184), (77, 175, 74), (152, 78, 163), (255, 127, 0),
           (166, 86, 40), (247, 129, 191), (153, 153, 153)]


def rgb(c) -> str:
    return f"{c[0]}; {c[1]}; {c[2]}"


def robot_group(i: int) -> dict:
    colour = PALETTE[i % len(PALETTE)]
    ns = f"robot_{i}"
    return {
        "Class": "rviz/Group", "Name": ns, "Enabled": True,
        "Displays": [
            {"Class": "rviz/LaserScan", "Name": "scan", "Enabled": True, "Topic": f"/{ns}/base_scan",
             "Style": "Flat Squares", "Size (m)": 0.06, "Size (Pixels)": 3, "Color Transformer": "FlatColor", "Color": rgb(colour),
             "Alpha": 0.8, "Decay Time": 0, "Queue Size": 10, "Unreliable": False,
             "Position Transformer": "XYZ", "Use Fixed Frame": True, "Use rainbow": False},
            {"Class": "rviz/Odometry", "Name": "pose", "Enabled": True, "Topic": f"/{ns}/odom",
             "Keep": 1, "Position Tolerance": 0.1, "Angle Tolerance": 0.1, "Queue Size": 10,
             "Unreliable": False,
             "Shape": {"Value": "Arrow", "Color": rgb(colour), "Alpha": 1,
                       "Shaft Length": 0.5, "Shaft Radius": 0.08, "Head Length": 0.25, "Head Radius": 0.18},
             "Covariance": {"Value": False}},
            {"Class": "rviz/Path", "Name": "trajectory", "Enabled": True, "Topic": f"/{ns}/trajectory",
             "Color": rgb(colour), "Alpha": 1, "Line Style": "Billboards", "Line Width": 0.05,
             "Buffer Length": 1, "Pose Style": "None", "Queue Size": 10, "Unreliable": False,
             "Offset": {"X": 0, "Y": 0, "Z": 0}},
            {"Class": "rviz/Path", "Name": "plan", "Enabled": True, "Topic": f"/{ns}/move_base/plan",
             "Color": rgb(colour), "Alpha": 0.5, "Line Style": "Lines", "Line Width": 0.03,
             "Buffer Length": 1, "Pose Style": "None", "Queue Size": 10, "Unreliable": False,
             "Offset": {"X": 0, "Y": 0, "Z": 0}},
        ],
    }


def config(robots: int, centre=(10.0, 10.0), scale: float = 38.0) -> dict:
    displays = [
        {"Class": "rviz/Map", "Name": "merged map", "Enabled": True, "Topic": "/map", "Alpha": 0.8,
         "Color Scheme": "map", "Draw Behind": True, "Unreliable": False, "Use Timestamp": False},
        {"Class": "rviz/MarkerArray", "Name": "frontiers", "Enabled": True,
         "Marker Topic": "/coexplore/frontier_markers", "Queue Size": 10,
         "Namespaces": {"frontier_cells": True, "frontier_goals": True, "frontier_sizes": True}},
        {"Class": "rviz/MarkerArray", "Name": "assignment", "Enabled": True,
         "Marker Topic": "/coexplore/assignment_markers", "Queue Size": 10, "Namespaces": {"assignment": True}},
    ] + [robot_group(i) for i in range(robots)]
    return {
        "Panels": [
            {"Class": "rviz/Displays", "Name": "Displays", "Help Height": 0, "Tree Height": 400,
             "Property Tree Widget": {"Expanded": ["/Global Options1"], "Splitter Ratio": 0.5}},
        ],
        "Visualization Manager": {
            "Class": "", "Name": "root", "Enabled": True,
            "Displays": displays,
            "Global Options": {"Background Color": "48; 48; 48", "Default Light": True,
                               "Fixed Frame": "map", "Frame Rate": 15},
            "Tools": [{"Class": "rviz/Interact", "Hide Inactive Objects": True}, {"Class": "rviz/MoveCamera"},
                      {"Class": "rviz/Select"}, {"Class": "rviz/FocusCamera"}, {"Class": "rviz/Measure"},
                      {"Class": "rviz/SetGoal", "Topic": "/move_base_simple/goal"}],
            "Value": True,
            "Views": {
                "Current": {"Class": "rviz/TopDownOrtho", "Name": "Current View", "Target Frame": "<Fixed Frame>",
                            "X": centre[0], "Y": centre[1], "Angle": 0, "Scale": scale,
                            "Near Clip Distance": 0.01, "Invert Z Axis": False, "Value": "TopDownOrtho (rviz)",
                            "Enable Stereo Rendering": {"Value": False}},
                "Saved": None,
            },
        },
        "Window Geometry": {"Displays": {"collapsed": False}, "Height": 900, "Width": 1200,
                            "Hide Left Dock": False, "Hide Right Dock": True, "X": 0, "Y": 0,
                            "QMainWindow State": None},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=5)
    parser.add_argument("--out", default=str(Path(__file__).with_name("coexplore.rviz")))
    args = parser.parse_args()
    cfg = config(args.robots)
    cfg["Window Geometry"].pop("QMainWindow State")
    with open(args.out, "w") as f:
        f.write("# Generated by rviz/generate_rviz.py; rerun it (e.g. --robots 8) rather than edit.\n")
        yaml.safe_dump(cfg, f, sort_keys=False, default_flow_style=False)
    print(args.out)


if __name__ == "__main__":
    main()
