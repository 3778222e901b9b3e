#!/usr/bin/python3
"""rostest, the base station's failure under ``coordination: centralised`` (issue 24):
``sim.launch comm_range:=8 comm_base_failure:=60`` with 3 robots in the office. The planner sits
at the base station and dies with it, as in the engine: no goal is decided after 60 s (the
allocator's ``~fails_at``), nothing reaches the base station any more (the relay drops it from
the graph: no robot is in its contact, its ``/map`` stops where it was), exploration is never
declared done (a planner that outlived its station would give up on no coverage gain) and the
run ends at ``max_time`` with the base knowing less than the robots."""
import os
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import CommStatusLog, LaunchRun, SimClock, results_dir  # noqa: E402

#: beyond the failure plus the allocator's gain_timeout (300 s): a planner that outlived its
#: station would see the base's /map stop growing and give up (gave_up at ~362 s) instead
MAX_TIME = 420.0
FAILS_AT = 60.0


class CommBaseFailureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_comm_base_failure")
        cls.clock = SimClock()
        cls.lock = threading.Lock()
        cls.comm_status = CommStatusLog()
        # (stamp, known cells of the base's /map): by the merge's stamp (the robot maps' it
        # holds; a republication's is the time it went out again), not the arrival here, which
        # a loaded machine delays by more than an exchange at realtime factor 8
        cls.base_maps = []
        cls.subs = [rospy.Subscriber("map", OccupancyGrid, cls.on_base_map, queue_size=5)]
        cls.launch = LaunchRun(results_dir("comm_base_failure"), world="office", robots=3,
                               strategy="coexplore", seed=0, max_time=MAX_TIME,
                               comm_range=8.0, comm_base_failure=FAILS_AT, realtime_factor=8.0)
        cls.launch.wait(timeout=300)
        cls.status = cls.comm_status.entries()   # (t, robots in contact with the base)

    @classmethod
    def on_base_map(cls, msg):
        known = int(np.count_nonzero(np.asarray(msg.data, dtype=np.int8) >= 0))
        with cls.lock:
            cls.base_maps.append((msg.header.stamp.to_sec(), known))

    def test_the_run_ends_at_max_time_never_done(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertEqual(s["params"]["coordination"], "centralised")
        self.assertEqual(s["params"]["comm_base_failure"], FAILS_AT)
        self.assertEqual(s["outcome"], "max_time", s["end_reason"])
        self.assertFalse(s["completed"])
        self.assertEqual(s["sim_time"], MAX_TIME)
        self.assertLess(s["base_coverage_final"], s["final_coverage"] - 0.05, s)

    def test_no_goal_after_the_base_station_failed(self):
        goals = self.launch.goals()
        self.assertTrue([g for g in goals if g[0] < FAILS_AT], "no goal before the failure")
        late = [g for g in goals if g[0] >= FAILS_AT - 1e-9]
        self.assertEqual(late, [], "the dead base station's planner still sent goals")
        self.assertIn("failed at t = 60 s (~fails_at)", self.launch.log)

    def test_nothing_reaches_the_dead_base_station(self):
        before = [c for t, c in self.status if t < FAILS_AT - 1e-9]
        after = [c for t, c in self.status if t >= FAILS_AT - 1e-9]
        self.assertTrue(any(before), "no robot was ever in the base's contact")
        self.assertTrue(after and not any(after), f"robots heard a dead base: {after[:5]}")
        # the base's /map: what it knew when it died (one exchange of slack for the delivery)
        at_death = [k for t, k in self.base_maps if t <= FAILS_AT + 2.0]
        self.assertTrue(at_death, "no /map before the failure")
        self.assertLessEqual(max(k for _, k in self.base_maps), max(at_death))


if __name__ == "__main__":
    rostest.rosrun("coexplore", "comm_base_failure", CommBaseFailureTest)
