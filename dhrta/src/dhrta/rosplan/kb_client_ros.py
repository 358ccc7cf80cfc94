"""Client of a knowledge_base node's services (for the problem interface, the
dispatcher and action executors), and a StateView over it."""
from __future__ import annotations

from typing import Dict, List, Optional, Sequence, Tuple

import rospy
from dhrta_msgs.srv import (GetAttributeService, GetDomainNameService, GetDomainTypeService, GetInstanceService,
                            GetMetricService, GetTimeService, KnowledgeUpdateServiceArray)

from dhrta.pddl.sexpr import PddlError
from dhrta.rosplan.convert_ros import msg_to_knowledge
from dhrta.rosplan.kb import (EXPRESSION, REFUSED, Atom, Knowledge, KnowledgeBaseUnavailable,  # noqa: F401
                              KnowledgeError, StateView, Update)
from dhrta.rosplan.convert_ros import knowledge_to_msg
from std_srvs.srv import Empty


class KnowledgeBaseClient:
    """Calls ``<prefix>/...`` services; ``prefix`` resolves like a node name
    (``knowledge_base`` -> ``/auv1/knowledge_base`` for a node in /auv1)."""

    def __init__(self, prefix: str = "knowledge_base", timeout: float = 5.0):
        self.prefix = rospy.resolve_name(prefix)
        self.timeout = timeout
        self._proxies: Dict[str, rospy.ServiceProxy] = {}

    def _call(self, name: str, srv, *args):
        full = self.prefix + "/" + name
        try:
            rospy.wait_for_service(full, timeout=self.timeout)
            proxy = self._proxies.get(full)
            if proxy is None:
                proxy = self._proxies[full] = rospy.ServiceProxy(full, srv)
            return proxy(*args)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            self._proxies.pop(full, None)
            raise KnowledgeBaseUnavailable("%s: %s" % (full, exc)) from exc

    def _attributes(self, which: str, name: str) -> List[Knowledge]:
        return [msg_to_knowledge(m) for m in self._call("state/" + which, GetAttributeService, name).attributes]

    def propositions(self, name: str = "") -> List[Knowledge]:
        return self._attributes("propositions", name)

    def functions(self, name: str = "") -> List[Knowledge]:
        return self._attributes("functions", name)

    def goals(self, name: str = "") -> List[Knowledge]:
        return self._attributes("goals", name)

    def timed_knowledge(self, name: str = "") -> List[Knowledge]:
        return self._attributes("timed_knowledge", name)

    def instances(self, type_name: str = "") -> List[Tuple[str, str]]:
        """``[(name, declared type)]`` of ``type_name`` and its subtypes (all when empty):
        ROSPlan's GetInstanceService names no types, so each type is asked exactly."""
        types = ["object"] + [t for t in self._call("domain/types", GetDomainTypeService).types if t != "object"]
        out = [(n, t) for t in types
               for n in self._call("state/instances", GetInstanceService, t, False, False).instances]
        if type_name:
            wanted = set(self._call("state/instances", GetInstanceService, type_name, False, True).instances)
            out = [(n, t) for n, t in out if n in wanted]
        return out

    def metric(self):
        """The metric as a tree ``("minimize", expr)`` or None."""
        m = self._call("state/metric", GetMetricService).metric
        if m.knowledge_type != EXPRESSION or not m.values:
            return None
        from dhrta.pddl.parser import parse_problem
        try:
            prob = parse_problem("(define (problem m) (:domain d) (:goal (and)) (:metric %s %s))"
                                 % (m.attribute_name, m.values[0].value), "<metric>")
        except PddlError as exc:
            raise KnowledgeBaseUnavailable("bad metric from the knowledge base: %s" % exc) from exc
        return prob.metric

    def time(self) -> float:
        """The knowledge base's mission time (s)."""
        return self._call("state/time", GetTimeService).time

    def domain_name(self) -> str:
        return self._call("domain/name", GetDomainNameService).domain_name

    def clear(self) -> None:
        """Forget the whole state (``<prefix>/clear``)."""
        self._call("clear", Empty)

    def update_array(self, updates: Sequence[Update]) -> Tuple[bool, str]:
        if not updates:
            return True, ""
        r = self._call("update_array", KnowledgeUpdateServiceArray, [u.update_type for u in updates],
                       [knowledge_to_msg(u.knowledge) for u in updates])
        return bool(r.success), "" if r.success else REFUSED

    def goals_achieved(self) -> bool:
        facts = {(k.attribute_name,) + k.args() for k in self.propositions()}
        return all((((k.attribute_name,) + k.args()) in facts) != k.is_negative for k in self.goals())


class RemoteStateView(StateView):
    """A StateView reading a remote knowledge base (each name fetched once)."""

    def __init__(self, client: KnowledgeBaseClient):
        self.client = client
        self._facts: Dict[str, set] = {}
        self._values: Dict[str, Dict[Atom, float]] = {}

    def holds(self, atom: Atom) -> bool:
        if atom[0] not in self._facts:
            self._facts[atom[0]] = {(k.attribute_name,) + k.args() for k in self.client.propositions(atom[0])}
        return tuple(atom) in self._facts[atom[0]]

    def value(self, key: Atom) -> float:
        if key[0] not in self._values:
            self._values[key[0]] = {(k.attribute_name,) + k.args(): k.function_value
                                    for k in self.client.functions(key[0])}
        v: Optional[float] = self._values[key[0]].get(tuple(key))
        if v is None:
            raise KnowledgeError("function (%s) has no value" % " ".join(key))
        return v

    def objects_of_type(self, type_: str) -> List[str]:
        return [n for n, _ in self.client.instances(type_)]
