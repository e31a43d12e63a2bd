#!/usr/bin/env python3
"""rostest of the node's checkpoints (issue 13, item 3; a structure run's too, issue 26):
~save_checkpoint saves the run; a node killed with SIGKILL and started again with the same ~checkpoint
goes on with the same run (run id, no packing) and publishes the same loads, bit for bit, as the killed
node did after the checkpoint; a truncated checkpoint stops the node at start with exit 2 and the
reason."""
import os
import shutil
import subprocess
import tempfile
import unittest

import rospkg
import rospy
import rostest
from std_srvs.srv import SetBool, Trigger

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch
import ridge_test_support

NAME = "ridge_ckpt"
NS = "/" + NAME + "/"
PKG = rospkg.RosPack().get_path("ice_ridge_dem")
TINY = os.path.join(PKG, "test", "data", "punch_tiny.yaml")
STRUCTURE = os.path.join(PKG, "config", "structure_quick.yaml")


def start_node(config, checkpoint, output=subprocess.DEVNULL):
    # rosrun execs the node, so that kill() is a SIGKILL of the node itself.
    return subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=" + NAME, "_config:=" + config,
                             "_checkpoint:=" + checkpoint], stdout=output, stderr=subprocess.STDOUT, text=True)


def wait_until(condition, timeout_s, what):
    if not ridge_test_support.wait_until(condition, timeout_s, 0.05):
        raise AssertionError("timed out after %.0f s waiting for %s" % (timeout_s, what))


class CheckpointTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="ridge_ckpt_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_checkpoint", anonymous=True)

    def test_a_killed_node_goes_on_from_its_checkpoint(self):
        self.check_kill_and_go_on(TINY, "indenter/force")

    def test_b_a_structure_run_too(self):
        self.check_kill_and_go_on(STRUCTURE, "structure/load")

    def check_kill_and_go_on(self, config, load_topic):
        checkpoint = os.path.join(self.tmp, "run.ckpt")
        forces, statuses = [], []
        force_sub = rospy.Subscriber(NS + load_topic, IndenterForce, forces.append, queue_size=10000)
        status_sub = rospy.Subscriber(NS + "status", SimStatus, statuses.append, queue_size=1000)
        self.addCleanup(force_sub.unregister)
        self.addCleanup(status_sub.unregister)
        save = rospy.ServiceProxy(NS + "save_checkpoint", Trigger)
        pause = rospy.ServiceProxy(NS + "pause", SetBool)

        first = start_node(config, checkpoint)
        try:
            rospy.wait_for_service(NS + "start_punch", timeout=60)
            wait_until(lambda: statuses and statuses[-1].phase == "ready", 90, "the keel")
            started = rospy.ServiceProxy(NS + "start_punch", StartPunch)(0.0, 0.0 if config == STRUCTURE else 1.0)
            self.assertTrue(started.success, started.message)
            wait_until(lambda: forces and forces[-1].displacement_m > 0.05, 120, "the punch to pass 5 cm")
            # Saved while paused, so that the resumed node waits until this test listens to it.
            self.assertTrue(pause(True).success)
            wait_until(lambda: statuses[-1].phase == "paused", 30, "the pause")
            saved = save()
            self.assertTrue(saved.success, saved.message)
            self.assertIn("saved run %d (paused) at step" % started.run_id, saved.message)
            self.assertTrue(os.path.exists(checkpoint))
            at_save = forces[-1].displacement_m
            self.assertTrue(pause(False).success)
            wait_until(lambda: forces[-1].displacement_m > at_save + 0.03, 120, "samples after the checkpoint")
        finally:
            first.kill()  # SIGKILL: no destructor, nothing saved at exit
            first.wait(timeout=30)
        before_kill = {m.displacement_m: (m.force_n, m.header.stamp) for m in forces if m.displacement_m > at_save}
        self.assertGreater(len(before_kill), 3)
        del forces[:]
        del statuses[:]

        second = start_node(config, checkpoint)
        try:
            wait_until(lambda: statuses and statuses[-1].phase == "paused", 90, "the resumed node, paused")
            wait_until(lambda: force_sub.get_num_connections() > 0, 30, "the force topic")
            self.assertTrue(pause(False).success)
            wait_until(lambda: forces and forces[-1].displacement_m > max(before_kill) + 0.01, 120,
                       "the resumed run to pass the killed one")
            self.assertEqual({m.run_id for m in forces}, {started.run_id})
            self.assertNotIn("packing", {s.phase for s in statuses})
            self.assertIn("resumed from " + checkpoint, [s.message for s in statuses])
            self.assertEqual(forces[0].displacement_m, min(before_kill), "the first sample after the checkpoint")
            after = {m.displacement_m: (m.force_n, m.header.stamp) for m in forces}
            common = sorted(set(after) & set(before_kill))
            self.assertEqual(common, sorted(before_kill), "the two nodes' samples are at the same displacements")
            for d in common:
                self.assertEqual(after[d], before_kill[d], "force and stamp (the clock) at d = %r m" % d)
        finally:
            second.kill()
            second.wait(timeout=30)

        with open(checkpoint, "rb") as f:
            whole = f.read()
        with open(checkpoint, "wb") as f:
            f.write(whole[: len(whole) // 2])
        third = start_node(config, checkpoint, subprocess.PIPE)
        try:
            out, _ = third.communicate(timeout=60)
        finally:
            if third.poll() is None:
                third.kill()
        self.assertEqual(third.returncode, 2, out)
        fatal = [line for line in out.splitlines() if "FATAL" in line]
        self.assertEqual(len(fatal), 1, out)
        self.assertIn("~checkpoint: %s: cannot go on from it: " % checkpoint, fatal[0])
        self.assertIn("truncated", fatal[0])


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_checkpoint", CheckpointTest)
