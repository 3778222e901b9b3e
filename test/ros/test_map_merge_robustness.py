#!/usr/bin/python3
"""rostest: map_merge_node's first robot maps have a NaN or zero resolution or a NaN origin.

Before the fix the first map fixed the merge's geometry whatever it was: with a NaN resolution
every later (good) map was rejected as "resolution 0.05 != nan" and /map stayed NaN for good;
with a NaN origin /map kept a NaN origin, which frontier_node drops.
"""
import math
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid


def robot_map(secs, resolution=0.05, origin_x=0.0, fill=0):
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.header.stamp = rospy.Time(secs)
    m.info.resolution = resolution
    m.info.height, m.info.width = 4, 5
    m.info.origin.position.x = origin_x
    m.info.origin.orientation.w = 1.0
    m.data = [fill] * 20
    return m


class MapMergeRobustnessTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.merged = []
        rospy.Subscriber("map", OccupancyGrid, self._on_map)
        self.pubs = [rospy.Publisher(f"robot_{i}/map", OccupancyGrid, queue_size=10)
                     for i in range(2)]
        deadline = rospy.Time.now() + rospy.Duration(10)
        while any(p.get_num_connections() == 0 for p in self.pubs) and \
                rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def _on_map(self, msg):
        with self.lock:
            self.merged.append(msg)

    def test_invalid_first_maps_do_not_fix_the_grid(self):
        secs = 10
        for bad in (dict(resolution=float("nan")), dict(resolution=0.0),
                    dict(origin_x=float("nan"))):
            for pub in self.pubs:
                pub.publish(robot_map(secs, **bad))
            secs += 1
        rospy.sleep(1.0)
        with self.lock:
            self.assertEqual(self.merged, [], "an invalid robot map was merged")
        # Good maps from both robots (a few stamps: robots that sent rejected maps are not
        # waited for, so the first good stamp may hold one robot's map only).
        for _ in range(5):
            self.pubs[0].publish(robot_map(secs, fill=0))
            self.pubs[1].publish(robot_map(secs, fill=100))
            secs += 1
            rospy.sleep(0.3)
        deadline = rospy.Time.now() + rospy.Duration(5)
        while rospy.Time.now() < deadline:
            with self.lock:
                if any(max(m.data) == 100 and min(m.data) == 100 for m in self.merged):
                    break
            rospy.sleep(0.1)
        with self.lock:
            self.assertTrue(self.merged, "no /map after good robot maps")
            last = self.merged[-1]
        self.assertAlmostEqual(last.info.resolution, 0.05, places=6)
        self.assertTrue(math.isfinite(last.info.origin.position.x))
        self.assertEqual((last.info.width, last.info.height), (5, 4))
        self.assertEqual(set(last.data), {100})   # cell-wise max of 0 and 100


if __name__ == "__main__":
    rospy.init_node("map_merge_robustness_test")
    rostest.rosrun("coexplore", "map_merge_robustness", MapMergeRobustnessTest)
