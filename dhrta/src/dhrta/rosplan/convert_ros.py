"""Conversions between the plain cores' types and dhrta_msgs messages."""
from __future__ import annotations

from typing import List, Sequence, Tuple

import rospy
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import ActionDispatch, KnowledgeItem

from dhrta.rosplan.kb import EXPRESSION, Knowledge
from dhrta.rosplan.plan_parser import Dispatch


def key_values(pairs: Sequence[Tuple[str, str]]) -> List[KeyValue]:
    return [KeyValue(key=str(k), value=str(v)) for k, v in pairs]


def pairs(kvs) -> List[Tuple[str, str]]:
    return [(kv.key, kv.value) for kv in kvs]


def knowledge_to_msg(k: Knowledge) -> KnowledgeItem:
    """``initial_time`` (mission seconds, >= 0 on the wire: an earlier time is due now) as a ROS time;
    a metric's sense also goes to ``optimization`` (ROSPlan's field)."""
    return KnowledgeItem(knowledge_type=k.knowledge_type,
                         initial_time=rospy.Time.from_sec(max(0.0, float(k.initial_time))),
                         is_negative=bool(k.is_negative), instance_type=k.instance_type,
                         instance_name=k.instance_name, attribute_name=k.attribute_name,
                         values=key_values(k.values), function_value=float(k.function_value),
                         assign_op=int(k.assign_op),
                         optimization=k.attribute_name if k.knowledge_type == EXPRESSION else "")


def msg_to_knowledge(m: KnowledgeItem) -> Knowledge:
    name = m.attribute_name.strip()
    if m.knowledge_type == EXPRESSION and not name:
        name = m.optimization.strip()
    return Knowledge(knowledge_type=m.knowledge_type, instance_type=m.instance_type.strip(),
                     instance_name=m.instance_name.strip(), attribute_name=name,
                     values=[(k.strip(), v.strip()) for k, v in pairs(m.values)],
                     function_value=m.function_value, assign_op=m.assign_op, is_negative=m.is_negative,
                     initial_time=m.initial_time.to_sec())


def dispatch_to_msg(d: Dispatch) -> ActionDispatch:
    return ActionDispatch(action_id=d.action_id, plan_id=d.plan_id, name=d.name,
                          parameters=key_values(d.parameters), duration=d.duration,
                          dispatch_time=d.dispatch_time)


def msg_to_dispatch(m: ActionDispatch) -> Dispatch:
    return Dispatch(action_id=m.action_id, plan_id=m.plan_id, name=m.name, parameters=pairs(m.parameters),
                    duration=float(m.duration), dispatch_time=float(m.dispatch_time))
