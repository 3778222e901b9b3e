#!/usr/bin/python3
"""rostest for frontier_node: fixture map + 2 robots in tf -> frontiers, distances, markers;
a malformed map is survived and the next good map is processed."""
import math
import os
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid
from visualization_msgs.msg import MarkerArray

from coexplore.msg import FrontierArray
from coexplore.frontiers import frontiers_with_distances

FIXTURE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "frontier_fixture.txt")
RES = 0.1
ORIGIN = (-1.0, -0.5)


def load_fixture():
    with open(FIXTURE) as f:
        rows = [line.rstrip("\n") for line in f if line.strip() and not line.startswith(";")]
    lut = {"#": 100, ".": 0, "?": -1}
    return np.array([[lut[ch] for ch in r] for r in rows], dtype=np.int8)


def to_msg(grid, stamp, data_override=None, resolution=RES):
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.header.stamp = stamp
    m.info.resolution = resolution
    m.info.height, m.info.width = grid.shape
    m.info.origin.position.x, m.info.origin.position.y = ORIGIN
    m.info.origin.orientation.w = 1.0
    m.data = list(grid.ravel()) if data_override is None else data_override
    return m


def transform(child, x, y):
    """map -> ``child`` at (x, y), stamped now."""
    t = TransformStamped()
    t.header.frame_id = "map"
    t.header.stamp = rospy.Time.now()
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation.w = 1.0
    return t


def robot_transform(name, x, y):
    return transform(name + "/base_link", x, y)



def wait_locked(lock, pred, timeout):
    """Polls ``pred()`` under ``lock`` every 0.05 s until it is true (True) or ``timeout`` s of ROS
    time pass (False); shared by the rostests whose callbacks fill lists under a lock."""
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    while not rospy.is_shutdown() and rospy.Time.now() < deadline:
        with lock:
            if pred():
                return True
        rospy.sleep(0.05)
    return False

class FrontierNodeTest(unittest.TestCase):
    def setUp(self):
        self.tf_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.tf_broadcaster.sendTransform([robot_transform("robot_0", -0.75, -0.25),
                                           robot_transform("robot_1", 0.65, -0.15)])
        self.lock = threading.Lock()
        self.frontiers = []
        self.markers = []
        rospy.Subscriber("coexplore/frontiers", FrontierArray, self._on_frontiers)
        rospy.Subscriber("coexplore/frontier_markers", MarkerArray, self._on_markers)
        self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=5, latch=True)
        deadline = rospy.Time.now() + rospy.Duration(10)
        while self.map_pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def _on_frontiers(self, msg):
        with self.lock:
            self.frontiers.append(msg)

    def _on_markers(self, msg):
        with self.lock:
            self.markers.append(msg)

    def wait_for(self, pred, timeout=15.0):
        return wait_locked(self.lock, pred, timeout)

    def test_frontiers_distances_markers_and_bad_maps(self):
        grid = load_fixture()
        self.assertEqual(grid.shape, (8, 20))
        stamp1 = rospy.Time(100, 0)
        # tf may take a moment: republish until the distances are finite for both robots.
        got = None
        for _ in range(20):
            self.map_pub.publish(to_msg(grid, stamp1))
            if self.wait_for(lambda: any(f.header.stamp == stamp1 for f in self.frontiers), 3.0):
                with self.lock:
                    got = [f for f in self.frontiers if f.header.stamp == stamp1][-1]
                if len(got.distances) and all(math.isfinite(d) for d in got.distances[:2]) \
                        and math.isfinite(got.distances[2]):
                    break
        self.assertIsNotNone(got, "no FrontierArray for the fixture map")
        self.assertEqual(got.header.frame_id, "map")
        self.assertEqual(list(got.robot_names), ["robot_0", "robot_1"])
        self.assertEqual(len(got.frontiers), 2)
        self.assertEqual([f.size for f in got.frontiers], [9, 4])
        # Goals: corridor (3,14) and room gap (5,4) -> metres at the cell centres.
        self.assertAlmostEqual(got.frontiers[0].goal.x, -1.0 + 14.5 * RES, places=6)
        self.assertAlmostEqual(got.frontiers[0].goal.y, -0.5 + 3.5 * RES, places=6)
        self.assertAlmostEqual(got.frontiers[1].goal.x, -1.0 + 4.5 * RES, places=6)
        self.assertAlmostEqual(got.frontiers[1].goal.y, -0.5 + 5.5 * RES, places=6)
        self.assertEqual(len(got.frontiers[0].cells), 0)  # publish_cells is false by default
        # 2 x M distances in metres, by hand (see the fixture's header) ...
        self.assertEqual(len(got.distances), 2 * 2)
        d = np.array(got.distances).reshape(2, 2)
        self.assertAlmostEqual(d[0, 0], (11 + 99 / 70) * RES, places=6)       # robot_0 -> corridor
        self.assertAlmostEqual(d[1, 0], 2 * RES, places=6)                    # robot_1 -> corridor
        self.assertAlmostEqual(d[1, 1], (8 + 2 + 2 * 99 / 70) * RES, places=6)  # robot_1 -> room gap
        # ... and exactly what the in-process engine computes for the same cells.
        _, ref = frontiers_with_distances(grid, [[2, 2], [3, 16]], min_size=3)
        np.testing.assert_allclose(d, ref * RES, rtol=1e-6)  # resolution is float32 in the message
        self.assertEqual(len(got.robot_poses), 2)
        self.assertAlmostEqual(got.robot_poses[1].position.x, 0.65, places=6)

        self.assertTrue(self.wait_for(lambda: len(self.markers) > 0), "no frontier markers")
        with self.lock:
            markers = self.markers[-1].markers
        ns = {m.ns for m in markers}
        self.assertIn("frontier_cells", ns)
        self.assertIn("frontier_sizes", ns)
        cells = [m for m in markers if m.ns == "frontier_cells"][0]
        self.assertEqual(len(cells.points), 9 + 4)
        self.assertGreater(cells.color.b, 0.9)
        texts = sorted(m.text for m in markers if m.ns == "frontier_sizes")
        self.assertEqual(texts, ["4", "9"])

        # Malformed maps are dropped and the node keeps going.
        self.map_pub.publish(to_msg(grid, rospy.Time(101, 0), data_override=[0] * 7))
        self.map_pub.publish(to_msg(grid, rospy.Time(102, 0), resolution=float("nan")))
        self.map_pub.publish(to_msg(grid, rospy.Time(103, 0), resolution=0.0))
        rospy.sleep(0.5)
        grid2 = grid.copy()
        grid2[1:6, 10:19] = 0  # the right part is now known: only the room gap remains
        stamp2 = rospy.Time(104, 0)
        self.map_pub.publish(to_msg(grid2, stamp2))
        self.assertTrue(self.wait_for(lambda: any(f.header.stamp == stamp2 for f in self.frontiers)),
                        "the good map after the malformed ones was not processed")
        with self.lock:
            bad = [f for f in self.frontiers if f.header.stamp.secs in (101, 102, 103)]
            last = [f for f in self.frontiers if f.header.stamp == stamp2][-1]
        self.assertEqual(bad, [])
        self.assertEqual([f.size for f in last.frontiers], [4])


if __name__ == "__main__":
    rospy.init_node("frontier_node_test")
    rostest.rosrun("coexplore", "frontier_node_test", FrontierNodeTest)
