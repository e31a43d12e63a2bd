#!/usr/bin/env python3
"""rostest of ridge_sim_node: topics and types, services in every state, force messages."""
import os
import subprocess
import time
import unittest

import rospy
import rostest
from std_srvs.srv import SetBool, Trigger

from ice_ridge_dem.msg import BondState, IndenterForce, SimStatus
from ice_ridge_dem.srv import GetBondParams, SetBondParams, StartPunch
from ridge_test_support import wait_until

NS = "/ridge_sim/"


class NodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_ridge_sim", anonymous=True)
        cls.forces, cls.statuses = [], []
        rospy.Subscriber(NS + "indenter/force", IndenterForce, cls.forces.append, queue_size=1000)
        rospy.Subscriber(NS + "status", SimStatus, cls.statuses.append, queue_size=100)
        for name in ("set_bond_params", "get_bond_params", "start_punch", "stop_punch", "reset", "pause"):
            rospy.wait_for_service(NS + name, timeout=60)
        cls.set_bonds = rospy.ServiceProxy(NS + "set_bond_params", SetBondParams)
        cls.get_bonds = rospy.ServiceProxy(NS + "get_bond_params", GetBondParams)
        cls.start = rospy.ServiceProxy(NS + "start_punch", StartPunch)
        cls.stop = rospy.ServiceProxy(NS + "stop_punch", Trigger)
        cls.reset = rospy.ServiceProxy(NS + "reset", Trigger)
        cls.pause = rospy.ServiceProxy(NS + "pause", SetBool)

    def wait_phase(self, phase, timeout=90.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.statuses and self.statuses[-1].phase == phase:
                return
            time.sleep(0.1)
        self.fail("phase %s not reached (last: %s)" % (phase, self.statuses[-1].phase if self.statuses else None))

    def test_1_topics_are_advertised_with_their_types(self):
        self.wait_phase("ready")
        topics = dict(rospy.get_published_topics())
        expected = {
            NS + "indenter/force": "ice_ridge_dem/IndenterForce",
            NS + "indenter/wrench": "geometry_msgs/WrenchStamped",
            NS + "bonds/state": "ice_ridge_dem/BondState",
            NS + "markers": "visualization_msgs/MarkerArray",
            NS + "section/markers": "visualization_msgs/MarkerArray",
            "/tf_static": "tf2_msgs/TFMessage",
            NS + "status": "ice_ridge_dem/SimStatus",
            NS + "run_info": "std_msgs/String",
            "/clock": "rosgraph_msgs/Clock",
            "/tf": "tf2_msgs/TFMessage",
        }
        for topic, kind in expected.items():
            self.assertEqual(topics.get(topic), kind, topic)

    def test_2_bad_bond_params_are_rejected_and_nothing_changes(self):
        self.wait_phase("ready")
        before = self.get_bonds()
        for fields, name in [((-1e8, 1.0, 1.3e5, 0.5, 2e-5), "normal_stiffness_npm3"),
                             ((1e8, 7.0, 1.3e5, 0.5, 2e-5), "shear_factor"),
                             ((1e8, 1.0, float("nan"), 0.5, 2e-5), "strength_pa"),
                             ((1e8, 1.0, 1.3e5, 0.05, 2e-5), "disk_scale"),
                             ((1e8, 1.0, 1.3e5, 0.5, 0.0), "dissipation_distance_m")]:
            res = self.set_bonds(*fields)
            self.assertFalse(res.success, name)
            self.assertIn(name, res.message)
        after = self.get_bonds()
        self.assertEqual((before.strength_pa, before.disk_scale), (after.strength_pa, after.disk_scale))
        good = self.set_bonds(1e8, 1.0, 1.2e5, 0.5, 2e-5)
        self.assertTrue(good.success, good.message)
        self.assertEqual(self.get_bonds().strength_pa, 1.2e5)

    def test_2b_the_logger_services_are_withdrawn_and_cannot_kill_the_node(self):
        """roscpp's ~get_loggers crashed the node (Debian 12's rosconsole against log4cxx 1.0):
        withdrawn, rosconsole is told so, and the node goes on."""
        self.wait_phase("ready")
        for service in ("get_loggers", "set_logger_level"):
            self.assertRaises(rospy.ROSException, rospy.wait_for_service, NS + service, 1.0)
        listed = subprocess.run(["rosconsole", "list", "/ridge_sim"], capture_output=True, text=True, timeout=30)
        self.assertNotEqual(listed.returncode, 0)
        time.sleep(2.0)
        self.assertTrue(self.get_bonds().strength_pa > 0)  # alive

    def test_3_wrong_state_calls_say_why(self):
        self.wait_phase("ready")
        res = self.stop()
        self.assertFalse(res.success)
        self.assertIn("no punch is running", res.message)
        self.assertFalse(self.pause(False).success)
        bad = self.start(-0.03, 0.0)
        self.assertFalse(bad.success)
        self.assertIn("velocity_mps", bad.message)
        # issue 13, item 15: 5e-324 m/s was taken, a run that never ends; the config's range
        never_ends = self.start(5e-324, 0.0)
        self.assertFalse(never_ends.success)
        self.assertIn("velocity_mps: 5e-324 is outside the allowed range [0.0001, 1]", never_ends.message)
        self.assertEqual(self.statuses[-1].phase, "ready")
        # No ~checkpoint: nowhere to save to.
        saved = rospy.ServiceProxy(NS + "save_checkpoint", Trigger)()
        self.assertFalse(saved.success)
        self.assertIn("no file to save to", saved.message)
        self.assertIn("~checkpoint", saved.message)

    def test_4_force_flows_after_start_and_stop_and_reset_work(self):
        self.wait_phase("ready")
        del self.forces[:]
        # A long run (1.5 m, the most the tiny keel allows): the tiny keel runs far faster than
        # real time, and the calls below must find the punch still running however slow they are.
        started = self.start(0.0, 1.5)
        self.assertTrue(started.success, started.message)
        again = self.start(0.0, 0.0)
        self.assertFalse(again.success)
        self.assertIn("already running", again.message)
        refused = self.set_bonds(1e8, 1.0, 1.3e5, 0.5, 2e-5)
        self.assertFalse(refused.success)
        self.assertIn("running", refused.message)
        deadline = time.time() + 120
        while time.time() < deadline and len([m for m in self.forces if m.run_id == started.run_id]) < 5:
            time.sleep(0.1)
        run = [m for m in self.forces if m.run_id == started.run_id]
        self.assertGreaterEqual(len(run), 5)
        stamps = [m.header.stamp.to_sec() for m in run]
        self.assertEqual(stamps, sorted(stamps))
        self.assertGreater(run[-1].displacement_m, run[0].displacement_m)
        for m in run:
            self.assertGreaterEqual(m.peak_force_n, m.force_n)
            self.assertEqual(m.force_n, m.force_n)  # no NaN
        stopped = self.stop()
        if stopped.success:
            self.wait_phase("stopped", 10)
        else:
            self.wait_phase("done", 10)
        clock_before = rospy.get_time()
        res = self.reset()
        self.assertTrue(res.success, res.message)
        self.wait_phase("ready")
        self.assertGreaterEqual(rospy.get_time(), clock_before)  # the clock stays monotonic
        second = self.start(0.0, 1.5)
        self.assertTrue(second.success, second.message)
        self.assertGreater(second.run_id, started.run_id)
        self.assertTrue(self.pause(True).success)
        self.assertFalse(self.pause(True).success)
        self.assertTrue(self.pause(False).success)
        self.stop()

    def test_5_the_readmes_command_line_tools_work(self):
        """The README's commands, each from a Debian package that scripts/lib.bash installs:
        a missing one (python3-tf2-msgs for /tf, rospack-tools) fails here."""
        deadline = time.time() + 30
        while time.time() < deadline and not (self.statuses and self.statuses[-1].phase in ("stopped", "done")):
            time.sleep(0.1)
        # A slow punch (0.002 m/s), so that it still publishes when the last tool has started.
        started = self.start(0.002, 1.5)
        self.assertTrue(started.success, started.message)
        commands = [["rostopic", "echo", "-n", "1", topic]
                    for topic in ("/tf", NS + "indenter/wrench", NS + "indenter/force", NS + "bonds/state", "/clock")]
        commands += [["rosservice", "call", NS + "get_bond_params"], ["rospack", "find", "ice_ridge_dem"]]
        try:
            tools = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                     for c in commands]
            outputs = []
            for command, tool in zip(commands, tools):
                try:
                    out, err = tool.communicate(timeout=90)
                except subprocess.TimeoutExpired:
                    tool.kill()
                    out, err = tool.communicate()
                self.assertEqual(tool.returncode, 0, "%s: %s" % (" ".join(command), err))
                outputs.append(out)
        finally:
            self.stop()
        for command, out in zip(commands, outputs):
            if command[0] == "rospack":
                self.assertTrue(os.path.isfile(os.path.join(out.strip(), "package.xml")), out)
                continue
            expected = {"/clock": "clock", NS + "get_bond_params": "strength_pa"}.get(command[-1], "stamp")
            self.assertIn(expected, out, " ".join(command))

    def test_6_rosrun_finds_one_executable_per_name(self):
        """The workspace lies outside the package: rosrun finds the built ridge_dem and force_plot
        once, beside scripts/ridge_dem and scripts/force_plot, and runs them without asking."""
        for command, expected in [(["rosrun", "ice_ridge_dem", "ridge_dem", "--help"], "usage: ridge_dem"),
                                  (["rosrun", "ice_ridge_dem", "force_plot", "--help"], "usage:")]:
            done = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
            self.assertNotIn("non-unique", done.stdout + done.stderr, " ".join(command))
            self.assertIn(expected, done.stdout + done.stderr, " ".join(command))

    def test_7_markers_only_when_the_world_changes(self):
        """No marker traffic while paused or after the run ended; a late subscriber still gets the
        last array (latched)."""
        from visualization_msgs.msg import MarkerArray
        arrivals, section_arrivals = [], []
        sub = rospy.Subscriber(NS + "markers", MarkerArray, lambda m: arrivals.append(time.time()), queue_size=100)
        section_sub = rospy.Subscriber(NS + "section/markers", MarkerArray,
                                       lambda m: section_arrivals.append(time.time()), queue_size=100)
        try:
            deadline = time.time() + 30
            while time.time() < deadline and self.statuses[-1].phase not in ("ready", "stopped", "done"):
                time.sleep(0.1)
            started = self.start(0.002, 1.5)
            self.assertTrue(started.success, started.message)
            deadline = time.time() + 60
            while time.time() < deadline and len(arrivals) < 3:
                time.sleep(0.1)
            self.assertGreaterEqual(len(arrivals), 3)  # 10 Hz while running
            self.assertTrue(wait_until(lambda: len(section_arrivals) >= 3, 30))
            # The full 3-D view at most ~full_marker_rate_hz (2 Hz): most of the marker bytes.
            window = time.time()
            time.sleep(3.0)
            full = len([t for t in arrivals if t > window])
            self.assertLessEqual(full, 3 * 2 + 1, "full markers at more than 2 Hz")
            self.assertGreater(full, 0)
            self.assertTrue(self.pause(True).success)
            time.sleep(1.0)  # an array already under way may still arrive
            before, section_before = len(arrivals), len(section_arrivals)
            time.sleep(2.0)
            self.assertEqual(len(arrivals), before, "markers sent while paused")
            self.assertEqual(len(section_arrivals), section_before, "section markers sent while paused")
            self.assertTrue(self.pause(False).success)
            self.assertTrue(self.stop().success)
            self.wait_phase("stopped", 10)
            time.sleep(1.0)
            before = len(arrivals)
            time.sleep(2.0)
            self.assertEqual(len(arrivals), before, "markers sent after the run ended")
        finally:
            sub.unregister()
            section_sub.unregister()
        late = rospy.wait_for_message(NS + "markers", MarkerArray, timeout=10)  # latched
        self.assertIn("bonds", {m.ns for m in late.markers})
        late = rospy.wait_for_message(NS + "section/markers", MarkerArray, timeout=10)
        self.assertEqual({m.ns for m in late.markers}, {"section_blocks", "section_bonds", "section_geometry"})
    def test_8_dynamic_reconfigure_follows_the_services_rules(self):
        """dynparam lists the bond parameters by their config names; a change between runs is
        taken, one while a punch runs or out of range is refused and snaps back (issue 14, item 4)."""
        import dynamic_reconfigure.client
        deadline = time.time() + 30
        while time.time() < deadline and self.statuses[-1].phase not in ("ready", "stopped", "done"):
            time.sleep(0.1)
        listed = subprocess.run(["rosrun", "dynamic_reconfigure", "dynparam", "get", "/ridge_sim"],
                                capture_output=True, text=True, timeout=60)
        self.assertEqual(listed.returncode, 0, listed.stderr)
        for name in ("strength_pa", "normal_stiffness_npm3", "disk_scale", "indenter_velocity_mps"):
            self.assertIn(name, listed.stdout)
        client = dynamic_reconfigure.client.Client("/ridge_sim", timeout=30)
        taken = client.update_configuration({"strength_pa": 1.4e5, "final_displacement_m": 1.2})
        self.assertEqual(taken["strength_pa"], 1.4e5)
        self.assertEqual(self.get_bonds().strength_pa, 1.4e5)
        refused = client.update_configuration({"disk_scale": 0.05})  # outside the paper's [0.1, 1]
        self.assertEqual(refused["disk_scale"], 0.5)
        huge = client.update_configuration({"strength_pa": 1e13})  # the .cfg's old limit clamped it to 1e12
        self.assertEqual(huge["strength_pa"], 1.4e5)
        wait_until(lambda: "strength_pa" in self.statuses[-1].message, 10)
        self.assertIn("strength_pa: 1e+13 is outside", self.statuses[-1].message)
        velocity = client.get_configuration(timeout=10)["indenter_velocity_mps"]  # an earlier run's
        slow = client.update_configuration({"indenter_velocity_mps": 5e-324})  # outside [1e-4, 1]
        self.assertEqual(slow["indenter_velocity_mps"], velocity)
        wait_until(lambda: "indenter_velocity_mps" in self.statuses[-1].message, 10)  # the status says why
        self.assertIn("indenter_velocity_mps: 5e-324 is outside the allowed range [0.0001, 1]",
                      self.statuses[-1].message)
        self.assertEqual(self.get_bonds().disk_scale, 0.5)
        started = self.start(0.002, 0.0)  # the travel set above
        self.assertTrue(started.success, started.message)
        self.assertIn("to 1.2", started.message)
        during = client.update_configuration({"strength_pa": 1.5e5})
        self.assertEqual(during["strength_pa"], 1.4e5)  # snapped back: a punch runs
        self.assertEqual(self.get_bonds().strength_pa, 1.4e5)
        self.stop()
        self.wait_phase("stopped", 10)
        good = self.set_bonds(1e8, 1.0, 1.3e5, 0.5, 2e-5)  # the service, and dynparam sees it
        self.assertTrue(good.success, good.message)
        deadline = time.time() + 10
        while time.time() < deadline and client.get_configuration(timeout=10)["strength_pa"] != 1.3e5:
            time.sleep(0.1)
        self.assertEqual(client.get_configuration(timeout=10)["strength_pa"], 1.3e5)

    def test_9_the_punch_action_runs_reports_and_cancels(self):
        """actionlib ~punch (issue 14, item 5): a short goal succeeds with the peak and failure mode;
        a long one sends feedback and stops when cancelled; a bad goal is aborted with the reason."""
        import actionlib
        from actionlib_msgs.msg import GoalStatus
        from ice_ridge_dem.msg import PunchAction, PunchGoal
        deadline = time.time() + 30
        while time.time() < deadline and self.statuses[-1].phase not in ("ready", "stopped", "done"):
            time.sleep(0.1)
        client = actionlib.SimpleActionClient(NS + "punch", PunchAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))

        client.send_goal(PunchGoal(velocity_mps=0.0, final_displacement_m=0.05))
        self.assertTrue(client.wait_for_result(rospy.Duration(120)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED)
        result = client.get_result()
        self.assertEqual(result.phase, "done")
        self.assertIn(result.failure_mode, ("continuous", "critical", "minimal"))
        self.assertGreater(result.peak_force_n, 0.0)
        self.assertGreater(result.displacement_at_peak_m, 0.0)

        feedback = []
        client.send_goal(PunchGoal(velocity_mps=0.002, final_displacement_m=1.5), feedback_cb=feedback.append)
        deadline = time.time() + 60
        while time.time() < deadline and len(feedback) < 2:
            time.sleep(0.1)
        self.assertGreaterEqual(len(feedback), 2)  # at the status rate
        self.assertGreaterEqual(feedback[-1].displacement_m, feedback[0].displacement_m)
        client.cancel_goal()
        self.assertTrue(client.wait_for_result(rospy.Duration(30)))
        self.assertEqual(client.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(client.get_result().phase, "stopped")
        self.wait_phase("stopped", 10)

        for velocity in (-1.0, 5e-324):
            client.send_goal(PunchGoal(velocity_mps=velocity, final_displacement_m=0.0))
            self.assertTrue(client.wait_for_result(rospy.Duration(30)))
            self.assertEqual(client.get_state(), GoalStatus.ABORTED)
            self.assertIn("velocity_mps", client.get_result().message)
            self.assertIn("[0.0001, 1]", client.get_result().message)

    def test_10_diagnostics(self):
        """diagnostic_updater (issue 14, item 8): /diagnostics carries the simulation's status."""
        from diagnostic_msgs.msg import DiagnosticArray
        deadline = time.time() + 30
        found = None
        while time.time() < deadline and found is None:
            array = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=30)
            found = next((s for s in array.status if "simulation" in s.name), None)
        self.assertIsNotNone(found)
        values = {kv.key: kv.value for kv in found.values}
        for key in ("phase", "real_time_factor", "wall_s_per_step", "time_step_s", "particle_count"):
            self.assertIn(key, values)
        self.assertEqual(found.hardware_id, "ridge_sim_node")

    def test_9b_a_new_goal_preempts_the_running_one_with_its_result(self):
        """Two SimpleActionClients, as two users would (issue 26): the second goal stops the
        first's run, which is preempted with that run's result; the second runs and succeeds."""
        import actionlib
        from actionlib_msgs.msg import GoalStatus
        from ice_ridge_dem.msg import PunchAction, PunchGoal
        deadline = time.time() + 30
        while time.time() < deadline and self.statuses[-1].phase not in ("ready", "stopped", "done"):
            time.sleep(0.1)
        first = actionlib.SimpleActionClient(NS + "punch", PunchAction)
        second = actionlib.SimpleActionClient(NS + "punch", PunchAction)
        self.assertTrue(first.wait_for_server(rospy.Duration(30)))
        self.assertTrue(second.wait_for_server(rospy.Duration(30)))
        del self.forces[:]
        first.send_goal(PunchGoal(velocity_mps=0.002, final_displacement_m=1.5))  # a long one
        self.assertTrue(wait_until(lambda: first.get_state() == GoalStatus.ACTIVE, 30))
        self.assertTrue(wait_until(lambda: len(self.forces) >= 3, 60))
        first_run = self.forces[-1].run_id
        second.send_goal(PunchGoal(velocity_mps=0.0, final_displacement_m=0.05))
        self.assertTrue(first.wait_for_result(rospy.Duration(30)))
        self.assertEqual(first.get_state(), GoalStatus.PREEMPTED)
        preempted = first.get_result()
        self.assertEqual(preempted.run_id, first_run)  # its own run's result, not an empty one
        self.assertEqual(preempted.phase, "stopped")
        self.assertIn("replaced by a new ~punch goal", preempted.message)
        self.assertTrue(second.wait_for_result(rospy.Duration(120)))
        self.assertEqual(second.get_state(), GoalStatus.SUCCEEDED, second.get_goal_status_text())
        done = second.get_result()
        self.assertEqual(done.run_id, first_run + 1)
        self.assertEqual(done.phase, "done")
        self.assertGreater(done.peak_force_n, 0.0)
        runs = {m.run_id for m in self.forces}
        self.assertEqual(runs, {first_run, first_run + 1})  # the first run did not go on

    def test_9d_a_vtk_series_while_serving(self):
        """~vtk_dir (node.test sets it): each run's ParaView series, VTK_DIR/run<N>/run.pvd, a set per
        force sample, every file read back by VTK's own reader."""
        import json
        import xml.etree.ElementTree as ElementTree
        vtk_dir = rospy.get_param(NS + "vtk_dir")
        self.wait_phase_in(("ready", "stopped", "done"), 60)
        del self.forces[:]
        started = self.start(0.0, 0.05)
        self.assertTrue(started.success, started.message)
        self.wait_phase("done", 60)
        self.assertTrue(wait_until(lambda: any(m.phase == "done" for m in self.forces if m.run_id == started.run_id), 5))
        samples = [m for m in self.forces if m.run_id == started.run_id]
        series = os.path.join(vtk_dir, "run%d" % started.run_id)
        steps = [d.get("timestep") for d in ElementTree.parse(os.path.join(series, "run.pvd")).getroot().iter("DataSet")]
        self.assertEqual(len(steps), 3 * len(samples), "a blocks, bonds and geometry file per force sample")
        reader = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support", "read_vtk.py")
        done = subprocess.run(["/usr/bin/python3", reader, series], capture_output=True, text=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        files = json.loads(done.stdout)["files"]
        blocks = {f["points"] for f in files if f["part"] == 0}
        self.assertEqual(len(blocks), 1, "every set has all the blocks")
        self.assertGreater(blocks.pop(), 0)
        bonds = [f for f in files if f["part"] == 1]
        self.assertEqual({len(f["state"]) for f in bonds}, {len(bonds[0]["state"])}, "every bond formed, in every set")
        self.assertGreater(len(bonds[0]["state"]), 0)
        self.assertEqual(bonds[-1]["state"].count(2), samples[-1].bonds_broken)

    def test_9e_tf_stamps_only_go_forward(self):
        """The indenter's /tf never comes twice at one stamp nor goes back: a new run's start (its
        pose back at z = 0) shared the stamp of the last run's end, and while a ~step ran (paused)
        the status timer's idle pose, of an older snapshot, came among its samples."""
        from tf2_msgs.msg import TFMessage
        from ice_ridge_dem.srv import Step
        self.wait_phase_in(("ready", "stopped", "done"), 60)
        seen = []
        sub = rospy.Subscriber("/tf", TFMessage, lambda m: seen.extend(
            (t.header.stamp.to_sec(), t.transform.translation.z) for t in m.transforms if t.child_frame_id == "indenter"),
            queue_size=100000)
        try:
            self.assertTrue(wait_until(lambda: seen, 5))
            for _ in range(2):
                started = self.start(0.002, 1.5)
                self.assertTrue(started.success, started.message)
                time.sleep(1.0)
                self.stop()
                self.wait_phase("stopped", 10)
                time.sleep(1.5)  # the status timer's idle pose
            stepped = rospy.ServiceProxy(NS + "step", Step)(steps=20000)  # a new run, held paused
            self.assertTrue(stepped.success, stepped.message)
            time.sleep(1.5)
            self.assertTrue(self.pause(False).success)  # resumed: the rest of the run
            time.sleep(0.5)
            self.stop()
            self.wait_phase("stopped", 10)
            time.sleep(1.5)
        finally:
            sub.unregister()
        stamps = [t for t, _ in seen]
        backwards = [(a, b) for a, b in zip(stamps, stamps[1:]) if not b > a]
        self.assertEqual(backwards, [], "stamps not strictly increasing (of %d)" % len(stamps))
        self.assertTrue(any(z == 0.0 for _, z in seen[1:]), "no new run's start pose")

    def wait_phase_in(self, phases, timeout):
        self.assertTrue(wait_until(lambda: self.statuses and self.statuses[-1].phase in phases, timeout),
                        "none of %s reached" % (phases,))

    def idle_tf_and_diagnostics(self, phase):
        """A new /tf listener gets the indenter's frame, and /diagnostics comes, in `phase`."""
        from diagnostic_msgs.msg import DiagnosticArray
        from tf2_msgs.msg import TFMessage
        self.wait_phase(phase, 60)
        frames = []
        sub = rospy.Subscriber("/tf", TFMessage, lambda m: frames.extend(t.child_frame_id for t in m.transforms))
        try:
            self.assertTrue(wait_until(lambda: "indenter" in frames, 5), "no /tf of the indenter while " + phase)
        finally:
            sub.unregister()
        array = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=5)
        found = next((s for s in array.status if "simulation" in s.name), None)
        self.assertIsNotNone(found, phase)
        self.assertEqual({kv.key: kv.value for kv in found.values}["phase"], phase)

    def test_9c_tf_diagnostics_physics_and_pace_in_every_phase(self):
        """/tf and /diagnostics in every phase under use_sim_time (the clock stands still while
        idle); ~get_physics_properties; the pace set by dynamic_reconfigure while running, its
        refusals quoting the value given; SimStatus's phase constants (issue 29)."""
        import dynamic_reconfigure.client
        from ice_ridge_dem.srv import GetPhysicsProperties
        self.assertEqual((SimStatus.PHASE_PACKING, SimStatus.PHASE_READY, SimStatus.PHASE_RUNNING,
                          SimStatus.PHASE_PAUSED, SimStatus.PHASE_DONE, SimStatus.PHASE_STOPPED,
                          SimStatus.PHASE_FAILED),
                         ("packing", "ready", "running", "paused", "done", "stopped", "failed"))
        self.idle_tf_and_diagnostics("done")
        physics = rospy.ServiceProxy(NS + "get_physics_properties", GetPhysicsProperties)()
        self.assertGreater(physics.time_step_s, 0.0)
        self.assertEqual(physics.gravity_mps2.z, -9.81)
        self.assertTrue(physics.has_water)
        self.assertEqual(physics.water_density_kgpm3, 1028.0)
        self.assertEqual(physics.drive_mode, "schedule")
        self.assertEqual(physics.phase, "done")
        self.assertFalse(physics.paused)
        started = self.start(0.002, 1.5)
        self.assertTrue(started.success, started.message)
        client = dynamic_reconfigure.client.Client("/ridge_sim", timeout=30)
        paced = client.update_configuration({"real_time_factor": 0.5})  # while running: taken
        self.assertEqual(paced["real_time_factor"], 0.5)
        self.assertTrue(wait_until(lambda: self.statuses[-1].target_real_time_factor == 0.5, 10))
        time.sleep(2.5)
        self.assertLess(self.statuses[-1].real_time_factor, 0.6)
        self.assertGreater(self.statuses[-1].real_time_factor, 0.2)
        # 1e7 and -5e6 lay beyond the .cfg's old limits: the server clamped them to 1e6 (taken
        # without a word) and -1e6 (refused as "-1e+06"). The status names the value given.
        for bad, shown in ((-1.0, "-1 is"), (5e-324, "5e-324"), (1e7, "1e+07"), (-5e6, "-5e+06")):
            refused = client.update_configuration({"real_time_factor": bad})
            self.assertEqual(refused["real_time_factor"], 0.5, bad)
            self.assertTrue(wait_until(lambda: "real_time_factor" in self.statuses[-1].message
                                       and shown in self.statuses[-1].message, 10),
                            (bad, self.statuses[-1].message))
        self.assertEqual(rospy.ServiceProxy(NS + "get_physics_properties", GetPhysicsProperties)()
                         .target_real_time_factor, 0.5)
        client.update_configuration({"real_time_factor": 0.0})
        self.assertTrue(self.pause(True).success)
        self.idle_tf_and_diagnostics("paused")
        self.assertTrue(rospy.ServiceProxy(NS + "get_physics_properties", GetPhysicsProperties)().paused)
        self.stop()
        self.idle_tf_and_diagnostics("stopped")
        self.assertTrue(self.reset().success)
        self.idle_tf_and_diagnostics("ready")


if __name__ == "__main__":
    rostest.rosrun("ice_ridge_dem", "test_ridge_sim_node", NodeTest)
