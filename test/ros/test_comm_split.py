#!/usr/bin/python3
"""rostest, limited communication: ``sim.launch coordination:=decentralised comm_range:=3``
with 3 robots in the office. The team splits (``coexplore/comm_status`` shows two groups or
more); while split, robots of two different groups both get goals from their own allocators and
coverage grows; comm_relay_node delivers nothing from one group into the other's inboxes
(``robot_i/team/robot_j/...``) that could not have travelled there along the links of the
exchanges since it was made (the groups and base-station contacts the relay reported: the base
station holds and passes on what reached it); and the run ends by itself, explored."""
import json
import os
import sys
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String

from coexplore.msg import TeamReport

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402

ROBOTS = 3
MAX_TIME = 900.0
#: s of sim time this node's view of the clock may lag the exchange that made a delivery (the
#: relay's publish, the subscriber's queue, a loaded machine: at realtime factor 3 half a second
#: was 0.17 s of wall time) before it counts as delivered while apart; under the exchanges'
#: period (planning_period, 2 s), so a delivery made while apart still has no status to excuse it
SLACK = 1.5


class CommSplitTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_comm_split")
        cls.clock = SimClock()
        cls.lock = threading.Lock()
        cls.status = []       # (t, groups as sets of names, names in contact with the base)
        cls.deliveries = []   # (sim t received, receiver, robot, stamp of what was delivered)
        cls.subs = [rospy.Subscriber("coexplore/comm_status", String, cls.on_status,
                                     queue_size=100)]
        for i in range(ROBOTS):
            for j in range(ROBOTS):
                if i != j:
                    for topic, kind in (("coexplore/team_report", TeamReport),
                                        ("map", OccupancyGrid)):
                        cls.subs.append(rospy.Subscriber(
                            f"robot_{i}/team/robot_{j}/{topic}", kind,
                            lambda msg, i=i, j=j: cls.on_delivery(i, j, msg), queue_size=100))
        cls.launch = LaunchRun(results_dir("comm_split"), world="office", robots=ROBOTS,
                               strategy="coexplore", seed=0, max_time=MAX_TIME,
                               coordination="decentralised", comm_range=3.0,
                               realtime_factor=3.0)
        cls.launch.wait(timeout=420)

    @classmethod
    def on_status(cls, msg):
        data = json.loads(msg.data)
        with cls.lock:
            cls.status.append((float(data["t"]), [set(g) for g in data["groups"]],
                               set(data["base_contact"])))

    @classmethod
    def on_delivery(cls, i, j, msg):
        with cls.lock:
            # no earlier than the newest exchange heard of (the relay sends its status first)
            heard = cls.status[-1][0] if cls.status else 0.0
            cls.deliveries.append((max(cls.clock.now, heard), f"robot_{i}", f"robot_{j}",
                                   msg.header.stamp.to_sec()))

    def split_windows(self):
        """(start, end, groups) of runs of consecutive exchanges with the same split."""
        windows, previous = [], None
        for t, groups, _ in self.status:
            if len(groups) >= 2 and groups == previous:
                windows[-1][1] = t
            elif len(groups) >= 2:
                windows.append([t, t, groups])
            previous = groups
        return windows

    def test_the_run_ends_by_itself_explored(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertTrue(s["completed"], s)
        self.assertEqual(s["params"]["coordination"], "decentralised")
        self.assertEqual(s["params"]["comm_range"], 3.0)
        self.assertGreaterEqual(s["final_coverage"], 0.99)
        self.assertTrue(0.0 < s["comm_fraction"] < 1.0, s["comm_fraction"])   # it split
        self.assertEqual(len(s["knowledge_coverage"]), ROBOTS)

    def test_the_team_splits_and_both_groups_explore(self):
        windows = [w for w in self.split_windows() if w[1] - w[0] >= 10.0]
        self.assertTrue(windows, f"the team never split for 10 s: {self.status[-5:]}")
        goals = self.launch.goals()
        series = self.launch.series()
        explored_apart = []
        for start, end, groups in windows:
            active = [g for g in groups
                      if any(start <= t <= end and robot in g for t, robot, *_ in goals)]
            before = [float(r["coverage"]) for r in series if float(r["t"]) <= start]
            after = [float(r["coverage"]) for r in series if float(r["t"]) <= end]
            if len(active) >= 2 and before and after[-1] > before[-1] + 0.01:
                explored_apart.append((start, end, groups))
        self.assertTrue(explored_apart, "no split in which robots of two groups got goals and "
                        f"coverage grew; splits {windows}, goals {goals[:40]}")

    def holders(self, robot, made):
        """After each exchange since ``made``: (t, the nodes that may hold a report of
        ``robot`` made at ``made``), spreading it through every group (with the base station
        when one of the group hears it) as the exchanges' status says."""
        have, out = {robot}, []
        for t, groups, base in self.status:
            if t < made - 1e-6:
                continue
            for group in groups:
                members = set(group) | ({"base"} if group & base else set())
                if members & have:
                    have |= members
            out.append((t, set(have)))
        return out

    def test_nothing_crosses_between_groups(self):
        first = self.status[0][0] if self.status else float("inf")
        last = self.status[-1][0] if self.status else float("-inf")
        crossed = []
        for t, receiver, robot, made in self.deliveries:
            if t <= first or t > last + SLACK:
                continue   # latched at the test's subscription; after the last status heard
            if not any(when <= t + SLACK and receiver in have
                       for when, have in self.holders(robot, made)):
                crossed.append((t, receiver, robot, made))
        self.assertTrue(self.split_windows(), "the team never split")
        self.assertTrue(self.deliveries, "the relay delivered nothing at all")
        self.assertEqual(crossed, [], "reports made while apart delivered between robots that "
                         "could not hear each other")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "comm_split", CommSplitTest)
