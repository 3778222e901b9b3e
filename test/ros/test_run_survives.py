#!/usr/bin/python3
"""rostest: a run survives its nodes (issue 11, item 2). Three headless launches of sim.launch:

1. spoofed completion: the test node publishes ``coexplore/exploration_done: true`` (and an empty
   ``coexplore/assignment``) from t = 10 s; the run is not recorded as complete, goes on to
   ``max_time`` and both sim_node and the recorder say whose message they ignored;
2. broken graph: map_merge_node is SIGKILLed and not respawned in a lockstep run; the run ends
   by itself with ``completed: false``, ``outcome: failed`` and ``end_reason`` "lockstep: 3 ticks
   in a row ...", within a few lockstep timeouts, with the condition logged once; series.csv and goals.csv
   hold what was recorded;
3. Ctrl-C: SIGINT to roslaunch mid-run writes the summary (``completed: false``, "interrupted"),
   and ``coexplore.evaluation.summary_check`` rejects it (what ``make demo`` runs).
"""
import math
import os
import signal
import subprocess
import sys
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import Point
from std_msgs.msg import Bool, Header

from coexplore.msg import Assignment

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import SUMMARY_KEYS, LaunchRun, SimClock, results_dir  # noqa: E402
from test_fault_respawn import node_pid, wall_wait  # noqa: E402


def summary_check(path):
    return subprocess.run([sys.executable, "-m", "coexplore.evaluation.summary_check", str(path)],
                          capture_output=True, text=True)


class RunSurvivesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        master = rosgraph.Master("/test_run_survives")
        if master.hasParam("/use_sim_time"):
            master.deleteParam("/use_sim_time")
        rospy.init_node("test_run_survives")
        cls.clock = SimClock()
        cls.done_pub = rospy.Publisher("coexplore/exploration_done", Bool, queue_size=1,
                                       latch=True)
        cls.assignment_pub = rospy.Publisher("coexplore/assignment", Assignment, queue_size=1)

    def setUp(self):
        master = rosgraph.Master("/test_run_survives")
        if master.hasParam("/use_sim_time"):
            master.deleteParam("/use_sim_time")
        with self.clock.lock:
            self.clock.now = 0.0     # the last launch's /clock

    def check_partial_files(self, launch):
        rows = launch.series()
        self.assertGreater(len(rows), 1, "series.csv lost what was recorded")
        self.assertTrue(launch.goals(), "goals.csv lost the goals")
        s = launch.summary()
        for key in SUMMARY_KEYS:
            self.assertIn(key, s)
        return s

    def test_1_spoofed_exploration_done_is_ignored(self):
        launch = LaunchRun(results_dir("spoof"), world="office", robots=2, seed=0,
                           realtime_factor=2, max_time=30)
        self.assertTrue(self.clock.wait_until(6.0, timeout=90), launch.log_tail())
        for _ in range(20):   # a spoofer: "done", and an assignment giving nobody a goal
            self.done_pub.publish(Bool(data=True))
            nan = Point(math.nan, math.nan, math.nan)
            self.assignment_pub.publish(Assignment(
                header=Header(stamp=rospy.Time(int(self.clock.now // 2 * 2))), strategy="spoof",
                robot_names=["robot_0", "robot_1"], goals=[nan, nan], frontier_indices=[-1, -1]))
            time.sleep(0.05)
        code = launch.wait(timeout=120)
        self.assertEqual(code, 0, launch.log_tail())
        s = launch.summary()
        self.assertFalse(s["completed"], s)
        self.assertEqual(s["outcome"], "max_time")
        self.assertEqual(s["sim_time"], 30.0)
        self.assertLess(s["final_coverage"], 0.9)
        log = launch.log
        me = rospy.get_name()
        self.assertIn(f"sim_node: ignoring coexplore/exploration_done from {me}", log)
        self.assertIn(f"recorder_node: ignoring coexplore/exploration_done from {me}", log)
        self.assertIn(f"sim_node: ignoring coexplore/assignment from {me}", log)
        self.assertIn(f"recorder_node: ignoring coexplore/assignment from {me}", log)
        self.assertEqual(summary_check(launch.results_dir).returncode, 0)

    def test_2_broken_lockstep_graph_ends_with_a_recorded_failure(self):
        launch = LaunchRun(results_dir("broken"), world="office", robots=2, seed=0,
                           lockstep="true", lockstep_timeout=2.0, respawn_map_merge="false",
                           max_time=1800)
        self.assertTrue(self.clock.wait_until(20.0, timeout=90), launch.log_tail())
        pid = wall_wait(lambda: node_pid("map_merge_node"), 10)
        self.assertIsNotNone(pid)
        os.kill(pid, signal.SIGKILL)
        killed_at = time.monotonic()
        code = launch.wait(timeout=90)
        self.assertIsNotNone(code, "the launch did not end by itself:\n" + launch.log_tail())
        # 3 ticks x 2 s timeout, plus the recorder's end; not hours of 30 s waits
        self.assertLess(time.monotonic() - killed_at, 40.0)
        s = self.check_partial_files(launch)
        self.assertFalse(s["completed"])
        self.assertEqual(s["outcome"], "failed")
        self.assertTrue(s["end_reason"].startswith("lockstep: 3 ticks in a row"), s)
        self.assertLess(s["sim_time"], 60.0)
        self.assertEqual(launch.log.count("after 2 s (wall); continuing"), 1,
                         "the missing assignment should be reported once")
        check = summary_check(launch.results_dir)
        self.assertEqual(check.returncode, 1)
        self.assertIn("did not end as planned: failed (lockstep", check.stderr)

    def test_3_ctrl_c_writes_the_summary(self):
        launch = LaunchRun(results_dir("sigint"), world="office", robots=2, seed=0,
                           lockstep="false", realtime_factor=4, max_time=1800)
        self.assertTrue(self.clock.wait_until(30.0, timeout=90), launch.log_tail())
        interrupted_at = self.clock.now
        os.killpg(launch.proc.pid, signal.SIGINT)
        launch.proc.wait(timeout=40)
        launch.wait(timeout=1)
        s = self.check_partial_files(launch)
        self.assertFalse(s["completed"])
        self.assertEqual(s["outcome"], "interrupted")
        self.assertTrue(s["end_reason"].startswith("interrupted"), s)
        self.assertGreaterEqual(s["sim_time"], interrupted_at - 1.0)
        self.assertGreater(s["final_coverage"], 0.0)
        check = summary_check(launch.results_dir)
        self.assertEqual(check.returncode, 1)
        self.assertIn("did not end as planned: interrupted", check.stderr)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "run_survives", RunSurvivesTest)
