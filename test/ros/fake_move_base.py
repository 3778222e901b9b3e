#!/usr/bin/python3
"""Test-only stand-in for move_base: one MoveBaseAction server per robot.

Goals within ``~abort_radius`` of a point in ``~abort_points`` ([[x, y], ...]) are ABORTED at
once; every other goal stays active (the robot "drives") until it is preempted or cancelled.
Parameters: ``~robots`` (names), ``~abort_points``, ``~abort_radius`` (m).
"""
import math

import actionlib
import rospy
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult


class FakeMoveBase:
    def __init__(self, robot: str, abort_points, abort_radius: float) -> None:
        self.robot = robot
        self.abort_points = abort_points
        self.abort_radius = abort_radius
        self.server = actionlib.SimpleActionServer(f"{robot}/move_base" if robot else "move_base",
                                                   MoveBaseAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal) -> None:
        x, y = goal.target_pose.pose.position.x, goal.target_pose.pose.position.y
        if any(math.hypot(x - ax, y - ay) <= self.abort_radius for ax, ay in self.abort_points):
            rospy.loginfo(f"fake_move_base: {self.robot} aborts goal ({x:.2f}, {y:.2f})")
            self.server.set_aborted(MoveBaseResult(), "fake_move_base: unreachable goal")
            return
        rate = rospy.Rate(50)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.server.set_preempted()
                return
            rate.sleep()


def main() -> None:
    rospy.init_node("fake_move_base")
    robots = rospy.get_param("~robots", ["robot_0"])
    abort_points = [tuple(p) for p in rospy.get_param("~abort_points", [])]
    abort_radius = float(rospy.get_param("~abort_radius", 0.2))
    servers = [FakeMoveBase(r, abort_points, abort_radius) for r in robots]
    rospy.loginfo(f"fake_move_base: serving {[s.robot for s in servers]}")
    rospy.spin()


if __name__ == "__main__":
    main()
