"""``parsing_interface`` node: planner output -> CompletePlan.

Parameters: ``~domain_path`` (required; action parameter names become the keys),
``~planner_topic`` (default ``planner_interface/planner_output``, resolved in the
node's namespace), ``~data_path`` (relative plan paths), ``~wait_for_plan``
(s, default 5: how long ``parse_plan`` waits for a plan not parsed yet, so a
call right after ``planning_server`` does not race the topic).

Services: ``~parse_plan`` (std_srvs/Empty: parse the last planner output; an
error is a service error naming the line) and ``~parse_plan_from_file``
(ParsingService; raw planner output is accepted: the last block of steps).
Topic: ``~complete_plan`` (CompletePlan, latched); plan_id counts up.
"""
from __future__ import annotations

import sys
import threading
from typing import Optional

import rospy
from dhrta_msgs.msg import CompletePlan
from dhrta_msgs.srv import ParsingService, ParsingServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from dhrta.pddl.parser import read_domain
from dhrta.pddl.sexpr import PddlError
from dhrta.rosplan.config import ConfigError, ParsingInterfaceConfig, _inside
from dhrta.rosplan.convert_ros import dispatch_to_msg
from dhrta.rosplan.plan_parser import PlanError, parse_dispatches
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node


class ParsingInterfaceNode:
    def __init__(self, cfg: ParsingInterfaceConfig, domain):
        self.cfg = cfg
        self.domain = domain
        self.cond = threading.Condition()
        self.text: Optional[str] = None
        self.fresh = False      # a planner output not parsed yet
        self.plan_id = 0
        self.pub = None
        self.sub = None
        self.services = []

    def advertise(self) -> None:
        self.pub = rospy.Publisher("~complete_plan", CompletePlan, queue_size=1, latch=True)
        self.sub = rospy.Subscriber(self.cfg.planner_topic, String, self.on_planner_output, queue_size=1)
        self.services.append(rospy.Service("~parse_plan", Empty, self.on_parse))
        self.services.append(rospy.Service("~parse_plan_from_file", ParsingService, self.on_parse_file))

    def on_planner_output(self, msg: String) -> None:
        with self.cond:
            self.text = msg.data
            self.fresh = True
            self.cond.notify_all()

    def parse(self, text: str, source: str, last_block: bool = False) -> int:
        with self.cond:
            plan_id = self.plan_id
            dispatches = parse_dispatches(text, self.domain, plan_id=plan_id, source=source, last_block=last_block)
            self.plan_id += 1
        self.pub.publish(CompletePlan(plan=[dispatch_to_msg(d) for d in dispatches]))
        rospy.loginfo("plan %d parsed: %d actions", plan_id, len(dispatches))
        return len(dispatches)

    def on_parse(self, _req):
        with self.cond:
            if not self.fresh:
                self.cond.wait_for(lambda: self.fresh, timeout=self.cfg.wait_for_plan)
            if self.text is None:
                raise rospy.ServiceException("no planner output received on %s" % self.sub.resolved_name)
            if not self.fresh:
                rospy.logwarn("parse_plan: no new planner output; parsing the last one again")
            text, self.fresh = self.text, False
        try:
            self.parse(text, self.sub.resolved_name)
        except PlanError as exc:
            rospy.logerr("plan parsing failed: %s", exc)
            raise rospy.ServiceException("plan parsing failed: %s" % exc)
        return EmptyResponse()

    def on_parse_file(self, req):
        path = _inside(self.cfg.data_path, req.plan_path.strip() or "plan.txt")
        try:
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
            n = self.parse(text, path, last_block=True)
        except OSError as exc:
            return ParsingServiceResponse(plan_parsed=False, message="cannot read %s: %s" % (path, exc.strerror))
        except PlanError as exc:
            rospy.logerr("plan parsing failed: %s", exc)
            return ParsingServiceResponse(plan_parsed=False, message=str(exc))
        return ParsingServiceResponse(plan_parsed=True, message="%d actions" % n)


def main() -> None:
    cli.node_cli("parsing_interface", "One AUV's ROSPlan-style parsing interface: the plan as a CompletePlan.")
    init_node("parsing_interface")
    try:
        cfg = ParsingInterfaceConfig.from_params(lambda n, d: rospy.get_param("~" + n, d), rospy.get_namespace())
        domain = read_domain(cfg.domain_path)
    except (ConfigError, PddlError) as exc:
        rospy.logfatal("parsing_interface: %s", exc)
        sys.stderr.write("parsing_interface: %s\n" % exc)
        sys.exit(cli.EXIT_BAD_INPUT)
    node = ParsingInterfaceNode(cfg, domain)
    node.advertise()
    rospy.loginfo("parsing interface: planner output from %s", node.sub.resolved_name)
    rospy.spin()
