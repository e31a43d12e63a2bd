#!/usr/bin/env python3
"""rostest: two ridge_sim_nodes in two namespaces run at once; each has its own tf frames
(~frame_prefix) and only one publishes /clock (~publish_clock false on the other)."""
import unittest

import rosgraph
import rospy
import rostest
from tf2_msgs.msg import TFMessage

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch
from ridge_test_support import wait_until


class SideBySideTest(unittest.TestCase):
    def test_two_simulations_side_by_side(self):
        rospy.init_node("test_ridge_side_by_side", anonymous=True)
        statuses = {"a": [], "b": []}
        forces = {"a": [], "b": []}
        frames = set()
        for ns in statuses:
            rospy.Subscriber("/%s/ridge_sim/status" % ns, SimStatus, statuses[ns].append, queue_size=100)
            rospy.Subscriber("/%s/ridge_sim/indenter/force" % ns, IndenterForce, forces[ns].append, queue_size=1000)
        rospy.Subscriber("/tf", TFMessage,
                         lambda m: frames.update((t.header.frame_id, t.child_frame_id) for t in m.transforms))
        for ns in statuses:
            rospy.wait_for_service("/%s/ridge_sim/start_punch" % ns, timeout=60)
        self.assertTrue(self.wait(lambda: all(s and s[-1].phase == "ready" for s in statuses.values()), 120))
        for ns in statuses:
            started = rospy.ServiceProxy("/%s/ridge_sim/start_punch" % ns, StartPunch)(0.002, 1.5)
            self.assertTrue(started.success, started.message)
        self.assertTrue(self.wait(lambda: all(len(f) >= 5 for f in forces.values()), 60))
        self.assertTrue(self.wait(lambda: {("a/world", "a/indenter"), ("b/world", "b/indenter")} <= frames, 30),
                        frames)
        self.assertEqual(forces["a"][-1].header.frame_id, "a/indenter")
        self.assertEqual(forces["b"][-1].header.frame_id, "b/indenter")
        publishers = dict(rosgraph.Master("/test_side_by_side").getSystemState()[0])
        self.assertEqual(publishers.get("/clock"), ["/a/ridge_sim"])
        for ns in statuses:  # both run: their own time, their own messages
            self.assertTrue(all(m.run_id == 1 for m in forces[ns]))
            stamps = [m.header.stamp.to_sec() for m in forces[ns]]
            self.assertEqual(stamps, sorted(stamps))

    @staticmethod
    def wait(condition, timeout):
        return wait_until(condition, timeout, 0.1)


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_side_by_side", SideBySideTest)
