"""Test-only helpers for the allocator rostests: synthetic FrontierArrays, robot tf, and
recorders of goals, cancels, assignments, markers and exploration_done."""
import math
import threading
import time

import rospy
import tf2_ros
from actionlib_msgs.msg import GoalID
from geometry_msgs.msg import Point, Pose, TransformStamped
from move_base_msgs.msg import MoveBaseActionGoal
from std_msgs.msg import Bool
from visualization_msgs.msg import MarkerArray

from coexplore.msg import Assignment, Frontier, FrontierArray


def frontier_array(stamp, robots, poses, frontiers, distances, frame="map"):
    """``frontiers``: [(goal_x, goal_y, size)], ``distances``: rows per robot (metres)."""
    msg = FrontierArray()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    for gx, gy, size in frontiers:
        f = Frontier()
        f.centroid = Point(x=gx, y=gy, z=0.0)
        f.goal = Point(x=gx, y=gy, z=0.0)
        f.size = size
        msg.frontiers.append(f)
    msg.robot_names = list(robots)
    for name in robots:
        pose = Pose()
        pose.position.x, pose.position.y = poses[name]
        pose.orientation.w = 1.0
        msg.robot_poses.append(pose)
    msg.distances = [float(d) for row in distances for d in row]
    return msg


class AllocatorHarness:
    """Publishes tf (10 Hz) and the current frontiers (``frontier_rate`` Hz, fresh stamps)."""

    def __init__(self, robots, poses, frontier_rate=4.0, publish_frontiers=True):
        self.robots = list(robots)
        self.poses = dict(poses)
        self.lock = threading.Lock()
        self.tf_enabled = {r: True for r in robots}
        self.scene = None  # (frontiers, distances)
        self.goals = {r: [] for r in robots}       # [(x, y, wall time)]
        self.cancels = {r: 0 for r in robots}
        self.assignments = []                      # [(wall time, Assignment)]
        self.markers = []
        self.done = []
        self.published_stamps = []
        #: what the allocator publishes: a message sent before its connection is up is lost
        self.subscribers = []
        for r in robots:
            self.subscribers.append(rospy.Subscriber(f"{r}/move_base/goal", MoveBaseActionGoal,
                                                     self._on_goal, r))
            self.subscribers.append(rospy.Subscriber(f"{r}/move_base/cancel", GoalID,
                                                     self._on_cancel, r))
        self.subscribers.append(rospy.Subscriber("coexplore/assignment", Assignment,
                                                 self._on_assignment))
        self.subscribers.append(rospy.Subscriber("coexplore/assignment_markers", MarkerArray,
                                                 self._on_markers))
        self.subscribers.append(rospy.Subscriber("coexplore/exploration_done", Bool,
                                                 self._on_done))
        self.frontier_pub = rospy.Publisher("coexplore/frontiers", FrontierArray, queue_size=10)
        self.tf = tf2_ros.TransformBroadcaster()
        self._stop = threading.Event()
        threading.Thread(target=self._tf_loop, daemon=True).start()
        if publish_frontiers:
            threading.Thread(target=self._frontier_loop, args=(frontier_rate,),
                             daemon=True).start()

    # ---- recorders -------------------------------------------------------------------------
    def _on_goal(self, msg, robot):
        p = msg.goal.target_pose.pose.position
        with self.lock:
            self.goals[robot].append((p.x, p.y, time.time()))

    def _on_cancel(self, _msg, robot):
        with self.lock:
            self.cancels[robot] += 1

    def _on_assignment(self, msg):
        with self.lock:
            self.assignments.append((time.time(), msg))

    def _on_markers(self, msg):
        with self.lock:
            self.markers.append(msg)

    def _on_done(self, msg):
        with self.lock:
            self.done.append(msg.data)

    # ---- publishers ------------------------------------------------------------------------
    def _tf_loop(self):
        while not self._stop.is_set() and not rospy.is_shutdown():
            now = rospy.Time.now()
            transforms = []
            with self.lock:
                for r in self.robots:
                    if not self.tf_enabled[r]:
                        continue
                    t = TransformStamped()
                    t.header.stamp = now
                    t.header.frame_id = "map"
                    t.child_frame_id = f"{r}/base_link"
                    t.transform.translation.x, t.transform.translation.y = self.poses[r]
                    t.transform.rotation.w = 1.0
                    transforms.append(t)
            if transforms:
                self.tf.sendTransform(transforms)
            time.sleep(0.1)

    def _frontier_loop(self, rate):
        while not self._stop.is_set() and not rospy.is_shutdown():
            with self.lock:
                scene = self.scene
            if scene is not None:
                self.publish_scene(*scene)
            time.sleep(1.0 / rate)

    def publish_scene(self, frontiers, distances, stamp=None):
        stamp = stamp or rospy.Time.now()
        msg = frontier_array(stamp, self.robots, self.poses, frontiers, distances)
        with self.lock:
            self.published_stamps.append(stamp)
        self.frontier_pub.publish(msg)
        return msg

    def set_scene(self, frontiers, distances):
        with self.lock:
            self.scene = (frontiers, distances)

    def set_tf(self, robot, enabled):
        with self.lock:
            self.tf_enabled[robot] = enabled

    # ---- queries ---------------------------------------------------------------------------
    def wait_connected(self, timeout=20.0, publisher="/allocator_node") -> bool:
        """Until every recorder above is connected to the allocator (a goal the allocator sends
        once, before the connection is up, would never be seen: a race under load). Both ends
        must agree: this side counts a connection once the handshake is read, while the
        publisher adds it to the connections it sends on only when its server thread gets the
        GIL, up to a second later under load (a goal sent in between was lost in CI)."""
        topics = {sub.resolved_name for sub in self.subscribers}
        return self.wait_for(lambda: all(sub.get_num_connections() > 0
                                         for sub in self.subscribers) and
                             topics <= self._topics_sent_to_us(publisher), timeout)

    @staticmethod
    def _topics_sent_to_us(publisher):
        """The topics on which ``publisher`` has an outbound connection to this node (its
        XML-RPC getBusInfo), or nothing while it cannot be asked."""
        import xmlrpc.client
        import rosgraph
        import rosnode
        me = rospy.get_name()
        try:
            uri = rosnode.get_api_uri(rosgraph.Master(me), publisher, skip_cache=True)
            if not uri:
                return set()
            _code, _msg, bus = xmlrpc.client.ServerProxy(uri).getBusInfo(me)
        except (OSError, rosnode.ROSNodeIOException, rosgraph.MasterException,
                xmlrpc.client.Error):
            return set()
        # each entry: [connection id, the other end's caller id, direction, transport, topic, ...]
        return {entry[4] for entry in bus or () if entry[1] == me and entry[2] == "o"}

    def wait_for(self, predicate, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return True
            time.sleep(0.05)
        with self.lock:
            return bool(predicate())

    def got_goal(self, robot, x, y, since=0.0, tol=0.05):
        return any(math.hypot(gx - x, gy - y) <= tol and t >= since
                   for gx, gy, t in self.goals[robot])

    def assignments_since(self, since):
        return [a for t, a in self.assignments if t >= since]

    def stop(self):
        self._stop.set()
