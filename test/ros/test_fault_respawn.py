#!/usr/bin/python3
"""rostest fault: a free-running (not lockstep) office exploration, 3 robots at realtime_factor
6, in which one node (``frontier_node``, ``allocator_node`` or ``map_merge_node``, the first
argument) is killed with SIGKILL at 30 s of sim time, as a crash would, and respawned by roslaunch
(sim.launch's ``respawn_frontier`` / ``respawn_allocator`` / ``respawn_map_merge``). Exploration resumes and completes (coverage >=
0.99, summary written, the launch ends by itself).

frontier_node: no coexplore/frontiers while it is dead, fresh ones after the respawn.
allocator_node: the new allocator has none of the dead one's goals or blacklist; it must send
every robot a goal again, and sim_node must not keep the dead allocator's goals ACTIVE next to
them (at most one ACTIVE goal per robot, none of them sent before the kill once the new
allocator has sent that robot a goal).
"""
import os
import signal
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus, GoalStatusArray

from coexplore.msg import FrontierArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402

NODES = ("frontier_node", "allocator_node", "map_merge_node")
ROBOTS = 3
KILL_AT = 30.0          # sim s
MAX_TIME = 600.0        # sim s: 100 s wall at realtime_factor 6
REALTIME_FACTOR = 6


def node_pid(name):
    """The pid ``/name`` reports through its XML-RPC API, or None while it is not reachable."""
    try:
        uri = rosgraph.Master("/test_fault_respawn").lookupNode("/" + name)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/test_fault_respawn")
        return pid if code == 1 else None
    except (rosgraph.MasterException, OSError, xmlrpc.client.Error):
        return None


def wall_wait(predicate, timeout, period=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return None


class FaultRespawnTest(unittest.TestCase):
    #: the node to kill; set from argv before the tests run
    victim = NODES[0]

    @classmethod
    def setUpClass(cls):
        # The harness's test node runs on wall time; a launch of an earlier test on this master
        # left /use_sim_time set.
        master = rosgraph.Master("/test_fault_respawn")
        if master.hasParam("/use_sim_time"):
            master.deleteParam("/use_sim_time")
        rospy.init_node("test_fault_respawn")
        cls.lock = threading.Lock()
        cls.frontier_stamps = []       # (wall arrival, header stamp s)
        cls.statuses = {}              # robot -> [(sim time, GoalStatusArray)]
        cls.clock = SimClock()
        rospy.Subscriber("coexplore/frontiers", FrontierArray, cls.on_frontiers, queue_size=5)
        cls.map_walls = []             # wall arrival of every /map
        rospy.Subscriber("/map", rospy.AnyMsg, cls.on_map, queue_size=5)
        for i in range(ROBOTS):
            rospy.Subscriber(f"robot_{i}/move_base/status", GoalStatusArray, cls.on_status,
                             f"robot_{i}", queue_size=20)
        cls.launch = LaunchRun(results_dir(f"respawn_{cls.victim}"), world="office",
                               robots=ROBOTS, strategy="coexplore", seed=0, lockstep="false",
                               realtime_factor=REALTIME_FACTOR, max_time=MAX_TIME)
        cls.pid_before = cls.pid_after = None
        cls.kill_sim = cls.kill_wall = cls.respawn_sim = cls.respawn_wall = None
        cls.reached = cls.clock.wait_until(KILL_AT, timeout=60)
        if cls.reached:
            cls.pid_before = wall_wait(lambda: node_pid(cls.victim), 10)
        if cls.pid_before:
            os.kill(cls.pid_before, signal.SIGKILL)
            cls.kill_wall, cls.kill_sim = time.monotonic(), cls.clock.now
            new_pid = wall_wait(lambda: (node_pid(cls.victim) or cls.pid_before)
                                != cls.pid_before and node_pid(cls.victim), 30)
            if new_pid:
                cls.pid_after = new_pid
                cls.respawn_wall, cls.respawn_sim = time.monotonic(), cls.clock.now
                print(f"{cls.victim} SIGKILLed at {cls.kill_sim:.1f} s sim, respawned after "
                      f"{cls.respawn_wall - cls.kill_wall:.2f} s wall "
                      f"({cls.respawn_sim - cls.kill_sim:.1f} s sim)", flush=True)
        cls.launch.wait(timeout=120)

    @classmethod
    def on_frontiers(cls, msg):
        with cls.lock:
            cls.frontier_stamps.append((time.monotonic(), msg.header.stamp.to_sec()))

    @classmethod
    def on_map(cls, _msg):
        with cls.lock:
            cls.map_walls.append(time.monotonic())

    @classmethod
    def on_status(cls, msg, robot):
        with cls.lock:
            cls.statuses.setdefault(robot, []).append((cls.clock.now, msg))

    def test_1_killed_and_respawned(self):
        self.assertTrue(self.reached, f"sim time never reached {KILL_AT} s:\n"
                        + self.launch.log_tail())
        self.assertIsNotNone(self.pid_before, f"/{self.victim} never answered getPid")
        self.assertIsNotNone(self.pid_after, f"/{self.victim} was not respawned:\n"
                             + self.launch.log_tail())
        log = self.launch.log
        self.assertIn(f"[{self.victim}-", log)
        self.assertIn("process has died", log)
        self.assertIn("exit code -9", log)

    def test_2_exploration_completes(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.log_tail())
        s = self.launch.summary()
        self.assertTrue(s["completed"], s)
        self.assertGreaterEqual(s["final_coverage"], 0.99)
        self.assertLess(s["t_complete"], MAX_TIME)
        self.assertFalse(s["lockstep"])
        # the kill was mid-run: frontiers were left, and the run finished after the respawn
        self.assertLess(s["t_99"], MAX_TIME)
        self.assertGreater(s["t_complete"], self.respawn_sim)
        rows = [r for r in self.launch.series() if float(r["t"]) <= self.kill_sim]
        self.assertLess(float(rows[-1]["coverage"]), 0.9, "the kill came too late to matter")
        leftovers = [p for p in self.launch.results_dir.iterdir() if p.name.startswith(".")]
        self.assertEqual(leftovers, [], "temporary files left behind")

    def test_3_robots_keep_exploring_after_the_respawn(self):
        rows = self.launch.series()
        before = [r for r in rows if float(r["t"]) <= self.respawn_sim][-1]
        last = rows[-1]
        for i in range(ROBOTS):
            key = f"distance_{i}"
            self.assertGreater(float(last[key]), float(before[key]) + 1.0,
                               f"robot_{i} did not move after the respawn")
        self.assertGreater(float(last["coverage"]), float(before["coverage"]))

    def check_frontiers_stop_and_come_back(self):
        with self.lock:
            arrivals = list(self.frontier_stamps)
        # after the SIGKILL and before the new node is up (>= respawn_delay, 1 s), nothing is
        # published; the new node registers with the master before it publishes
        grace = 0.3   # wall s for messages already on the wire, and for spotting the new pid
        self.assertGreater(self.respawn_wall - self.kill_wall, 1.0)
        silent = [a for a in arrivals
                  if self.kill_wall + grace < a[0] < self.respawn_wall - grace]
        self.assertEqual(silent, [], "coexplore/frontiers kept coming while frontier_node was dead")
        fresh = [stamp for wall, stamp in arrivals if wall > self.respawn_wall]
        self.assertGreater(len(fresh), 5, "no coexplore/frontiers from the respawned frontier_node")
        self.assertGreater(max(fresh), self.respawn_sim)

    def check_new_allocator_drives_every_robot(self):
        goals = self.launch.goals()
        after = {robot for t, robot, *_ in goals if t > self.respawn_sim}
        self.assertEqual(after, {f"robot_{i}" for i in range(ROBOTS)},
                         "the respawned allocator did not send every robot a goal")
        self.assertIn("allocator_node: strategy", self.launch.log.split("process has died")[-1],
                      "no start-up line of the respawned allocator")

    def check_dead_allocators_goals_do_not_stay_active(self):
        with self.lock:
            statuses = {robot: list(v) for robot, v in self.statuses.items()}
        for i in range(ROBOTS):
            robot = f"robot_{i}"
            new_goal_seen = False
            for t, msg in statuses.get(robot, []):
                active = [s for s in msg.status_list if s.status == GoalStatus.ACTIVE]
                self.assertLessEqual(len(active), 1, f"{robot}: several ACTIVE goals at {t:.1f} s")
                # a goal id's stamp is the sim time the client sent it at; a goal is PENDING
                # until sim_node's main thread takes it (between two steps)
                new_goal_seen |= any(s.goal_id.stamp.to_sec() > self.kill_sim and
                                     s.status != GoalStatus.PENDING for s in msg.status_list)
                if new_goal_seen:
                    old = [s for s in active if s.goal_id.stamp.to_sec() <= self.kill_sim]
                    self.assertEqual(old, [], f"{robot}: a goal of the dead allocator is still "
                                     f"ACTIVE at {t:.1f} s next to the new allocator's goals")
            self.assertTrue(new_goal_seen, f"{robot} never got a goal from the new allocator")

    def check_map_comes_back(self):
        with self.lock:
            arrivals = list(self.map_walls)
        fresh = [a for a in arrivals if a > self.respawn_wall]
        self.assertGreater(len(fresh), 5, "no /map from the respawned map_merge_node")

    def test_4_victim_specific(self):
        if self.victim == "frontier_node":
            self.check_frontiers_stop_and_come_back()
        elif self.victim == "map_merge_node":
            self.check_map_comes_back()
        else:
            self.check_new_allocator_drives_every_robot()
            self.check_dead_allocators_goals_do_not_stay_active()


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("-") and ":=" not in a]
    if not args or args[0] not in NODES:
        sys.exit(f"usage: test_fault_respawn.py {{{'|'.join(NODES)}}}")
    FaultRespawnTest.victim = args[0]
    rostest.rosrun("coexplore", f"fault_respawn_{args[0]}", FaultRespawnTest)
