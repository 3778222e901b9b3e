#!/usr/bin/python3
"""rostest: the graph under the real stack's timing and faults (issue 21), on sim_node's SLAM-like
mode, free-running at 4x: maze, 3 robots, robot maps only after 0.5 m / 0.5 rad of motion,
teammates mapped as obstacles, the move_base servers up at 10 s, robot_1 stuck in recovery (every
goal it gets is ABORTED 5 s later, it never moves).

Each test is a fault the real stack showed:
- the map_merge deadlock: the only FrontierArray before move_base is up has goals that cannot be
  sent, and standing robots send no maps: without map_merge_node's ``~republish_period`` and
  allocator_node's planning on the timer from the last data no goal was ever sent;
- a teammate in the map: without frontier_node's ``~robot_clear_radius`` a robot standing in its
  mapped disc (the robots start side by side) has "no cell near robot_i where a disc fits" and
  infinite distances;
- one stuck robot: without the planner's ``failures_per_robot`` robot_1's aborts dropped the
  frontiers for the team and the run ended ``gave_up`` while robot_0 and robot_2 were free.
"""
import os
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest

from coexplore.msg import FrontierArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, results_dir  # noqa: E402

MOVE_BASE_UP = 10.0
MAX_TIME = 900.0


class SlamLikeStackTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_slam_like_stack")
        cls.lock = threading.Lock()
        cls.frontier_rows = []   # per FrontierArray with frontiers: robots with a finite row
        rospy.Subscriber("coexplore/frontiers", FrontierArray, cls._on_frontiers, queue_size=50)
        cls.launch = LaunchRun(results_dir("slam_like_stack"), world="maze", robots=3,
                               strategy="coexplore", seed=0, max_time=MAX_TIME, lockstep="false",
                               realtime_factor=4, slam_like="true",
                               move_base_start_delay=MOVE_BASE_UP,
                               stuck_robots="[robot_1]")
        cls.launch.wait(timeout=360)

    @classmethod
    def _on_frontiers(cls, msg):
        n, m = len(msg.robot_names), len(msg.frontiers)
        if m == 0 or len(msg.distances) != n * m:
            return
        finite = np.isfinite(np.array(msg.distances).reshape(n, m)).any(axis=1)
        with cls.lock:
            cls.frontier_rows.append(dict(zip(msg.robot_names, finite.tolist())))

    def summary(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        return self.launch.summary()

    def test_goals_come_although_move_base_was_late_and_standing_robots_send_no_maps(self):
        self.summary()
        goals = self.launch.goals()
        self.assertTrue(goals, "no goal in the whole run (the map_merge deadlock):\n"
                        + self.launch.log_tail())
        first = {robot: min(t for t, r, *_ in goals if r == robot) for _, robot, *_ in goals}
        for robot in ("robot_0", "robot_2"):
            self.assertIn(robot, first, f"{robot} never got a goal: {first}")
            self.assertLessEqual(first[robot], MOVE_BASE_UP + 10.0, first)

    def test_robots_mapped_by_teammates_keep_finite_distances(self):
        self.summary()
        errors = [line for line in self.launch.log.splitlines()
                  if "where a disc of ~footprint_radius" in line]
        self.assertEqual(len(errors), 0, f"{len(errors)} times, first: {errors[:1]}")
        with self.lock:
            rows = list(self.frontier_rows)
        self.assertGreater(len(rows), 20, "too few FrontierArrays recorded")
        # a teammate's stale mapped body (it moved on; log-odds clear it over a few scans) may
        # close a corridor for a moment; a robot in its own mapped disc lost every frontier for
        # the rest of the run (73 s to the end in the run without the clearing)
        lost = [r for r in rows if not all(r.values())]
        self.assertLessEqual(len(lost), 0.05 * len(rows),
                             f"{len(lost)} of {len(rows)} FrontierArrays left a robot without a "
                             f"reachable frontier, first: {lost[:1]}")

    def test_one_stuck_robot_does_not_end_the_run(self):
        s = self.summary()
        self.assertEqual(s.get("outcome"), "completed", s.get("end_reason"))
        self.assertGreaterEqual(s["final_coverage"], 0.95)
        # robot_1 never drives (it may only step aside when a teammate asks it to yield)
        self.assertLess(s["distance_per_robot"][1], 1.0)
        self.assertIn("the problem is robot_1", self.launch.log)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "slam_like_stack", SlamLikeStackTest)
