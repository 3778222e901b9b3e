#!/usr/bin/python3
"""rostest: frontier_node frees the robots' mapped bodies along their paths (``~trail_spacing``,
issue 21).

A 0.05 m map: a left room whose only way out is a 0.55 m door in a 3-cell wall, a right room
with unknown space behind it. robot_1 stands in the door (A), then goes on into the left room
(B); the next map holds a ring of occupied cells 0.18 m around A, as a teammate's lidar maps a
robot, and nothing has seen the door since. The ring closes the door to a 0.18 m disc: without
the trail robot_1 reaches no frontier (maze / 3 robots / seed 1 of the real stack: robot_2 got
no goal for 300 s); with it robot_1 plans as on the map without the ring. The core's trail
clearing is checked cell by cell in test/gtest/test_frontier_cycle_robots.cpp.
"""
import math
import os
import sys
import unittest

import numpy as np
import rospy
import rostest


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_frontier_node import robot_transform  # noqa: E402
from test_frontier_node_teammates import H, RES, W, FrontierNodeProbe  # noqa: E402

DOOR_ROWS = range(25, 36)     # 11 cells: a 0.36 m disc passes
WALL_COLS = range(20, 23)
A, B = (30, 21), (30, 10)     # robot_1: in the door, then in the left room
ROBOT_0 = (30, 45)            # in the right room, never near the door


def rooms(stale_body_at=None):
    g = np.zeros((H, W), dtype=np.int8)
    g[:, 60:] = -1
    g[0, :60] = g[H - 1, :60] = g[:, 0] = 100
    for c in WALL_COLS:
        g[:, c] = 100
        g[DOOR_ROWS.start:DOOR_ROWS.stop, c] = 0
    if stale_body_at is not None:
        r0, c0 = stale_body_at
        for a in np.linspace(0.0, 2 * math.pi, 64, endpoint=False):
            g[int(round(r0 + 3.6 * math.sin(a))), int(round(c0 + 3.6 * math.cos(a)))] = 100
    return g


def centre(cell):
    r, c = cell
    return (c + 0.5) * RES, (r + 0.5) * RES


class FrontierNodeTrailsTest(unittest.TestCase):
    def test_a_stale_body_on_a_robots_path_does_not_close_the_door(self):
        rospy.init_node("test_frontier_node_trails")
        probe = FrontierNodeProbe(self)

        def frontiers_with(grid, robot_1, first_stamp):
            """Publishes ``grid`` until frontier_node placed robot_1 at ``robot_1``."""
            probe.tf.sendTransform([robot_transform("robot_0", *centre(ROBOT_0)),
                                    robot_transform("robot_1", *centre(robot_1))])
            for attempt in range(20):
                msg = probe.frontiers_for(self, grid, first_stamp + attempt)
                pose = msg.robot_poses[1].position
                if math.hypot(pose.x - centre(robot_1)[0], pose.y - centre(robot_1)[1]) < 1e-6:
                    return msg, np.array(msg.distances).reshape(2, -1)
                rospy.sleep(0.1)
            self.fail(f"frontier_node never placed robot_1 at {centre(robot_1)}")

        frontiers_with(rooms(), A, 100)            # robot_1 in the door: on its trail
        rospy.sleep(0.5)                           # the trail's timer runs too
        clean_msg, clean = frontiers_with(rooms(), B, 200)
        ringed_msg, ringed = frontiers_with(rooms(stale_body_at=A), B, 300)
        self.assertGreater(clean.shape[1], 0, "no frontier in the right room")
        self.assertTrue(np.isfinite(clean).all(), clean)
        self.assertTrue(np.isfinite(ringed[1]).all(),
                        f"robot_1 behind its stale body reaches no frontier: {ringed}")
        np.testing.assert_allclose(ringed, clean, rtol=1e-6)
        self.assertEqual([(f.goal.x, f.goal.y) for f in ringed_msg.frontiers],
                         [(f.goal.x, f.goal.y) for f in clean_msg.frontiers])


if __name__ == "__main__":
    rostest.rosrun("coexplore", "frontier_node_trails", FrontierNodeTrailsTest)
