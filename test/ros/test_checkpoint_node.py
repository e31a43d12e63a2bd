#!/usr/bin/env python3
"""rostest: ~save_checkpoint saves a running punch; a node killed with SIGKILL and started again with
the same ~checkpoint goes on with the same run (run id, no packing) and publishes the same forces,
bit for bit, as the killed node did after the checkpoint; a corrupt checkpoint stops the node (exit 2)."""
import os
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest
from std_srvs.srv import SetBool, Trigger

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch

NAME = "ridge_ckpt"
NS = "/" + NAME + "/"


def start_node(config, checkpoint):
    return subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=" + NAME, "_config:=" + config,
                             "_checkpoint:=" + checkpoint], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_until(condition, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError("timed out waiting for " + what)


class CheckpointTest(unittest.TestCase):
    def test_a_killed_node_goes_on_from_its_checkpoint(self):
        directory = tempfile.mkdtemp(prefix="ridge_ckpt_")
        checkpoint = os.path.join(directory, "checkpoint.bin")
        config = os.path.join(rospkg.RosPack().get_path("ice_ridge_dem"), "test", "data", "punch_tiny.yaml")
        rospy.init_node("test_ridge_checkpoint", anonymous=True)
        forces, statuses = [], []
        force_sub = rospy.Subscriber(NS + "indenter/force", IndenterForce, forces.append, queue_size=10000)
        rospy.Subscriber(NS + "status", SimStatus, statuses.append, queue_size=1000)

        first = start_node(config, checkpoint)
        try:
            rospy.wait_for_service(NS + "start_punch", timeout=60)
            wait_until(lambda: statuses and statuses[-1].phase == "ready", 90, "the keel")
            save = rospy.ServiceProxy(NS + "save_checkpoint", Trigger)
            pause = rospy.ServiceProxy(NS + "pause", SetBool)
            started = rospy.ServiceProxy(NS + "start_punch", StartPunch)(0.0, 1.0)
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
            first.kill()  # SIGKILL: rosrun execs the node
            first.wait(timeout=30)
        before_kill = {m.displacement_m: m.force_n for m in forces if m.displacement_m > at_save}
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
            self.assertEqual(forces[0].displacement_m, min(before_kill), "the first sample after the checkpoint")
            after = {m.displacement_m: m.force_n for m in forces}
            common = sorted(set(after) & set(before_kill))
            self.assertEqual(common, sorted(before_kill), "the two nodes' samples are at the same displacements")
            for d in common:
                self.assertEqual(after[d], before_kill[d], "force at d = %r m" % d)
        finally:
            second.kill()
            second.wait(timeout=30)

        with open(checkpoint, "rb") as f:
            whole = f.read()
        with open(checkpoint, "wb") as f:
            f.write(whole[: len(whole) // 2])
        third = start_node(config, checkpoint)
        self.assertEqual(third.wait(timeout=60), 2, "a truncated checkpoint stops the node with exit 2")


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_checkpoint", CheckpointTest)
