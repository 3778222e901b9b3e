#!/usr/bin/python3
"""rostest for rviz_node without a display (~start_rviz false): the generated config is the one
for the run's robots, the legend markers carry each robot's name in its colour, and a
"2D Nav Goal" on robot_1/move_base_simple/goal reaches robot_1's move_base (and only it)."""
import os
import threading
import unittest

import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseActionGoal
from visualization_msgs.msg import MarkerArray

from coexplore.ros.conversions import ROBOT_COLOURS
from test_frontier_node import wait_locked


class RvizNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.goals = {"robot_0": [], "robot_1": []}
        for r in self.goals:
            rospy.Subscriber(f"{r}/move_base/goal", MoveBaseActionGoal, self._on_goal, callback_args=r)
        self.legend = []
        rospy.Subscriber("coexplore/legend_markers", MarkerArray, lambda m: self.legend.append(m))

    def _on_goal(self, msg, robot):
        with self.lock:
            self.goals[robot].append(msg)

    def wait(self, pred, timeout=20.0):
        return wait_locked(self.lock, pred, timeout)

    def test_config_legend_and_goal_relay(self):
        path = rospy.get_param("/rviz_node/config_out")
        self.assertTrue(self.wait(lambda: os.path.exists(path)), f"rviz_node wrote no {path}")
        with open(path) as f:
            cfg = yaml.safe_load(f)
        goals = [t["Topic"] for t in cfg["Visualization Manager"]["Tools"] if t["Class"] == "rviz/SetGoal"]
        self.assertEqual(goals, ["robot_0/move_base_simple/goal", "robot_1/move_base_simple/goal"])

        self.assertTrue(self.wait(lambda: self.legend), "no legend markers")
        markers = self.legend[-1].markers
        self.assertEqual([m.text for m in markers], ["robot_0", "robot_1"])
        for i, m in enumerate(markers):
            self.assertEqual(m.ns, "legend")
            self.assertEqual(tuple(round(c, 3) for c in (m.color.r, m.color.g, m.color.b)),
                             tuple(round(c, 3) for c in ROBOT_COLOURS[i]))
            self.assertGreater(m.pose.position.x, 20.0)  # beside the office (20 m wide)

        pub = rospy.Publisher("robot_1/move_base_simple/goal", PoseStamped, queue_size=1)
        goal = PoseStamped()
        goal.header.frame_id = "map"
        goal.pose.position.x, goal.pose.position.y = 3.5, 7.25
        goal.pose.orientation.w = 1.0
        got = False
        for _ in range(40):  # until the relay's subscriber and action client are connected
            pub.publish(goal)
            if self.wait(lambda: self.goals["robot_1"], 0.5):
                got = True
                break
        self.assertTrue(got, "robot_1's move_base got no goal")
        target = self.goals["robot_1"][-1].goal.target_pose
        self.assertEqual(target.header.frame_id, "map")
        self.assertAlmostEqual(target.pose.position.x, 3.5)
        self.assertAlmostEqual(target.pose.position.y, 7.25)
        self.assertEqual(self.goals["robot_0"], [])


if __name__ == "__main__":
    rospy.init_node("rviz_node_test")
    rostest.rosrun("coexplore", "rviz_node", RvizNodeTest)
