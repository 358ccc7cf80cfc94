#!/usr/bin/env python3
"""A ROSPlan action interface for the navigation action, written against ROSPlan's
documented protocol only (rosplan_planning_system's RPActionInterface): it reads
ROSPlan's parameters (``~pddl_action_name``, ``~knowledge_base``,
``~action_dispatch_topic``, ``~action_feedback_topic``), learns the operator from
the knowledge base (``domain/operator_details``, ``domain/predicate_details``),
and for every ActionDispatch of its action:

1. checks the at start conditions with ``query_state``; if one is false it
   answers ACTION_PRECONDITION_FALSE;
2. answers ACTION_ENABLED, runs the action on the robot (auv_sim: a path from
   ``/navigation/plan_path``, followed through ``/<auv>/follow_path``), and
   answers ACTION_SUCCEEDED_TO_GOAL_STATE or ACTION_FAILED.

One difference from RPActionInterface: it does not write the action's effects
into the knowledge base itself, because dhrta's dispatcher applies them when the
feedback arrives (doing both would apply the numeric effects twice).

No dhrta Python code is used: waypoints come from the mission YAML (``~mission``)."""
import math
import threading

import actionlib
import rospy
import yaml
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import ActionDispatch, ActionFeedback, FollowPathAction, FollowPathGoal, KnowledgeItem
from dhrta_msgs.srv import (GetDomainOperatorDetailsService, GetDomainPredicateDetailsService,
                            KnowledgeQueryService, PlanPath, PlanPathRequest)
from geometry_msgs.msg import Pose
from nav_msgs.msg import Odometry


class NavigationInterface:
    def __init__(self):
        self.name = rospy.get_param("~pddl_action_name", "navigation")
        kb = rospy.get_param("~knowledge_base", "knowledge_base")
        with open(rospy.get_param("~mission")) as f:
            self.waypoints = {w["name"]: (w["x"], w["y"], w["z"]) for w in yaml.safe_load(f)["waypoints"]}
        for s in ("domain/operator_details", "domain/predicate_details", "query_state"):
            rospy.wait_for_service(kb + "/" + s, timeout=60.0)
        self.op = rospy.ServiceProxy(kb + "/domain/operator_details", GetDomainOperatorDetailsService)(self.name).op
        predicates = rospy.ServiceProxy(kb + "/domain/predicate_details", GetDomainPredicateDetailsService)
        self.labels = {}
        for f in self.op.at_start_simple_condition + self.op.at_start_neg_condition:
            self.labels[f.name] = [kv.key for kv in predicates(f.name).predicate.typed_parameters]
        self.query = rospy.ServiceProxy(kb + "/query_state", KnowledgeQueryService)
        self.plan_path = rospy.ServiceProxy("/navigation/plan_path", PlanPath)
        self.pose = {}
        self.clients = {}
        self.lock = threading.Lock()
        self.pub = rospy.Publisher(rospy.get_param("~action_feedback_topic", "action_feedback"), ActionFeedback,
                                   queue_size=10)
        rospy.Subscriber(rospy.get_param("~action_dispatch_topic", "action_dispatch"), ActionDispatch,
                         self.on_dispatch, queue_size=10)
        rospy.loginfo("ROSPlan action interface for %s ready", self.name)

    def feedback(self, msg, status, reason=""):
        self.pub.publish(ActionFeedback(action_id=msg.action_id, plan_id=msg.plan_id, status=status,
                                        information=[KeyValue("reason", reason)] if reason else []))

    def ground(self, formula, binding, negative):
        args = [binding.get(kv.key, kv.key) for kv in formula.typed_parameters]
        return KnowledgeItem(knowledge_type=KnowledgeItem.FACT, attribute_name=formula.name, is_negative=negative,
                             values=[KeyValue(k, a) for k, a in zip(self.labels[formula.name], args)])

    def on_dispatch(self, msg):
        if msg.name != self.name:
            return
        threading.Thread(target=self.run, args=(msg,), daemon=True).start()

    def run(self, msg):
        binding = {kv.key: kv.value for kv in msg.parameters}
        items = ([self.ground(f, binding, False) for f in self.op.at_start_simple_condition] +
                 [self.ground(f, binding, True) for f in self.op.at_start_neg_condition])
        if not self.query(items).all_true:
            self.feedback(msg, ActionFeedback.ACTION_PRECONDITION_FALSE, "at start condition false")
            return
        self.feedback(msg, ActionFeedback.ACTION_ENABLED)
        ok, why = self.go(binding["auv"], binding["to"])
        self.feedback(msg, ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE if ok else ActionFeedback.ACTION_FAILED, why)

    def go(self, auv, wp):
        with self.lock:
            if auv not in self.clients:
                rospy.Subscriber("/%s/pose_gt" % auv, Odometry, lambda m: self.pose.__setitem__(auv, m))
                self.clients[auv] = actionlib.SimpleActionClient("/%s/follow_path" % auv, FollowPathAction)
        client = self.clients[auv]
        deadline = rospy.Time.now() + rospy.Duration(36000.0)
        while auv not in self.pose and not rospy.is_shutdown() and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        if auv not in self.pose or not client.wait_for_server(rospy.Duration(36000.0)):
            return False, "no pose or no follow_path server for %s" % auv
        start = self.pose[auv].pose.pose
        goal = Pose()
        goal.position.x, goal.position.y, goal.position.z = self.waypoints[wp]
        yaw = math.atan2(goal.position.y - start.position.y, goal.position.x - start.position.x)
        goal.orientation.z, goal.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
        res = self.plan_path(PlanPathRequest(vehicle=auv, start=start, goal=goal, time_budget=1.0))
        if not res.success:
            return False, "no path: %s" % res.message
        client.send_goal(FollowPathGoal(path=res.path))
        if not client.wait_for_result(rospy.Duration(3600.0)):
            client.cancel_goal()
            return False, "follow_path did not finish"
        result = client.get_result()
        return bool(result and result.success), (result.message if result else "no result")


if __name__ == "__main__":
    rospy.init_node("rosplan_navigation_interface")
    NavigationInterface()
    rospy.spin()
