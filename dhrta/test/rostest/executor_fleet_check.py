#!/usr/bin/env python3
"""rostest (executor_fleet.test): mission.launch minus the coordinator brings up
every AUV's stack under /<auv>/, all in the one launch tree (one
/roslaunch/uris entry, every node a child of it); parameters resolve inside the
group; a per-AUV node that dies is respawned. Waits are bounded by wall time; no timing is asserted."""
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest

WAIT = 120.0  # wall s
AUVS = ("auv1", "auv2", "auv3")
NODES = ("knowledge_base", "problem_interface", "planner_interface", "parsing_interface", "plan_dispatcher",
         "action_executor")
SERVICES = ("knowledge_base/update_array", "problem_interface/problem_generation_server",
            "planner_interface/planning_server", "parsing_interface/parse_plan", "plan_dispatcher/dispatch_plan")


def node_pid(name):
    """pid of a node, or None (it is not up)."""
    master = rosgraph.Master("/executor_fleet_check")
    try:
        uri = master.lookupNode(name)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/executor_fleet_check")
        return pid if code == 1 else None
    except (rosgraph.MasterError, OSError, xmlrpc.client.Error):
        return None


def executor_subscribed(auv):
    """/<auv>/action_executor subscribes to /<auv>/plan_dispatcher/action_dispatch."""
    _, subs, _ = rosgraph.Master("/executor_fleet_check").getSystemState()
    return "/%s/action_executor" % auv in dict(subs).get("/%s/plan_dispatcher/action_dispatch" % auv, [])


def wait_for(what, pred):
    deadline = time.monotonic() + WAIT
    while time.monotonic() < deadline and not rospy.is_shutdown():
        v = pred()
        if v:
            return v
        time.sleep(0.1)
    raise AssertionError("timed out waiting for %s" % what)


class FleetUp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("executor_fleet_check")
        cls.data_dir = rospy.get_param("~data_dir")
        # every test starts with the whole fleet up (so none depends on another's order)
        expected = {"/%s/%s" % (a, n) for a in AUVS for n in NODES}
        wait_for("the per-AUV nodes", lambda: expected <= set(rosnode.get_node_names()))

    def wait_for(self, what, pred):
        return wait_for(what, pred)

    def test_every_auv_stack_is_up_in_its_namespace(self):
        for a in AUVS:
            for s in SERVICES:
                rospy.wait_for_service("/%s/%s" % (a, s), timeout=WAIT)  # wall time
        for s in ("/navigation/plan_path", "/navigation/distance_matrix", "/dhrta/goal_allocation",
                  "/sim/get_world_state"):
            rospy.wait_for_service(s, timeout=WAIT)
        # no per-AUV node outside the AUV namespaces
        stray = [n for n in rosnode.get_node_names() if n.split("/")[-1] in NODES and n.split("/")[1] not in AUVS]
        self.assertEqual(stray, [])

    def test_parameters_resolve_inside_the_group(self):
        for a in AUVS:
            self.assertEqual(rospy.get_param("/%s/action_executor/robot" % a), a)
            self.assertEqual(rospy.get_param("/%s/planner_interface/data_path" % a), os.path.join(self.data_dir, a))
            self.assertEqual(rospy.get_param("/%s/problem_interface/data_path" % a), os.path.join(self.data_dir, a))
            self.assertTrue(rospy.get_param("/%s/plan_dispatcher/domain_path" % a).endswith("dhrta_auv.pddl"))
            # the mission's planning section reaches every AUV's planner
            self.assertEqual(rospy.get_param("/%s/planner_interface/planner" % a), "kairos-fast")
        # the executors subscribe to their own dispatcher
        for a in AUVS:
            self.wait_for("/%s/action_executor on its dispatcher's topic" % a, lambda: executor_subscribed(a))

    def test_one_launch_tree_runs_every_node(self):
        # one roslaunch (this test's) for the whole mission, every AUV included: one
        # /roslaunch/uris entry, and every per-AUV node a child of that one process
        uris = rospy.get_param("/roslaunch/uris")
        self.assertEqual(len(uris), 1, uris)
        code, _, launch_pid = xmlrpc.client.ServerProxy(list(uris.values())[0]).get_pid()
        self.assertEqual(code, 1)
        for a in AUVS:
            for n in NODES:
                pid = self.wait_for("the pid of /%s/%s" % (a, n), lambda: node_pid("/%s/%s" % (a, n)))
                with open("/proc/%d/stat" % pid) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                self.assertEqual(ppid, launch_pid, "/%s/%s" % (a, n))
        self.assertEqual(sorted(rospy.get_param("/mission_vehicles")), sorted(AUVS))

    def test_a_crashed_node_respawns(self):
        name = "/auv2/action_executor"
        pid = self.wait_for("the pid of " + name, lambda: node_pid(name))
        os.kill(pid, signal.SIGKILL)  # a crash: no clean shutdown
        new = self.wait_for("%s to respawn" % name, lambda: (lambda p: p if p and p != pid else None)(node_pid(name)))
        self.assertNotEqual(new, pid)
        self.wait_for("the respawned executor to subscribe again", lambda: executor_subscribed("auv2"))


if __name__ == "__main__":
    rostest.rosrun("dhrta", "executor_fleet", FleetUp)
