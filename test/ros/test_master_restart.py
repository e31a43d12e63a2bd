#!/usr/bin/env python3
"""rostest: ridge_sim_node registers again after its master restarts (issue 13). The test runs a
master of its own on a free port, kills it (SIGKILL, as a crash) while the node runs, starts it
again on the same port, and then finds the node's services and topics through the new master; and
a master that knows the node but has lost one of its services gets it back."""
import os
import signal
import socket
import subprocess
import time
import unittest

import rosgraph
import rospkg
import rostest
from ridge_test_support import wait_until

TINY = os.path.join(rospkg.RosPack().get_path("ice_ridge_dem"), "test", "data", "punch_tiny.yaml")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class MasterRestartTest(unittest.TestCase):
    def setUp(self):
        self.port = free_port()
        self.uri = "http://127.0.0.1:%d" % self.port
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_IP="127.0.0.1")
        self.env.pop("ROS_HOSTNAME", None)
        self.core = None

    def start_core(self):
        # rosmaster itself (roscore's rosout would live on in a session of its own after a SIGKILL)
        self.core = subprocess.Popen(["rosmaster", "--core", "-p", str(self.port)], env=self.env,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.assertTrue(self.wait(lambda: self.master_pid() is not None, 60), "rosmaster did not start")

    def kill_core(self):
        if self.core and self.core.poll() is None:
            self.core.kill()
            self.core.wait(timeout=30)

    def master_pid(self):
        try:
            return rosgraph.Master("/test_master_restart", master_uri=self.uri).getPid()
        except Exception:
            return None

    def service_known(self, name):
        try:
            return bool(rosgraph.Master("/test_master_restart", master_uri=self.uri).lookupService(name))
        except Exception:
            return False

    @staticmethod
    def wait(condition, timeout):
        return wait_until(condition, timeout, 0.2)

    def start_node(self, name):
        return subprocess.Popen(["rosrun", "ice_ridge_dem", "ridge_sim_node", "__name:=" + name, "_config:=" + TINY],
                                env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def stop_node_and_core(self, node):
        """SIGINT to the node, then the master killed; the node's output."""
        node.send_signal(signal.SIGINT)
        try:
            node.wait(timeout=30)
        except subprocess.TimeoutExpired:
            node.kill()
        log = node.stdout.read()
        self.kill_core()
        return log

    def tool(self, *command):
        return subprocess.run(list(command), env=self.env, capture_output=True, text=True, timeout=60)

    def test_the_node_registers_again_after_the_master_restarts(self):
        self.start_core()
        node = self.start_node("ridge_mr")
        try:
            self.assertTrue(self.wait(lambda: self.service_known("/ridge_mr/get_bond_params"), 60))
            first_pid = self.master_pid()
            self.kill_core()
            time.sleep(2.0)  # the node sees the master gone
            self.start_core()
            self.assertNotEqual(self.master_pid(), first_pid)
            self.assertTrue(self.wait(lambda: self.service_known("/ridge_mr/get_bond_params"), 30),
                            "the node's services are not registered with the new master")
            for service in ("set_bond_params", "start_punch", "stop_punch", "reset", "pause"):
                self.assertTrue(self.service_known("/ridge_mr/" + service), service)
            for service in ("get_loggers", "set_logger_level"):  # withdrawn (docs/node.md): not again either
                self.assertFalse(self.service_known("/ridge_mr/" + service), service)
            called = self.tool("rosservice", "call", "/ridge_mr/get_bond_params")
            self.assertEqual(called.returncode, 0, called.stderr)
            self.assertIn("strength_pa", called.stdout)
            echoed = self.tool("rostopic", "echo", "-n", "1", "/ridge_mr/status")  # a new subscriber gets data
            self.assertEqual(echoed.returncode, 0, echoed.stderr)
            self.assertIn("phase", echoed.stdout)
            topics = self.tool("rostopic", "list")
            for topic in ("/ridge_mr/indenter/force", "/ridge_mr/markers", "/clock", "/tf", "/rosout"):
                self.assertIn(topic, topics.stdout.split(), topic)
        finally:
            log = self.stop_node_and_core(node)
        self.assertIn("registered", log)  # the node said what it did


    def test_a_service_the_master_forgot_is_registered_again(self):
        # A master that knows the node but not all of its services: what a restart during the
        # node's start leaves (roscpp registers what it makes after the restart, and nothing from
        # before), so asking whether the master knows the node is not enough.
        self.start_core()
        node = self.start_node("ridge_mr2")
        try:
            self.assertTrue(self.wait(lambda: self.service_known("/ridge_mr2/set_parameters"), 60))
            self.assertTrue(self.service_known("/ridge_mr2/get_bond_params"))
            master = rosgraph.Master("/ridge_mr2", master_uri=self.uri)
            service_api = master.lookupService("/ridge_mr2/get_bond_params")
            master.unregisterService("/ridge_mr2/get_bond_params", service_api)
            self.assertFalse(self.service_known("/ridge_mr2/get_bond_params"))
            self.assertTrue(self.wait(lambda: self.service_known("/ridge_mr2/get_bond_params"), 20),
                            "the node did not register its forgotten service again")
            called = self.tool("rosservice", "call", "/ridge_mr2/get_bond_params")
            self.assertEqual(called.returncode, 0, called.stderr)
        finally:
            log = self.stop_node_and_core(node)
        self.assertIn("registered", log)


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_master_restart", MasterRestartTest)
