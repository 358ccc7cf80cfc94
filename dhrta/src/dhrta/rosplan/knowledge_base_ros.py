"""``knowledge_base`` node: the KnowledgeBase core behind ROSPlan's services.

Parameters (private, read once): ``~domain_path`` (required), ``~problem_path``
(optional initial state), ``~time_origin`` (ROS time of mission time 0; default:
when the node starts — a coordinator gives every AUV the same), ``~speed_factor``
(mission seconds per ROS second), ``~til_rate`` (Hz). Timed initial literals
(``initial_time`` in mission seconds) are applied to the state when they fall due.
A PDDL error in either file is a fatal start-up error
naming ``FILE:LINE:COL`` (the node exits with status 1).

Services (in the node's namespace, e.g. ``/auv1/knowledge_base/update``):
``update``, ``update_array``, ``state/propositions``, ``state/functions``,
``state/goals``, ``state/timed_knowledge``, ``state/instances``, ``state/metric``,
``state/time``,
``clear``, ``domain/name``, ``domain/types``, ``domain/predicates``,
``domain/functions``, ``domain/operators``.
"""
from __future__ import annotations

import sys
import threading

import rospy
from dhrta_msgs.msg import DomainFormula, KnowledgeItem
from dhrta_msgs.srv import (GetAttributeService, GetAttributeServiceResponse, GetDomainAttributeService,
                            GetDomainAttributeServiceResponse, GetDomainNameService, GetDomainNameServiceResponse,
                            GetDomainTypeService, GetDomainTypeServiceResponse, GetInstanceService,
                            GetInstanceServiceResponse, GetMetricService, GetMetricServiceResponse,
                            GetTimeService, GetTimeServiceResponse,
                            KnowledgeUpdateService, KnowledgeUpdateServiceArray,
                            KnowledgeUpdateServiceArrayResponse, KnowledgeUpdateServiceResponse)
from std_srvs.srv import Empty, EmptyResponse

from dhrta.pddl.sexpr import PddlError
from dhrta.pddl.writer import sexpr
from dhrta.rosplan.config import ConfigError, KnowledgeBaseConfig
from dhrta.rosplan.convert_ros import key_values, knowledge_to_msg, msg_to_knowledge
from dhrta.rosplan.kb import EXPRESSION, KnowledgeBase, KnowledgeError, Update


class KnowledgeBaseNode:
    """ROS services over one KnowledgeBase (every call under one lock)."""

    def __init__(self, kb: KnowledgeBase, cfg: KnowledgeBaseConfig):
        self.kb = kb
        self.cfg = cfg
        self.lock = threading.Lock()
        self.services = []
        self.timer = None
        self.origin = cfg.time_origin

    def mission_time(self) -> float:
        return (rospy.get_time() - self.origin) * self.cfg.speed_factor

    def on_tick(self, _event=None) -> None:
        now = self.mission_time()
        with self.lock:
            n = self.kb.advance_time(now)
        if n:
            rospy.loginfo("%d timed initial literal(s) applied at mission time %.1f s", n, now)

    def advertise(self) -> None:
        s = self.services
        s.append(rospy.Service("~update", KnowledgeUpdateService, self.on_update))
        s.append(rospy.Service("~update_array", KnowledgeUpdateServiceArray, self.on_update_array))
        s.append(rospy.Service("~state/propositions", GetAttributeService,
                               lambda r: self._attributes(self.kb.propositions, r)))
        s.append(rospy.Service("~state/functions", GetAttributeService,
                               lambda r: self._attributes(self.kb.functions, r)))
        s.append(rospy.Service("~state/goals", GetAttributeService, lambda r: self._attributes(self.kb.goals, r)))
        s.append(rospy.Service("~state/timed_knowledge", GetAttributeService,
                               lambda r: self._attributes(self.kb.timed_knowledge, r)))
        s.append(rospy.Service("~state/instances", GetInstanceService, self.on_instances))
        s.append(rospy.Service("~state/metric", GetMetricService, self.on_metric))
        s.append(rospy.Service("~state/time", GetTimeService, lambda r: GetTimeServiceResponse(self.mission_time())))
        s.append(rospy.Service("~clear", Empty, self.on_clear))
        s.append(rospy.Service("~domain/name", GetDomainNameService,
                               lambda r: GetDomainNameServiceResponse(self.kb.domain.name)))
        s.append(rospy.Service("~domain/types", GetDomainTypeService, self.on_types))
        s.append(rospy.Service("~domain/predicates", GetDomainAttributeService,
                               lambda r: self._formulas(self.kb.domain.predicates.values())))
        s.append(rospy.Service("~domain/functions", GetDomainAttributeService,
                               lambda r: self._formulas(self.kb.domain.functions.values())))
        s.append(rospy.Service("~domain/operators", GetDomainAttributeService,
                               lambda r: self._formulas(self.kb.domain.actions)))

    # -- updates ---------------------------------------------------------------------
    def on_update(self, req):
        with self.lock:
            ok, msg = self.kb.update(req.update_type, msg_to_knowledge(req.knowledge))
        if not ok:
            rospy.logwarn("knowledge update refused: %s", msg)
        return KnowledgeUpdateServiceResponse(success=ok, message=msg)

    def on_update_array(self, req):
        types = list(req.update_type)
        if len(types) == 1 and len(req.knowledge) > 1:
            types = types * len(req.knowledge)
        if len(types) != len(req.knowledge):
            msg = "update_type has %d entries for %d knowledge items" % (len(types), len(req.knowledge))
            rospy.logwarn("knowledge update refused: %s", msg)
            return KnowledgeUpdateServiceArrayResponse(success=False, message=msg)
        ups = [Update(t, msg_to_knowledge(k)) for t, k in zip(types, req.knowledge)]
        with self.lock:
            ok, msg = self.kb.update_array(ups)
        if not ok:
            rospy.logwarn("knowledge update refused: %s", msg)
        return KnowledgeUpdateServiceArrayResponse(success=ok, message=msg)

    def on_clear(self, _req):
        with self.lock:
            self.kb.clear()
        rospy.loginfo("knowledge base cleared")
        return EmptyResponse()

    # -- queries ---------------------------------------------------------------------
    def _attributes(self, fn, req):
        with self.lock:
            items = fn(req.predicate_name.strip())
        return GetAttributeServiceResponse(attributes=[knowledge_to_msg(k) for k in items])

    def on_instances(self, req):
        with self.lock:
            try:
                pairs = self.kb.instances(req.type_name.strip())
            except KnowledgeError as exc:
                rospy.logwarn("state/instances: %s", exc)
                pairs = []
        return GetInstanceServiceResponse(instances=[n for n, _ in pairs], types=[t for _, t in pairs])

    def on_metric(self, _req):
        with self.lock:
            metric = self.kb.state.metric
        if metric is None:
            return GetMetricServiceResponse(metric=KnowledgeItem())
        return GetMetricServiceResponse(metric=KnowledgeItem(
            knowledge_type=EXPRESSION, attribute_name=metric[0], values=key_values([("expression", sexpr(metric[1]))])))

    def on_types(self, _req):
        dom = self.kb.domain
        return GetDomainTypeServiceResponse(types=list(dom.types), super_types=[dom.types[t] for t in dom.types])

    @staticmethod
    def _formulas(items):
        return GetDomainAttributeServiceResponse(items=[
            DomainFormula(name=x.name, typed_parameters=key_values([(p.lstrip("?"), t) for p, t in x.params]))
            for x in items])


def _get(name, default):
    return rospy.get_param("~" + name, default)


def main() -> None:
    rospy.init_node("knowledge_base")
    try:
        cfg = KnowledgeBaseConfig.from_params(_get)
        kb = KnowledgeBase.from_files(cfg.domain_path, cfg.problem_path)
    except (ConfigError, PddlError, KnowledgeError) as exc:
        rospy.logfatal("knowledge_base: %s", exc)
        sys.stderr.write("knowledge_base: %s\n" % exc)
        sys.stderr.flush()
        sys.exit(1)
    node = KnowledgeBaseNode(kb, cfg)
    if not cfg.time_origin:
        node.origin = rospy.get_time()
    node.on_tick()
    node.advertise()
    node.timer = rospy.Timer(rospy.Duration(1.0 / cfg.til_rate), node.on_tick)
    rospy.loginfo("knowledge base of domain %s: %d instances, %d facts, %d function values, %d goals%s",
                  kb.domain.name, len(kb.state.instances), len(kb.state.facts), len(kb.state.fluents),
                  len(kb.state.goals), (" from " + cfg.problem_path) if cfg.problem_path else "")
    rospy.spin()
