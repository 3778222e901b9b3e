#!/usr/bin/python3
"""rostest: map_merge_node does not leave a lagging robot out of the merge (issue 11).

The clock of a headless run runs far ahead of the wall clock: here robot maps are stamped at 20x
real time, and robot_1's maps reach map_merge_node 0.3 s (wall) after robot_0's of the same
stamp, as a loaded machine delivers them: robot_1 is 6 s of sim time behind the team's newest
map, beyond ``~robot_timeout`` (3 s), but it is alive. Every ``/map`` stamped t must hold
robot_1's map of stamp t (which knows exactly t cells). Before the fix the merges went out with
robot_1's map of 6 s before: judged gone by sim time alone.
"""
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

RATE, LAG, STAMPS = 20.0, 0.3, 40
WIDTH, HEIGHT = 8, 8


def robot_map(secs, known):
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.header.stamp = rospy.Time(secs)
    m.info.resolution = 0.05
    m.info.width, m.info.height = WIDTH, HEIGHT
    m.info.origin.orientation.w = 1.0
    m.data = [0] * known + [-1] * (WIDTH * HEIGHT - known)
    return m


class MapMergeLagTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.merged = {}
        rospy.Subscriber("map", OccupancyGrid, self._on_map, queue_size=100)
        self.pubs = [rospy.Publisher(f"robot_{i}/map", OccupancyGrid, queue_size=100)
                     for i in range(2)]
        deadline = time.monotonic() + 10
        while any(p.get_num_connections() == 0 for p in self.pubs) and \
                time.monotonic() < deadline:
            time.sleep(0.1)

    def _on_map(self, msg):
        with self.lock:
            self.merged[msg.header.stamp.secs] = sum(1 for v in msg.data if v >= 0)

    def test_a_late_robot_is_merged_at_its_own_stamps(self):
        events = sorted([(t / RATE, 0, t) for t in range(1, STAMPS + 1)]
                        + [(t / RATE + LAG, 1, t) for t in range(1, STAMPS + 1)])
        start = time.monotonic()
        for at, robot, t in events:
            time.sleep(max(0.0, start + at - time.monotonic()))
            # robot_0 knows cell 0 only; robot_1's map of stamp t knows cells 0..t-1
            self.pubs[robot].publish(robot_map(t, 1 if robot == 0 else t))
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            with self.lock:
                if STAMPS in self.merged:
                    break
            time.sleep(0.1)
        with self.lock:
            merged = dict(self.merged)
        self.assertIn(STAMPS, merged, f"no /map of the last stamp: {sorted(merged)}")
        wrong = {t: known for t, known in merged.items() if known != t}
        self.assertEqual(wrong, {}, "stamp: known cells of /map (robot_1's map of that stamp "
                                    "knows as many cells as the stamp's seconds)")
        self.assertGreaterEqual(len(merged), STAMPS - 2, sorted(merged))


if __name__ == "__main__":
    rospy.init_node("map_merge_lag_test")
    rostest.rosrun("coexplore", "map_merge_lag", MapMergeLagTest)
