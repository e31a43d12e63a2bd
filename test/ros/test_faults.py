#!/usr/bin/env python3
"""rostest of ridge_sim_node under faults (issue 13): bad parameters and configs end with one clear
line and exit 2 (never SIGABRT); status and /clock flow while packing; SIGINT (and SIGTERM) stop the
engine within a second in every phase and the node exits; a bag survives SIGKILL up to its last
second or so."""
import glob
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rosbag
import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from ice_ridge_dem.msg import IndenterForce, SimStatus
from ice_ridge_dem.srv import StartPunch
import ridge_test_support

PKG = rospkg.RosPack().get_path("ice_ridge_dem")
TINY = os.path.join(PKG, "test", "data", "punch_tiny.yaml")
PAPER = os.path.join(PKG, "config", "punch_paper.yaml")
# After SIGINT the engine stops within a step or a 20 ms slice: no /clock is published later than
# ENGINE_STOP_S after it. The whole exit also waits for roscpp to unregister the node's topics and
# services from the master, one XML-RPC call each, which the node does not control: 0.2-0.4 s
# here, 0.2-1.0 s with two busy loops beside a niced node, 2.03 s once in a loaded fresh chroot.
ENGINE_STOP_S = 1.0
SIGINT_EXIT_S = 5.0


def start_node(name, *params):
    return subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=" + name] + list(params),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def wait_until(condition, timeout):
    return ridge_test_support.wait_until(condition, timeout, 0.05)


class FaultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_faults", anonymous=True)
        cls.tmp = tempfile.mkdtemp(prefix="ridge_faults_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def interrupt(self, node, signum=signal.SIGINT):
        """Sends the signal; returns the exit code, the time to exit and the time of the signal."""
        sent = time.time()
        node.send_signal(signum)
        try:
            code = node.wait(timeout=30)
        finally:
            if node.poll() is None:
                node.kill()
        return code, time.time() - sent, sent

    def assertEngineStopped(self, clock_arrivals, sent, what):
        late = [t - sent for t in clock_arrivals if t > sent + ENGINE_STOP_S]
        self.assertEqual(late, [], "%s: /clock went on %.2f s after the signal" % (what, max(late or [0])))

    def test_1_bad_configs_and_parameters_exit_2_with_one_line(self):
        with open(TINY) as f:
            tiny = f.read()
        list_value = self.write("list_value.yaml", tiny.replace("strength_pa: 1.3e5", "strength_pa: [1, 2]"))
        list_section = self.write("list_section.yaml", tiny.replace("\nbond:\n", "\nbond: [1]\nunused:\n"))
        fifo = os.path.join(self.tmp, "checkpoint.fifo")
        if not os.path.exists(fifo):
            os.mkfifo(fifo)  # opened, it would hang the node before it heeds SIGINT
        cases = [
            (["_config:=" + self.tmp], "is a directory"),
            (["_config:=" + list_value], "bond.strength_pa"),
            (["_config:=" + list_section], "bond: expected a mapping"),
            (["_config:=" + TINY, "_seed:=abc"], "~seed: expected an integer, found a string"),
            (["_config:=" + TINY, "_record:=maybe"], "~record: expected true or false, found a string"),
            (["_config:=" + TINY], "~bag_dir: expected a string, found a list", {"bag_dir": [1, 2]}),
            (["_config:=" + TINY], "~autostart: expected true or false, found a mapping", {"autostart": {"a": 1}}),
            (["_config:=" + TINY, "_marker_rate_hz:=-1"], "~marker_rate_hz: -1 is outside the allowed range"),
            (["_config:=" + TINY, "_real_time_factor:=nan"], "~real_time_factor"),
            (["_config:=" + TINY, "_frame_prefix:=a b"], "~frame_prefix"),
            (["_config:=" + TINY, "_section_plane:=xy"], '~section_plane: "xy" is not one of xz, yz'),
            (["_config:=" + TINY, "_section_width_m:=0"], "~section_width_m: 0 is outside the allowed range (0, 100]"),
            # issue 29, hostile retest: quoted as given ("100 is outside (0, 100]" before), a
            # leading '/' tf2 refuses, a denormal pace that never stepped, a directory and a FIFO
            # as the checkpoint (basic_filebuf::underflow, a hang)
            (["_config:=" + TINY, "_section_width_m:=100.0001"], "~section_width_m: 100.0001 is outside"),
            (["_config:=" + TINY, "_frame_prefix:=/abs/"], "~frame_prefix: \"/abs/\" may not start with '/'"),
            (["_config:=" + TINY, "_real_time_factor:=5e-324"], "~real_time_factor: 5e-324 is outside"),
            (["_config:=" + TINY, "_checkpoint:=" + self.tmp], "is a directory, not a file"),
            (["_config:=" + TINY, "_checkpoint:=" + fifo], "not a regular file"),
        ]
        for k, case in enumerate(cases):
            params, expected = case[:2]
            for key, value in (case[2] if len(case) > 2 else {}).items():  # a list or a map: set on the master
                rospy.set_param("/ridge_bad_%d/%s" % (k, key), value)
            node = start_node("ridge_bad_%d" % k, *params)
            try:
                out, _ = node.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                node.kill()  # it took the bad input and runs: never leave it behind
                out, _ = node.communicate()
            self.assertEqual(node.returncode, 2, "%s: exit %s, output %r" % (params, node.returncode, out))
            fatal = [line for line in out.splitlines() if "FATAL" in line]
            self.assertEqual(len(fatal), 1, out)
            self.assertIn(expected, fatal[0], params)

    def test_2_status_and_clock_while_packing_then_sigint_within_a_second(self):
        statuses, clocks, clock_arrivals = [], [], []

        def on_clock(message):
            clocks.append(message.clock.to_sec())
            clock_arrivals.append(time.time())

        rospy.Subscriber("/ridge_pack/status", SimStatus, statuses.append, queue_size=100)
        clock_sub = rospy.Subscriber("/clock", Clock, on_clock, queue_size=1000)
        checkpoint = os.path.join(self.tmp, "packing.ckpt")
        # 4300 blocks: packing takes many seconds
        node = start_node("ridge_pack", "_config:=" + PAPER, "_checkpoint:=" + checkpoint)
        try:
            self.assertTrue(wait_until(lambda: len([s for s in statuses if s.phase == "packing"]) >= 3, 90),
                            "fewer than 3 status messages while packing: %s" % [s.phase for s in statuses])
            saved = rospy.ServiceProxy("/ridge_pack/save_checkpoint", Trigger)()
            self.assertFalse(saved.success)
            self.assertEqual(saved.message, "refused: the keel is being packed; there is no run to save yet")
            self.assertFalse(os.path.exists(checkpoint))
            packing = [s for s in statuses if s.phase == "packing"]
            self.assertEqual([s.phase for s in statuses[:len(packing)]], ["packing"] * len(packing))
            self.assertGreater(packing[-1].sim_time_s, packing[0].sim_time_s)  # the packing's time runs
            self.assertGreater(len(clocks), 10)
            self.assertEqual(clocks, sorted(clocks))
            self.assertEqual(statuses[-1].phase, "packing")
        finally:
            code, elapsed, sent = self.interrupt(node)
            clock_sub.unregister()
        self.assertEqual(code, 0, node.stdout.read())
        self.assertEngineStopped(clock_arrivals, sent, "SIGINT while packing")
        self.assertLess(elapsed, SIGINT_EXIT_S, "SIGINT while packing took %.2f s" % elapsed)

    def test_3_sigint_while_running_and_while_paused_and_sigterm(self):
        for k, (pause, signum) in enumerate(((False, signal.SIGINT), (True, signal.SIGINT), (False, signal.SIGTERM))):
            statuses, clock_arrivals = [], []
            name = "ridge_run_%d" % k
            sub = rospy.Subscriber("/%s/status" % name, SimStatus, statuses.append, queue_size=100)
            clock_sub = rospy.Subscriber("/clock", Clock, lambda m: clock_arrivals.append(time.time()), queue_size=1000)
            node = start_node(name, "_config:=" + TINY)
            try:
                rospy.wait_for_service("/%s/start_punch" % name, timeout=60)
                self.assertTrue(wait_until(lambda: statuses and statuses[-1].phase == "ready", 90))
                started = rospy.ServiceProxy("/%s/start_punch" % name, StartPunch)(0.002, 1.5)
                self.assertTrue(started.success, started.message)
                if pause:
                    from std_srvs.srv import SetBool
                    self.assertTrue(rospy.ServiceProxy("/%s/pause" % name, SetBool)(True).success)
                phase = "paused" if pause else "running"
                self.assertTrue(wait_until(lambda: statuses and statuses[-1].phase == phase, 30))
            finally:
                code, elapsed, sent = self.interrupt(node, signum)
                sub.unregister()
                clock_sub.unregister()
            what = "%s while %s" % (signal.Signals(signum).name, phase)
            self.assertEqual(code, 0, what)
            if not pause:
                self.assertTrue(any(t < sent for t in clock_arrivals), "no /clock while running")
            self.assertEngineStopped(clock_arrivals, sent, what)
            self.assertLess(elapsed, SIGINT_EXIT_S, "%s took %.2f s" % (what, elapsed))

    def test_4_a_bag_survives_sigkill(self):
        bag_dir = os.path.join(self.tmp, "bags")
        os.makedirs(bag_dir)
        received = []  # (wall time of receipt, message)
        rospy.Subscriber("/ridge_kill/indenter/force", IndenterForce, lambda m: received.append((time.time(), m)),
                         queue_size=10000)
        statuses = []
        rospy.Subscriber("/ridge_kill/status", SimStatus, statuses.append, queue_size=100)
        # Few messages, as at paper scale (there, about 40 a second of wall time): a force sample every
        # 0.5 s of simulated time. (rosbag's default chunk of 768 kB then stays open for minutes.)
        with open(TINY) as f:
            config = self.write("sparse.yaml", f.read().replace("output_interval_s: 0.02", "output_interval_s: 0.5"))
        node = start_node("ridge_kill", "_config:=" + config, "_record:=true", "_bag_dir:=" + bag_dir)
        try:
            rospy.wait_for_service("/ridge_kill/start_punch", timeout=60)
            self.assertTrue(wait_until(lambda: statuses and statuses[-1].phase == "ready", 90))
            started = rospy.ServiceProxy("/ridge_kill/start_punch", StartPunch)(0.002, 1.5)
            self.assertTrue(started.success, started.message)
            # Eight seconds of wall time with messages flowing (the run lasts far longer).
            self.assertTrue(wait_until(lambda: received and received[-1][0] - received[0][0] > 8.0, 90))
        finally:
            killed = time.time()
            node.kill()  # SIGKILL: no destructor, no bag index
            node.wait(timeout=30)
        margin_s = 3.0  # what the bag may lose: a status interval (1 s) and scheduling on a loaded machine
        expected = [m for t, m in received if t < killed - margin_s]
        self.assertGreater(len(expected), 10)
        bags = glob.glob(os.path.join(bag_dir, "ridge_sim_*run1*.bag"))
        self.assertEqual(len(bags), 1, os.listdir(bag_dir))
        reindex = subprocess.run(["rosbag", "reindex", bags[0]], capture_output=True, text=True, timeout=120)
        self.assertEqual(reindex.returncode, 0, reindex.stderr)
        with rosbag.Bag(bags[0]) as bag:
            in_bag = [m for _, m, _ in bag.read_messages(topics=["/ridge_kill/indenter/force"])]
            statuses_in_bag = list(bag.read_messages(topics=["/ridge_kill/status"]))
        stamps = {m.header.stamp.to_nsec() for m in in_bag}
        missing = [m for m in expected if m.header.stamp.to_nsec() not in stamps]
        self.assertEqual(len(missing), 0, "%d of the %d force messages sent more than %.0f s before the kill are not in "
                         "the reindexed bag (it holds %d)" % (len(missing), len(expected), margin_s, len(in_bag)))
        self.assertGreater(len(statuses_in_bag), 3)

    def test_5_packing_file_is_honoured_as_by_the_cli(self):
        """issue 13, item 6: the node reads packing.file as ridge_dem punch does; a missing or bad keel
        file ends it with exit 2 and the CLI's message (it used to pack anew without a word)."""
        with open(TINY) as f:
            tiny = f.read()
        self.assertIn('file: ""', tiny)
        # A keel of seed 2, so that the node (seed 1) can only show these blocks by reading the file.
        packed = os.path.join(self.tmp, "packed")
        made = subprocess.run(["rosrun", "ice_ridge_dem", "ridge_dem", "punch", TINY, "--out", packed,
                               "--set", "run.seed=2", "--set", "run.final_displacement_m=0.001"],
                              capture_output=True, text=True, timeout=300)
        self.assertEqual(made.returncode, 0, made.stderr)
        keel_csv = os.path.join(packed, "keel.csv")
        with open(keel_csv) as f:
            rows = f.read().splitlines()
        truncated = self.write("truncated_keel.csv", "\n".join(rows[:len(rows) // 4]) + "\n")
        for k, keel in enumerate([os.path.join(self.tmp, "no_such_keel.csv"), truncated]):
            config = self.write("bad_keel_%d.yaml" % k, tiny.replace('file: ""', 'file: "%s"' % keel))
            cli = subprocess.run(["rosrun", "ice_ridge_dem", "ridge_dem", "punch", config, "--out",
                                  os.path.join(self.tmp, "cli_%d" % k)], capture_output=True, text=True, timeout=60)
            self.assertEqual(cli.returncode, 2, cli.stderr)
            self.assertTrue(cli.stderr.startswith("ridge_dem punch: "), cli.stderr)
            message = cli.stderr.strip()[len("ridge_dem punch: "):]
            self.assertIn("packing.file", message)
            node = start_node("ridge_keel_bad_%d" % k, "_config:=" + config)
            try:
                out, _ = node.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                node.kill()  # it packed anew: never leave it behind
                out, _ = node.communicate()
            self.assertEqual(node.returncode, 2, out)
            fatal = [line for line in out.splitlines() if "FATAL" in line]
            self.assertEqual(len(fatal), 1, out)
            line = re.sub(r"\x1b\[[0-9;]*m", "", fatal[0]).rstrip()  # without the console's colour codes
            self.assertTrue(line.endswith("ridge_sim: " + message), (line, message))

        # A good file: the node's blocks are the file's (its markers, before any step).
        from visualization_msgs.msg import MarkerArray
        markers = []
        rospy.Subscriber("/ridge_keel/markers", MarkerArray, markers.append, queue_size=10)
        config = self.write("good_keel.yaml", tiny.replace('file: ""', 'file: "%s"' % keel_csv))
        node = start_node("ridge_keel", "_config:=" + config)
        try:
            self.assertTrue(wait_until(lambda: markers, 60), "no markers")
        finally:
            code, _, _ = self.interrupt(node)
        self.assertEqual(code, 0)
        shown = {(p.x, p.y, p.z) for m in markers[0].markers if m.ns == "particles" for p in m.points}
        in_file = {tuple(float(v) for v in row.split(",")[2:5]) for row in rows[1:]}
        self.assertEqual(shown, in_file)


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_faults", FaultsTest)
