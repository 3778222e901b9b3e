"""The real ROS stack (issue 21): launch/real_stack_sim.launch with navigation's move_base,
slam_gmapping / slam_toolbox and m-explore's multirobot_map_merge / explore_lite, built from
source (tools/realstack/). Each test runs one whole exploration in a subprocess on its own ROS
master and checks the recorder's summary against the world's ground truth. Where an upstream
package is not installed (CI, Debian 12 without tools/realstack/) the test is skipped and says
which package is missing. A run takes 3-6 minutes of wall time.

Run them alone:
  source /work/realstack/ws/devel/setup.bash; source build/ws/devel/setup.bash --extend
  /usr/bin/python3 -m pytest -q test/python/test_real_stack.py
On a loaded machine, where move_base and SLAM would not keep up in real time, set
COEXPLORE_REAL_STACK_RTF (the launch's realtime_factor, e.g. 0.5; the wall limit grows with it).
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
from pathlib import Path
from typing import List

import pytest

#: sim s per wall s of every run (COEXPLORE_REAL_STACK_RTF; the launch's realtime_factor)
REALTIME_FACTOR = float(os.environ.get("COEXPLORE_REAL_STACK_RTF", "1.0"))
WALL_LIMIT = 900.0 / min(1.0, REALTIME_FACTOR)   # s: a run that has not ended by then fails


def missing(packages: List[str]) -> List[str]:
    """The packages rospack cannot find."""
    try:
        import rospkg
    except ImportError:
        return list(packages)
    rospack = rospkg.RosPack()
    out = []
    for name in packages:
        try:
            rospack.get_path(name)
        except rospkg.ResourceNotFound:
            out.append(name)
    return out


def require(*packages: str) -> None:
    absent = missing(list(packages))
    if absent:
        pytest.skip("real-stack test: upstream package(s) " + ", ".join(absent) + " not installed "
                    "(build them with tools/realstack/ and source that workspace first)")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def run_launch(tmp_path: Path, *launch_args: str) -> dict:
    """One real_stack_sim.launch to its end; the recorder's summary."""
    port = free_port()
    results = tmp_path / "results"
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}",
               ROS_LOG_DIR=str(tmp_path / "logs"))
    cmd = ["roslaunch", "-p", str(port), "coexplore", "real_stack_sim.launch",
           f"results_dir:={results}", f"realtime_factor:={REALTIME_FACTOR}", *launch_args]
    with open(tmp_path / "launch.log", "wb") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        try:
            proc.wait(WALL_LIMIT)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
            pytest.fail(f"{' '.join(cmd)} did not end by itself within {WALL_LIMIT:g} s "
                        f"(log: {tmp_path / 'launch.log'})")
    summary = results / "summary.json"
    assert summary.exists(), f"no summary.json from {' '.join(cmd)}; log {tmp_path / 'launch.log'}"
    return json.loads(summary.read_text())


def check_explored(s: dict, robots: int) -> None:
    assert s["n_robots"] == robots
    assert all(d > 5.0 for d in s["distance_per_robot"]), s["distance_per_robot"]
    assert s["t_90"] is not None and s["t_95"] is not None, s
    assert s["final_coverage"] >= 0.95, s
    assert s["false_done"] is False, s      # the recorder's ground-truth verdict on the end


def test_gmapping_multirobot_map_merge_coexplore_ends_by_itself(tmp_path):
    """The issue's first configuration: gmapping + move_base + multirobot_map_merge (its
    output's origin lines up with `world` only with the geometry docs/real_stack.md sets up), and
    coexplore ends the run itself (exploration_done, confirmed by the recorder against the
    robots' own maps) at >= 95 % of the office."""
    require("move_base", "gmapping", "multirobot_map_merge", "navfn", "dwa_local_planner")
    s = run_launch(tmp_path, "world:=office", "robots:=2", "slam:=gmapping",
                   "map_merge:=multirobot_map_merge", "max_time:=700")
    check_explored(s, 2)
    assert s["completed"] and s["outcome"] == "completed", s


def test_gmapping_map_merge_node_coexplore_ends_by_itself(tmp_path):
    """The same with coexplore's map_merge_node for the team map (it deadlocked before issue 21:
    one /map, no goal)."""
    require("move_base", "gmapping", "navfn", "dwa_local_planner")
    s = run_launch(tmp_path, "world:=office", "robots:=2", "slam:=gmapping",
                   "map_merge:=coexplore", "max_time:=700")
    check_explored(s, 2)
    assert s["completed"] and s["outcome"] == "completed", s


def test_slam_toolbox_map_merge_node_coexplore(tmp_path):
    """slam_toolbox's growing maps, placed on one grid by map_merge_node and the recorder, with
    the simulation's config/slam_toolbox_sim.yaml and range noise (until session 8 this ended
    false dones at 0.85, 0.73 and 0.86 of the office: doubled walls from scan matching, then the
    right and top outer walls left out of karto's maps; docs/real_stack.md)."""
    require("move_base", "slam_toolbox", "navfn", "dwa_local_planner")
    s = run_launch(tmp_path, "world:=office", "robots:=2", "slam:=slam_toolbox",
                   "map_merge:=coexplore", "max_time:=700")
    assert s["params"]["range_noise"] == pytest.approx(0.02), s["params"]   # the launch's default
    check_explored(s, 2)
    assert s["completed"] and s["outcome"] == "completed", s


def test_explore_lite_per_robot_explores_the_team_map(tmp_path):
    """m-explore's multi-robot setup (one explore_lite per robot on the team map) drives both
    robots through move_base; the run ends idle (explore_lite stops silently) or at max_time."""
    require("move_base", "gmapping", "multirobot_map_merge", "explore_lite", "navfn",
            "dwa_local_planner")
    s = run_launch(tmp_path, "world:=office", "robots:=2", "slam:=gmapping",
                   "map_merge:=multirobot_map_merge", "explorer:=explore_lite", "max_time:=240")
    assert s["strategy"] == "explore_lite"
    assert s["outcome"] in ("idle", "max_time"), s
    assert all(d > 5.0 for d in s["distance_per_robot"]), s["distance_per_robot"]
    assert s["final_coverage"] > 0.3, s
