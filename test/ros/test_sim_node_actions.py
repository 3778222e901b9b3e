#!/usr/bin/python3
"""rostest for sim_node (maze, 2 robots, free-running at 4x real time) and map_merge_node:

- a plain actionlib client's move_base goal is reached (SUCCEEDED, feedback with the pose, the
  robot ends within the goal tolerance); a goal outside the map is ABORTED; a cancelled goal is
  PREEMPTED; a goal in an unknown frame is REJECTED;
- robot_1/cmd_vel drives the robot and the watchdog stops it when the commands stop;
- robot_i/map has the world's geometry; tf map -> robot_0/base_link matches robot_0/odom;
- /map is the cell-wise max of the robot maps of its stamp, and map_merge_node rejects (and
  survives) a map of another size from a third robot;
- robot_1/kill stops and silences robot_1 (no more odom), a second kill reports failure;
- (first, before anything moves) robot_1/base_scan sees robot_0's disc straight ahead
  (fidelity stage: robots appear in each other's lidar).
Tests run in name order (unittest); the kill comes last.
"""
import math
import re
import threading
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from rospy.numpy_msg import numpy_msg
from nav_msgs.msg import OccupancyGrid
from std_srvs.srv import Trigger

from coexplore.ros.conversions import move_base_goal, occupancy_grid
from coexplore.sim.engine import Episode

Grid = numpy_msg(OccupancyGrid)
WORLD = "maze"
GOAL = (11.5, 9.5)          # 1.4 m from robot_0's start (10.5, 8.5), free
TOLERANCE = 0.3


def wall_wait(predicate, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not rospy.is_shutdown():
        if predicate():
            return True
        time.sleep(0.01)
    return False


class SimNodeActionsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_node_actions")
        cls.episode = Episode(WORLD, n_robots=2)
        cls.lock = threading.Lock()
        cls.odom = {}
        cls.odom_count = {"robot_0": 0, "robot_1": 0}
        cls.maps = {}      # topic -> {stamp_ns: grid}
        for name in ("robot_0", "robot_1"):
            rospy.Subscriber(f"{name}/odom", Odometry, cls.on_odom, name, queue_size=50)
        for topic in ("robot_0/map", "robot_1/map", "map"):
            rospy.Subscriber(topic, Grid, cls.on_map, topic, queue_size=20)
        cls.client = actionlib.SimpleActionClient("robot_0/move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(60)), "no robot_0/move_base server"
        assert wall_wait(lambda: len(cls.odom) == 2, 30), "no odometry"

    @classmethod
    def on_odom(cls, msg, name):
        with cls.lock:
            cls.odom[name] = msg
            cls.odom_count[name] += 1

    @classmethod
    def on_map(cls, msg, topic):
        grid = np.array(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
        with cls.lock:
            cls.maps.setdefault(topic, {})[msg.header.stamp.to_nsec()] = (msg.info, grid)

    def pose(self, name):
        with self.lock:
            p = self.odom[name].pose.pose.position
            return p.x, p.y

    def odom_stamp(self, name):
        """The sim time (s) of the latest odometry of ``name``."""
        with self.lock:
            return self.odom[name].header.stamp.to_sec()

    def send(self, x, y, frame="map", feedback=None):
        goal = move_base_goal(frame, rospy.Time.now(), x, y, 0.0)
        self.client.send_goal(goal, feedback_cb=feedback)

    def test_0_teammates_appear_in_base_scan(self):
        # robot_1 starts at (9.5, 8.5) facing +x, robot_0 1 m ahead at (10.5, 8.5): the middle
        # beam ends on robot_0's disc, 1 m - 0.18 m away (the maze's wall there is farther).
        scan = rospy.wait_for_message("robot_1/base_scan", LaserScan, timeout=30)
        ahead = scan.ranges[len(scan.ranges) // 2]
        self.assertAlmostEqual(ahead, 1.0 - self.episode.params.robot_radius, places=4)

    def test_1_goal_is_reached_with_feedback(self):
        self.assertTrue(self.episode.world.is_free_point(*GOAL))
        feedback = []
        self.send(*GOAL, feedback=lambda fb: feedback.append(fb.base_position))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)), "goal not finished")
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED)
        self.assertGreater(len(feedback), 3)
        self.assertEqual(feedback[-1].header.frame_id, "map")
        x, y = self.pose("robot_0")   # robot_i/odom coincides with map by default
        self.assertLessEqual(math.hypot(x - GOAL[0], y - GOAL[1]), TOLERANCE + 0.05)
        last = feedback[-1].pose.position
        self.assertLessEqual(math.hypot(last.x - GOAL[0], last.y - GOAL[1]), TOLERANCE + 0.1)

    def test_2_goal_outside_the_map_is_aborted(self):
        self.send(-50.0, -50.0)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)

    def test_3_cancelled_goal_is_preempted(self):
        start = self.episode.starts[0]
        self.send(start[0], start[1] + 0.01)   # back to the start: ~1.4 m, a few seconds
        rospy.sleep(0.5)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)

    def test_4_goal_in_unknown_frame_is_rejected(self):
        self.send(*GOAL, frame="nowhere")
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        self.assertEqual(self.client.get_state(), GoalStatus.REJECTED)

    def test_5_cmd_vel_overrides_and_watchdog_stops(self):
        pub = rospy.Publisher("robot_1/cmd_vel", Twist, queue_size=1)
        self.assertTrue(wall_wait(lambda: pub.get_num_connections() > 0, 10))
        before = self.pose("robot_1")
        cmd = Twist()
        cmd.linear.x = 0.3
        t_end = rospy.get_time() + 1.5
        while rospy.get_time() < t_end:
            pub.publish(cmd)
            time.sleep(0.02)
        last_command = rospy.get_time()
        moved = math.hypot(*np.subtract(self.pose("robot_1"), before))
        self.assertGreater(moved, 0.15, "cmd_vel did not move robot_1")
        # by the odometry's stamps, not sleeps: at realtime factor 4 a sleep of 1 s of sim time
        # is 0.25 s of wall time, less than a loaded machine may hold back a delivery
        stopped_by = last_command + 1.5   # > ~base_watchdog_timeout (0.5 s) without commands
        self.assertTrue(wall_wait(lambda: self.odom_stamp("robot_1") >= stopped_by, 20))
        with self.lock:
            twist = self.odom["robot_1"].twist.twist
        self.assertAlmostEqual(twist.linear.x, 0.0, places=6)
        settled, settled_at = self.pose("robot_1"), self.odom_stamp("robot_1")
        self.assertTrue(wall_wait(lambda: self.odom_stamp("robot_1") >= settled_at + 0.5, 20))
        self.assertAlmostEqual(math.hypot(*np.subtract(self.pose("robot_1"), settled)), 0.0,
                               places=6)

    def test_6_maps_tf_and_merge(self):
        world = self.episode.world
        self.assertTrue(wall_wait(lambda: len(self.maps.get("map", {})) >= 2, 30), "no /map")
        with self.lock:
            info, _ = next(iter(self.maps["robot_0/map"].values()))
        self.assertEqual((info.width, info.height), (world.width, world.height))
        self.assertEqual(info.resolution, np.float32(0.05))
        self.assertEqual((info.origin.position.x, info.origin.position.y), world.origin[:2])
        # /map of a stamp = cell-wise max of the robot maps of that stamp
        with self.lock:
            common = sorted(set(self.maps["map"]) & set(self.maps["robot_0/map"])
                            & set(self.maps["robot_1/map"]))
            self.assertTrue(common)
            stamp = common[-1]
            merged = self.maps["map"][stamp][1]
            expected = np.maximum(self.maps["robot_0/map"][stamp][1],
                                  self.maps["robot_1/map"][stamp][1])
        np.testing.assert_array_equal(merged, expected)
        self.assertGreater(int(np.count_nonzero(merged >= 0)), 1000)
        # tf map -> robot_0/base_link (polled on the wall clock) agrees with robot_0/odom
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        self.assertTrue(wall_wait(lambda: buffer.can_transform("map", "robot_0/base_laser_link",
                                                                rospy.Time(0)), 10))
        t = buffer.lookup_transform("map", "robot_0/base_link", rospy.Time(0))
        x, y = self.pose("robot_0")
        self.assertLess(math.hypot(t.transform.translation.x - x, t.transform.translation.y - y),
                        0.05)

    def test_7_map_merge_rejects_a_foreign_map(self):
        pub = rospy.Publisher("robot_x/map", Grid, queue_size=1, latch=True)
        self.assertTrue(wall_wait(lambda: pub.get_num_connections() > 0, 10))
        pub.publish(occupancy_grid(np.zeros((10, 12), np.int8), 0.05, (0.0, 0.0, 0.0), "map",
                                   rospy.Time.now()))
        with self.lock:
            seen = len(self.maps["map"])
        self.assertTrue(wall_wait(lambda: len(self.maps["map"]) >= seen + 2, 20),
                        "map_merge_node stopped publishing after a foreign map")
        with self.lock:
            info, _ = self.maps["map"][max(self.maps["map"])]
        self.assertEqual((info.width, info.height), (self.episode.world.width,
                                                     self.episode.world.height))

    def test_8_kill_silences_the_robot(self):
        kill = rospy.ServiceProxy("robot_1/kill", Trigger)
        kill.wait_for_service(timeout=10)
        reply = kill()
        self.assertTrue(reply.success)
        match = re.search(r"at t = ([0-9.]+) s", reply.message)
        self.assertIsNotNone(match, reply.message)
        killed_at = float(match.group(1))   # sim_node's time of the kill, not this node's view
        # by the odometry's stamps, not sleeps (a sleep of sim time is a quarter of it in wall
        # time here, which a loaded machine outlasts): robot_0's a second past the kill means
        # sim_node's ticks since went out, and robot_1's sent before it have come
        self.assertTrue(wall_wait(lambda: self.odom_stamp("robot_0") >= killed_at + 1.0, 20))
        with self.lock:
            count = self.odom_count["robot_1"]
            alive_count = self.odom_count["robot_0"]
        self.assertLessEqual(self.odom_stamp("robot_1"), killed_at + 1e-6,
                             "robot_1's odometry went on after the kill")
        self.assertTrue(wall_wait(lambda: self.odom_stamp("robot_0") >= killed_at + 2.0, 20))
        with self.lock:
            self.assertEqual(self.odom_count["robot_1"], count, "a killed robot still publishes")
            self.assertGreater(self.odom_count["robot_0"], alive_count + 3)
        self.assertFalse(kill().success)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "sim_node_actions", SimNodeActionsTest)
