#!/usr/bin/python3
"""rostest fuzz: every message a node receives is validated (issue 11, item 1).

A free-running office run (2 robots, no respawns, so a death is seen) gets, on every topic one of
its nodes subscribes to (and on both sides of the robots' move_base actions), a stream of random
messages (every field drawn from a hostile palette: NaN, +-inf, +-1e308, 5e-324, integer bounds,
empty/huge/odd strings and frame names, arrays of random length) and hand-made near-valid
messages with one bad field (a goal at x = 1e308, a NaN quaternion, a 2**31 x 2**31 map with 4
cells, a map with a NaN origin, a map update far outside the map, a FrontierArray whose distances
do not match, ...). Then every
node must have its original pid, sim time must still advance and the pipeline must still produce
maps and frontiers, and a Ctrl-C still writes the summary.

Not fuzzed: ``/clock`` (the time source of every node by design) and the ``robot_i/kill``
services (their request is empty).
"""
import math
import os
import random
import signal
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatusArray
from geometry_msgs.msg import Twist
from map_msgs.msg import OccupancyGridUpdate
from move_base_msgs.msg import (MoveBaseActionFeedback, MoveBaseActionGoal,
                                MoveBaseActionResult)
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import Bool, String
from tf2_msgs.msg import TFMessage

from coexplore.msg import Assignment, FrontierArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402
from test_fault_respawn import node_pid, wall_wait  # noqa: E402

ROBOTS = 2
NODES = ("sim_node", "map_merge_node", "frontier_node", "allocator_node", "recorder_node")
RANDOM_PER_TOPIC = 25

FLOATS = [math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, 0.0, -0.0, 1.0, -1.0, 0.05,
          1e9, -1e9, 3.4e38]
INTS = {"int8": (-128, 127), "uint8": (0, 255), "int16": (-2**15, 2**15 - 1),
        "uint16": (0, 2**16 - 1), "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1),
        "int64": (-2**63, 2**63 - 1), "uint64": (0, 2**64 - 1), "char": (0, 255), "byte": (-128, 127)}
STRINGS = ["", "map", "/map", "robot_0", "robot_0/odom", "robot_1/base_link", "odom_x", " ",
           "ü" * 50, "x" * 5000, "robot_0/../map", "\t", "a/b/c/d"]


def random_value(rng, slot_type, depth=0):
    """A random value of a ROS field type, from the hostile palette."""
    if slot_type.endswith("]"):
        base, _, size = slot_type[:-1].partition("[")
        n = int(size) if size else rng.choice([0, 0, 1, 2, 3, 7, rng.randint(0, 60)])
        if base in ("uint8", "char") and not size:
            return bytes(rng.randrange(256) for _ in range(n))
        return [random_value(rng, base, depth + 1) for _ in range(n)]
    if slot_type in ("float32", "float64"):
        return rng.choice(FLOATS) if rng.random() < 0.7 else rng.gauss(0, 100)
    if slot_type in INTS:
        lo, hi = INTS[slot_type]
        return rng.choice([lo, hi, 0, 1, -1 if lo < 0 else 0, rng.randint(lo, hi)])
    if slot_type == "bool":
        return rng.random() < 0.5
    if slot_type == "string":
        return rng.choice(STRINGS)
    if slot_type in ("time", "duration"):
        cls = rospy.Time if slot_type == "time" else rospy.Duration
        secs = rng.choice([0, 1, 2**31 - 1, rng.randint(0, 10**6)])
        if slot_type == "duration":
            secs = rng.choice([secs, -secs])
        return cls(secs, rng.randint(0, 999999999))
    return random_message(rng, _message_class(slot_type), depth + 1)


def _message_class(type_name):
    import roslib.message
    if type_name == "Header":
        type_name = "std_msgs/Header"
    return roslib.message.get_message_class(type_name)


def random_message(rng, cls, depth=0):
    msg = cls()
    for name, slot_type in zip(msg.__slots__, msg._slot_types):
        setattr(msg, name, random_value(rng, slot_type, depth))
    return msg


def grid(width, height, data, resolution=0.05, x=0.0, y=0.0, frame="map", stamp=None):
    msg = OccupancyGrid()
    msg.header.frame_id = frame
    msg.header.stamp = stamp or rospy.Time(0)
    msg.info.width, msg.info.height, msg.info.resolution = width, height, resolution
    msg.info.origin.position.x, msg.info.origin.position.y = x, y
    msg.info.origin.orientation.w = 1.0
    msg.data = data
    return msg


def action_goal(x, y, frame="map", qw=1.0, qz=0.0, goal_id="fuzz"):
    msg = MoveBaseActionGoal()
    msg.goal_id.id = goal_id
    pose = msg.goal.target_pose
    pose.header.frame_id = frame
    pose.pose.position.x, pose.pose.position.y = x, y
    pose.pose.orientation.w, pose.pose.orientation.z = qw, qz
    return msg


def hostile_messages():
    """(topic, message) pairs with one bad field each, near-valid otherwise."""
    out = []
    nan, inf = math.nan, math.inf
    for i in range(ROBOTS):
        r = f"robot_{i}"
        for x, y in [(1e308, 0.0), (-1e308, 1e308), (nan, 1.0), (inf, 0.0), (1e9, 1e9),
                     (5e-324, 5e-324), (3.4e38, -3.4e38), (10.0, 1e15)]:
            out.append((f"{r}/move_base/goal", action_goal(x, y, goal_id=f"fuzz-{x}-{y}")))
        for q in [(nan, nan), (inf, 0.0), (0.0, 0.0), (1e308, 1e308), (-1e-300, 0.0)]:
            out.append((f"{r}/move_base/goal", action_goal(5.0, 5.0, qw=q[0], qz=q[1],
                                                           goal_id=f"fuzz-q{q}")))
        for frame in ["", "odom_x", "/" * 300, "robot_1/odom" if i == 0 else "robot_0/odom"]:
            out.append((f"{r}/move_base/goal", action_goal(5.0, 5.0, frame=frame,
                                                           goal_id=f"fuzz-f{frame[:5]}")))
        out.append((f"{r}/move_base/cancel", GoalID(id="")))          # cancel everything
        out.append((f"{r}/move_base/cancel", GoalID(id="no such goal")))
        for w, h, data in [(2**31, 2**31, [0] * 4), (0, 0, []), (10, 10, [0] * 99),
                           (3, 3, [127, -128, 101, -2, 0, 0, 0, 0, 0]), (2**32 - 1, 1, [])]:
            out.append((f"{r}/map", grid(w, h, data)))
        out.append((f"{r}/map", grid(460, 380, [0] * (460 * 380), resolution=nan)))
        out.append((f"{r}/map", grid(460, 380, [0] * (460 * 380), x=nan)))
        out.append((f"{r}/map", grid(460, 380, [0] * (460 * 380), resolution=1e308, x=1e308)))
        out.append((f"{r}/map", grid(460, 380, [0] * (460 * 380), frame="elsewhere")))
        t = Twist()
        t.linear.x, t.angular.z = nan, inf
        out.append((f"{r}/cmd_vel", t))
        t = Twist()
        t.linear.x, t.linear.y, t.angular.z = 1e308, -1e308, 1e308
        out.append((f"{r}/cmd_vel", t))
        odom = Odometry()
        odom.header.stamp = rospy.Time(2**31 - 1)
        odom.pose.pose.position.x = nan
        out.append((f"{r}/base_pose_ground_truth", odom))
        odom = Odometry()
        odom.pose.pose.position.x, odom.pose.pose.orientation.w = 1e308, nan
        out.append((f"{r}/base_pose_ground_truth", odom))
        res = MoveBaseActionResult()
        res.status.goal_id.id, res.status.status = "unknown", 255
        out.append((f"{r}/move_base/result", res))
        fb = MoveBaseActionFeedback()
        fb.feedback.base_position.pose.position.x = nan
        out.append((f"{r}/move_base/feedback", fb))
    for w, h, data in [(2**31, 2**31, [0] * 4), (5, 5, [0] * 24), (460, 380, [0] * 10)]:
        out.append(("/map", grid(w, h, data)))
    out.append(("/map", grid(460, 380, [-1] * (460 * 380), resolution=nan)))
    out.append(("/map", grid(460, 380, [-1] * (460 * 380), resolution=1e-300)))
    out.append(("/map", grid(460, 380, [-1] * (460 * 380), x=inf, y=-inf)))
    for x, y, w, h, n in [(2**31 - 1, 2**31 - 1, 2, 2, 4), (0, 0, 2**31, 2**31, 4),
                          (0, 0, 10, 10, 3), (4294967295, 0, 1, 1, 1)]:
        update = OccupancyGridUpdate(x=x, y=y, width=w, height=h, data=[100] * n)
        update.header.frame_id = "map"
        out.append(("/map_updates", update))
    fa = FrontierArray()
    fa.robot_names = ["robot_0", "robot_1"]
    fa.distances = [1.0]                              # wrong length
    out.append(("coexplore/frontiers", fa))
    fa = FrontierArray()
    fa.robot_names = ["robot_0", "robot_0"]           # duplicates
    out.append(("coexplore/frontiers", fa))
    a = Assignment()
    a.robot_names, a.frontier_indices = ["robot_0", "robot_1"], [5]   # lengths differ
    out.append(("coexplore/assignment", a))
    out.append(("coexplore/exploration_done", Bool(data=True)))
    out.append(("coexplore/run_failed", String(data="spoofed failure")))
    tf = TFMessage()
    tf.transforms = [random_message(random.Random(1), _message_class(
        "geometry_msgs/TransformStamped"))]
    tf.transforms[0].header.frame_id, tf.transforms[0].child_frame_id = "map", "fuzz_frame"
    tf.transforms[0].transform.translation.x = nan
    out.append(("/tf", tf))
    return out


def topics():
    """Every topic a node of sim.launch subscribes to (and the action topics), with its type."""
    out = [("/map", OccupancyGrid), ("/map_updates", OccupancyGridUpdate),
           ("coexplore/frontiers", FrontierArray),
           ("coexplore/assignment", Assignment), ("coexplore/exploration_done", Bool),
           ("coexplore/run_failed", String), ("/tf", TFMessage)]
    for i in range(ROBOTS):
        r = f"robot_{i}"
        out += [(f"{r}/map", OccupancyGrid), (f"{r}/cmd_vel", Twist),
                (f"{r}/base_pose_ground_truth", Odometry),
                (f"{r}/move_base/goal", MoveBaseActionGoal), (f"{r}/move_base/cancel", GoalID),
                (f"{r}/move_base/status", GoalStatusArray),
                (f"{r}/move_base/result", MoveBaseActionResult),
                (f"{r}/move_base/feedback", MoveBaseActionFeedback)]
    return out


class FuzzInputsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        master = rosgraph.Master("/test_fuzz_inputs")
        if master.hasParam("/use_sim_time"):
            master.deleteParam("/use_sim_time")
        rospy.init_node("test_fuzz_inputs")
        cls.clock = SimClock()
        cls.lock = threading.Lock()
        cls.frontier_walls = []
        rospy.Subscriber("coexplore/frontiers", rospy.AnyMsg, cls.on_frontiers, queue_size=5)
        cls.launch = LaunchRun(results_dir("fuzz"), world="office", robots=ROBOTS, seed=0,
                               lockstep="false", realtime_factor=2, max_time=1800,
                               respawn_map_merge="false", respawn_frontier="false",
                               respawn_allocator="false")
        cls.started = cls.clock.wait_until(8.0, timeout=90)
        cls.pids = {name: wall_wait(lambda n=name: node_pid(n), 20) for name in NODES}
        cls.publishers = {}
        cls.sent = 0
        if cls.started:
            cls.fuzz()
        cls.after_fuzz = (time.monotonic(), cls.clock.now)
        time.sleep(6.0)           # the graph keeps working after the fuzz
        cls.pids_after = {name: node_pid(name) for name in NODES}
        cls.alive = cls.launch.proc.poll() is None
        cls.end_sim = cls.clock.now
        os.killpg(cls.launch.proc.pid, signal.SIGINT)
        cls.launch.wait(timeout=40)

    @classmethod
    def on_frontiers(cls, _msg):
        with cls.lock:
            cls.frontier_walls.append(time.monotonic())

    @classmethod
    def publisher(cls, topic, msg_class):
        if topic not in cls.publishers:
            cls.publishers[topic] = rospy.Publisher(topic, msg_class, queue_size=100)
        return cls.publishers[topic]

    @classmethod
    def fuzz(cls):
        rng = random.Random(11)
        randoms = [(topic, random_message(rng, cls_)) for topic, cls_ in topics()
                   for _ in range(RANDOM_PER_TOPIC)]
        rng.shuffle(randoms)
        # the hand-made ones first: a random cancel (GoalID stamp 2**31 s) makes actionlib drop
        # every later goal before any node sees it
        plan = hostile_messages() + randoms
        for topic, msg in plan:       # create first, then let the subscribers connect
            cls.publisher(topic, type(msg))
        time.sleep(2.0)
        for topic, msg in plan:
            try:
                cls.publisher(topic, type(msg)).publish(msg)
                cls.sent += 1
            except (rospy.ROSSerializationException, struct_error(), ValueError, TypeError,
                    OverflowError):
                pass   # not even serialisable: nobody can receive it
            time.sleep(0.005)

    def test_1_every_node_survives(self):
        self.assertTrue(self.started, self.launch.log_tail())
        self.assertGreater(self.sent, 500)
        for name in NODES:
            self.assertIsNotNone(self.pids[name], f"/{name} never answered")
            self.assertEqual(self.pids_after[name], self.pids[name],
                             f"/{name} died during the fuzz:\n" + self.launch.log_tail(80))
        self.assertTrue(self.alive, self.launch.log_tail(80))
        self.assertNotIn("Traceback", self.launch.log)

    def test_2_the_run_goes_on(self):
        wall, sim = self.after_fuzz
        self.assertGreater(self.end_sim, sim + 4.0, "sim time stopped after the fuzz")
        with self.lock:
            fresh = [w for w in self.frontier_walls if w > wall + 1.0]
        self.assertGreater(len(fresh), 0, "no coexplore/frontiers after the fuzz")
        s = self.launch.summary()
        self.assertTrue(s["end_reason"].startswith("interrupted"), s)
        self.assertGreater(s["final_coverage"], 0.1)


def struct_error():
    import struct
    return struct.error


if __name__ == "__main__":
    rostest.rosrun("coexplore", "fuzz_inputs", FuzzInputsTest)
