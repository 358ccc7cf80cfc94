#!/usr/bin/env python3
"""rostest (rosplan_protocol.test): a ROSPlan action interface
(rosplan_protocol_interface.py, written against ROSPlan's protocol) runs auv1's
navigation actions in auv_sim; dhrta's stack plans and dispatches. Checks the
feedback codes on the wire (ROSPlan's numbers), the goal in the knowledge base, the
vehicle at the goal in the simulator, the KB's status/update topic, a
precondition-false answer, and the KB's operator and predicate details."""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import (ActionDispatch, ActionFeedback, CompletePlan, DomainAssignment, DomainInequality,
                            KnowledgeItem, StatusUpdate)
from dhrta_msgs.srv import (DispatchService, GetDomainOperatorDetailsService, GetDomainPredicateDetailsService,
                            KnowledgeQueryService)
from nav_msgs.msg import Odometry
from std_srvs.srv import Empty

TIMEOUT = 60.0
WP2 = (60.0, 60.0, -25.0)   # auv_sim/config/test_mission.yaml


class Recorder:
    def __init__(self, topic, cls):
        self.msgs = []
        self.cond = threading.Condition()
        self.sub = rospy.Subscriber(topic, cls, self.cb, queue_size=100)

    def cb(self, msg):
        with self.cond:
            self.msgs.append(msg)
            self.cond.notify_all()

    def wait_for(self, pred, timeout=TIMEOUT):
        with self.cond:
            return self.cond.wait_for(lambda: pred(self.msgs), timeout=timeout)


def srv(name, cls):
    rospy.wait_for_service(name, timeout=TIMEOUT)
    return rospy.ServiceProxy(name, cls)


def fact(name, *args, keys=None):
    return KnowledgeItem(knowledge_type=KnowledgeItem.FACT, attribute_name=name,
                         values=[KeyValue(k, a) for k, a in zip(keys or [""] * len(args), args)])


class RosplanProtocolTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rosplan_protocol_check")
        cls.feedback = Recorder("/auv1/plan_dispatcher/action_feedback", ActionFeedback)
        cls.plans = Recorder("/auv1/parsing_interface/complete_plan", CompletePlan)
        cls.status = Recorder("/auv1/knowledge_base/status/update", StatusUpdate)
        cls.pose = Recorder("/auv1/pose_gt", Odometry)
        cls.query = srv("/auv1/knowledge_base/query_state", KnowledgeQueryService)

    def test_1_operator_and_predicate_details(self):
        op = srv("/auv1/knowledge_base/domain/operator_details", GetDomainOperatorDetailsService)("navigation").op
        self.assertEqual([kv.key for kv in op.formula.typed_parameters], ["auv", "from", "to"])
        self.assertEqual(sorted(f.name for f in op.at_start_simple_condition), ["at", "available"])
        self.assertEqual([kv.key for kv in op.at_start_simple_condition[0].typed_parameters], ["auv", "from"])
        self.assertEqual(sorted(f.name for f in op.at_start_del_effects), ["at", "available"])
        self.assertEqual(sorted(f.name for f in op.at_end_add_effects), ["at", "available"])
        self.assertEqual([(a.assign_type, a.LHS.name) for a in op.at_start_assign_effects],
                         [(DomainAssignment.DECREASE, "energy")])
        self.assertEqual([c.comparison_type for c in op.at_start_comparison], [DomainInequality.GREATEREQ])
        pred = srv("/auv1/knowledge_base/domain/predicate_details", GetDomainPredicateDetailsService)("at")
        self.assertEqual([kv.value for kv in pred.predicate.typed_parameters], ["auv", "waypoint"])
        self.assertFalse(pred.is_sensed)

    def test_2_the_rosplan_interface_drives_auv1_to_the_goal(self):
        self.assertTrue(self.query([fact("at", "auv1", "wp0")]).all_true)
        n_status = len(self.status.msgs)
        srv("/auv1/problem_interface/problem_generation_server", Empty)()
        srv("/auv1/planner_interface/planning_server", Empty)()
        srv("/auv1/parsing_interface/parse_plan", Empty)()
        self.assertTrue(self.plans.wait_for(lambda m: len(m) >= 1))
        plan = self.plans.msgs[-1].plan
        self.assertEqual([(a.name, [kv.value for kv in a.parameters]) for a in plan],
                         [("navigation", ["auv1", "wp0", "wp1"]), ("navigation", ["auv1", "wp1", "wp2"])])
        res = srv("/auv1/plan_dispatcher/dispatch_plan", DispatchService)()
        self.assertTrue(res.success, res.message)
        self.assertTrue(res.goal_achieved, res.message)
        # on the wire, per action: ROSPlan's ACTION_ENABLED (1) then ACTION_SUCCEEDED_TO_GOAL_STATE (2)
        codes = {}
        for m in self.feedback.msgs:
            codes.setdefault(m.action_id, []).append(m.status)
        self.assertEqual(codes, {0: [1, 2], 1: [1, 2]})
        q = self.query([fact("at", "auv1", "wp2"), fact("at", "auv1", "wp0"), fact("available", "auv1")])
        self.assertEqual(list(q.results), [True, False, True])
        self.assertFalse(q.all_true)
        self.assertEqual([k.values[1].value for k in q.false_knowledge], ["wp0"])
        # the simulator agrees: auv1 is at wp2 (its pose is published at a fixed rate of
        # simulated time, so the latest one may predate the arrival: wait for one after it)
        def off(m):
            p = m.pose.pose.position
            return ((p.x - WP2[0]) ** 2 + (p.y - WP2[1]) ** 2 + (p.z - WP2[2]) ** 2) ** 0.5
        self.assertTrue(self.pose.wait_for(lambda m: len(m) > 0 and off(m[-1]) < 5.0),
                        "auv1 is %.1f m from wp2" % (off(self.pose.msgs[-1]) if self.pose.msgs else -1.0))
        # every effect the dispatcher applied was announced on status/update
        self.assertTrue(self.status.wait_for(lambda m: len(m) >= n_status + 4))

    def test_3_a_false_precondition_is_answered_with_rosplans_code(self):
        pub = rospy.Publisher("/auv1/plan_dispatcher/action_dispatch", ActionDispatch, queue_size=1, latch=True)
        # auv1 is not at wp5
        pub.publish(ActionDispatch(action_id=7, plan_id=99, name="navigation", duration=10.0,
                                   parameters=[KeyValue("auv", "auv1"), KeyValue("from", "wp5"),
                                               KeyValue("to", "wp0")]))
        self.assertTrue(self.feedback.wait_for(lambda m: any(x.plan_id == 99 for x in m)))
        self.assertEqual([x.status for x in self.feedback.msgs if x.plan_id == 99], [0])   # PRECONDITION_FALSE


if __name__ == "__main__":
    rostest.rosrun("dhrta", "rosplan_protocol", RosplanProtocolTest)
