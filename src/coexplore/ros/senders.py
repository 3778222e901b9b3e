"""Who published a message: nodes act on some topics only when the expected node sent them.

Anyone can publish on ``coexplore/exploration_done`` or ``coexplore/assignment``; one spoofed
``true`` ended a run as ``completed`` at 59 % coverage and held a lockstep clock for good (issue 11).
rospy keeps the publisher's node name in each message's connection header (``callerid``), and ROS
names are unique in a graph (a second node of the same name shuts the first down), so comparing it
with the resolved name of the expected node tells its messages from anybody else's.
"""
from __future__ import annotations

import threading
import time
from typing import Dict, Optional

import rospy
from rosgraph_msgs.msg import Clock

__all__ = ["sender_of", "resolve_node_name", "is_from", "accept_from", "SenderClock",
           "warn_wall_throttled"]


def sender_of(msg) -> str:
    """The node name that published ``msg`` ('' when rospy did not record one)."""
    header = getattr(msg, "_connection_header", None) or {}
    return str(header.get("callerid", ""))


def resolve_node_name(name: str) -> str:
    """A node name as given in a parameter (relative names are in this node's namespace)."""
    return rospy.resolve_name(str(name).strip() or "?")


def is_from(msg, node: str) -> bool:
    """Whether ``msg`` was published by the node ``node`` (a resolved name)."""
    return sender_of(msg) == node


_last_warned: Dict[str, float] = {}
_warn_lock = threading.Lock()


def warn_wall_throttled(period: float, text: str) -> None:
    """``rospy.logwarn(text)`` at most once per ``period`` seconds of *wall* time per text.
    (rospy's throttles count ROS time, which a foreign ``/clock`` moves at will: under the fuzz
    every message was logged.)"""
    now = time.monotonic()
    with _warn_lock:
        last = _last_warned.get(text)
        if last is not None and now - last < period:
            return
        if len(_last_warned) > 10000:     # texts with varying parts: bounded memory
            _last_warned.clear()
        _last_warned[text] = now
    rospy.logwarn(text)


def accept_from(msg, node: str, me: str, topic: str, note: str = "") -> bool:
    """Whether ``msg`` (received on ``topic`` by the node ``me``) is ``node``'s; if not, warn
    (throttled per sender and topic, wall clock) that it is ignored."""
    if is_from(msg, node):
        return True
    warn_wall_throttled(30.0, f"{me}: ignoring {topic} from {sender_of(msg) or 'an unknown node'} "
                              f"({note or 'not ' + node})")
    return False


class SenderClock:
    """Sim time as one node publishes it on ``/clock``.

    rospy's own time follows every ``/clock`` message, whoever sent it: one spoofed stamp of
    2**32 s made ``rospy.get_time()`` pass any ``max_time`` (the recorder ended the run as
    ``max_time`` reached at 35 s) and every timeout of the allocator (it gave up: "no coverage
    gain for 300 s" at 24 s) (issue 11, found by the fuzz rostest). Decisions read this clock
    instead: the latest ``/clock`` of ``node`` (seconds; 0 before the first). ``node`` None: the
    first node heard on ``/clock`` (a graph has one clock: the simulator, or rosbag play)."""

    def __init__(self, node: Optional[str], me: str) -> None:
        self.node, self.me = node, me
        self._now = 0.0
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10)

    def _on_clock(self, msg: Clock) -> None:
        with self._lock:
            if self.node is None and sender_of(msg):
                self.node = sender_of(msg)
                rospy.loginfo(f"{self.me}: sim time from {self.node}'s /clock")
        if not accept_from(msg, self.node or "?", self.me, "/clock"):
            return
        with self._lock:
            self._now = msg.clock.to_sec()

    def now(self) -> float:
        """The latest sim time of ``node``."""
        with self._lock:
            return self._now
