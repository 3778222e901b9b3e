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

rviz_node runs too, as sim.launch runs it with a display (``~relay_goals``; without rviz), so its
``robot_i/move_base_simple/goal`` relay is fuzzed as well.

Also (issue 11, round three): every service of every node is called in hostile patterns (the
allocator's start/pause/stop Trigger services in bursts from three threads at once, every node's
``~get_loggers`` / ``~set_logger_level`` with bad logger names and levels, ``robot_1/kill`` twice);
map_merge_node is SIGKILLed in the middle of the message fuzz (respawned by roslaunch; every other
node keeps running); and ``/clock`` gets hostile sim time from a second publisher: time going
backwards (to 0 and step by step), stamps at the end of time (2**32 - 1 s, non-canonical
nanoseconds), far in the future, and bursts of random times. Afterwards the allocator must still
plan (assignments after the fuzz), and the run must not have ended (the summary is the Ctrl-C's).
"""
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
import unittest

import genpy
import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatusArray
from geometry_msgs.msg import PoseStamped, Twist
from map_msgs.msg import OccupancyGridUpdate
from move_base_msgs.msg import (MoveBaseActionFeedback, MoveBaseActionGoal,
                                MoveBaseActionResult)
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage

from coexplore.msg import Assignment, FrontierArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_launch_harness import LaunchRun, SimClock, results_dir  # noqa: E402
from test_fault_respawn import node_pid, wall_wait  # noqa: E402

ROBOTS = 2
NODES = ("sim_node", "map_merge_node", "frontier_node", "allocator_node", "recorder_node",
         "rviz_node")
KILLED = "map_merge_node"          # SIGKILLed mid-fuzz (respawned by roslaunch)
RANDOM_PER_TOPIC = 25
ALLOCATOR_SERVICES = ("coexplore/start_exploration", "coexplore/pause_exploration",
                      "coexplore/stop_exploration")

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
        for x, qz, qw in [(1e308, 0.0, 1.0), (nan, 0.0, 1.0), (5.0, nan, nan), (5.0, 1e308, 1e308)]:
            goal = PoseStamped()
            goal.header.frame_id = "map"
            goal.pose.position.x, goal.pose.position.y = x, 5.0
            goal.pose.orientation.z, goal.pose.orientation.w = qz, qw
            out.append((f"{r}/move_base_simple/goal", goal))    # rviz_node's 2D Nav Goal relay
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


def hostile_clocks(rng, now):
    """``/clock`` values from a second publisher: backwards, the end of time, bursts."""
    def at(secs, nsecs=0):
        t = rospy.Time()
        t.secs, t.nsecs = secs, nsecs        # bypass canonicalisation: nsecs may be >= 1e9
        return Clock(clock=t)
    out = [at(0), at(1), at(int(now) - 5)]                               # backwards
    out += [at(max(0, int(now) - k)) for k in range(20)]                # step by step back
    out += [at(2**32 - 1, 999999999), at(2**32 - 1, 2**32 - 1), at(0, 2**32 - 1),
            at(2**31), at(int(now) + 10**6), at(int(now) + 3600), at(0)]   # end of time, future
    out += [at(rng.randrange(2**32), rng.randrange(2**32)) for _ in range(300)]   # a burst
    out += [at(int(now) + rng.randint(-50, 50)) for _ in range(300)]
    out += [at(0)]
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
                (f"{r}/move_base_simple/goal", PoseStamped),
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
        cls.clock = SimNodeClock()
        cls.lock = threading.Lock()
        cls.frontier_walls = []
        cls.assignment_walls = []
        cls.map_walls = []
        rospy.Subscriber("coexplore/assignment", rospy.AnyMsg, cls.on_assignment, queue_size=5)
        rospy.Subscriber("/map", rospy.AnyMsg, cls.on_map, queue_size=5)
        cls.poses_seen = []       # (wall, stamp ns, robot_0's pose in the FrontierArray)
        cls.truth = {}            # stamp ns -> robot_0's ground truth (x, y)
        rospy.Subscriber("coexplore/frontiers", FrontierArray, cls.on_frontiers, queue_size=5)
        rospy.Subscriber("robot_0/base_pose_ground_truth", Odometry, cls.on_truth,
                         queue_size=100)
        cls.launch = LaunchRun(results_dir("fuzz"), world="office", robots=ROBOTS, seed=0,
                               lockstep="false", realtime_factor=2, max_time=1800,
                               respawn_map_merge="true", respawn_frontier="false",
                               respawn_allocator="false")
        # rviz_node as sim.launch runs it with a display (2D Nav Goals relayed), without rviz
        cls.rviz = subprocess.Popen(
            ["rosrun", "coexplore", "rviz_node", "__name:=rviz_node", f"_robots:={ROBOTS}",
             "_world:=office", "_relay_goals:=true", "_start_rviz:=false"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        cls.started = cls.clock.wait_until(8.0, timeout=90)
        cls.pids = {name: wall_wait(lambda n=name: node_pid(n), 20) for name in NODES}
        cls.publishers = {}
        cls.sent = 0
        cls.calls = {"answered": 0, "failed": []}
        cls.clocks_sent = 0
        cls.killed_pid = None
        if cls.started:
            cls.fuzz()
            cls.fuzz_services()
            cls.fuzz_clock()
            cls.restart_exploration()
        cls.after_fuzz = (time.monotonic(), cls.clock.now)
        time.sleep(8.0)           # the graph keeps working after the fuzz
        cls.pids_after = {name: node_pid(name) for name in NODES}
        cls.alive = cls.launch.proc.poll() is None
        cls.end_sim = cls.clock.now
        os.killpg(cls.launch.proc.pid, signal.SIGINT)
        cls.launch.wait(timeout=40)
        cls.rviz.send_signal(signal.SIGINT)
        try:
            cls.rviz_log = cls.rviz.communicate(timeout=20)[0]
        except subprocess.TimeoutExpired:
            cls.rviz.kill()
            cls.rviz_log = cls.rviz.communicate()[0]

    @classmethod
    def on_frontiers(cls, msg):
        if msg._connection_header.get("callerid") != "/frontier_node":
            return
        with cls.lock:
            cls.frontier_walls.append(time.monotonic())
            if msg.robot_poses:
                p = msg.robot_poses[0].position
                cls.poses_seen.append((time.monotonic(), msg.header.stamp.to_nsec(), (p.x, p.y)))

    @classmethod
    def on_truth(cls, msg):
        if msg._connection_header.get("callerid") == "/sim_node":
            p = msg.pose.pose.position
            with cls.lock:
                cls.truth[msg.header.stamp.to_nsec()] = (p.x, p.y)

    @classmethod
    def on_assignment(cls, msg):
        if msg._connection_header.get("callerid") == "/allocator_node":
            with cls.lock:
                cls.assignment_walls.append(time.monotonic())

    @classmethod
    def on_map(cls, msg):
        if msg._connection_header.get("callerid") == "/map_merge_node":
            with cls.lock:
                cls.map_walls.append(time.monotonic())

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
        for i, (topic, msg) in enumerate(plan):
            if i == len(plan) // 2:     # a node dies mid-fuzz: the rest keep running
                cls.killed_pid = node_pid(KILLED)
                if cls.killed_pid:
                    os.kill(cls.killed_pid, signal.SIGKILL)
            try:
                cls.publisher(topic, type(msg)).publish(msg)
                cls.sent += 1
            except (rospy.ROSSerializationException, struct_error(), ValueError, TypeError,
                    OverflowError):
                pass   # not even serialisable: nobody can receive it
            time.sleep(0.005)

    @classmethod
    def call(cls, name, srv_class, *args):
        try:
            rospy.ServiceProxy(name, srv_class)(*args)
            with cls.lock:
                cls.calls["answered"] += 1
        except rospy.ServiceException as exc:
            answered = "responded with an error" in str(exc)   # an error answer: fine
            with cls.lock:
                cls.calls["answered"] += int(answered)
                if not answered:
                    cls.calls["failed"].append(f"{name}: {exc}")
        except Exception as exc:  # noqa: BLE001 - recorded, checked by the test
            with cls.lock:
                cls.calls["failed"].append(f"{name}: {type(exc).__name__}: {exc}")

    @classmethod
    def fuzz_services(cls):
        """Every node's services, in hostile patterns (all requests of Trigger are empty: the
        patterns are the input)."""
        from roscpp.srv import GetLoggers, SetLoggerLevel
        for name in ALLOCATOR_SERVICES:
            rospy.wait_for_service(name, timeout=10)
        rng = random.Random(12)

        def burst(seed):
            r = random.Random(seed)
            for _ in range(25):
                cls.call(r.choice(ALLOCATOR_SERVICES), Trigger)
        threads = [threading.Thread(target=burst, args=(k,)) for k in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=60)
        for name in [n for n in NODES if n != KILLED]:
            if name != "frontier_node":
                # roscpp nodes: not get_loggers (any roscpp node, rosout too, dies of a
                # set_logger_level after a get_loggers with Debian's rosconsole 1.14.3 and
                # log4cxx 1.0: upstream, docs/robustness.md "Left")
                cls.call(f"/{name}/get_loggers", GetLoggers)
            for logger, level in [("", "info"), ("rosout", "nonsense"), ("x" * 5000, "warn"),
                                  ("rospy", ""), ("ros", "INFO\x00"), ("ü" * 40, "error"),
                                  (rng.choice(STRINGS), rng.choice(STRINGS))]:
                cls.call(f"/{name}/set_logger_level", SetLoggerLevel, logger, level)
        for _ in range(2):                    # a robot of the team dies, twice
            cls.call("robot_1/kill", Trigger)

    @classmethod
    def fuzz_clock(cls):
        """Hostile sim time from a second ``/clock`` publisher."""
        pub = cls.publisher("/clock", Clock)
        time.sleep(1.0)
        for msg in hostile_clocks(random.Random(13), cls.clock.now):
            try:
                pub.publish(msg)
                cls.clocks_sent += 1
            except (rospy.ROSSerializationException, struct_error(), genpy.SerializationError):
                pass   # negative seconds: not serialisable
            time.sleep(0.002)
        pub.unregister()

    @classmethod
    def restart_exploration(cls):
        """The services left the allocator paused or stopped: start it again."""
        rospy.ServiceProxy("coexplore/start_exploration", Trigger)()

    def test_1_every_node_survives(self):
        self.assertTrue(self.started, self.launch.log_tail())
        self.assertGreater(self.sent, 500)
        for name in NODES:
            self.assertIsNotNone(self.pids[name], f"/{name} never answered")
            if name == KILLED:
                continue
            self.assertEqual(self.pids_after[name], self.pids[name],
                             f"/{name} died during the fuzz:\n" + self.launch.log_tail(80))
        self.assertEqual(self.killed_pid, self.pids[KILLED])
        self.assertIsNotNone(self.pids_after[KILLED], f"/{KILLED} was not respawned")
        self.assertNotEqual(self.pids_after[KILLED], self.killed_pid)
        self.assertTrue(self.alive, self.launch.log_tail(80))
        self.assertNotIn("Traceback", self.launch.log)
        self.assertNotIn("Traceback", self.rviz_log)
        self.assertGreaterEqual(self.rviz_log.count("2D Nav Goal for"), 8)   # the relay was fuzzed

    def test_2_the_run_goes_on(self):
        wall, sim = self.after_fuzz
        self.assertGreater(self.end_sim, sim + 4.0, "sim time stopped after the fuzz")
        with self.lock:
            fresh = [w for w in self.frontier_walls if w > wall + 1.0]
            plans = [w for w in self.assignment_walls if w > wall + 1.0]
            maps = [w for w in self.map_walls if w > wall + 1.0]
        self.assertGreater(len(fresh), 0, "no coexplore/frontiers after the fuzz")
        self.assertGreater(len(maps), 0, "no /map after the fuzz (map_merge_node respawned?)")
        self.assertGreater(len(plans), 0, "allocator_node plans no more after the fuzz:\n"
                           + self.launch.log_tail(60))
        s = self.launch.summary()
        self.assertTrue(s["end_reason"].startswith("interrupted"), s)
        self.assertGreater(s["final_coverage"], 0.1)

    def test_2b_frontier_node_still_follows_tf(self):
        """After the /clock fuzz frontier_node's robot poses are the robots' (tf2_ros's
        listener threw on a jump back of more than 2**31 s, for every later message)."""
        wall, _ = self.after_fuzz
        with self.lock:
            seen = [(stamp, xy) for w, stamp, xy in self.poses_seen if w > wall + 2.0]
            truth = dict(self.truth)
        self.assertGreater(len(seen), 0)
        stamps = sorted(truth)
        errors = []
        for stamp, (x, y) in seen:
            near = min(stamps, key=lambda t: abs(t - stamp))
            tx, ty = truth[near]
            errors.append(math.hypot(x - tx, y - ty) if math.isfinite(x) else math.inf)
        self.assertLess(errors[-1], 0.5, f"robot_0 in coexplore/frontiers vs ground truth: "
                                         f"{errors}")

    def test_3_every_service_call_was_answered(self):
        self.assertEqual(self.calls["failed"], [])
        self.assertEqual(self.calls["answered"], 3 * 25 + 4 * 8 + 7 + 2)
        self.assertGreater(self.clocks_sent, 500)


class SimNodeClock(SimClock):
    """The latest ``/clock`` of sim_node only (the fuzz publishes hostile ones)."""

    def _on_clock(self, msg):
        if msg._connection_header.get("callerid") == "/sim_node":
            super()._on_clock(msg)


def struct_error():
    import struct
    return struct.error


if __name__ == "__main__":
    rostest.rosrun("coexplore", "fuzz_inputs", FuzzInputsTest)
