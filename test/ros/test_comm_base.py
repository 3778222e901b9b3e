#!/usr/bin/python3
"""rostest, limited communication under ``coordination: centralised``: ``sim.launch
comm_range:=5`` with 3 robots in the office. The base station (robot_0's start) plans on what
reached it: ``/map`` (its merge of ``base_station/team/robot_j/map``) never knows a cell no
robot knew, and ends knowing less than the robots' own maps together; a robot out of the base
station's contact (``coexplore/comm_status``) gets no goal (it keeps its last); the run ends
by itself (the plain strategies have no rule to come back: the base gives up on no gain)."""
import os
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import (CommStatusLog, GoalSendLog, LaunchRun, SimClock,  # noqa: E402
                                results_dir)

ROBOTS = 3
MAX_TIME = 700.0
#: s: a robot counts as out of contact at the allocator once its last report is this old
#: (sim.launch's robot_timeout for the base's allocator) plus an exchange
OUT_FOR = 6.0 + 2.0


def grid_of(msg):
    return np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)


class CommBaseTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_comm_base")
        cls.clock = SimClock()
        cls.lock = threading.Lock()
        cls.comm_status = CommStatusLog()
        cls.goal_sends = GoalSendLog([f"robot_{i}" for i in range(ROBOTS)])
        cls.base_map = None
        cls.robot_maps = {}
        # every cell ever known, by the base and by any robot: compared at the end, because the
        # base's /map (relay, then merge) and the robots' maps (direct) reach this node on
        # separate threads, and under load a base map can be handled before the robot map it
        # came from; a robot's known cell can also fall back to unknown (log-odds), which is
        # why it is "ever known" and not the robots' last maps
        cls.base_ever = None
        cls.robots_ever = None
        cls.subs = [rospy.Subscriber("map", OccupancyGrid, cls.on_base_map, queue_size=20)]
        cls.subs += [rospy.Subscriber(f"robot_{i}/map", OccupancyGrid,
                                      lambda msg, i=i: cls.on_robot_map(i, msg), queue_size=20)
                     for i in range(ROBOTS)]
        cls.launch = LaunchRun(results_dir("comm_base"), world="office", robots=ROBOTS,
                               strategy="coexplore", seed=0, max_time=MAX_TIME,
                               comm_range=5.0, realtime_factor=4.0)
        cls.launch.wait(timeout=360)
        cls.status = cls.comm_status.entries()   # (t, robots in contact with the base)
        cls.sent = cls.goal_sends.entries()       # (t sent, t decided on, robot)

    @classmethod
    def on_robot_map(cls, i, msg):
        known = grid_of(msg) >= 0
        with cls.lock:
            cls.robot_maps[i] = known
            cls.robots_ever = known.copy() if cls.robots_ever is None else cls.robots_ever | known

    @classmethod
    def on_base_map(cls, msg):
        known = grid_of(msg) >= 0
        with cls.lock:
            cls.base_map = known
            cls.base_ever = known.copy() if cls.base_ever is None else cls.base_ever | known

    def test_the_run_ends_by_itself(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertEqual(s["params"]["coordination"], "centralised")
        self.assertEqual(s["params"]["comm_range"], 5.0)
        self.assertIn(s["outcome"], ("completed", "gave_up"), s)
        self.assertLess(s["sim_time"], MAX_TIME)

    def test_the_base_knows_only_what_reached_it(self):
        self.assertIsNotNone(self.base_map, "no /map")
        self.assertIsNotNone(self.robots_ever, "no robot_i/map")
        base_not_team = int(np.count_nonzero(self.base_ever & ~self.robots_ever))
        self.assertEqual(base_not_team, 0, "the base's /map knew cells no robot knew")
        team = np.logical_or.reduce(list(self.robot_maps.values()))
        self.assertLess(np.count_nonzero(self.base_map), 0.98 * np.count_nonzero(team),
                        "the base station knows what the robots know: nothing was held back")

    def test_the_summary_has_the_communication_measures(self):
        s = self.launch.summary()
        self.assertLess(s["base_coverage_final"], s["final_coverage"] - 0.05, s)
        self.assertGreater(s["base_coverage_final"], 0.05, s)
        self.assertIsNone(s["t_base_99"])
        self.assertTrue(0.0 < s["comm_fraction"] < 1.0, s["comm_fraction"])
        self.assertGreater(s["bytes_exchanged"], 0)
        self.assertEqual(len(s["knowledge_coverage"]), ROBOTS)
        self.assertTrue(all(0.0 < k <= s["final_coverage"] + 1e-9
                            for k in s["knowledge_coverage"]), s["knowledge_coverage"])
        self.assertTrue(0.0 < s["overlap"] < 1.0)
        self.assertEqual(s["robots_failed"], [])

    def test_robots_out_of_contact_get_no_goals(self):
        out_since = {}   # robot -> sim t it left the base's contact
        windows = []     # (robot, from, to): out of contact for the whole stretch
        for t, contact in self.status:
            for i in range(ROBOTS):
                name = f"robot_{i}"
                if name not in contact:
                    out_since.setdefault(name, t)
                elif name in out_since:
                    windows.append((name, out_since.pop(name), t))
        end = self.status[-1][0] if self.status else 0.0
        windows += [(name, since, end) for name, since in out_since.items()]
        long = [w for w in windows if w[2] - w[1] > OUT_FOR + 10.0]
        self.assertTrue(long, f"no robot was out of the base's contact for long: {windows}")
        # The allocator decides between the tick's stamp (goals.csv's t, the frontier data it
        # plans on) and the goal's sending (the action goal's stamp): a goal is late only when
        # both lie in the window. The planning timer decides on the latest data, which under
        # load is older than the report that brought a robot back into contact (CI, stop 30: a
        # goal of robot_1 decided on data of 49.0, sent after the exchange of 50.0 that heard it
        # again); and a tick that began while the robot was still heard may send after OUT_FOR.
        heard = {(robot, round(decided, 6)) for _, decided, robot in self.sent}
        recorded = [(robot, round(t, 6)) for t, robot, *_ in self.launch.goals()]
        self.assertTrue(self.sent, "no goal heard on robot_i/move_base/goal")
        # all but the first seconds' (subscriber connections race the first goals)
        missed = [g for g in recorded if g[1] > 10.0 and g not in heard]
        self.assertEqual(missed, [], "goals.csv has goals robot_i/move_base/goal did not carry")
        late = [(sent, decided, robot) for sent, decided, robot in self.sent
                for name, since, until in long
                if robot == name and since + OUT_FOR < decided and sent < until]
        self.assertEqual(late, [], f"goals reached robots out of contact; windows {long}")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "comm_base", CommBaseTest)
