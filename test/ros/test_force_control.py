#!/usr/bin/env python3
"""rostest of launch/force_control.launch (issue 26): scripts/force_controller holds the quick
keel's indenter load at its set-point within 5 % once settled, paced at real time, through
~drive/command; the node's command log holds the commands the controller sent, each taken at a
step at or after the load sample it answers (the loop's latency, printed)."""
import csv
import statistics
import unittest

import rospy
import rostest

from ice_ridge_dem.msg import IndenterForce
from ridge_test_support import wait_until

SETPOINT_N = 30000.0
SETTLED_S, UNTIL_S = 8.0, 20.0  # the window checked, in run time


class ForceControlTest(unittest.TestCase):
    def test_the_load_holds_at_the_set_point(self):
        rospy.init_node("test_ridge_force_control", anonymous=True)
        samples = []
        rospy.Subscriber("/ridge_sim/indenter/force", IndenterForce, samples.append, queue_size=10000)
        self.assertTrue(wait_until(lambda: samples and samples[-1].header.stamp.to_sec() -
                                   samples[0].header.stamp.to_sec() > UNTIL_S, 180),
                        "the run did not reach %g s (%d samples)" % (UNTIL_S, len(samples)))
        t0 = samples[0].header.stamp.to_sec()
        window = [m for m in samples if SETTLED_S <= m.header.stamp.to_sec() - t0 <= UNTIL_S]
        self.assertGreater(len(window), 100)
        worst = max(abs(m.force_n - SETPOINT_N) for m in window) / SETPOINT_N
        print("load within %.3f %% of %g N from %g s to %g s (%d samples)" % (100 * worst, SETPOINT_N, SETTLED_S,
                                                                              UNTIL_S, len(window)))
        self.assertLess(worst, 0.05)
        self.assertEqual({m.phase for m in window}, {"running"})

        # The loop: every command the controller sent was taken by the node, none before its sample.
        with open(rospy.get_param("/force_controller/log")) as f:
            sent = list(csv.DictReader(f))
        with open(rospy.get_param("/ridge_sim/command_log")) as f:
            taken = list(csv.DictReader(f))
        offset = float(sent[0]["sample_stamp_s"])  # the run's first sample, at its start
        taken_at = {}
        for row in taken:
            taken_at.setdefault(row["velocity_mps"], float(row["time_s"]) + offset)
        latency = [taken_at[r["command_mps"]] - float(r["sample_stamp_s"]) for r in sent
                   if r["command_mps"] in taken_at]
        self.assertGreater(len(latency), 0.9 * len(sent))  # the last few may still be on their way
        self.assertGreaterEqual(min(latency), -1e-6)
        latency.sort()
        print("loop latency, load sample to the step that used the answer: median %.4f s, 90th percentile "
              "%.4f s, largest %.4f s" % (statistics.median(latency), latency[int(0.9 * len(latency))], latency[-1]))
        self.assertLess(statistics.median(latency), 0.05)  # within one sample interval


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "ridge_sim_force_control", ForceControlTest)
