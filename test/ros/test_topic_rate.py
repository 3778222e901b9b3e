#!/usr/bin/python3
"""rostest: a topic's publishing rate in sim time, from the messages' own stamps (``header.stamp``,
or ``clock`` for rosgraph_msgs/Clock), the rate the simulator produces them at.

rostest's hztest times each message by when its callback ran, in the test node's ROS time: on a
loaded machine a late /clock or a burst of deliveries moves the first and last receipt by a few
tenths of a second, and 50 messages in 5 s of sim time measured 10.8 Hz (a CI beside real-time
runs). The stamps say when sim_node made the data, whatever the delivery.

Private parameters (hztest's names): ``~topic``; ``~hz``; ``~hzerror`` (the allowed deviation,
Hz); ``~test_duration`` (s of stamps to cover); ``~wait_time`` (wall s for the whole measure).
"""
import threading
import time
import unittest

import rospy
import rostest
import rostopic


def stamp_of(msg) -> float:
    """The message's sim time (s): its header's stamp, or a Clock's clock."""
    if hasattr(msg, "header"):
        return msg.header.stamp.to_sec()
    return msg.clock.to_sec()


class TopicRateTest(unittest.TestCase):
    def test_rate_in_sim_time(self):
        rospy.init_node("topic_rate")
        topic = rospy.resolve_name(rospy.get_param("~topic"))
        hz = float(rospy.get_param("~hz"))
        hzerror = float(rospy.get_param("~hzerror"))
        duration = float(rospy.get_param("~test_duration"))
        deadline = time.monotonic() + float(rospy.get_param("~wait_time", 30.0))
        msg_class = None
        while msg_class is None and time.monotonic() < deadline:
            msg_class, _, _ = rostopic.get_topic_class(topic)
            if msg_class is None:
                time.sleep(0.2)
        self.assertIsNotNone(msg_class, f"{topic} was never advertised")
        lock = threading.Lock()
        stamps = []

        def on_message(msg):
            with lock:
                stamps.append(stamp_of(msg))

        sub = rospy.Subscriber(topic, msg_class, on_message, queue_size=200)
        while time.monotonic() < deadline:
            with lock:
                if len(stamps) >= 3 and stamps[-1] - stamps[1] >= duration:
                    break
            time.sleep(0.05)
        sub.unregister()
        with lock:
            # the first may be a latched one from before (sim_node's /clock 0 at start, then the
            # tick of 0): the rate is that of the stream that follows it
            got = list(stamps[1:])
        self.assertGreaterEqual(len(got), 2, f"{len(got)} message(s) on {topic}")
        span = got[-1] - got[0]
        self.assertGreaterEqual(span, duration, f"{topic}: only {span:.2f} s of stamps in time")
        self.assertTrue(all(b > a for a, b in zip(got, got[1:])),
                        f"{topic}: stamps not increasing: {got[:20]}")
        rate = (len(got) - 1) / span
        self.assertLessEqual(abs(rate - hz), hzerror,
                             f"{topic}: {rate:.3f} Hz of sim time ({len(got)} messages over "
                             f"{span:.2f} s), expected {hz:g} +- {hzerror:g}")


if __name__ == "__main__":
    rostest.rosrun("coexplore", "topic_rate", TopicRateTest)
