#!/usr/bin/python3
"""rostest: allocator_node sends the goals of the last FrontierArray once move_base is up.

One FrontierArray is published while no move_base server runs (fake_move_base starts 6 s later,
see allocator_late_move_base.test), and none after it. The allocator must send both robots
their goals when the servers appear, planning on its timer from that last data. Before issue 21
a tick without a new FrontierArray only re-planned on a goal event or a change of the live
robots, so the goals that could not be sent were never sent: on the real stack (SLAM maps only
after motion) the team never moved.
"""
import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from allocator_harness import AllocatorHarness  # noqa: E402

ROBOTS = ["robot_0", "robot_1"]
POSES = {"robot_0": (0.0, 0.0), "robot_1": (0.5, 0.5)}
F0, F1 = (3.0, 0.0, 50), (0.0, 3.0, 100)


class AllocatorLateMoveBaseTest(unittest.TestCase):
    def test_goals_of_the_last_frontier_data_are_sent_when_move_base_comes_up(self):
        rospy.init_node("test_allocator_late_move_base")
        h = AllocatorHarness(ROBOTS, POSES, publish_frontiers=False)
        self.assertTrue(h.wait_for(lambda: h.frontier_pub.get_num_connections() > 0, 20))
        self.assertTrue(h.wait_for(lambda: all(
            s.get_num_connections() > 0 for s in h.subscribers
            if s.name.endswith("assignment")), 20))
        time.sleep(1.0)   # the allocator sees the robots' tf
        h.publish_scene([F0, F1], [[1.0, 2.0], [5.0, 1.0]])
        self.assertTrue(h.wait_for(lambda: h.assignments, 5), "no assignment for the frontiers")
        with h.lock:
            self.assertEqual(h.goals, {r: [] for r in ROBOTS}, "goals before any move_base")
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_0", 3.0, 0.0) and
                                   h.got_goal("robot_1", 0.0, 3.0), 30),
                        f"goals received after move_base came up: {h.goals}")
        with h.lock:
            self.assertEqual(len(h.published_stamps), 1)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "allocator_late_move_base", AllocatorLateMoveBaseTest)
