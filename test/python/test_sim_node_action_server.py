"""sim_node's hardening of actionlib's ActionServer (harden_action_server): a publish that fails
(under a hostile /clock, messages stamped past 2**32 s do not serialise) is logged, not raised
inside actionlib's own callbacks; the status timer is replaced by one that survives time jumps."""
import rospy

from coexplore.ros import sim_node


class StandInServer:
    """The attributes of actionlib.ActionServer that harden_action_server touches."""

    ns = "robot_0/move_base"
    status_timer = None

    def __init__(self):
        self.calls = []

    def _fail(self, name):
        self.calls.append(name)
        raise rospy.exceptions.ROSSerializationException(
            "'I' format requires 0 <= number <= 4294967295")

    def publish_result(self, status, result):
        self._fail("result")

    def publish_feedback(self, status, feedback):
        self._fail("feedback")

    def publish_status(self):
        self._fail("status")


def test_failed_publishes_are_logged_not_raised(monkeypatch):
    warnings = []
    monkeypatch.setattr("coexplore.ros.senders.warn_wall_throttled",
                        lambda period, text: warnings.append(text))
    server = StandInServer()
    sim_node.harden_action_server(server)
    server.publish_result(None, None)       # raised ROSSerializationException before
    server.publish_feedback(None, None)
    server.publish_status()
    assert server.calls == ["result", "feedback", "status"]
    assert len(warnings) == 3
    assert all("robot_0/move_base/publish_" in w and "ROSSerializationException" in w
               for w in warnings)

