#!/usr/bin/python3
"""rostest (sim_node_driver.test): sim_node under ~driver_only is what a robot's driver gives a
real navigation stack and nothing more. /clock advances in 0.02 s steps (50 Hz of sim time, what
move_base's timers need), every robot has odometry and the dynamic tf robot_i/odom ->
robot_i/base_link with the static robot_i/base_link -> robot_i/base_laser_link, scans come at
10 Hz of sim time, a cmd_vel moves the robot by what it commands and the watchdog stops it; there
is no move_base action server, no robot map and no transform into any robot_i/odom (SLAM
publishes map -> odom)."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

ROBOTS = ("robot_0", "robot_1")


class SimNodeDriverTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.RLock()
        self.clock, self.scans, self.odom, self.tf, self.tf_static = [], [], [], [], []
        self.truth = []
        rospy.Subscriber("/clock", Clock, lambda m: self._add(self.clock, m.clock.to_nsec()),
                         queue_size=1000)
        rospy.Subscriber("robot_0/base_scan", LaserScan,
                         lambda m: self._add(self.scans, m), queue_size=100)
        rospy.Subscriber("robot_0/odom", Odometry, lambda m: self._add(self.odom, m),
                         queue_size=1000)
        rospy.Subscriber("robot_0/base_pose_ground_truth", Odometry,
                         lambda m: self._add(self.truth, m), queue_size=1000)
        rospy.Subscriber("/tf", TFMessage, lambda m: self._add(self.tf, m), queue_size=1000)
        rospy.Subscriber("/tf_static", TFMessage, lambda m: self._add(self.tf_static, m),
                         queue_size=10)

    def _add(self, into, item):
        with self.lock:
            into.append(item)

    def wait(self, pred, timeout=30.0):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if pred():
                    return True
            time.sleep(0.02)
        return False

    def sim_now(self):
        with self.lock:
            return self.clock[-1] * 1e-9 if self.clock else 0.0

    def test_driver(self):
        self.assertTrue(self.wait(lambda: len(self.clock) > 150 and self.scans and self.odom),
                        "no /clock, robot_0/base_scan or robot_0/odom from sim_node")

        # /clock: every step 0.02 s of sim time (50 Hz); a loaded machine may drop one from a
        # publisher's queue (a step of 0.04 s), not change the step
        with self.lock:
            stamps = sorted(set(self.clock[-150:]))
        steps = [b - a for a, b in zip(stamps, stamps[1:])]
        self.assertTrue(all(s % 20_000_000 == 0 and s > 0 for s in steps),
                        f"/clock steps (ns): {sorted(set(steps))[:5]}")
        self.assertGreaterEqual(steps.count(20_000_000), 0.9 * len(steps),
                                f"/clock steps (ns): {sorted(set(steps))[:5]}")

        # scans at 10 Hz of sim time, in the laser frame
        t0 = self.sim_now()
        # until a scan stamped after the window came (not this node's clock: a scan of the
        # window may still be on its way then)
        self.assertTrue(self.wait(lambda: self.scans[-1].header.stamp.to_sec() >= t0 + 2.0))
        with self.lock:
            scan_stamps = sorted({s.header.stamp.to_sec() for s in self.scans
                                  if t0 <= s.header.stamp.to_sec() < t0 + 2.0})
            frame = self.scans[-1].header.frame_id
        self.assertEqual(frame, "robot_0/base_laser_link")
        self.assertTrue(19 <= len(scan_stamps) <= 21, f"{len(scan_stamps)} scans in 2 s")

        # tf: odom -> base_link dynamic, base_link -> laser static, nothing into odom
        with self.lock:
            dynamic = {(t.header.frame_id, t.child_frame_id) for m in self.tf for t in m.transforms}
            static = {(t.header.frame_id, t.child_frame_id)
                      for m in self.tf_static for t in m.transforms}
        for robot in ROBOTS:
            self.assertIn((f"{robot}/odom", f"{robot}/base_link"), dynamic)
            self.assertIn((f"{robot}/base_link", f"{robot}/base_laser_link"), static)
        into_odom = [p for p in dynamic | static if p[1].endswith("/odom")]
        self.assertEqual(into_odom, [], "a driver must leave map -> odom to SLAM")

        # no move_base server and no maps
        topics = {name for name, _ in rospy.get_published_topics()}
        for robot in ROBOTS:
            for name in (f"/{robot}/move_base/status", f"/{robot}/move_base/result",
                         f"/{robot}/map", f"/{robot}/trajectory"):
                self.assertNotIn(name, topics)
        self.assertIn("/robot_0/odom", topics)

        # cmd_vel: 0.3 m/s forward for 2 s of sim time moves robot_0 about 0.6 m along its yaw
        with self.lock:
            start = self.truth[-1].pose.pose
        yaw = 2.0 * math.atan2(start.orientation.z, start.orientation.w)
        pub = rospy.Publisher("robot_0/cmd_vel", Twist, queue_size=1)
        self.assertTrue(self.wait(lambda: pub.get_num_connections() > 0))
        cmd = Twist()
        cmd.linear.x = 0.3
        t0 = self.sim_now()
        while self.sim_now() < t0 + 2.0 and not rospy.is_shutdown():
            pub.publish(cmd)
            time.sleep(0.05)
        with self.lock:
            moving = self.odom[-1].twist.twist.linear.x
            here = self.truth[-1].pose.pose.position
        along = (here.x - start.position.x) * math.cos(yaw) + \
            (here.y - start.position.y) * math.sin(yaw)
        self.assertGreater(moving, 0.25, "odometry's twist does not show the commanded speed")
        self.assertTrue(0.45 < along < 0.75, f"moved {along:.3f} m for 0.6 m commanded")

        # the watchdog stops it once commands stop
        t1 = self.sim_now()
        self.assertTrue(self.wait(lambda: self.sim_now() >= t1 + 1.5))
        with self.lock:
            self.assertAlmostEqual(self.odom[-1].twist.twist.linear.x, 0.0, places=6)
            still = self.truth[-1].pose.pose.position
        time.sleep(0.5)
        with self.lock:
            later = self.truth[-1].pose.pose.position
        self.assertAlmostEqual(still.x, later.x, places=6)


if __name__ == "__main__":
    rospy.init_node("test_sim_node_driver")
    rostest.rosrun("coexplore", "sim_node_driver", SimNodeDriverTest)
