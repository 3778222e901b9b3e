#!/usr/bin/python3
"""rostest: a headless lockstep ``sim.launch`` run makes exactly the decisions of the in-process
engine (``coexplore.sim.Episode``, i.e. ``coexplore run``) for the same world, strategy, robots
and seed: the same goals (robot, tick, position) in the same order, the same T_complete, and
the same coverage times, final coverage, distances and 5 s series. Three configurations, all
under fidelity stage (the default): open with 3 robots (coexplore), office with 2 robots (co122,
seed 1), and open with 3 robots under nearest, which drives them as a pack: they meet (robot
blocks, time within 1 m of a teammate, yields, the robot filter at work), asserted so that the
case cannot silently stop testing meetings."""
import math
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import run_sim_launch  # noqa: E402

from coexplore.sim import engine as engine_module  # noqa: E402
from coexplore.sim.engine import Episode  # noqa: E402
from coexplore.sim.simulator import Simulator  # noqa: E402

MAX_TIME = 900.0
CASES = [("open", 3, "coexplore", 0), ("office", 2, "co122", 1), ("open", 3, "nearest", 0)]


def engine_run(world, robots, strategy, seed, results_dir, **params):
    """The in-process episode with every navigation goal logged as (t, robot, x, y, yaw);
    ``params``: engine parameters (``coordination``, ...)."""
    goals = []

    class LoggingSimulator(Simulator):
        def send_goal(self, index, x, y, yaw=None):
            goals.append((round(self.time, 9), f"robot_{index}", float(x), float(y), yaw))
            return super().send_goal(index, x, y, yaw)

    engine_module.Simulator = LoggingSimulator
    try:
        result = Episode(world, strategy=strategy, n_robots=robots, seed=seed,
                         max_time=MAX_TIME, **params).run()
    finally:
        engine_module.Simulator = Simulator
    path = results_dir.parent / "engine_series.csv"
    result.write_series_csv(path)
    return result.summary(), path.read_text().splitlines(), goals


def by_tick(goals):
    # goals of one tick travel on different topics: compare them ordered by (tick, robot)
    return sorted(goals, key=lambda g: (g[0], g[1]))


class LockstepIdentityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_lockstep_identity")

    def check(self, world, robots, strategy, seed, meet=False, timeout=180, **params):
        """One configuration; ``params``: sim.launch arguments that are engine parameters too
        (the same for both runs)."""
        launch = run_sim_launch(f"identity_{world}", timeout=timeout, world=world, robots=robots,
                                strategy=strategy, seed=seed, max_time=MAX_TIME, **params)
        self.assertEqual(launch.returncode, 0, launch.log_tail())
        ros = launch.summary()
        self.assertTrue(ros["lockstep"], ros)
        eng, eng_series, eng_goals = engine_run(world, robots, strategy, seed, launch.results_dir,
                                                **params)
        self.assertTrue(eng["completed"] and ros["completed"], (eng, ros))
        self.assertEqual(eng["params"]["fidelity"], "stage")
        if meet:     # the robots demonstrably meet (and the ROS run agrees below)
            self.assertGreater(eng["robot_blocks"], 0, eng)
            self.assertGreater(eng["proximity_fraction"], 0.1, eng)
        self.assertEqual(ros["t_complete"], eng["t_complete"])
        ros_goals, eng_goals = by_tick(launch.goals()), by_tick(eng_goals)
        self.assertEqual(len(ros_goals), len(eng_goals))
        for k, (r, e) in enumerate(zip(ros_goals, eng_goals)):
            self.assertEqual(r[:2], e[:2], f"goal {k}: ROS {r} vs engine {e}")
            self.assertTrue(math.isclose(r[2], e[2], abs_tol=1e-9) and
                            math.isclose(r[3], e[3], abs_tol=1e-9),
                            f"goal {k}: ROS {r} vs engine {e}")
            # the yaw travels as a quaternion
            self.assertAlmostEqual(math.remainder(r[4] - e[4], 2 * math.pi), 0.0, places=9)
        for key in ("t_90", "t_95", "t_99", "goals_sent", "n_ticks", "explorable_cells",
                    "proximity_fraction", "robot_blocks"):
            self.assertEqual(ros[key], eng[key], key)
        self.assertAlmostEqual(ros["final_coverage"], eng["final_coverage"], places=12)
        for a, b in zip(ros["distance_per_robot"], eng["distance_per_robot"]):
            self.assertAlmostEqual(a, b, places=6)
        self.assertEqual(ros["params"], eng["params"])
        self.assertEqual(launch.series_text(), eng_series)

    def test_open_three_robots_coexplore(self):
        self.check(*CASES[0])

    def test_office_two_robots_co122(self):
        self.check(*CASES[1])

    def test_open_three_robots_nearest_meeting(self):
        self.check(*CASES[2], meet=True)


if __name__ == "__main__":
    rostest.rosrun("coexplore", "lockstep_identity", LockstepIdentityTest)
