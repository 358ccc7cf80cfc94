#!/usr/bin/env python3
"""rostest of the per-AUV stack (dhrta/test/rosplan_stack.test).

Two stacks run side by side, /auv1 and /auv2, each with its own data directory
and a fake executor; auv2's executor fails the second action. Checked: the
problem is generated from the KB into the AUV's own directory, a plan is found,
parsed into a CompletePlan with the domain's parameter names, dispatched in time
order, each action once, the effects reach the KB (the goals hold afterwards)
and dispatch_plan reports goal_achieved; with the failure dispatch_plan reports
success=false and nothing after the failed action was dispatched. A domain with
a PDDL error makes the knowledge base exit at once naming file:line.
"""
import os
import subprocess
import threading
import unittest

import rospy
import rostest
import roslib.packages
from dhrta_msgs.msg import ActionDispatch, ActionFeedback, CompletePlan, KnowledgeItem
from dhrta_msgs.srv import (DispatchService, GetAttributeService, GetTimeService, KnowledgeUpdateService,
                            KnowledgeUpdateServiceRequest, PlanningService)
from diagnostic_msgs.msg import KeyValue
from rosgraph_msgs.msg import Log
from std_msgs.msg import String
from std_srvs.srv import Empty

PKG = "dhrta"
HERE = os.path.dirname(os.path.abspath(__file__))
BAD_DOMAIN = os.path.join(HERE, "..", "python", "data", "rosplan", "bad_domain.pddl")
TIMEOUT = 60.0


class Recorder:
    """Everything published on one topic, in arrival order."""

    def __init__(self, topic, cls):
        self.msgs = []
        self.cond = threading.Condition()
        self.sub = rospy.Subscriber(topic, cls, self.cb, queue_size=100)

    def cb(self, msg):
        with self.cond:
            self.msgs.append(msg)
            self.cond.notify_all()

    def wait_count(self, n, timeout=10.0):
        with self.cond:
            return self.cond.wait_for(lambda: len(self.msgs) >= n, timeout=timeout)


class Stack:
    def __init__(self, ns):
        self.ns = ns
        self.data = rospy.get_param("/%s/problem_interface/data_path" % ns)
        self.dispatches = Recorder("/%s/plan_dispatcher/action_dispatch" % ns, ActionDispatch)
        self.feedback = Recorder("/%s/plan_dispatcher/action_feedback" % ns, ActionFeedback)
        self.plans = Recorder("/%s/parsing_interface/complete_plan" % ns, CompletePlan)
        self.problems = Recorder("/%s/problem_interface/problem_instance" % ns, String)

    def srv(self, name, cls):
        full = "/%s/%s" % (self.ns, name)
        rospy.wait_for_service(full, timeout=TIMEOUT)
        return rospy.ServiceProxy(full, cls)

    def facts(self, predicate):
        r = self.srv("knowledge_base/state/propositions", GetAttributeService)(predicate)
        return {tuple(kv.value for kv in k.values) for k in r.attributes}

    def functions(self, name):
        r = self.srv("knowledge_base/state/functions", GetAttributeService)(name)
        return {tuple(kv.value for kv in k.values): k.function_value for k in r.attributes}

    def plan_and_dispatch(self, test, first="navigation"):
        """Generate, plan, parse, dispatch; returns (CompletePlan, dispatch response).
        ``first``: the expected first action (None: any)."""
        problem = os.path.join(self.data, "problem.pddl")
        if os.path.exists(problem):
            os.remove(problem)
        n_problems = len(self.problems.msgs)
        self.srv("problem_interface/problem_generation_server", Empty)()
        test.assertTrue(os.path.isfile(problem), "no problem written to %s" % problem)
        text = open(problem).read()
        test.assertIn("(:domain dhrta_auv)", text)
        test.assertIn("(at %s " % self.ns, text)
        test.assertTrue(self.problems.wait_count(n_problems + 1), "no problem_instance published")
        test.assertEqual(self.problems.msgs[-1].data, text)
        self.srv("planner_interface/planning_server", Empty)()
        test.assertTrue(os.path.isfile(os.path.join(self.data, "plan.txt")))
        n_plans = len(self.plans.msgs)
        self.srv("parsing_interface/parse_plan", Empty)()
        test.assertTrue(self.plans.wait_count(n_plans + 1), "no complete_plan published")
        plan = self.plans.msgs[-1]
        test.assertGreaterEqual(len(plan.plan), 1)
        if first == "navigation":
            test.assertEqual(plan.plan[0].name, "navigation")
            test.assertEqual([kv.key for kv in plan.plan[0].parameters], ["auv", "from", "to"])
        test.assertEqual(plan.plan[0].parameters[0].value, self.ns)
        times = [a.dispatch_time for a in plan.plan]
        test.assertEqual(times, sorted(times))
        test.assertEqual([a.action_id for a in plan.plan], list(range(len(plan.plan))))
        res = self.srv("plan_dispatcher/dispatch_plan", DispatchService)()
        return plan, res


class RosplanStackTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rosplan_stack_check")
        cls.auv1 = Stack("auv1")
        cls.auv2 = Stack("auv2")

    def test_two_auvs_have_their_own_directories(self):
        self.assertNotEqual(os.path.realpath(self.auv1.data), os.path.realpath(self.auv2.data))

    def test_plan_dispatched_in_time_order_and_goals_reach_the_kb(self):
        s = self.auv1
        self.assertEqual(s.facts("image_taken"), set())
        energy0 = s.functions("energy")[("auv1",)]
        plan, res = s.plan_and_dispatch(self)
        self.assertTrue(res.success, res.message)
        self.assertTrue(res.goal_achieved, res.message)
        # every action dispatched once, in time order
        self.assertTrue(s.dispatches.wait_count(len(plan.plan)))
        sent = [m for m in s.dispatches.msgs if m.name != "cancel_action"]
        self.assertEqual(sorted(m.action_id for m in sent), [a.action_id for a in plan.plan])
        self.assertEqual([m.dispatch_time for m in sent], sorted(m.dispatch_time for m in sent))
        # the effects are in the KB
        self.assertEqual(s.facts("image_taken"), {("poi2",)})
        self.assertEqual(s.facts("structure_identified"), {("poi2",)})
        self.assertEqual(s.facts("at"), {("auv1", "poi2")})
        self.assertLess(s.functions("energy")[("auv1",)], energy0)
        self.assertEqual(s.functions("data")[("auv1",)], 2.0)
        # the same plan is never dispatched twice
        again = s.srv("plan_dispatcher/dispatch_plan", DispatchService)()
        self.assertFalse(again.success)
        self.assertEqual(len([m for m in s.dispatches.msgs if m.name != "cancel_action"]), len(plan.plan))

    def test_failed_action_stops_dispatch_then_replan_and_cancel(self):
        s = self.auv2
        plan, res = s.plan_and_dispatch(self)
        self.assertFalse(res.success)
        self.assertFalse(res.goal_achieved)
        self.assertIn("action 1 ", res.message)
        self.assertIn("failed", res.message)
        rospy.sleep(1.0)  # anything dispatched after the failure would show up by now
        sent = [m.action_id for m in s.dispatches.msgs if m.name != "cancel_action"]
        self.assertEqual(sent, [0, 1])
        # the first action (navigation to poi2) was achieved and its effects applied
        self.assertEqual(s.facts("at"), {("auv2", "poi2")})
        self.assertEqual(s.facts("image_taken") | s.facts("structure_identified"), set())

        # replanning from the state the KB now holds: the robot is at poi2 already
        n_sent = len(s.dispatches.msgs)
        plan, res = s.plan_and_dispatch(self, first=None)
        self.assertTrue(res.success, res.message)
        self.assertTrue(res.goal_achieved, res.message)
        self.assertNotIn("navigation", [a.name for a in plan.plan])
        self.assertEqual(len(s.dispatches.msgs) - n_sent, len(plan.plan))
        self.assertEqual(s.facts("image_taken"), {("poi2",)})

        # cancel: a new goal at poi1, cancelled once its first action is out
        upd = s.srv("knowledge_base/update", KnowledgeUpdateService)
        r = upd(KnowledgeUpdateServiceRequest.ADD_GOAL,
                KnowledgeItem(knowledge_type=KnowledgeItem.FACT, attribute_name="valve_inspected",
                              values=[KeyValue("poi", "poi1")]))
        self.assertTrue(r.success)
        n_sent = len(s.dispatches.msgs)
        out = {}
        worker = threading.Thread(target=lambda: out.update(res=s.plan_and_dispatch(self, first="navigation")))
        worker.start()
        self.assertTrue(s.dispatches.wait_count(n_sent + 1, timeout=TIMEOUT))
        s.srv("plan_dispatcher/cancel_dispatch", Empty)()
        worker.join(TIMEOUT)
        self.assertFalse(worker.is_alive())
        plan, res = out["res"]
        self.assertFalse(res.success)
        self.assertIn("cancel", res.message)
        new = s.dispatches.msgs[n_sent:]
        self.assertEqual([(m.name, m.action_id) for m in new], [("navigation", 0), ("cancel_action", 0)])
        # the fake executor ignores cancels: its late ACHIEVED still reaches the KB
        deadline = rospy.get_time() + 10.0
        while s.facts("at") != {("auv2", "poi1")} and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        self.assertEqual(s.facts("at"), {("auv2", "poi1")})
        self.assertEqual(s.facts("valve_inspected"), set())

    def test_planner_failure_is_reported_not_a_silent_success(self):
        plan_srv = self.auv1.srv("planner_interface/planning_server_params", PlanningService)
        problem = os.path.join(HERE, "..", "python", "data", "rosplan", "auv1_small.pddl")
        r = plan_srv(domain_path="", problem_path=os.path.abspath(problem), data_path="",
                     planner_command="no_such_planner_binary {domain} {problem}", use_problem_topic=False)
        self.assertFalse(r.plan_found)
        self.assertTrue(r.message)

    def test_bad_update_is_refused_with_a_message(self):
        """ROSPlan's update answers only success: the reason goes to the KB's log (rosout)."""
        logs = []
        sub = rospy.Subscriber("/rosout", Log,
                               lambda m: logs.append(m.msg) if "knowledge_base" in m.name else None)
        rospy.sleep(0.5)
        upd = self.auv1.srv("knowledge_base/update", KnowledgeUpdateService)
        k = KnowledgeItem(knowledge_type=KnowledgeItem.FACT, attribute_name="at",
                          values=[KeyValue("auv", "auv1"), KeyValue("wp", "atlantis")])
        r = upd(KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE, k)
        self.assertFalse(r.success)
        deadline = rospy.get_time() + 10.0
        while not any("unknown object 'atlantis'" in m for m in logs) and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        sub.unregister()
        self.assertTrue(any("unknown object 'atlantis'" in m for m in logs), logs)

    def test_timed_literal_is_applied_when_due(self):
        s = self.auv1
        now = s.srv("knowledge_base/state/time", GetTimeService)().time
        self.assertGreater(now, 0.0)
        self.assertIn(("poi1",), s.facts("poi_available"))
        upd = s.srv("knowledge_base/update", KnowledgeUpdateService)
        k = KnowledgeItem(knowledge_type=KnowledgeItem.FACT, attribute_name="poi_available", is_negative=True,
                          initial_time=rospy.Time.from_sec(now + 25.0), values=[KeyValue("poi", "poi1")])
        r = upd(KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE, k)
        self.assertTrue(r.success)
        timed = s.srv("knowledge_base/state/timed_knowledge", GetAttributeService)("poi_available").attributes
        self.assertTrue(any(abs(t.initial_time.to_sec() - (now + 25.0)) < 1e-6 and t.is_negative for t in timed))
        deadline = rospy.get_time() + 20.0
        while ("poi1",) in s.facts("poi_available") and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        self.assertNotIn(("poi1",), s.facts("poi_available"))
        self.assertGreaterEqual(s.srv("knowledge_base/state/time", GetTimeService)().time, now + 25.0)

    def test_domain_error_is_fatal_at_start_and_names_the_line(self):
        exe = roslib.packages.find_node(PKG, "knowledge_base")
        self.assertTrue(exe, "knowledge_base not found")
        proc = subprocess.run([exe[0], "__name:=bad_kb", "__ns:=/bad", "_domain_path:=" + BAD_DOMAIN],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=dict(os.environ),
                              timeout=60, universal_newlines=True)
        self.assertEqual(proc.returncode, 2, proc.stdout)   # bad input
        self.assertIn("bad_domain.pddl:8:33: undefined predicate 'moved'", proc.stdout)


if __name__ == "__main__":
    rostest.rosrun(PKG, "rosplan_stack", RosplanStackTest)
