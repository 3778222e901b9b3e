#!/usr/bin/python3
"""rostest, no single point of failure: ``sim.launch coordination:=decentralised
comm_range:=8`` with 3 robots in the office and ``respawn_allocator:=false``. At 40 s of sim
time robot_0's allocator (the lowest index: the one whose planner the engine's groups take) is
killed with ``rosnode kill``; at 80 s robot_1 dies (``robot_failures:=1@80``: it stops and its
messages stop); at 60 s the base station dies too (``comm_base_failure``: it relays nothing
more and learns nothing more). robot_2's allocator explores on to the end: the run ends by
itself, completed, with the office covered but for what robot_1's body may close (a dead robot
stays an obstacle), the end decided by the allocators still alive (robot_2's only)."""
import os
import subprocess
import sys
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402

KILL_ALLOCATOR_AT = 40.0
ROBOT_DIES_AT = 80.0
BASE_DIES_AT = 60.0
MAX_TIME = 1500.0
#: the office's coverage at the end, and what robot_2 alone must add after robot_1's death
#: (0.68 known at 80 s in CI's run; 0.90 at its end with a room behind robot_1's body)
MIN_FINAL_COVERAGE = 0.85
MIN_GAIN_AFTER_DEATHS = 0.1


class CommFaultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_comm_faults")
        cls.clock = SimClock()
        # the stamps of the maps delivered to the base station's inbox (the robot maps as they
        # were made, passed on unchanged by the relay)
        cls.lock = threading.Lock()
        cls.base_inbox = []
        cls.subs = [rospy.Subscriber(f"base_station/team/robot_{j}/map", OccupancyGrid,
                                     cls.on_base_inbox, queue_size=20) for j in range(3)]
        cls.launch = LaunchRun(results_dir("comm_faults"), world="office", robots=3,
                               strategy="coexplore", seed=0, max_time=MAX_TIME,
                               coordination="decentralised", comm_range=8.0,
                               robot_failures=f"1@{ROBOT_DIES_AT:g}", respawn_allocator="false",
                               comm_base_failure=BASE_DIES_AT,
                               realtime_factor=4.0)
        cls.reached = cls.clock.wait_until(KILL_ALLOCATOR_AT, timeout=180)
        cls.killed = None
        if cls.reached:
            cls.killed = subprocess.run(["rosnode", "kill", "/robot_0/allocator_node"],
                                        capture_output=True, text=True, timeout=30)
            cls.killed_at = cls.clock.now
        cls.launch.wait(timeout=540)

    @classmethod
    def on_base_inbox(cls, msg):
        with cls.lock:
            cls.base_inbox.append(msg.header.stamp.to_sec())

    def test_the_allocator_was_killed(self):
        self.assertTrue(self.reached, self.launch.log_tail())
        self.assertEqual(self.killed.returncode, 0, self.killed.stdout + self.killed.stderr)
        self.assertIn("killed", self.killed.stdout)

    def test_the_survivor_explores_to_the_end(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertTrue(s["completed"], s)
        self.assertEqual(s["outcome"], "completed", s)
        self.assertLess(s["t_complete"], MAX_TIME)
        # Not 0.99: robot_1's body stays where it died (a dead robot is an obstacle), and in a
        # free-running run that place varies; in CI (7a95170) it died in the only door of the
        # office's lower-right room and the team honestly ended at 0.90. What the survivor must
        # show is that it went on exploring after the deaths, far beyond what was known then.
        self.assertGreaterEqual(s["final_coverage"], MIN_FINAL_COVERAGE, s)
        at_death = [float(r["coverage"]) for r in self.launch.series()
                    if float(r["t"]) <= ROBOT_DIES_AT]
        self.assertGreaterEqual(s["final_coverage"] - at_death[-1], MIN_GAIN_AFTER_DEATHS,
                                (at_death[-1], s["final_coverage"]))
        # only robot_2's allocator was alive (and its robot) to declare the end
        self.assertIn("(robot_2)", s["end_reason"])

    def test_the_failed_ones_stop(self):
        goals = self.launch.goals()
        late = [g for g in goals if g[1] == "robot_0" and g[0] > self.killed_at + 2.0]
        self.assertEqual(late, [], "robot_0 got goals after its allocator was killed")
        rows = self.launch.series()
        after = [r for r in rows if float(r["t"]) >= ROBOT_DIES_AT + 1.0]
        self.assertGreater(len(after), 5)
        self.assertEqual(len({r["distance_1"] for r in after}), 1, "robot_1 moved after it died")
        self.assertGreater(float(after[-1]["distance_2"]), float(after[0]["distance_2"]) + 10.0)
        self.assertTrue(any(g[1] == "robot_2" and g[0] > ROBOT_DIES_AT for g in goals))
        self.assertIn("robot_1 killed", self.launch.log)

    def test_the_dead_base_station_learns_nothing_more(self):
        s = self.launch.summary()
        # the recorder times a delivery by its arrival: the last exchange before the death
        # (every 2 s) may arrive after it, so 5 s of slack; a relay that went on delivering to
        # the dead base would add entries for the rest of the run
        late = [c for t, c in s["base_coverage_series"] if t > BASE_DIES_AT + 5.0]
        early = [c for t, c in s["base_coverage_series"] if t <= BASE_DIES_AT + 5.0]
        self.assertTrue(early and late == [], (early[-3:], late[:3]))
        with self.lock:
            inbox = list(self.base_inbox)
        self.assertTrue(inbox, "nothing ever reached the base station's inbox")
        made_after = [t for t in inbox if t > BASE_DIES_AT + 1e-6]
        self.assertEqual(made_after, [], "maps made after the base station died reached it")
        self.assertLess(s["base_coverage_final"], s["final_coverage"] - 0.1, s)
        self.assertEqual(s["robots_failed"], [1])


if __name__ == "__main__":
    rostest.rosrun("coexplore", "comm_faults", CommFaultsTest)
