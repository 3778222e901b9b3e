"""Who published a message: nodes act on some topics only when the expected node sent them.

Anyone can publish on ``coexplore/exploration_done`` or ``coexplore/assignment``; one spoofed
``true`` ended a run as ``completed`` at 59 % coverage and held a lockstep clock for good (issue 11).
rospy keeps the publisher's node name in each message's connection header (``callerid``), and ROS
names are unique in a graph (a second node of the same name shuts the first down), so comparing it
with the resolved name of the expected node tells its messages from anybody else's.
"""
from __future__ import annotations

import rospy

__all__ = ["sender_of", "resolve_node_name", "is_from", "accept_from"]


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


def accept_from(msg, node: str, me: str, topic: str, note: str = "") -> bool:
    """Whether ``msg`` (received on ``topic`` by the node ``me``) is ``node``'s; if not, warn
    (throttled per sender and topic) that it is ignored."""
    if is_from(msg, node):
        return True
    rospy.logwarn_throttle_identical(
        30.0, f"{me}: ignoring {topic} from {sender_of(msg) or 'an unknown node'} "
        f"({note or 'not ' + node})")
    return False
