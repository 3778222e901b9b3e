#!/usr/bin/python3
"""rostest, returning to report over ROS (issue 24, ``comm_return``): ``sim.launch comm_range:=5
comm_return:=true`` with 3 robots in the office, under both coordinations. Every robot's
``return_node`` runs the engine's rule (``coexplore.sim.returning.ReturnRule``): an idle robot out
of the base station's contact drives back to it and is stopped once it hears it. So the base
station (robot_0's start) ends knowing the building (at 5 m without the rule it knows a third of
it and the centralised planner gives up: test/ros/comm_base.test), every goal home goes to a
robot out of the base's contact, which hears the base again later, and the run ends by itself,
under ``decentralised`` only once every robot is back."""
import math
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import CommStatusLog, LaunchRun, results_dir  # noqa: E402

MAX_TIME = 600.0
COORDINATIONS = ("centralised", "decentralised")


class CommReturnTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_comm_return")
        comm_status = CommStatusLog()
        cls.status = {}   # coordination: [(t, robots in the base's contact)]
        cls.launches = {}
        for coordination in COORDINATIONS:
            comm_status.drain()   # what a previous launch's relay sent after its run ended
            cls.launches[coordination] = LaunchRun(
                results_dir(f"comm_return_{coordination}"), world="office", robots=3,
                strategy="coexplore", seed=0, max_time=MAX_TIME, comm_range=5.0,
                comm_return="true", coordination=coordination, realtime_factor=8.0)
            cls.launches[coordination].wait(timeout=240)
            cls.status[coordination] = comm_status.drain()

    def summary(self, coordination):
        launch = self.launches[coordination]
        self.assertEqual(launch.returncode, 0, launch.log_tail())
        return launch.summary()

    def check_the_base_station_learns_the_building(self, coordination):
        s = self.summary(coordination)
        self.assertEqual(s["params"]["comm_return"], True)
        self.assertEqual(s["params"]["coordination"], coordination)
        self.assertEqual(s["outcome"], "completed", s["end_reason"])
        self.assertLess(s["sim_time"], MAX_TIME)
        self.assertGreaterEqual(s["base_coverage_final"], 0.95, s)
        self.assertIsNotNone(s["t_base_99"], s)

    def check_goals_home_go_to_robots_out_of_contact_who_come_back(self, coordination):
        s = self.summary(coordination)
        home = s["starts"][0][:2]
        status = self.status[coordination]
        self.assertTrue(status, "no coexplore/comm_status")
        homes = [(t, robot) for t, robot, x, y, _ in self.launches[coordination].goals()
                 if math.hypot(x - home[0], y - home[1]) < 1e-6]
        self.assertTrue(homes, "no robot was sent back to the base station")
        for t, robot in homes:
            at = [c for st, c in status if abs(st - t) < 1e-6]
            self.assertTrue(at and robot not in at[-1],
                            f"{robot} sent home at t = {t} while in the base's contact")
            self.assertTrue(any(robot in c for st, c in status if st > t),
                            f"{robot}, sent home at t = {t}, never heard the base again")

    def test_centralised_the_base_station_learns_the_building(self):
        self.check_the_base_station_learns_the_building("centralised")

    def test_centralised_goals_home(self):
        self.check_goals_home_go_to_robots_out_of_contact_who_come_back("centralised")

    def test_decentralised_the_base_station_learns_the_building(self):
        self.check_the_base_station_learns_the_building("decentralised")
        s = self.summary("decentralised")
        self.assertIn("every live robot is back", s["end_reason"])

    def test_decentralised_goals_home(self):
        self.check_goals_home_go_to_robots_out_of_contact_who_come_back("decentralised")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "comm_return", CommReturnTest)
