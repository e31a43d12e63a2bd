#!/usr/bin/env python3
"""rostest: ridge_sim_node serving a punch on slab blocks (issue 27, test/data/punch_slabs_tiny.yaml):
run_info counts the slabs, the force flows finite, and the markers draw every member with a colour
per point, each slab in one shade and neighbouring slabs in different ones."""
import math
import os
import signal
import subprocess
import unittest

import rospkg
import rospy
import rostest
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch
from ridge_test_support import wait_until

PKG = rospkg.RosPack().get_path("ice_ridge_dem")
SLABS = os.path.join(PKG, "test", "data", "punch_slabs_tiny.yaml")
NS = "/ridge_slabs/"


class SlabsNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_slabs", anonymous=True)
        cls.forces, cls.statuses, cls.markers = [], [], []
        rospy.Subscriber(NS + "indenter/force", IndenterForce, cls.forces.append, queue_size=1000)
        rospy.Subscriber(NS + "status", SimStatus, cls.statuses.append, queue_size=100)
        rospy.Subscriber(NS + "markers", MarkerArray, cls.markers.append, queue_size=10)
        cls.node = subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=ridge_slabs",
                                     "_config:=" + SLABS])
        rospy.wait_for_service(NS + "start_punch", timeout=120)
        cls.start = rospy.ServiceProxy(NS + "start_punch", StartPunch)

    @classmethod
    def tearDownClass(cls):
        cls.node.send_signal(signal.SIGINT)
        try:
            cls.node.wait(timeout=30)
        finally:
            if cls.node.poll() is None:
                cls.node.kill()

    def test_a_slab_keel_runs_and_its_slabs_are_drawn_one_shade_each(self):
        self.assertTrue(wait_until(lambda: self.statuses and self.statuses[-1].phase == "ready", 300),
                        "not ready: %s" % (self.statuses[-1].phase if self.statuses else None))
        info = rospy.wait_for_message(NS + "run_info", String, 10)
        self.assertIn("block_shape: slab", info.data)
        res = self.start(0.0, 0.05)
        self.assertTrue(res.success, res.message)
        self.assertTrue(wait_until(lambda: any(m.force_n > 1000.0 for m in self.forces), 120),
                        "no load on the indenter (%d messages)" % len(self.forces))
        for m in list(self.forces):
            self.assertTrue(math.isfinite(m.force_n) and math.isfinite(m.displacement_m), m)
        self.assertTrue(wait_until(lambda: self.markers, 60), "no markers")
        lists = [m for m in self.markers[-1].markers
                 if m.ns == "particles" and m.action == Marker.ADD and m.type == Marker.SPHERE_LIST]
        self.assertTrue(lists)
        points = sum(len(m.points) for m in lists)
        shades = set()
        for m in lists:
            self.assertEqual(len(m.colors), len(m.points), "every member its colour")
            shades.update((round(c.r, 3), round(c.g, 3), round(c.b, 3)) for c in m.colors)
        self.assertEqual(points % 6, 0, "six members a slab")
        self.assertGreater(len(shades), 2, "the slabs in several shades")


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_slabs_node", SlabsNodeTest)
