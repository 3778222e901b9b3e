#!/usr/bin/python3
"""rostest: frontier_node with bad parameters (defaults used, names deduplicated) and maps with a
NaN origin orientation, a tiny resolution or huge dimensions (dropped or handled, node alive)."""
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid

from coexplore.msg import FrontierArray
from test_frontier_node import RES, load_fixture, robot_transform, to_msg


class FrontierNodeRobustnessTest(unittest.TestCase):
    def setUp(self):
        self.tf_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.tf_broadcaster.sendTransform([robot_transform("robot_0", -0.75, -0.25),
                                           robot_transform("robot_1", 0.65, -0.15)])
        self.lock = threading.Lock()
        self.frontiers = {}
        rospy.Subscriber("coexplore/frontiers", FrontierArray, self._on_frontiers)
        self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(10)
        while self.map_pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def _on_frontiers(self, msg):
        with self.lock:
            self.frontiers[msg.header.stamp.secs] = msg

    def publish_and_wait(self, msg, timeout=3.0):
        """Publishes until a FrontierArray with the map's stamp arrives (None if none does)."""
        secs = msg.header.stamp.secs
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        self.map_pub.publish(msg)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            with self.lock:
                if secs in self.frontiers:
                    return self.frontiers[secs]
            rospy.sleep(0.05)
        return None

    def good_map_processed(self, secs):
        """The fixture map gets an answer with finite distances for both robots (tf may lag)."""
        grid = load_fixture()
        for attempt in range(10):
            got = self.publish_and_wait(to_msg(grid, rospy.Time(secs + attempt, 0)))
            if got is not None and got.distances and all(math.isfinite(d) for d in got.distances):
                return got
        return got

    def test_bad_parameters_fall_back_and_bad_maps_are_survived(self):
        got = self.good_map_processed(100)
        self.assertIsNotNone(got, "no FrontierArray for the fixture map")
        # ~robots [robot_0, robot_0, '', robot_1]: the empty and the repeated name are dropped
        self.assertEqual(list(got.robot_names), ["robot_0", "robot_1"])
        # ~min_frontier_size 'abc' -> 0.5 m = 5 cells at 0.1 m: the 4-cell frontier is dropped
        # (with 0 or garbage both fixture frontiers, sizes 9 and 4, would be kept)
        self.assertEqual([f.size for f in got.frontiers], [9])
        # ~publish_cells 'maybe' -> false; ~robot_base_frame '' -> base_link (tf lookups work)
        self.assertEqual(len(got.frontiers[0].cells), 0)
        self.assertTrue(all(math.isfinite(d) for d in got.distances))

        grid = load_fixture()
        nan_orientation = to_msg(grid, rospy.Time(200, 0))
        nan_orientation.info.origin.orientation.x = float("nan")
        self.assertIsNone(self.publish_and_wait(nan_orientation, 1.5),
                          "a map with a NaN origin orientation must be dropped (goals would be NaN)")

        tiny = self.publish_and_wait(to_msg(grid, rospy.Time(201, 0), resolution=1e-30))
        self.assertIsNotNone(tiny, "a map with a tiny resolution must still be answered")
        self.assertEqual(len(tiny.frontiers), 0)  # 0.5 m of cells is more than the whole map

        wide = OccupancyGrid()
        wide.header.frame_id = "map"
        wide.header.stamp = rospy.Time(202, 0)
        wide.info.resolution = RES
        wide.info.width, wide.info.height = 2**31 - 1, 0
        wide.info.origin.orientation.w = 1.0
        answer = self.publish_and_wait(wide)
        self.assertIsNotNone(answer, "a 0-row map must be answered (no frontiers)")
        self.assertEqual(len(answer.frontiers), 0)

        too_wide = OccupancyGrid()
        too_wide.header = wide.header
        too_wide.header.stamp = rospy.Time(203, 0)
        too_wide.info = wide.info
        too_wide.info.width, too_wide.info.height = 2**32 - 1, 0
        self.assertIsNone(self.publish_and_wait(too_wide, 1.5))

        again = self.good_map_processed(300)
        self.assertIsNotNone(again, "frontier_node stopped answering after the bad maps")
        self.assertEqual([f.size for f in again.frontiers], [9])


if __name__ == "__main__":
    rospy.init_node("frontier_node_robustness_test")
    rostest.rosrun("coexplore", "frontier_node_robustness_test", FrontierNodeRobustnessTest)
