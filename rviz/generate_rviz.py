#!/usr/bin/env python3
"""Writes an rviz config for a team (coexplore.ros.rviz_config): rviz/coexplore.rviz is the one
for 3 robots in the office world. sim.launch does not need it: its rviz_node generates the config
for the run's robots and world at launch time. Usage:

    rviz/generate_rviz.py [--robots N | --robots a,b,c] [--world W] [--out FILE] [--geometry]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from coexplore.ros import rviz_config
from coexplore.ros.rviz_node import world_extent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", default="3", help="a count N or comma-separated namespaces")
    parser.add_argument("--world", default="office", help="world whose extent the view fits ('' = none)")
    parser.add_argument("--out", default=str(Path(__file__).with_name("coexplore.rviz")))
    parser.add_argument("--geometry", action="store_true",
                        help="print the window size WIDTHxHEIGHT instead of writing a config")
    args = parser.parse_args()
    robots = rviz_config.robot_names(int(args.robots) if args.robots.isdigit()
                                     else args.robots.split(","))
    extent = world_extent(args.world)
    if args.geometry:
        width, height, _ = rviz_config.geometry(extent)
        print(f"{width}x{height}")
        return 0
    Path(args.out).write_text(rviz_config.dump(rviz_config.config(robots, extent)))
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
