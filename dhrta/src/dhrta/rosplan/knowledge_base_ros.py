"""``knowledge_base`` node: the KnowledgeBase core behind ROSPlan's services.

Parameters (private, read once): ``~domain_path`` (required), ``~problem_path``
(optional initial state), ``~time_origin`` (ROS time of mission time 0; default:
when the node starts — a coordinator gives every AUV the same), ``~speed_factor``
(mission seconds per ROS second), ``~til_rate`` (Hz). Timed initial literals
(``initial_time`` in mission seconds) are applied to the state when they fall due.
A PDDL error in either file is a fatal start-up error
naming ``FILE:LINE:COL`` (the node exits with status 1).  With ``~data_path``
the state is written atomically to ``knowledge_base.json`` there after every
change, tagged with the launch's ``/run_id``; a node respawned in the same launch
restores it instead of starting from ``~problem_path``.

Services (in the node's namespace, e.g. ``/auv1/knowledge_base/update``), those
of ROSPlan's knowledge base with ROSPlan's types: ``update``, ``update_array``,
``query_state``, ``state/propositions``, ``state/functions``, ``state/goals``,
``state/timed_knowledge``, ``state/instances``, ``state/metric``, ``clear``,
``domain/name``, ``domain/types``, ``domain/predicates``, ``domain/functions``,
``domain/operators``, ``domain/operator_details``, ``domain/predicate_details``;
and ``state/time`` (dhrta's: the mission time). A refused update answers
``success: false`` and logs why. Topic ``status/update`` (StatusUpdate): one
message after every change of the state.
"""
from __future__ import annotations

import sys
import threading

import rospy
from dhrta_msgs.msg import (DomainAssignment, DomainFormula, DomainInequality, DomainOperator, ExprBase,
                            ExprComposite, KnowledgeItem, StatusUpdate)
from dhrta_msgs.srv import (GetAttributeService, GetAttributeServiceResponse, GetDomainAttributeService,
                            GetDomainAttributeServiceResponse, GetDomainNameService, GetDomainNameServiceResponse,
                            GetDomainOperatorDetailsService, GetDomainOperatorDetailsServiceResponse,
                            GetDomainOperatorService, GetDomainOperatorServiceResponse,
                            GetDomainPredicateDetailsService, GetDomainPredicateDetailsServiceResponse,
                            GetDomainTypeService, GetDomainTypeServiceResponse, GetInstanceService,
                            GetInstanceServiceResponse, GetMetricService, GetMetricServiceResponse,
                            GetTimeService, GetTimeServiceResponse, KnowledgeQueryService,
                            KnowledgeQueryServiceResponse, KnowledgeUpdateService, KnowledgeUpdateServiceArray,
                            KnowledgeUpdateServiceArrayResponse, KnowledgeUpdateServiceResponse)
from std_srvs.srv import Empty, EmptyResponse

from dhrta.pddl.sexpr import PddlError
from dhrta.pddl.writer import sexpr
from dhrta.rosplan.config import ConfigError, KnowledgeBaseConfig
from dhrta.rosplan.convert_ros import key_values, knowledge_to_msg, msg_to_knowledge
from dhrta.pddl.model import ASSIGN_OPS, TIME_SPECS, conjuncts, is_number
from dhrta.rosplan.kb import EXPRESSION, FACT, FUNCTION, INSTANCE, KnowledgeBase, KnowledgeError, Update
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node

#: DomainAssignment.assign_type of a PDDL numeric effect
_ASSIGN_TYPES = {"assign": DomainAssignment.ASSIGN, "increase": DomainAssignment.INCREASE,
                 "decrease": DomainAssignment.DECREASE, "scale-up": DomainAssignment.SCALE_UP,
                 "scale-down": DomainAssignment.SCALE_DOWN}
#: DomainInequality.comparison_type of a PDDL comparison
_COMPARISONS = {">": DomainInequality.GREATER, ">=": DomainInequality.GREATEREQ, "<": DomainInequality.LESS,
                "<=": DomainInequality.LESSEQ, "=": DomainInequality.EQUALS}
_OPERATORS = {"+": ExprBase.ADD, "-": ExprBase.SUB, "*": ExprBase.MUL, "/": ExprBase.DIV}


class KnowledgeBaseNode:
    """ROS services over one KnowledgeBase (every call under one lock)."""

    def __init__(self, kb: KnowledgeBase, cfg: KnowledgeBaseConfig):
        self.kb = kb
        self.cfg = cfg
        self.lock = threading.Lock()
        self.services = []
        self.timer = None
        self.origin = cfg.time_origin
        self.status_pub = None
        self.run_tag = ""          # the launch's /run_id: a saved state of another launch is not restored

    def mission_time(self) -> float:
        return (rospy.get_time() - self.origin) * self.cfg.speed_factor

    def on_tick(self, _event=None) -> None:
        now = self.mission_time()
        with self.lock:
            n = self.kb.advance_time(now)
            if n:
                self.persist()
        if n:
            rospy.loginfo("%d timed initial literal(s) applied at mission time %.1f s", n, now)
            self.changed("timed initial literals")

    def persist(self) -> None:
        """Keep the state in the data folder (call with the lock held)."""
        if self.cfg.state_path:
            try:
                self.kb.save(self.cfg.state_path, self.run_tag)
            except OSError as exc:
                rospy.logerr("knowledge base: cannot save its state to %s: %s", self.cfg.state_path, exc)

    def changed(self, client: str) -> None:
        """ROSPlan's status/update: the state changed (``client``: who changed it)."""
        if self.status_pub is not None:
            self.status_pub.publish(StatusUpdate(last_update_client=client, last_update_time=rospy.Time.now()))

    def advertise(self) -> None:
        self.status_pub = rospy.Publisher("~status/update", StatusUpdate, queue_size=10)
        s = self.services
        s.append(rospy.Service("~query_state", KnowledgeQueryService, self.on_query))
        s.append(rospy.Service("~domain/operator_details", GetDomainOperatorDetailsService, self.on_operator))
        s.append(rospy.Service("~domain/predicate_details", GetDomainPredicateDetailsService, self.on_predicate))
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
        s.append(rospy.Service("~domain/operators", GetDomainOperatorService,
                               lambda r: GetDomainOperatorServiceResponse(
                                   operators=[_formula(x.name, x.params) for x in self.kb.domain.actions])))

    # -- updates ---------------------------------------------------------------------
    def on_update(self, req):
        with self.lock:
            ok, msg = self.kb.update(req.update_type, msg_to_knowledge(req.knowledge))
            if ok:
                self.persist()
        if not ok:
            rospy.logwarn("knowledge update refused: %s", msg)
        else:
            self.changed((getattr(req, "_connection_header", None) or {}).get("callerid", ""))
        return KnowledgeUpdateServiceResponse(success=ok)

    def on_update_array(self, req):
        types = list(req.update_type)
        if len(types) == 1 and len(req.knowledge) > 1:
            types = types * len(req.knowledge)
        if len(types) != len(req.knowledge):
            msg = "update_type has %d entries for %d knowledge items" % (len(types), len(req.knowledge))
            rospy.logwarn("knowledge update refused: %s", msg)
            return KnowledgeUpdateServiceArrayResponse(success=False)
        ups = [Update(t, msg_to_knowledge(k)) for t, k in zip(types, req.knowledge)]
        with self.lock:
            ok, msg = self.kb.update_array(ups)
            if ok:
                self.persist()
        if not ok:
            rospy.logwarn("knowledge update refused: %s", msg)
        else:
            self.changed((getattr(req, "_connection_header", None) or {}).get("callerid", ""))
        return KnowledgeUpdateServiceArrayResponse(success=ok)

    def on_clear(self, _req):
        with self.lock:
            self.kb.clear()
            self.persist()
        rospy.loginfo("knowledge base cleared")
        self.changed("clear")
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
        if req.type_name.strip() and not req.include_subtypes:
            pairs = [(n, t) for n, t in pairs if t == req.type_name.strip()]
        return GetInstanceServiceResponse(instances=[n for n, _ in pairs])

    def on_query(self, req):
        """ROSPlan's query_state: does each item hold (facts, instances, function
        values compared with ``assign_op`` as ``==``)?"""
        results, false = [], []
        with self.lock:
            for m in req.knowledge:
                try:
                    ok = self._holds(msg_to_knowledge(m))
                except KnowledgeError as exc:
                    rospy.logwarn("query_state: %s", exc)
                    ok = False
                results.append(ok)
                if not ok:
                    false.append(m)
        return KnowledgeQueryServiceResponse(all_true=all(results), results=results, false_knowledge=false)

    def _holds(self, k) -> bool:
        if k.knowledge_type == FACT:
            return self.kb.holds((k.attribute_name,) + k.args()) != bool(k.is_negative)
        if k.knowledge_type == FUNCTION:
            return abs(self.kb.value((k.attribute_name,) + k.args()) - k.function_value) < 1e-9
        if k.knowledge_type == INSTANCE:
            return self.kb.object_type(k.instance_name) is not None and (
                not k.instance_type or self.kb.domain.is_subtype(self.kb.object_type(k.instance_name),
                                                                 k.instance_type))
        raise KnowledgeError("query_state: knowledge_type %d cannot be queried" % k.knowledge_type)

    def on_predicate(self, req):
        p = self.kb.domain.predicates.get(req.name.strip())
        if p is None:
            rospy.logwarn("domain/predicate_details: no predicate %r", req.name)
            return GetDomainPredicateDetailsServiceResponse()
        # sensed predicates (ROSPlan's sensing interface) do not exist here
        return GetDomainPredicateDetailsServiceResponse(predicate=_formula(p.name, p.params), is_sensed=False)

    def on_operator(self, req):
        a = self.kb.domain.action(req.name.strip())
        if a is None:
            rospy.logwarn("domain/operator_details: no operator %r", req.name)
            return GetDomainOperatorDetailsServiceResponse()
        return GetDomainOperatorDetailsServiceResponse(op=operator_msg(a))

    def on_metric(self, _req):
        with self.lock:
            metric = self.kb.state.metric
        if metric is None:
            return GetMetricServiceResponse(metric=KnowledgeItem())
        try:
            expr = _expr(metric[1], {})
        except KnowledgeError as exc:   # e.g. an is-violated term: the PDDL text in values still says it
            rospy.logwarn_once("state/metric: %s", exc)
            expr = ExprComposite()
        return GetMetricServiceResponse(metric=KnowledgeItem(
            knowledge_type=EXPRESSION, attribute_name=metric[0], optimization=metric[0],
            expr=expr, values=key_values([("expression", sexpr(metric[1]))])))

    def on_types(self, _req):
        dom = self.kb.domain
        return GetDomainTypeServiceResponse(types=list(dom.types), super_types=[dom.types[t] for t in dom.types])

    @staticmethod
    def _formulas(items):
        return GetDomainAttributeServiceResponse(items=[_formula(x.name, x.params) for x in items])


def _formula(name, params) -> DomainFormula:
    """A signature: key = parameter name without '?', value = its type."""
    return DomainFormula(name=name, typed_parameters=key_values([(p.lstrip("?"), t) for p, t in params]))


def _atom(atom, types) -> DomainFormula:
    """An atom of an operator: key = the operator's parameter (or the constant), value = its type."""
    return DomainFormula(name=str(atom[0]), typed_parameters=key_values(
        [(str(x).lstrip("?"), types.get(x, "object")) for x in atom[1:]]))


def _expr(e, types) -> ExprComposite:
    """A PDDL numeric expression in prefix notation (ROSPlan's ExprComposite)."""
    tokens = []

    def walk(x):
        if isinstance(x, tuple) and x and x[0] in _OPERATORS and len(x) == 3:
            tokens.append(ExprBase(expr_type=ExprBase.OPERATOR, op=_OPERATORS[x[0]]))
            walk(x[1])
            walk(x[2])
        elif isinstance(x, tuple) and x and x[0] == "-" and len(x) == 2:
            tokens.append(ExprBase(expr_type=ExprBase.OPERATOR, op=ExprBase.UMINUS))
            walk(x[1])
        elif isinstance(x, tuple) and x == ("total-time",) or x == "total-time":
            tokens.append(ExprBase(expr_type=ExprBase.SPECIAL, special_type=ExprBase.TOTAL_TIME))
        elif x == "?duration":
            tokens.append(ExprBase(expr_type=ExprBase.SPECIAL, special_type=ExprBase.DURATION))
        elif x == "#t":
            tokens.append(ExprBase(expr_type=ExprBase.SPECIAL, special_type=ExprBase.HASHT))
        elif isinstance(x, tuple) and x:
            tokens.append(ExprBase(expr_type=ExprBase.FUNCTION, function=_atom(x, types)))
        elif is_number(x):
            tokens.append(ExprBase(expr_type=ExprBase.CONSTANT, constant=float(x)))
        else:
            raise KnowledgeError("expression %s cannot be written as an ExprComposite" % sexpr(x))
    walk(e)
    return ExprComposite(tokens=tokens)


def operator_msg(a) -> DomainOperator:
    """ROSPlan's DomainOperator of a domain action: its signature, the simple
    (literal and numeric) effects and conditions at start / over all / at end
    (``forall``/``when`` effects and disjunctive conditions are left out).  A
    non-durative action's precondition is an at start condition, its effect at end."""
    types = dict(a.params)
    op = DomainOperator(formula=_formula(a.name, a.params))

    def timed(f, default):
        for c in conjuncts(f):
            if isinstance(c, tuple) and len(c) == 3 and c[0] in ("at", "over") and c[1] in TIME_SPECS:
                yield ("start" if c[1] == "start" else "end" if c[1] == "end" else "all"), c[2]
            else:
                yield default, c

    for when, c in timed(a.condition, "start"):
        if not isinstance(c, tuple) or not c:
            continue
        if c[0] == "not" and isinstance(c[1], tuple):
            getattr(op, {"start": "at_start_neg_condition", "all": "over_all_neg_condition",
                         "end": "at_end_neg_condition"}[when]).append(_atom(c[1], types))
        elif c[0] in _COMPARISONS:
            try:
                ineq = DomainInequality(comparison_type=_COMPARISONS[c[0]], LHS=_expr(c[1], types),
                                        RHS=_expr(c[2], types), grounded=False)
            except KnowledgeError:
                continue
            getattr(op, {"start": "at_start_comparison", "all": "over_all_comparison",
                         "end": "at_end_comparison"}[when]).append(ineq)
        elif c[0] not in ("or", "imply", "exists", "forall", "and", "not"):
            getattr(op, {"start": "at_start_simple_condition", "all": "over_all_simple_condition",
                         "end": "at_end_simple_condition"}[when]).append(_atom(c, types))
    for when, e in timed(a.effect, "end"):
        if not isinstance(e, tuple) or not e or when == "all":
            continue
        if e[0] == "not" and isinstance(e[1], tuple):
            (op.at_start_del_effects if when == "start" else op.at_end_del_effects).append(_atom(e[1], types))
        elif e[0] in ASSIGN_OPS:
            try:
                asg = DomainAssignment(assign_type=_ASSIGN_TYPES[e[0]], LHS=_atom(e[1], types),
                                       RHS=_expr(e[2], types), grounded=False)
            except (KnowledgeError, KeyError):
                continue
            (op.at_start_assign_effects if when == "start" else op.at_end_assign_effects).append(asg)
        elif e[0] not in ("forall", "when", "and"):
            (op.at_start_add_effects if when == "start" else op.at_end_add_effects).append(_atom(e, types))
    return op


def _get(name, default):
    return rospy.get_param("~" + name, default)


def main() -> None:
    cli.node_cli("knowledge_base", "One AUV's ROSPlan-style knowledge base (ROSPlan's services and topics).")
    init_node("knowledge_base")
    try:
        cfg = KnowledgeBaseConfig.from_params(_get, rospy.get_namespace())
        kb = KnowledgeBase.from_files(cfg.domain_path, cfg.problem_path)
    except (ConfigError, PddlError, KnowledgeError) as exc:
        rospy.logfatal("knowledge_base: %s", exc)
        sys.stderr.write("knowledge_base: %s\n" % exc)
        sys.stderr.flush()
        sys.exit(cli.EXIT_BAD_INPUT)
    node = KnowledgeBaseNode(kb, cfg)
    node.run_tag = str(rospy.get_param("/run_id", ""))
    restored = False
    if cfg.state_path:
        try:
            restored = kb.restore(cfg.state_path, node.run_tag)
        except KnowledgeError as exc:
            rospy.logwarn("knowledge base: %s: %s; starting from the problem", cfg.state_path, exc)
        if restored:
            rospy.loginfo("knowledge base: state restored from %s", cfg.state_path)
        else:
            node.persist()
    if not cfg.time_origin:
        node.origin = rospy.get_time()
    node.on_tick()
    node.advertise()
    node.timer = rospy.Timer(rospy.Duration(1.0 / cfg.til_rate), node.on_tick)
    rospy.loginfo("knowledge base of domain %s: %d instances, %d facts, %d function values, %d goals%s",
                  kb.domain.name, len(kb.state.instances), len(kb.state.facts), len(kb.state.fluents),
                  len(kb.state.goals), (" from " + cfg.problem_path) if cfg.problem_path else "")
    rospy.spin()
