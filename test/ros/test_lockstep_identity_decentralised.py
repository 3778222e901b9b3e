#!/usr/bin/python3
"""rostest: the lockstep identity under ``coordination:=decentralised`` (issue 24, item 4). A
headless ``sim.launch coordination:=decentralised`` (comm_range inf: one allocator per robot
namespace, each on its own robot's knowledge merge and frontier_node, the relay between them)
makes exactly the decisions of the in-process engine with the same parameters: every goal
(robot, tick, position, yaw), T_complete, the coverage times, the number of ticks, distances,
the 5 s series and the recorded parameters (test_lockstep_identity.LockstepIdentityTest.check).
Every robot's allocator plans each tick on the same knowledge map, the same poses and, through
the teammates' tick reports, the same goal outcomes; the one of the engine plans for the whole
group. Office with 2 robots (co122, seed 1: 118 ticks, goals reached and replaced); open with 3 robots under nearest drives them as a pack, so they meet (robot blocks, yields)
and goals are reached, preempted and replaced at the same ticks in every allocator."""
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_lockstep_identity import LockstepIdentityTest  # noqa: E402


class DecentralisedLockstepIdentityTest(unittest.TestCase):
    check = LockstepIdentityTest.check

    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_lockstep_identity_decentralised")

    def test_office_two_robots_co122(self):
        self.check("office", 2, "co122", 1, timeout=400, coordination="decentralised")

    def test_open_three_robots_nearest_meeting(self):
        self.check("open", 3, "nearest", 0, meet=True, timeout=400, coordination="decentralised")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "lockstep_identity_decentralised",
                   DecentralisedLockstepIdentityTest)
