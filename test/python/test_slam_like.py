"""sim_node's SLAM-like mode without ROS: when a robot's map is due, and stuck robots' aborts."""
import math

from coexplore.ros.slam_like import MapGate, StuckRecovery


def test_the_first_map_then_only_after_travel_or_turn():
    gate = MapGate(2, min_travel=0.5, min_heading=0.5)
    assert gate.due(0, (1.0, 1.0, 0.0)) and gate.due(1, (5.0, 5.0, 3.0))
    gate.published(0, (1.0, 1.0, 0.0))
    assert not gate.due(0, (1.0, 1.0, 0.0))          # standing still: no map
    assert not gate.due(0, (1.3, 1.3, 0.4))          # 0.42 m, 0.4 rad
    assert gate.due(0, (1.0, 1.6, 0.0))              # 0.6 m
    assert gate.due(0, (1.0, 1.0, -0.5))             # 0.5 rad
    gate.published(0, (1.0, 1.0, math.pi - 0.1))
    assert not gate.due(0, (1.0, 1.0, -math.pi + 0.1))   # 0.2 rad across the wrap
    assert gate.due(1, (5.0, 5.0, 3.0))              # robot 1 has published nothing yet


def test_stuck_goals_abort_after_the_delay_the_newest_replacing_the_older():
    stuck = StuckRecovery(["robot_1"], abort_after=5.0)
    assert stuck.holds("robot_1") and not stuck.holds("robot_0")
    stuck.accept("robot_1", "g1", 10.0)
    assert stuck.due(14.9) == []
    stuck.accept("robot_1", "g2", 12.0)              # preempts g1: only g2 is aborted, at 17
    assert stuck.due(16.9) == []
    assert stuck.due(17.0) == [("robot_1", "g2")]
    assert stuck.due(100.0) == []                    # aborted once
