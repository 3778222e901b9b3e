#!/usr/bin/python3
"""rostest: frontier_node takes map_msgs/OccupancyGridUpdate on `<map topic>_updates` as
explore_lite does (a move_base costmap publishes its full grid once, then changed windows): each
update is applied to the last full map and that map's frontiers are published; updates that do not
fit the map are dropped with a logged reason and the node keeps going."""
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from map_msgs.msg import OccupancyGridUpdate
from nav_msgs.msg import OccupancyGrid

from coexplore.frontiers import frontiers_with_distances
from coexplore.msg import FrontierArray
from test_frontier_node import RES, load_fixture, robot_transform, to_msg

TOPIC = "move_base/global_costmap/costmap"


def update_msg(x, y, block, stamp, frame="map", data=None):
    u = OccupancyGridUpdate()
    u.header.frame_id, u.header.stamp = frame, stamp
    u.x, u.y = x, y
    u.height, u.width = block.shape
    u.data = list(block.ravel()) if data is None else data
    return u


class FrontierNodeUpdatesTest(unittest.TestCase):
    def setUp(self):
        self.tf = tf2_ros.StaticTransformBroadcaster()
        self.tf.sendTransform([robot_transform("robot_0", -0.75, -0.25)])
        self.lock = threading.Lock()
        self.got = []
        rospy.Subscriber("coexplore/frontiers", FrontierArray, self._on)
        self.map_pub = rospy.Publisher(TOPIC, OccupancyGrid, queue_size=5, latch=True)
        self.update_pub = rospy.Publisher(TOPIC + "_updates", OccupancyGridUpdate, queue_size=5)
        deadline = rospy.Time.now() + rospy.Duration(10)
        while (self.update_pub.get_num_connections() == 0 or self.map_pub.get_num_connections() == 0) \
                and rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def _on(self, msg):
        with self.lock:
            self.got.append(msg)

    def wait_stamp(self, stamp, timeout=10.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline:
            with self.lock:
                hit = [m for m in self.got if m.header.stamp == stamp]
            if hit:
                return hit[-1]
            rospy.sleep(0.05)
        return None

    def check_against_reference(self, msg, grid):
        fs, ref = frontiers_with_distances(grid, [[2, 2]], min_size=3)
        self.assertEqual([f.size for f in msg.frontiers], [f.size for f in fs])
        np.testing.assert_allclose(np.array(msg.distances).reshape(ref.shape), ref * RES, rtol=1e-6)

    def test_updates_are_applied_to_the_last_full_map(self):
        grid = load_fixture()
        # the full map, republished until robot_0's tf is there
        for k in range(20):
            stamp = rospy.Time(50, k)
            self.map_pub.publish(to_msg(grid, stamp))
            m = self.wait_stamp(stamp, 3.0)
            if m is not None and math.isfinite(m.robot_poses[0].position.x):
                break
        self.assertIsNotNone(m, "no FrontierArray for the full map")
        self.check_against_reference(m, grid)
        self.assertEqual(sorted(f.size for f in m.frontiers), [4, 9])

        # 1. an update that maps the gap of the left room as wall: that frontier goes
        block = np.full((1, 2), 100, dtype=np.int8)
        stamp = rospy.Time(60, 0)
        self.update_pub.publish(update_msg(4, 6, block, stamp))
        m = self.wait_stamp(stamp)
        self.assertIsNotNone(m, "no FrontierArray after the first update")
        grid[6, 4:6] = 100
        self.check_against_reference(m, grid)
        self.assertEqual([f.size for f in m.frontiers], [9])

        # 2. bad updates are dropped: outside the map, wrong data length, another frame
        for bad in (update_msg(19, 0, np.zeros((1, 2), np.int8), rospy.Time(61, 0)),
                    update_msg(0, 0, np.zeros((2, 2), np.int8), rospy.Time(62, 0), data=[0] * 3),
                    update_msg(1, 1, np.zeros((1, 1), np.int8), rospy.Time(63, 0), frame="odom")):
            self.update_pub.publish(bad)
        rospy.sleep(0.5)
        with self.lock:
            self.assertFalse([x for x in self.got if x.header.stamp.secs in (61, 62, 63)])

        # 3. a second update, on top of the first: part of the corridor's unknown becomes free
        block = np.zeros((2, 3), dtype=np.int8)
        stamp = rospy.Time(70, 0)
        self.update_pub.publish(update_msg(10, 1, block, stamp))
        m = self.wait_stamp(stamp)
        self.assertIsNotNone(m, "no FrontierArray after the second update")
        grid[1:3, 10:13] = 0
        self.check_against_reference(m, grid)

        # 4. a new full map replaces everything the updates did
        fresh = load_fixture()
        stamp = rospy.Time(80, 0)
        self.map_pub.publish(to_msg(fresh, stamp))
        m = self.wait_stamp(stamp)
        self.assertIsNotNone(m)
        self.check_against_reference(m, fresh)


if __name__ == "__main__":
    rospy.init_node("frontier_node_updates_test")
    rostest.rosrun("coexplore", "frontier_node_updates", FrontierNodeUpdatesTest)
