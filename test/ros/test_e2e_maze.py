#!/usr/bin/python3
"""rostest end to end: ``roslaunch coexplore sim.launch world:=maze robots:=2 headless:=true``
(lockstep, as fast as possible) explores the maze to coverage >= 0.99, completes before
max_time, ends by itself (the recorder is required), and the recorder's files exist and parse
in the formats of ``coexplore run``."""
import math
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import SUMMARY_KEYS, run_sim_launch  # noqa: E402

MAX_TIME = 900.0


class E2EMazeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_e2e_maze")
        cls.launch = run_sim_launch("e2e_maze", timeout=240, world="maze", robots=2,
                                 strategy="coexplore", seed=0, max_time=MAX_TIME)

    def test_launch_ends_by_itself(self):
        self.assertEqual(self.launch.returncode, 0,
                         f"sim.launch did not end cleanly:\n{self.launch.log_tail()}")

    def test_explores_the_maze_before_max_time(self):
        s = self.launch.summary()
        self.assertTrue(s["completed"], s)
        self.assertIsNotNone(s["t_complete"])
        self.assertLess(s["t_complete"], MAX_TIME)
        self.assertGreaterEqual(s["final_coverage"], 0.99)
        self.assertEqual(s["sim_time"], s["t_complete"])
        self.assertLessEqual(s["t_90"], s["t_95"])
        self.assertLessEqual(s["t_95"], s["t_99"])
        self.assertLessEqual(s["t_99"], s["t_complete"])

    def test_summary_has_the_run_keys(self):
        s = self.launch.summary()
        for key in SUMMARY_KEYS:
            self.assertIn(key, s)
        self.assertEqual((s["world"], s["strategy"], s["n_robots"], s["seed"]),
                         ("maze", "coexplore", 2, 0))
        self.assertEqual(len(s["distance_per_robot"]), 2)
        self.assertAlmostEqual(sum(s["distance_per_robot"]), s["distance_total"], places=6)
        self.assertTrue(all(d > 1.0 for d in s["distance_per_robot"]), s["distance_per_robot"])
        self.assertEqual(s["params"]["max_time"], MAX_TIME)
        self.assertTrue(s["lockstep"])

    def test_series_parses_as_coexplore_run_writes_it(self):
        rows = self.launch.series()
        self.assertEqual(list(rows[0]), ["t", "coverage", "n_frontiers", "distance_total",
                                         "distance_0", "distance_1"])
        times = [float(r["t"]) for r in rows]
        self.assertEqual(times[0], 0.0)
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])))
        self.assertTrue(all(math.isclose(b - a, 5.0) for a, b in zip(times[:-2], times[1:-1])))
        self.assertEqual(times[-1], self.launch.summary()["t_complete"])
        coverage = [float(r["coverage"]) for r in rows]
        self.assertTrue(all(b >= a for a, b in zip(coverage, coverage[1:])))
        self.assertGreaterEqual(coverage[-1], 0.99)
        for r in rows:
            total = float(r["distance_0"]) + float(r["distance_1"])
            self.assertAlmostEqual(total, float(r["distance_total"]), places=3)
            int(r["n_frontiers"])

    def test_picture_and_goals(self):
        png = (self.launch.results_dir / "map.png").read_bytes()
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        goals = self.launch.goals()
        self.assertGreater(len(goals), 5)
        self.assertEqual({g[1] for g in goals}, {"robot_0", "robot_1"})
        self.assertEqual(len(goals), self.launch.summary()["goals_sent"])
        # goals are decided at planning ticks (every 2 s of sim time)
        self.assertTrue(all(abs(t / 2.0 - round(t / 2.0)) < 1e-9 for t, *_ in goals))
        leftovers = [p for p in self.launch.results_dir.iterdir() if p.name.startswith(".")]
        self.assertEqual(leftovers, [], "temporary files left behind")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "e2e_maze", E2EMazeTest)
