#!/usr/bin/python3
"""rostest: frontier_node's robot naming (issue 12 item 1). The launch file starts two
frontier_nodes on the fixture map: `single` with ~robots [''] (one robot without namespace,
explore_lite's default: frame `base_link`) and `named` with ~robots [tb3_a, tb3_b] and
~robot_base_frames [tb3_a_footprint, tb3_b/base] (frames given in full). Each must place its
robots from exactly those frames."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid

from coexplore.msg import FrontierArray
from test_frontier_node import load_fixture, to_msg, transform


class FrontierNodeNamingTest(unittest.TestCase):
    def setUp(self):
        self.tf = tf2_ros.StaticTransformBroadcaster()
        self.tf.sendTransform([transform("base_link", -0.75, -0.25),
                               transform("tb3_a_footprint", -0.75, -0.25),
                               transform("tb3_b/base", 0.65, -0.15),
                               # decoys: the default naming would find these instead
                               transform("tb3_a/base_link", 0.65, -0.15),
                               transform("robot_0/base_link", 0.65, -0.15)])
        self.lock = threading.Lock()
        self.got = {"single": [], "named": []}
        for ns in self.got:
            rospy.Subscriber(f"{ns}/coexplore/frontiers", FrontierArray, self._on, callback_args=ns)
        self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=5, latch=True)

    def _on(self, msg, ns):
        with self.lock:
            self.got[ns].append(msg)

    def latest_placed(self, ns, n_robots, timeout=20.0):
        """Republishes the fixture map until `ns`'s FrontierArray places every robot."""
        grid = load_fixture()
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        k = 0
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            k += 1
            self.map_pub.publish(to_msg(grid, rospy.Time(100, k)))
            rospy.sleep(0.3)
            with self.lock:
                msgs = list(self.got[ns])
            for m in reversed(msgs):
                if len(m.robot_poses) == n_robots and all(
                        math.isfinite(p.position.x) for p in m.robot_poses):
                    return m
        self.fail(f"{ns}: no FrontierArray with all {n_robots} robots placed; got "
                  f"{[list(m.robot_names) for m in self.got[ns]][-1:]}")

    def test_single_robot_without_namespace(self):
        m = self.latest_placed("single", 1)
        self.assertEqual(list(m.robot_names), [""])
        self.assertAlmostEqual(m.robot_poses[0].position.x, -0.75, places=6)
        self.assertTrue(all(math.isfinite(d) for d in m.distances))

    def test_frames_given_in_full(self):
        m = self.latest_placed("named", 2)
        self.assertEqual(list(m.robot_names), ["tb3_a", "tb3_b"])
        self.assertAlmostEqual(m.robot_poses[0].position.x, -0.75, places=6)  # not tb3_a/base_link
        self.assertAlmostEqual(m.robot_poses[1].position.x, 0.65, places=6)


if __name__ == "__main__":
    rospy.init_node("frontier_node_naming_test")
    rostest.rosrun("coexplore", "frontier_node_naming", FrontierNodeNamingTest)
