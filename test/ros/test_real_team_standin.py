#!/usr/bin/python3
"""rostest: example_real_team.launch's wiring runs a team (real_team_standin.test): the static
tf world -> robot_i/map comes from the initial poses multirobot_map_merge reads and agrees with
where the robots start (robot_i/odom, at the start pose); the merged /map is in `world`; the
allocator's goals go to each robot's move_base in `world`; the team explores (the merged map's
known area grows, both robots travel)."""
import math
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from move_base_msgs.msg import MoveBaseActionGoal
from nav_msgs.msg import OccupancyGrid

STARTS = {"robot_0": (10.0, 10.0), "robot_1": (9.0, 10.0)}


class RealTeamStandinTest(unittest.TestCase):
    def setUp(self):
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(300))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.lock = threading.Lock()
        self.maps, self.goals = [], {r: [] for r in STARTS}
        rospy.Subscriber("/map", OccupancyGrid, self._on_map, queue_size=1)
        for r in STARTS:
            rospy.Subscriber(f"{r}/move_base/goal", MoveBaseActionGoal,
                             lambda m, r=r: self._add(self.goals[r], m))

    def _add(self, into, msg):
        with self.lock:
            into.append(msg)

    def _on_map(self, msg):
        known = int(np.count_nonzero(np.asarray(msg.data, dtype=np.int8) >= 0))
        with self.lock:
            self.maps.append((msg.header.frame_id, known))

    def wait(self, pred, timeout):
        deadline = time.time() + timeout   # wall clock: sim time runs 4x
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if pred():
                    return True
            time.sleep(0.05)
        return False

    def lookup(self, parent, child, timeout=30.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            try:
                return self.tf.lookup_transform(parent, child, rospy.Time(0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException):
                time.sleep(0.1)
        self.fail(f"no tf {parent} -> {child}")

    def test_the_wiring_explores(self):
        for robot, (x, y) in STARTS.items():
            t = self.lookup("world", f"{robot}/map").transform
            self.assertAlmostEqual(t.translation.x, x, places=6)
            self.assertAlmostEqual(t.translation.y, y, places=6)
            # SLAM's map -> odom is the identity at the start: odom starts where map is
            odom = self.lookup("world", f"{robot}/odom").transform
            self.assertAlmostEqual(odom.translation.x, x, places=3)
            self.assertAlmostEqual(odom.translation.y, y, places=3)
        self.assertTrue(self.wait(lambda: self.maps, 60), "no merged /map")
        self.assertEqual(self.maps[-1][0], "world")
        first_known = self.maps[0][1]
        self.assertTrue(self.wait(lambda: all(self.goals.values()), 60), "a robot got no goal")
        for robot in STARTS:
            self.assertEqual(self.goals[robot][0].goal.target_pose.header.frame_id, "world")
        start = {r: self.lookup("world", f"{r}/base_link").transform.translation for r in STARTS}

        def explored():
            return self.maps[-1][1] >= 2 * first_known
        self.assertTrue(self.wait(explored, 60), f"the known area did not double: {self.maps[-1]}")
        for robot, s in start.items():
            def moved():
                now = self.lookup("world", f"{robot}/base_link").transform.translation
                return math.hypot(now.x - s.x, now.y - s.y) > 0.5
            # (the known area may double before a robot moves: the first /map can lack a robot)
            self.assertTrue(self.wait(moved, 60), f"{robot} did not move 0.5 m")


if __name__ == "__main__":
    rospy.init_node("real_team_standin_test")
    rostest.rosrun("coexplore", "real_team_standin", RealTeamStandinTest)
