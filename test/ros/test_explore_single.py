#!/usr/bin/python3
"""rostest: explore.launch with its defaults runs one robot exactly where explore_lite's default
setup does — no namespace, tf frame `base_link`, the `move_base` action, the map on `/map` — and
the allocator's start / pause / stop services (std_srvs/Trigger) halt and resume its goals."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalID
from move_base_msgs.msg import MoveBaseActionGoal
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from coexplore.msg import Assignment, FrontierArray
from test_frontier_node import load_fixture, to_msg, transform, wait_locked


class ExploreSingleRobotTest(unittest.TestCase):
    def setUp(self):
        # a live robot: tf at 10 Hz (a static transform's stamp goes stale after ~robot_timeout)
        self.tf = tf2_ros.TransformBroadcaster()
        self.tf_timer = rospy.Timer(rospy.Duration(0.1), lambda _: self.tf.sendTransform(
            [transform("base_link", -0.75, -0.25)]))
        self.lock = threading.Lock()
        self.frontiers, self.goals, self.cancels, self.assignments = [], [], [], []
        rospy.Subscriber("coexplore/frontiers", FrontierArray, self._add, callback_args=self.frontiers)
        self.goal_sub = rospy.Subscriber("move_base/goal", MoveBaseActionGoal, self._add,
                                         callback_args=self.goals)
        rospy.Subscriber("move_base/cancel", GoalID, self._add, callback_args=self.cancels)
        rospy.Subscriber("coexplore/assignment", Assignment, self._add, callback_args=self.assignments)
        self.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        grid = load_fixture()   # republished at 1 Hz, as SLAM does
        self.map_timer = rospy.Timer(rospy.Duration(1.0), lambda _: self.map_pub.publish(
            to_msg(grid, rospy.Time.now())))
        for name in ("start", "pause", "stop"):
            rospy.wait_for_service(f"coexplore/{name}_exploration", timeout=30)
        self.start = rospy.ServiceProxy("coexplore/start_exploration", Trigger)
        self.pause = rospy.ServiceProxy("coexplore/pause_exploration", Trigger)
        self.stop = rospy.ServiceProxy("coexplore/stop_exploration", Trigger)

    def _add(self, msg, into):
        with self.lock:
            into.append(msg)

    def count(self, what):
        with self.lock:
            return len(what)

    def wait(self, pred, timeout=20.0):
        return wait_locked(self.lock, pred, timeout)

    def test_one_robot_without_namespace_and_the_services(self):
        # frontier_node places the robot '' from base_link
        self.assertTrue(self.wait(lambda: any(
            list(f.robot_names) == [""] and math.isfinite(f.robot_poses[0].position.x)
            for f in self.frontiers)), "no FrontierArray placing robot ''")
        # autostart:=false: nothing is sent before start (and the goal topic is connected)
        self.assertTrue(self.wait(lambda: self.goal_sub.get_num_connections() > 0))
        rospy.sleep(1.0)
        self.assertEqual(self.count(self.goals), 0, "a goal before coexplore/start_exploration")
        resp = self.start()
        self.assertTrue(resp.success, resp.message)
        # the allocator sends the robot a goal on move_base, at a frontier's goal
        self.assertTrue(self.wait(lambda: self.goals), "no goal on move_base")
        goal = self.goals[0].goal.target_pose
        self.assertEqual(goal.header.frame_id, "map")
        with self.lock:
            f = [f for f in self.frontiers if f.frontiers][-1]
        # at a frontier's goal, or (a viewpoint goal the robot already stands within
        # ~arrival_tolerance = 0.3 m of) pushed up to 0.29 m beyond it
        self.assertTrue(any(math.hypot(goal.pose.position.x - g.goal.x,
                                       goal.pose.position.y - g.goal.y) <= 0.29 + 1e-6
                            for g in f.frontiers))
        self.assertTrue(self.wait(lambda: self.assignments))
        self.assertEqual(list(self.assignments[-1].robot_names), [""])

        # already running
        self.assertFalse(self.start().success)
        # pause: the goal is cancelled and no goal follows while paused
        resp = self.pause()
        self.assertTrue(resp.success, resp.message)
        self.assertTrue(self.wait(lambda: self.cancels, 10.0), "pause cancelled no goal")
        self.assertFalse(self.pause().success)
        n_goals = self.count(self.goals)
        rospy.sleep(1.5)   # six planning ticks at rate 4
        self.assertEqual(self.count(self.goals), n_goals, "a goal was sent while paused")
        # start: goals again
        self.assertTrue(self.start().success)
        self.assertTrue(self.wait(lambda: len(self.goals) > n_goals, 10.0), "no goal after start")
        # stop and start: a fresh planner sends a goal again
        n_cancels = self.count(self.cancels)
        self.assertTrue(self.stop().success)
        self.assertTrue(self.wait(lambda: len(self.cancels) > n_cancels, 10.0), "stop cancelled no goal")
        n_goals = self.count(self.goals)
        rospy.sleep(1.0)
        self.assertEqual(self.count(self.goals), n_goals, "a goal was sent while stopped")
        self.assertTrue(self.start().success)
        self.assertTrue(self.wait(lambda: len(self.goals) > n_goals, 10.0), "no goal after stop + start")


if __name__ == "__main__":
    rospy.init_node("explore_single_test")
    rostest.rosrun("coexplore", "explore_single", ExploreSingleRobotTest)
