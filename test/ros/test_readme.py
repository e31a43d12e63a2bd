#!/usr/bin/env python3
"""rostest: the README's node tour works when typed. The test starts the node
with each of the README's start lines in turn, as printed (on rostest's master instead of the
`roscore &` line; rviz off, there is no display), and types every line of the tour two seconds
apart, as a person would: the run is paced to real time, so that the pause, the stop and the
action come while it runs. Under the rosrun line /use_sim_time starts unset (the node sets it);
under the roslaunch line the bag block follows. The action's Python client and the rostopic
action block of docs/node.md run too."""
import glob
import os
import re
import signal
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

from ice_ridge_dem.msg import IndenterForce, PunchActionResult, SimStatus
from ridge_test_support import wait_until

PKG = rospkg.RosPack().get_path("ice_ridge_dem")
PAUSE_S = 2.0  # between two typed lines
# The tour is in the README; the action's client and its rostopic form in the node's reference.
DOCS = [open(os.path.join(PKG, name)).read() for name in ("README.md", "docs/node.md")]


def block_after(marker, language="bash"):
    """The lines of the first code block of `language` after `marker` in the README (or, when
    the README has no such marker, in docs/node.md)."""
    text = next(doc for doc in DOCS if marker in doc)
    text = text[text.index(marker):]
    fence = "```%s\n" % language
    text = text[text.index(fence) + len(fence):]
    return [line for line in text[:text.index("```")].splitlines() if line.strip()]


def typed(line):
    """A README line as the shell runs it from the checkout (scripts/ is the package's)."""
    return re.sub(r"^scripts/", PKG + "/scripts/", line)


class ReadmeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_readme", anonymous=True)
        cls.statuses, cls.forces, cls.results = [], [], []
        rospy.Subscriber("/ridge_sim/status", SimStatus, cls.statuses.append, queue_size=100)
        rospy.Subscriber("/ridge_sim/indenter/force", IndenterForce, cls.forces.append, queue_size=1000)
        rospy.Subscriber("/ridge_sim/punch/result", PunchActionResult, cls.results.append, queue_size=10)
        cls.started_at = time.time()
        cls.cwd = tempfile.mkdtemp(prefix="ridge_readme_")

    @classmethod
    def tearDownClass(cls):
        for path in glob.glob("/tmp/ridge_sim_*_run*.bag"):
            if os.path.getmtime(path) >= cls.started_at - 1:
                os.remove(path)

    def start_node(self, line):
        """Starts a README start line (it ends with &) in a process group of its own; waits for ready."""
        self.assertTrue(line.endswith("&"), line)
        del self.statuses[:]
        # Its output to a file, as to a terminal: a pipe nobody reads would fill and stall it.
        self.node_log = open(os.path.join(self.cwd, "node_%d.log" % len(glob.glob(self.cwd + "/node_*.log"))), "w+")
        node = subprocess.Popen(["bash", "-c", "exec " + line[:-1].strip()], cwd=self.cwd, start_new_session=True,
                                stdout=self.node_log, stderr=subprocess.STDOUT)
        ready = wait_until(lambda: self.statuses and self.statuses[-1].phase == SimStatus.PHASE_READY, 180)
        if not ready:
            self.fail("%s: not ready in 180 s\n%s" % (line, self.stop_node(node, check=False)))
        return node

    def stop_node(self, node, check=True):
        os.killpg(node.pid, signal.SIGINT)  # Ctrl-C in the terminal that started it
        node.wait(timeout=60)
        self.node_log.seek(0)
        out = self.node_log.read()
        self.node_log.close()
        if check:
            self.assertEqual(node.returncode, 0, out)
            self.assertNotIn("[ERROR]", out)
        return out

    def type_lines(self, lines, preamble=""):
        """Types each line PAUSE_S after the last one ended; returns {line: output}."""
        outputs = {}
        for line in lines:
            command = typed(line)
            if re.match(r"^\w+=", line):
                preamble += command + "\n"
                continue
            words = line.split("#")[0].split()
            if words[:3] == ["rosrun", "ice_ridge_dem", "force_plot"] and "--png" not in words:
                continue  # the live plot needs a display and a person to close it
            time.sleep(PAUSE_S)
            endless = words[:2] == ["rostopic", "hz"]
            try:
                # unbuffered: rostopic hz is stopped by the timeout, and a block-buffered pipe would
                # lose what it printed
                done = subprocess.run(["bash", "-c", preamble + command], cwd=self.cwd, capture_output=True,
                                      text=True, timeout=8 if endless else 120,
                                      env=dict(os.environ, PYTHONUNBUFFERED="1"))
                out, err, code = done.stdout, done.stderr, done.returncode
            except subprocess.TimeoutExpired as e:
                out, err, code = (e.stdout or b"").decode(), (e.stderr or b"").decode(), None
            outputs[line] = out
            if endless:
                self.assertIn("average rate", out, line + "\n" + err)
                continue
            self.assertEqual(code, 0, "%s\n%s%s" % (line, out, err))
            self.assertNotIn("success: False", out, line + "\n" + out)
            self.assertNotIn("ERROR", err, line + "\n" + err)
            self.check_answer(line, out)
        return outputs

    def type_session(self, lines):
        """Types the lines into one shell, as into one terminal (a job started with & and its
        wait), PAUSE_S apart; returns what it printed."""
        shell = subprocess.Popen(["bash"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 cwd=self.cwd, text=True)
        for line in lines:
            time.sleep(PAUSE_S)
            shell.stdin.write(typed(line) + "\n")
            shell.stdin.flush()
        out, _ = shell.communicate(timeout=120)
        self.assertEqual(shell.returncode, 0, out)
        return out

    def check_answer(self, line, out):
        if "start_punch" in line:
            # paced: never faster than real time (a loaded machine may be slower)
            self.assertTrue(wait_until(lambda: len([s for s in self.statuses if s.phase == "running"]) >= 3, 30))
            running = [s for s in self.statuses if s.phase == "running"]
            self.assertEqual(running[-1].target_real_time_factor, 1.0)
            self.assertLess(running[-1].real_time_factor, 1.1)
        if line.startswith("rostopic echo -n 1 /ridge_sim/status"):
            expected = "paused" if "paused" in line else "ready"
            self.assertIn('phase: "%s"' % expected, out, line)
        if "pause \"data: true\"" in line:
            self.assertIn("success: True", out)
        if "stop_punch" in line:
            self.assertIn("stopped", out)
        if "punch_goal" in line:
            self.assertIn("SUCCEEDED: run 2 done", out)
            self.assertIn("d = ", out)  # its feedback

    def wait_ready(self):
        self.assertTrue(wait_until(lambda: self.statuses and self.statuses[-1].phase == SimStatus.PHASE_READY, 180))

    def test_1_the_tour_under_rosrun(self):
        if rospy.has_param("/use_sim_time"):
            rospy.delete_param("/use_sim_time")
        start = [line for line in block_after("Start a master and the node") if not line.startswith("roscore")]
        self.assertEqual(len(start), 1, start)
        node = self.start_node(start[0])
        try:
            # The node took the simulated clock for everyone started after it (the tf_monitor
            # saw its stamps 1.8e9 s old, action results carried wall time).
            self.assertIs(rospy.get_param("/use_sim_time"), True)
            lines = block_after("Then, each line as a person types it:")
            self.assertGreaterEqual(len(lines), 14, lines)
            self.type_lines(lines)
            self.wait_ready()  # the tour ends with a reset
            # The action's own client of the README, typed as a script, and the rostopic block.
            script = os.path.join(self.cwd, "my_punch_client.py")
            with open(script, "w") as f:
                f.write("\n".join(block_after("Its core, as a script of your own:", "python")) + "\n")
            # Twice, back to back: with a fixed node name and a goal sent before the first /clock,
            # the second goal's id was the first's, and the server ignored it (the script hung).
            for attempt in range(2):
                time.sleep(PAUSE_S)
                done = subprocess.run(["/usr/bin/python3", script], capture_output=True, text=True, timeout=120)
                self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
                self.assertRegex(done.stdout, r"(?m)^3 run_id: \d+", attempt)  # SUCCEEDED, then the result
            out = self.type_session(block_after("With rostopic alone, listen before the goal is sent"))
            self.assertIn('phase: "done"', out)  # the echo started first caught the result
            # The last result and the last force sample carry the same (simulated) clock.
            self.assertTrue(wait_until(lambda: len(self.results) >= 3, 10), len(self.results))
            gap = abs(self.results[-1].header.stamp.to_sec() - self.forces[-1].header.stamp.to_sec())
            self.assertLess(gap, 5.0, "an action result %.1f s from the force samples" % gap)
        finally:
            self.stop_node(node)

    def test_2_the_tour_under_roslaunch(self):
        start = block_after("or, with roslaunch, rviz and one bag per run:")
        self.assertEqual(len(start), 1, start)
        line = start[0].replace("rviz:=true", "rviz:=false")  # no display here
        node = self.start_node(line)
        try:
            self.type_lines(block_after("Then, each line as a person types it:"))
            self.type_lines(block_after("With `record:=true` (the roslaunch line), each run is a bag:"))
            self.assertTrue(os.path.isfile(os.path.join(self.cwd, "run1.png")))
        finally:
            self.stop_node(node)


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_readme", ReadmeTest)
