"""The knowledge base's ROSPlan messages: operator details of the domain's actions,
the metric as an ExprComposite, and KnowledgeItem conversions (initial_time is a
ROS time, the metric's sense is also ROSPlan's ``optimization``)."""
import os

from dhrta_msgs.msg import DomainAssignment, DomainInequality, ExprBase, KnowledgeItem

from dhrta.pddl import read_domain
from dhrta.rosplan.convert_ros import knowledge_to_msg, msg_to_knowledge
from dhrta.rosplan.kb import EXPRESSION, Knowledge
from dhrta.rosplan.knowledge_base_ros import _expr, operator_msg

HERE = os.path.dirname(os.path.abspath(__file__))
DOMAIN = read_domain(os.path.join(HERE, "..", "..", "..", "pddl", "dhrta_auv.pddl"))


def names(formulas):
    return sorted(f.name for f in formulas)


def test_navigation_operator_details():
    op = operator_msg(DOMAIN.action("navigation"))
    assert [(kv.key, kv.value) for kv in op.formula.typed_parameters] == [
        ("auv", "auv"), ("from", "waypoint"), ("to", "waypoint")]
    assert names(op.at_start_simple_condition) == ["at", "available"]
    at = [f for f in op.at_start_simple_condition if f.name == "at"][0]
    assert [(kv.key, kv.value) for kv in at.typed_parameters] == [("auv", "auv"), ("from", "waypoint")]
    assert names(op.at_start_del_effects) == ["at", "available"]
    assert names(op.at_end_add_effects) == ["at", "available"]
    assert op.at_start_add_effects == [] and op.at_end_del_effects == []
    (dec,) = op.at_start_assign_effects
    assert dec.assign_type == DomainAssignment.DECREASE and dec.LHS.name == "energy"
    # (* (distance ?from ?to) (energy_per_metre ?auv)) in prefix notation
    assert [t.expr_type for t in dec.RHS.tokens] == [ExprBase.OPERATOR, ExprBase.FUNCTION, ExprBase.FUNCTION]
    assert dec.RHS.tokens[0].op == ExprBase.MUL
    assert [t.function.name for t in dec.RHS.tokens[1:]] == ["distance", "energy_per_metre"]
    (ge,) = op.at_start_comparison
    assert ge.comparison_type == DomainInequality.GREATEREQ and ge.LHS.tokens[0].function.name == "energy"


def test_every_operator_of_the_domain_has_details():
    for a in DOMAIN.actions:
        op = operator_msg(a)
        assert op.formula.name == a.name
        assert op.at_start_simple_condition or op.over_all_simple_condition, a.name
        assert op.at_end_add_effects or op.at_end_assign_effects or op.at_start_add_effects, a.name


def test_metric_and_duration_tokens():
    assert [(t.expr_type, t.special_type) for t in _expr(("total-time",), {}).tokens] == [
        (ExprBase.SPECIAL, ExprBase.TOTAL_TIME)]
    toks = _expr(("+", "?duration", "2"), {}).tokens
    assert [(t.expr_type, t.op, t.special_type, t.constant) for t in toks] == [
        (ExprBase.OPERATOR, ExprBase.ADD, 0, 0.0), (ExprBase.SPECIAL, 0, ExprBase.DURATION, 0.0),
        (ExprBase.CONSTANT, 0, 0, 2.0)]


def test_knowledge_item_conversion():
    k = Knowledge.fact("poi_available", ["poi1"], keys=["poi"], negative=True, time=25.5)
    m = knowledge_to_msg(k)
    assert m.initial_time.secs == 25 and m.initial_time.nsecs == 500000000
    back = msg_to_knowledge(m)
    assert back.initial_time == 25.5 and back.is_negative and back.values == [("poi", "poi1")]
    metric = Knowledge(EXPRESSION, attribute_name="minimize", values=[("expression", "(total-time)")])
    assert knowledge_to_msg(metric).optimization == "minimize"
    # a ROSPlan client that fills only optimization
    m = KnowledgeItem(knowledge_type=KnowledgeItem.EXPRESSION, optimization="minimize")
    assert msg_to_knowledge(m).attribute_name == "minimize"
