#!/usr/bin/python3
"""rostest for allocator_node (timer mode, coexplore, 2 robots, fake move_base servers).

The phases run in order against one allocator (the blacklist carries over):
  a) goals reach the right robots; Assignment stamp = frontiers' stamp; markers; a malformed
     FrontierArray is dropped;
  b) a goal that comes back ABORTED is blacklisted and never assigned again;
  c) a robot whose tf stops is dropped and its frontier goes to the other robot; it rejoins;
  d) a FrontierArray without frontiers -> goals cancelled, exploration_done (latched) true,
     exploration_status "completed: no frontier left";
  e) a map that stops growing -> after ~gain_timeout "gave_up: no coverage gain", a map that
     grows again -> exploring.

Scene (metres): robot_0 at (0, 0), robot_1 at (0.5, 0.5); F0 goal (3, 0) 50 cells,
F1 goal (0, 3) 100 cells, F2 goal (-3, 0) 100 cells (aborted by fake_move_base).
coexplore: both robots -> r0 F0, r1 F1; robot_0 alone -> F1 (the larger frontier);
with F2 -> r1 F2 (worked in test/python/test_allocation_*: the same library).
"""
import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from allocator_harness import AllocatorHarness, frontier_array  # noqa: E402

ROBOTS = ["robot_0", "robot_1"]
POSES = {"robot_0": (0.0, 0.0), "robot_1": (0.5, 0.5)}
F0, F1, F2 = (3.0, 0.0, 50), (0.0, 3.0, 100), (-3.0, 0.0, 100)
TWO = ([F0, F1], [[1.0, 2.0], [5.0, 1.0]])
THREE = ([F0, F1, F2], [[1.0, 2.0, 6.0], [5.0, 1.5, 1.0]])


class AllocatorNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_allocator_node")
        cls.h = AllocatorHarness(ROBOTS, POSES, frontier_rate=4.0)
        deadline = time.time() + 20
        while cls.h.frontier_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        cls.h.wait_connected()

    def test_a_goals_reach_the_right_robots(self):
        h = self.h
        # A malformed message (distances of the wrong length) is dropped, the node survives.
        bad = frontier_array(rospy.Time(12345, 678), ROBOTS, POSES, [F0, F1], [[1.0, 2.0]])
        h.frontier_pub.publish(bad)
        h.set_scene(*TWO)
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_0", 3.0, 0.0) and
                                   h.got_goal("robot_1", 0.0, 3.0), 15),
                        f"goals received: {h.goals}")
        self.assertFalse(h.got_goal("robot_0", 0.0, 3.0) or h.got_goal("robot_1", 3.0, 0.0))
        self.assertTrue(h.wait_for(lambda: any(list(a.frontier_indices) == [0, 1]
                                               for _, a in h.assignments), 5))
        # the markers travel on their own topic: under load they may land after the Assignment
        self.assertTrue(h.wait_for(lambda: h.markers and h.markers[-1].markers and
                                   len(h.markers[-1].markers[0].points) == 4, 5))
        with h.lock:
            assignment = [a for _, a in h.assignments if list(a.frontier_indices) == [0, 1]][-1]
            stamps = set(h.published_stamps)
            markers = h.markers[-1]
        self.assertEqual(list(assignment.robot_names), ROBOTS)
        self.assertEqual(assignment.strategy, "coexplore")
        self.assertIn(assignment.header.stamp, stamps)
        self.assertEqual(assignment.header.frame_id, "map")
        self.assertEqual([(g.x, g.y) for g in assignment.goals], [(3.0, 0.0), (0.0, 3.0)])
        line = markers.markers[0]
        self.assertEqual(line.type, line.LINE_LIST)
        self.assertEqual([(p.x, p.y) for p in line.points],
                         [(0.0, 0.0), (3.0, 0.0), (0.5, 0.5), (0.0, 3.0)])
        self.assertFalse(any(a.header.stamp == bad.header.stamp for _, a in h.assignments))

    def test_b_aborted_goal_is_blacklisted(self):
        h = self.h
        start = time.time()
        h.set_scene(*THREE)
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_1", -3.0, 0.0, since=start), 10),
                        f"robot_1 goals: {h.goals['robot_1']}")
        aborted_at = time.time()
        # Aborted by fake_move_base -> blacklisted -> robot_1 is sent back to F1.
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_1", 0.0, 3.0, since=aborted_at), 10),
                        f"robot_1 goals: {h.goals['robot_1']}")
        reassigned_at = time.time()
        self.assertTrue(h.wait_for(lambda: len([t for t, _ in h.assignments
                                                if t > reassigned_at]) >= 5, 10))
        with h.lock:
            later = [list(a.frontier_indices) for t, a in h.assignments if t > reassigned_at]
        # The tick that sent robot_1 back decided without F2; its Assignment travels on another
        # connection than the goal, so one of an earlier tick may still arrive after the goal.
        # On the one assignment topic (in order), once one lacks F2 none may have it again.
        first = next((i for i, a in enumerate(later) if 2 not in a), None)
        self.assertIsNotNone(first, f"F2 still assigned after robot_1 was sent back: {later}")
        self.assertLessEqual(first, 2, later)
        for a in later[first:]:
            self.assertNotIn(2, a, later)

    def test_c_robot_without_tf_is_dropped_and_rejoins(self):
        h = self.h
        h.set_scene(*TWO)
        time.sleep(0.6)
        stopped = time.time()
        h.set_tf("robot_1", False)
        # robot_timeout is 1 s: robot_1 leaves, its frontier F1 goes to robot_0.
        self.assertTrue(h.wait_for(lambda: any(list(a.frontier_indices) == [1, -1]
                                               for a in h.assignments_since(stopped)), 10))
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_0", 0.0, 3.0, since=stopped), 5))
        restarted = time.time()
        h.set_tf("robot_1", True)
        self.assertTrue(h.wait_for(lambda: any(list(a.frontier_indices) == [0, 1]
                                               for a in h.assignments_since(restarted)), 10))
        self.assertTrue(h.wait_for(lambda: h.got_goal("robot_0", 3.0, 0.0, since=restarted), 5))

    def test_d_exploration_done_when_frontiers_run_out(self):
        h = self.h
        with h.lock:
            cancels_before = dict(h.cancels)
            self.assertEqual(h.done, [])
        start = time.time()
        h.set_scene([], [[], []])
        self.assertTrue(h.wait_for(lambda: h.done and h.done[-1] is True, 10))
        self.assertTrue(h.wait_for(lambda: all(h.cancels[r] > cancels_before[r]
                                               for r in ROBOTS), 5), f"cancels: {h.cancels}")
        self.assertTrue(h.wait_for(lambda: any(list(a.frontier_indices) == [-1, -1]
                                               for a in h.assignments_since(start)), 5))
        # latched: a late subscriber still gets it
        from std_msgs.msg import Bool
        self.assertTrue(rospy.wait_for_message("coexplore/exploration_done", Bool, 5).data)
        from std_msgs.msg import String
        self.assertEqual(rospy.wait_for_message("coexplore/exploration_status", String, 5).data,
                         "completed: no frontier left")

    def test_e_no_coverage_gain_gives_up_and_a_gain_resumes(self):
        from nav_msgs.msg import OccupancyGrid
        from std_msgs.msg import String
        h = self.h
        statuses = []
        rospy.Subscriber("coexplore/exploration_status", String,
                         lambda msg: statuses.append(msg.data))
        map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.info.resolution, grid.info.width, grid.info.height = 0.1, 100, 100
        grid.data = [0] * 2000 + [-1] * 8000            # 20 m² known
        map_pub.publish(grid)
        h.set_scene(*TWO)                                 # frontiers again: resumed
        self.assertTrue(h.wait_for(lambda: "exploring" in statuses, 10), statuses)
        # the known area stays at 20 m²: after gain_timeout (3 s) the team gives up
        self.assertTrue(h.wait_for(lambda: "gave_up: no coverage gain for 3 s" in statuses, 15),
                        statuses)
        # exploration_done and exploration_status are separate topics: wait, do not race them
        self.assertTrue(h.wait_for(lambda: h.done and h.done[-1], 5), h.done)
        grid.data = [0] * 4000 + [-1] * 6000            # 40 m²: it grows again
        map_pub.publish(grid)
        self.assertTrue(h.wait_for(lambda: statuses[-1] == "exploring" and not h.done[-1], 10),
                        statuses)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "allocator_node", AllocatorNodeTest)
