#!/usr/bin/python3
"""rostest: frontier_node frees the robots' mapped bodies (``~robot_clear_radius``, issue 21).

A 0.05 m map of a room with unknown space on its right; robot_1 stands in a ring of occupied
cells 0.18 m around its tf pose, as a SLAM map holds a teammate its lidar saw. Without the
clearing no cell near robot_1 fits its 0.18 m disc and it gets infinite distances to every
frontier (what frontier_node did on the real stack); with it both robots reach the frontier, at
the distances of the map without the ring (the core's clearing is checked cell by cell in
test/gtest/test_frontier_cycle_robots.cpp).
"""
import math
import os
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid

from coexplore.msg import FrontierArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_frontier_node import robot_transform, wait_locked  # noqa: E402

RES = 0.05
H, W = 60, 80
ROBOT_CELLS = {"robot_0": (30, 10), "robot_1": (30, 30)}


def room(ring_around=None):
    g = np.zeros((H, W), dtype=np.int8)
    g[:, 60:] = -1
    g[0, :60] = g[H - 1, :60] = g[:, 0] = 100
    if ring_around is not None:
        r0, c0 = ring_around
        for a in np.linspace(0.0, 2 * math.pi, 64, endpoint=False):
            g[int(round(r0 + 3.6 * math.sin(a))), int(round(c0 + 3.6 * math.cos(a)))] = 100
    return g


def grid_msg(grid, secs):
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.header.stamp = rospy.Time(secs)
    m.info.resolution = RES
    m.info.height, m.info.width = grid.shape
    m.info.origin.orientation.w = 1.0
    m.data = [int(v) for v in grid.ravel()]
    return m


class FrontierNodeProbe:
    """The test's side of a frontier_node under test: the latched ``map`` it publishes, the
    static tf of the robots, and every ``coexplore/frontiers`` heard, by its stamp's seconds."""

    def __init__(self, test):
        self.lock = threading.Lock()
        self.got = {}
        self._sub = rospy.Subscriber("coexplore/frontiers", FrontierArray, self._on_frontiers)
        self.tf = tf2_ros.StaticTransformBroadcaster()
        self.pub = rospy.Publisher("map", OccupancyGrid, queue_size=5, latch=True)
        test.assertTrue(wait_locked(self.lock, lambda: self.pub.get_num_connections() > 0, 10))

    def _on_frontiers(self, msg):
        with self.lock:
            self.got[msg.header.stamp.secs] = msg

    def frontiers_for(self, test, grid, stamp):
        """Publishes ``grid`` stamped ``stamp`` s and returns frontier_node's answer to it."""
        self.pub.publish(grid_msg(grid, stamp))
        test.assertTrue(wait_locked(self.lock, lambda: stamp in self.got, 10), "no FrontierArray")
        with self.lock:
            return self.got[stamp]


class FrontierNodeTeammatesTest(unittest.TestCase):
    def test_a_robot_mapped_as_an_obstacle_gets_finite_distances(self):
        rospy.init_node("test_frontier_node_teammates")
        probe = FrontierNodeProbe(self)
        probe.tf.sendTransform([robot_transform(name, (c + 0.5) * RES, (r + 0.5) * RES)
                                for name, (r, c) in ROBOT_CELLS.items()])
        results = {}
        for secs, grid in ((1, room()), (2, room(ROBOT_CELLS["robot_1"]))):
            # tf may take a moment: resend until robot_0 (never in a ring) has a finite row
            for attempt in range(10):
                msg = probe.frontiers_for(self, grid, secs * 100 + attempt)
                d = np.array(msg.distances).reshape(2, -1)
                if d.shape[1] and np.isfinite(d[0]).all():
                    break
            results[secs] = (msg, d)
        clean, ringed = results[1][1], results[2][1]
        self.assertGreater(clean.shape[1], 0, "no frontier in the room")
        self.assertTrue(np.isfinite(clean).all(), clean)
        self.assertTrue(np.isfinite(ringed[1]).all(),
                        f"robot_1 in its mapped body reaches no frontier: {ringed}")
        np.testing.assert_allclose(ringed, clean, rtol=1e-6)
        self.assertEqual([(f.goal.x, f.goal.y) for f in results[2][0].frontiers],
                         [(f.goal.x, f.goal.y) for f in results[1][0].frontiers])


if __name__ == "__main__":
    rostest.rosrun("coexplore", "frontier_node_teammates", FrontierNodeTeammatesTest)
