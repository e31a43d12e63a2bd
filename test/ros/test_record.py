#!/usr/bin/env python3
"""rostest: record:=true writes one bag per run, named uniquely across node starts; SIGINT shuts
the node down cleanly, bag intact; a bag holds what rviz needs (/tf, /tf_static, /clock, the
section markers, the latched topics latched) and rosbag play sends it (issue 29)."""
import glob
import os
import signal
import subprocess
import tempfile
import time
import unittest

import rosbag
import rospkg
import rospy
import rostest

from ice_ridge_dem.msg import SimStatus
from ice_ridge_dem.srv import StartPunch

NS = "/ridge_rec/"


class RecordTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_record", anonymous=True)

    def test_a_bag_per_run_and_clean_sigint(self):
        bag_dir = tempfile.mkdtemp(prefix="ridge_bags_")
        config = os.path.join(rospkg.RosPack().get_path("ice_ridge_dem"), "test", "data", "punch_tiny.yaml")
        node = subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=ridge_rec",
                                 "_config:=" + config, "_record:=true", "_bag_dir:=" + bag_dir])
        try:
            statuses = []
            rospy.Subscriber(NS + "status", SimStatus, statuses.append, queue_size=100)
            rospy.wait_for_service(NS + "start_punch", timeout=60)
            start = rospy.ServiceProxy(NS + "start_punch", StartPunch)
            deadline = time.time() + 90
            while time.time() < deadline and not (statuses and statuses[-1].phase == "ready"):
                time.sleep(0.1)
            first = start(0.0, 0.02)
            self.assertTrue(first.success, first.message)
            while time.time() < deadline and not (statuses and statuses[-1].phase == "done"):
                time.sleep(0.1)
            self.assertEqual(statuses[-1].phase, "done")
            second = start(0.0, 1.5)  # a second, long run, interrupted by SIGINT while it runs
            self.assertTrue(second.success, second.message)
            time.sleep(3.0)
        finally:
            node.send_signal(signal.SIGINT)
            code = node.wait(timeout=30)
        self.assertEqual(code, 0, "ridge_sim_node did not exit cleanly on SIGINT")
        bags = sorted(glob.glob(os.path.join(bag_dir, "ridge_sim_*_run*.bag")))
        self.assertEqual(len(bags), 2, bags)
        for path in bags:
            with rosbag.Bag(path) as bag:  # opens only if the bag was closed properly
                topics = bag.get_type_and_topic_info().topics
                for topic in ("indenter/force", "bonds/state", "status", "run_info"):
                    self.assertIn(NS + topic, topics, path)
                forces = [m for _, m, _ in bag.read_messages(topics=[NS + "indenter/force"])]
                self.assertGreater(len(forces), 0)
                self.assertEqual(len({m.run_id for m in forces}), 1)  # one run per bag
                info = next(m for _, m, _ in bag.read_messages(topics=[NS + "run_info"]))
                self.assertIn("seed:", info.data)

        # A second node start into the same directory: its run 1 gets a bag of its own (issue 14).
        node = subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=ridge_rec",
                                 "_config:=" + config, "_record:=true", "_bag_dir:=" + bag_dir])
        try:
            rospy.wait_for_service(NS + "start_punch", timeout=60)
            deadline = time.time() + 90
            del statuses[:]
            while time.time() < deadline and not (statuses and statuses[-1].phase == "ready"):
                time.sleep(0.1)
            again = start(0.0, 0.02)
            self.assertTrue(again.success, again.message)
            self.assertEqual(again.run_id, 1)
            while time.time() < deadline and not (statuses and statuses[-1].phase == "done"):
                time.sleep(0.1)
        finally:
            node.send_signal(signal.SIGINT)
            self.assertEqual(node.wait(timeout=30), 0)
        firsts = sorted(glob.glob(os.path.join(bag_dir, "ridge_sim_*_run1.bag")))
        self.assertEqual(len(firsts), 2, os.listdir(bag_dir))
        for path in firsts:
            with rosbag.Bag(path) as bag:
                self.assertGreater(bag.get_message_count(NS + "indenter/force"), 0, path)

    def test_b_a_bag_plays_back_what_rviz_shows(self):
        from rosgraph_msgs.msg import Clock
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray
        bag_dir = tempfile.mkdtemp(prefix="ridge_bags_")
        config = os.path.join(rospkg.RosPack().get_path("ice_ridge_dem"), "test", "data", "punch_tiny.yaml")
        node = subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=ridge_rec",
                                 "_config:=" + config, "_record:=true", "_bag_dir:=" + bag_dir,
                                 "_real_time_factor:=1.0"])
        try:
            statuses = []
            sub = rospy.Subscriber(NS + "status", SimStatus, statuses.append, queue_size=100)
            rospy.wait_for_service(NS + "start_punch", timeout=60)
            deadline = time.time() + 90
            while time.time() < deadline and not (statuses and statuses[-1].phase == "ready"):
                time.sleep(0.1)
            run = rospy.ServiceProxy(NS + "start_punch", StartPunch)(0.0, 0.03)  # 1 s at real time
            self.assertTrue(run.success, run.message)
            while time.time() < deadline and not (statuses and statuses[-1].phase == "done"):
                time.sleep(0.1)
            sub.unregister()
        finally:
            node.send_signal(signal.SIGINT)
            self.assertEqual(node.wait(timeout=30), 0)
        bags = glob.glob(os.path.join(bag_dir, "ridge_sim_*_run1.bag"))
        self.assertEqual(len(bags), 1, os.listdir(bag_dir))
        latched = {}
        with rosbag.Bag(bags[0]) as bag:
            topics = bag.get_type_and_topic_info().topics
            for topic in ("/tf", "/tf_static", "/clock", NS + "section/markers", NS + "run_info"):
                self.assertIn(topic, topics)
            for topic, _, _, header in bag.read_messages(return_connection_header=True):
                latched[topic] = header.get("latching", b"0") in (b"1", "1")
        self.assertTrue(latched["/tf_static"] and latched[NS + "run_info"] and latched[NS + "section/markers"])
        self.assertFalse(latched["/tf"] or latched["/clock"] or latched[NS + "indenter/force"])
        # rosbag play, as a user replays a run into rviz: the frames, the clock and the section.
        frames, clocks, sections = [], [], []
        subs = [rospy.Subscriber("/tf", TFMessage, lambda m: frames.extend(t.child_frame_id for t in m.transforms)),
                rospy.Subscriber("/tf_static", TFMessage,
                                 lambda m: frames.extend(t.child_frame_id for t in m.transforms)),
                rospy.Subscriber("/clock", Clock, clocks.append),
                rospy.Subscriber(NS + "section/markers", MarkerArray, sections.append)]
        time.sleep(1.0)
        play = subprocess.run(["rosbag", "play", "--quiet", bags[0]], capture_output=True, text=True, timeout=120)
        self.assertEqual(play.returncode, 0, play.stderr)
        time.sleep(1.0)
        for s in subs:
            s.unregister()
        self.assertIn("indenter", frames)
        self.assertIn("section", frames)
        self.assertGreater(len(clocks), 10)
        self.assertGreater(len(sections), 0)
        self.assertIn("section_bonds", {m.ns for m in sections[-1].markers})


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_record", RecordTest)
