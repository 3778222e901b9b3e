"""Test-only: runs ``roslaunch coexplore sim.launch`` (headless) on the rostest master as a
subprocess, the way a user does, and reads what recorder_node wrote.

The test node itself stays on wall time (it is initialised before sim.launch sets
``/use_sim_time``); it follows sim time by subscribing to ``/clock`` (:class:`SimClock`).
"""
import csv
import json
import os
import signal
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import List, Tuple

import rospy
from move_base_msgs.msg import MoveBaseActionGoal
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

#: Keys every summary must have (docs/evaluation.md: The run summary).
SUMMARY_KEYS = ("world", "strategy", "n_robots", "seed", "t_90", "t_95", "t_99", "t_complete",
                "completed", "final_coverage", "distance_total", "distance_per_robot", "sim_time",
                "wall_time", "cycle_ms_p50", "cycle_ms_p95", "params")


class LaunchRun:
    """A running (then finished) sim.launch; ``log`` is its combined output."""

    def __init__(self, results_dir, **args):
        self.results_dir = Path(results_dir)
        self.log_path = self.results_dir.parent / (self.results_dir.name + ".launch.log")
        argv = ["roslaunch", "coexplore", "sim.launch", "headless:=true",
                f"results_dir:={self.results_dir}"]
        argv += [f"{k}:={v}" for k, v in args.items()]
        self._log = open(self.log_path, "w")
        self.started = time.monotonic()
        self.proc = subprocess.Popen(argv, stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self.returncode = None
        self.wall = None

    def wait(self, timeout):
        """Waits for the launch to end by itself; kills it (its process group) after
        ``timeout`` wall seconds. Returns the exit code (None when it had to be killed)."""
        try:
            self.returncode = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
            self.returncode = None
        self.wall = time.monotonic() - self.started
        self._log.close()
        return self.returncode

    @property
    def log(self):
        return self.log_path.read_text(errors="replace")

    def log_tail(self, lines=60):
        return "\n".join(self.log.splitlines()[-lines:])

    # ---- the recorder's files ---------------------------------------------------------------
    def summary(self):
        return json.loads((self.results_dir / "summary.json").read_text())

    def series(self):
        with (self.results_dir / "series.csv").open() as fh:
            return list(csv.DictReader(fh))

    def series_text(self):
        return (self.results_dir / "series.csv").read_text().splitlines()

    def goals(self):
        with (self.results_dir / "goals.csv").open() as fh:
            return [(float(r["t"]), r["robot"], float(r["x"]), float(r["y"]), float(r["yaw"]))
                    for r in csv.DictReader(fh)]


def results_dir(name):
    """A fresh directory for one run's results (under $ROS_HOME or /tmp)."""
    base = os.environ.get("ROS_HOME") or tempfile.gettempdir()
    os.makedirs(base, exist_ok=True)
    root = Path(tempfile.mkdtemp(prefix=f"coexplore_{name}_", dir=base))
    return root / "results"


def run_sim_launch(name, timeout, **args):
    """Runs sim.launch to its end (or ``timeout``) and returns the :class:`LaunchRun`."""
    run = LaunchRun(results_dir(name), **args)
    run.wait(timeout)
    return run


class SimClock:
    """The latest /clock, for a test node that runs on wall time."""

    def __init__(self):
        self.now = 0.0
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10)

    def _on_clock(self, msg):
        with self.lock:
            self.now = msg.clock.to_sec()

    def wait_until(self, t, timeout):
        """Waits (wall clock) until sim time reaches ``t``; False on timeout."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.now >= t:
                    return True
            time.sleep(0.005)
        return False


class GoalSendLog:
    """Every goal sent to ``robot_i/move_base`` as ``(sim t it was sent, sim t of the tick it was
    decided on, robot)``, in arrival order. goals.csv's ``t`` is the tick's (the target pose's
    stamp: the frontier data the goal was decided on, docs/ros_api.md); the allocator decides
    between that stamp and the sending, which actionlib stamps on the action goal's header."""

    def __init__(self, robots: List[str]) -> None:
        self._lock = threading.Lock()
        self._entries: List[Tuple[float, float, str]] = []
        self._subs = [rospy.Subscriber(f"{name}/move_base/goal", MoveBaseActionGoal,
                                       lambda msg, n=name: self._on_goal(n, msg), queue_size=100)
                      for name in robots]

    def _on_goal(self, name: str, msg: MoveBaseActionGoal) -> None:
        with self._lock:
            self._entries.append((msg.header.stamp.to_sec(),
                                  msg.goal.target_pose.header.stamp.to_sec(), name))

    def entries(self) -> List[Tuple[float, float, str]]:
        """What was heard so far (a copy)."""
        with self._lock:
            return list(self._entries)


class CommStatusLog:
    """Every ``coexplore/comm_status`` heard (comm_relay_node's JSON on std_msgs/String), as
    ``(sim t, set of robots in the base station's contact)`` in arrival order."""

    def __init__(self, topic="coexplore/comm_status"):
        self._lock = threading.Lock()
        self._entries = []
        self._sub = rospy.Subscriber(topic, String, self._on_status, queue_size=100)

    def _on_status(self, msg):
        data = json.loads(msg.data)
        with self._lock:
            self._entries.append((float(data["t"]), set(data["base_contact"])))

    def entries(self):
        """What was heard so far (a copy)."""
        with self._lock:
            return list(self._entries)

    def drain(self):
        """What was heard so far, forgetting it (one log across several launches in a row)."""
        with self._lock:
            entries, self._entries = self._entries, []
            return entries
