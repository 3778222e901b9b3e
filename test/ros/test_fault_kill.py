#!/usr/bin/python3
"""rostest fault: 3 robots explore the office headless; at 30 s of sim time robot_1 is killed
through its ``robot_1/kill`` service (std_srvs/Trigger). It stops and goes silent, the
allocator drops it after ``robot_timeout``, map merge stops waiting for it, and the other two
finish the exploration (coverage >= 0.99, completed before max_time)."""
import os
import sys
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402

KILL_AT = 30.0
MAX_TIME = 900.0
ROBOT_TIMEOUT = 5.0     # config/allocator.yaml


class FaultKillTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_fault_kill")
        cls.clock = SimClock()
        cls.launch = LaunchRun(results_dir("fault_kill"), world="office", robots=3,
                               strategy="coexplore", seed=0, max_time=MAX_TIME)
        cls.reached = cls.clock.wait_until(KILL_AT, timeout=120)
        cls.responses = []
        if cls.reached:
            kill = rospy.ServiceProxy("robot_1/kill", Trigger)
            kill.wait_for_service(timeout=10)
            cls.responses = [kill(), kill()]
        cls.launch.wait(timeout=240)

    def test_kill_service_answers(self):
        self.assertTrue(self.reached, f"sim time never reached {KILL_AT} s:\n"
                        + self.launch.log_tail())
        first, second = self.responses
        self.assertTrue(first.success, first.message)
        self.assertFalse(second.success, "killing a dead robot again must report failure")

    def test_the_others_finish(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertTrue(s["completed"], s)
        self.assertLess(s["t_complete"], MAX_TIME)
        self.assertGreaterEqual(s["final_coverage"], 0.99)

    def test_killed_robot_stops_and_gets_no_more_goals(self):
        rows = self.launch.series()
        after = [r for r in rows if float(r["t"]) >= KILL_AT + 1.0]
        self.assertGreater(len(after), 2)
        self.assertEqual(len({r["distance_1"] for r in after}), 1, "robot_1 moved after its kill")
        for other in ("distance_0", "distance_2"):
            self.assertGreater(float(after[-1][other]), float(after[0][other]) + 1.0)
        late = [g for g in self.launch.goals()
                if g[1] == "robot_1" and g[0] > KILL_AT + ROBOT_TIMEOUT + 2.0]
        self.assertEqual(late, [], "the allocator kept sending goals to the dead robot")
        log = self.launch.log
        self.assertIn("robot_1 killed", log)
        self.assertIn("robot_1 left out", log)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "fault_kill", FaultKillTest)
