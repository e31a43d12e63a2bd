#!/usr/bin/env python3
"""rostest of the drive modes over ROS (issue 26): a Python node publishes a velocity profile on
~drive/command and the indenter's displacement follows its integral within a step's travel; the
watchdog holds the body still when the commands stop; a refused command (too fast, NaN) changes
nothing; ridge_dem's replay of the node's command log gives the node's samples; the same ~step
sequence twice gives the same samples bit for bit; ~step's refusals say why."""
import csv
import math
import os
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch, Step
from ridge_test_support import wait_until

NS = "/ridge_drive/"
TIMEOUT_S = 0.3  # the launch file's drive.command_timeout_s


def read_commands(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(float(r["time_s"]), float(r["velocity_mps"])) for r in rows]


def commanded_travel(commands, t, timeout_s):
    """The integral of the commands up to run time t: each in force from its time to the next one's,
    or until the watchdog holds the body timeout_s after it."""
    x = 0.0
    for k, (t0, v) in enumerate(commands):
        t1 = commands[k + 1][0] if k + 1 < len(commands) else float("inf")
        end = min(t1, t0 + timeout_s, t)
        if end > t0:
            x += v * (end - t0)
    return x


class DriveNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_drive", anonymous=True)
        cls.forces, cls.statuses = [], []
        rospy.Subscriber(NS + "indenter/force", IndenterForce, cls.forces.append, queue_size=100000)
        rospy.Subscriber(NS + "status", SimStatus, cls.statuses.append, queue_size=100)
        cls.command = rospy.Publisher(NS + "drive/command", Float64, queue_size=100)
        for name in ("start_punch", "stop_punch", "reset", "step"):
            rospy.wait_for_service(NS + name, timeout=60)
        cls.start = rospy.ServiceProxy(NS + "start_punch", StartPunch)
        cls.stop = rospy.ServiceProxy(NS + "stop_punch", Trigger)
        cls.reset = rospy.ServiceProxy(NS + "reset", Trigger)
        cls.step = rospy.ServiceProxy(NS + "step", Step)
        cls.log = rospy.get_param(NS + "command_log")

    def wait_phase(self, phase, timeout=90.0):
        self.assertTrue(wait_until(lambda: self.statuses and self.statuses[-1].phase == phase, timeout),
                        "phase %s not reached (last: %s)" % (phase, self.statuses[-1].phase if self.statuses else None))

    def run_samples(self, run_id):
        return [m for m in self.forces if m.run_id == run_id]

    def test_1_a_velocity_profile_over_the_topic_is_followed_and_replayed_headless(self):
        self.wait_phase("ready")
        self.assertTrue(wait_until(lambda: self.command.get_num_connections() > 0, 10))
        started = self.start(0.0, 0.0)
        self.assertTrue(started.success, started.message)
        self.assertIn("drive command", started.message)
        # 0.5 s forward at 2 cm/s, 0.5 s at 4 cm/s (with a command too fast and a NaN among them,
        # both refused), 0.4 s back at 1 cm/s; then nothing: the watchdog holds the body.
        profile = [(0.5, 0.02), (0.5, 0.04), (0.4, -0.01)]
        rate = rospy.Rate(50)
        for duration, velocity in profile:
            end = time.time() + duration
            while time.time() < end:
                self.command.publish(Float64(velocity))
                if velocity == 0.04:
                    self.command.publish(Float64(5.0))
                    self.command.publish(Float64(velocity))
                rate.sleep()
        self.command.publish(Float64(float("nan")))  # refused: the watchdog is not fed by it
        time.sleep(1.5)  # five watchdog periods at real time
        self.stop()
        self.wait_phase("stopped", 10)
        samples = self.run_samples(started.run_id)
        self.assertGreater(len(samples), 40)
        commands = read_commands(self.log)
        self.assertGreater(len(commands), 20)
        for _, v in commands:
            self.assertIn(v, (0.02, 0.04, -0.01))  # the refused ones were never taken
        dt = self.statuses[-1].time_step_s
        self.assertGreater(dt, 0.0)
        t0 = samples[0].header.stamp.to_sec()  # the run's first sample, at its start
        self.assertEqual(samples[0].displacement_m, 0.0)
        for m in samples:
            t = m.header.stamp.to_sec() - t0
            expected = commanded_travel(commands, t, TIMEOUT_S)
            self.assertLess(abs(m.displacement_m - expected), 0.04 * dt + 1e-6,
                            "t = %.4f s: %.6g m, the commands' integral %.6g m" % (t, m.displacement_m, expected))
        self.assertGreater(max(m.displacement_m for m in samples), 0.02)
        # The watchdog: the last second is held still.
        tail = [m for m in samples if m.header.stamp.to_sec() - t0 > commands[-1][0] + TIMEOUT_S + 2 * dt]
        self.assertGreater(len(tail), 5)
        for m in tail:
            self.assertEqual(m.velocity_mps, 0.0)
            self.assertEqual(m.displacement_m, tail[0].displacement_m)

        # ridge_dem replays the log headless: the node's samples, row for row.
        out = tempfile.mkdtemp(prefix="ridge_replay_")
        config = rospy.get_param(NS + "config")
        replay = subprocess.run(["rosrun", "ice_ridge_dem", "ridge_dem", "punch", config, "--out", out,
                                 "--set", "drive.mode=command", "--set", "drive.command_file=" + self.log,
                                 "--set", "drive.command_timeout_s=%g" % TIMEOUT_S],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(replay.returncode, 0, replay.stderr)
        with open(os.path.join(out, "force.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertGreater(len(rows), 30)
        compared = min(len(rows) - 1, len(samples))  # the replay's last row is its end, not a sample
        self.assertGreater(compared, 30)
        for k in range(compared):
            row, m = rows[k], samples[k]
            self.assertEqual(row["displacement_m"], "%.9g" % m.displacement_m, "row %d" % k)
            self.assertEqual(row["force_n"], "%.9g" % m.force_n, "row %d" % k)
            self.assertEqual(row["velocity_mps"], "%.9g" % m.velocity_mps, "row %d" % k)
            self.assertEqual(int(row["bonds_broken"]), m.bonds_broken, "row %d" % k)
            self.assertAlmostEqual(float(row["time_s"]), m.header.stamp.to_sec() - t0, delta=1e-8)

    def lockstep(self):
        """A fixed ~step sequence from a ready keel; its samples and answers."""
        sequence = [dict(steps=400, with_command=True, command_velocity_mps=0.02),
                    dict(steps=400, with_command=True, command_velocity_mps=0.04),
                    dict(duration_s=0.05, with_command=True, command_velocity_mps=-0.01),
                    dict(steps=250),
                    dict(steps=300, with_command=True, command_velocity_mps=0.03)]
        answers = []
        for request in sequence:
            res = self.step(**request)
            self.assertTrue(res.success, res.message)
            answers.append((res.sim_time_s, res.force_n, res.displacement_m, res.step))
        self.assertTrue(wait_until(lambda: self.statuses[-1].phase == "paused", 10))
        run_id = self.statuses[-1].run_id
        self.assertTrue(wait_until(lambda: len(self.run_samples(run_id)) >= 5, 10))
        time.sleep(0.5)  # the last samples on their way
        samples = [(m.displacement_m, m.velocity_mps, m.force_n, m.peak_force_n, m.bonds_broken)
                   for m in self.run_samples(run_id)]
        return answers, samples, run_id

    def test_2_the_same_step_sequence_twice_gives_the_same_samples(self):
        self.wait_phase("stopped", 60)
        first_answers, first, first_run = self.lockstep()
        self.assertEqual(first_answers[0][3], 400)
        self.assertEqual(first_answers[1][3], 800)
        self.assertGreater(first_answers[-1][2], 0.0)  # it moved
        self.assertGreater(len(first), 3)
        res = self.reset()
        self.assertTrue(res.success, res.message)
        self.wait_phase("ready")
        second_answers, second, second_run = self.lockstep()
        self.assertGreater(second_run, first_run)
        self.assertEqual(second_answers, first_answers)  # bit for bit
        self.assertEqual(second, first)

    def test_3_step_refusals_say_why_and_change_nothing(self):
        self.wait_phase("paused", 60)
        before = self.statuses[-1].step
        for request, words in [(dict(), "give one of steps"),
                               (dict(steps=5, duration_s=0.1), "give one of steps"),
                               (dict(steps=2000000), "steps: 2000000 is outside the allowed range [1, 1000000]"),
                               (dict(duration_s=-1.0), "duration_s: -1 is outside the allowed range"),
                               (dict(duration_s=float("nan")), "duration_s: NaN is not allowed"),
                               (dict(steps=5, with_command=True, command_velocity_mps=3.0),
                                "command_velocity_mps: 3 is outside the allowed range [-1, 1]")]:
            res = self.step(**request)
            self.assertFalse(res.success, request)
            self.assertIn(words, res.message, request)
        time.sleep(1.5)
        self.assertEqual(self.statuses[-1].step, before)  # nothing stepped
        resumed = rospy.ServiceProxy(NS + "pause", __import__("std_srvs.srv", fromlist=["SetBool"]).SetBool)(False)
        self.assertTrue(resumed.success, resumed.message)
        running = self.step(steps=5)
        self.assertFalse(running.success)
        self.assertIn("the phase is running", running.message)
        self.stop()


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "ridge_sim_drive", DriveNodeTest)
