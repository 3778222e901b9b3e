#!/usr/bin/python3
"""rostest for allocator_node with ~lockstep: exactly one Assignment per FrontierArray (a
malformed one is answered with an empty Assignment), in order, stamped like its FrontierArray;
~progress_timeout blacklists goals the robot does not get closer to; an unknown ~strategy makes
the node exit at start with a one-line error listing the valid names.

One robot (robot_0, fixed at the origin; fake_move_base never moves it), robot_timeout off:
F0 (1, 0) at 1 m and F1 (0, 5) at 5 m, equal sizes. coexplore picks F0; after 1 s without
progress F0 is blacklisted and F1 chosen; 1 s later F1 too -> no assignable frontier -> done.
"""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from allocator_harness import AllocatorHarness, frontier_array  # noqa: E402

from coexplore.allocation import strategy_names  # noqa: E402

ROBOTS = ["robot_0"]
POSES = {"robot_0": (0.0, 0.0)}
SCENE = ([(1.0, 0.0, 50), (0.0, 5.0, 50)], [[1.0, 5.0]])
MESSAGES = 24
PERIOD = 0.2


class AllocatorLockstepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_allocator_lockstep")
        cls.h = AllocatorHarness(ROBOTS, POSES, publish_frontiers=False)
        deadline = time.time() + 20
        while cls.h.frontier_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        cls.h.wait_connected()
        time.sleep(1.0)  # let the allocator's actionlib client connect to fake_move_base

    def test_one_assignment_per_frontier_array_and_progress_blacklist(self):
        h = self.h
        stamps = []
        for k in range(MESSAGES):
            stamp = rospy.Time(1000 + k, 0)
            if k == 3:
                bad = frontier_array(stamp, ROBOTS, POSES, SCENE[0], [[1.0]])
                h.frontier_pub.publish(bad)
            else:
                h.publish_scene(*SCENE, stamp=stamp)
            stamps.append(stamp)
            time.sleep(PERIOD)
        self.assertTrue(h.wait_for(lambda: len(h.assignments) >= MESSAGES, 10),
                        f"{len(h.assignments)} assignments for {MESSAGES} messages")
        time.sleep(1.0)
        with h.lock:
            assignments = [a for _, a in h.assignments]
            done = list(h.done)
        self.assertEqual(len(assignments), MESSAGES)
        self.assertEqual([a.header.stamp for a in assignments], stamps)
        self.assertEqual(list(assignments[3].robot_names), [])  # the malformed message
        indices = [a.frontier_indices[0] for k, a in enumerate(assignments) if k != 3]
        # F0 first, then F1 once F0 stalls, then nothing once F1 stalls too; never back.
        self.assertEqual(indices[0], 0)
        changes = [indices[0]] + [b for a, b in zip(indices, indices[1:]) if b != a]
        self.assertEqual(changes, [0, 1, -1], f"indices per message: {indices}")
        self.assertEqual(done, [True])
        self.assertTrue(h.got_goal("robot_0", 1.0, 0.0) and h.got_goal("robot_0", 0.0, 5.0))

    def test_unknown_strategy_exits_with_one_line_listing_valid_names(self):
        result = subprocess.run(
            ["rosrun", "coexplore", "allocator_node", "_strategy:=nosuch",
             "__name:=allocator_bad_strategy"],
            capture_output=True, text=True, timeout=30)
        self.assertNotEqual(result.returncode, 0)
        lines = [line for line in result.stderr.splitlines() if "nosuch" in line]
        self.assertEqual(len(lines), 1, result.stderr)
        for name in strategy_names():
            self.assertIn(name, lines[0])


if __name__ == "__main__":
    rostest.rosrun("coexplore", "allocator_lockstep", AllocatorLockstepTest)
