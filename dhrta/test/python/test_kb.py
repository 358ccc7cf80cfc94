"""Knowledge base core: loading, checked updates, queries, effects of actions."""
import os

import pytest
from support import small_kb
from ci_deps import import_required

from dhrta.pddl import read_domain, read_problem
from dhrta.rosplan.kb import (ADD_GOAL, ADD_KNOWLEDGE, ADD_METRIC, DECREASE, FACT, INCREASE, REMOVE_GOAL,
                              REMOVE_KNOWLEDGE, REMOVE_METRIC, Knowledge, KnowledgeBase, Update, ground_effects)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..", "..")
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
PROBLEM = os.path.join(HERE, "data", "rosplan", "auv1_small.pddl")




def test_load_problem_fills_state():
    kb = small_kb()
    assert ("at", "auv1", "start") in kb.state.facts
    assert kb.value(("energy", "auv1")) == 20.0
    assert (True, ("image_taken", "poi2")) in kb.state.goals
    assert kb.state.metric == ("minimize", ("total-time",))
    assert ("auv1", "auv") in kb.instances("auv")
    assert not kb.goals_achieved()


def test_propositions_use_domain_parameter_names_as_keys():
    kb = small_kb()
    items = kb.propositions("at")
    assert len(items) == 1
    assert items[0].values == [("auv", "auv1"), ("wp", "start")]
    assert len(kb.propositions("")) == len(kb.state.facts)
    assert kb.functions("speed")[0].function_value == 1.5
    assert {g.attribute_name for g in kb.goals()} == {"image_taken", "structure_identified"}


def test_update_adds_and_removes_a_fact_by_keys_or_position():
    kb = small_kb()
    ok, msg = kb.update(ADD_KNOWLEDGE, Knowledge.fact("at", ["poi1", "auv1"], keys=["wp", "auv"]))
    assert ok, msg
    assert ("at", "auv1", "poi1") in kb.state.facts
    ok, msg = kb.update(REMOVE_KNOWLEDGE, Knowledge.fact("at", ["auv1", "poi1"]))
    assert ok, msg
    assert ("at", "auv1", "poi1") not in kb.state.facts
    assert ("at", "auv1", "start") in kb.state.facts


def test_remove_with_partial_arguments_removes_every_match():
    kb = small_kb()
    ok, msg = kb.update(REMOVE_KNOWLEDGE, Knowledge.fact("poi_available", []))
    assert ok, msg
    assert not kb.propositions("poi_available")
    ok, msg = kb.update(REMOVE_KNOWLEDGE, Knowledge.fact("at", ["auv1"], keys=["auv"]))
    assert ok, msg
    assert not kb.propositions("at")


@pytest.mark.parametrize("item, words", [
    (Knowledge.fact("flying", ["auv1"]), "unknown predicate 'flying'"),
    (Knowledge.fact("at", ["auv1"]), "takes 2 arguments"),
    (Knowledge.fact("at", ["auv1", "nowhere"]), "unknown object 'nowhere'"),
    (Knowledge.fact("at", ["poi1", "poi2"]), "object 'poi1' of type 'waypoint' cannot be ?auv - auv"),
    (Knowledge.fact("at", ["auv1", "poi1"], keys=["robot", "wp"]), "no parameter 'robot'"),
    (Knowledge.function("speedd", ["auv1"], 2.0), "unknown function 'speedd'"),
    (Knowledge.instance("auv9", "submarine"), "unknown type 'submarine'"),
    (Knowledge.instance("9auv", "auv"), "not a valid PDDL identifier"),
])
def test_bad_updates_are_refused_with_a_message(item, words):
    kb = small_kb()
    before = (dict(kb.state.facts), dict(kb.state.fluents), dict(kb.state.instances))
    ok, msg = kb.update(ADD_KNOWLEDGE, item)
    assert not ok
    assert words in msg
    assert before == (dict(kb.state.facts), dict(kb.state.fluents), dict(kb.state.instances))


def test_update_array_is_all_or_nothing():
    kb = small_kb()
    ok, msg = kb.update_array([Update(ADD_KNOWLEDGE, Knowledge.fact("at", ["auv1", "poi1"])),
                               Update(ADD_KNOWLEDGE, Knowledge.fact("at", ["auv1", "mars"]))])
    assert not ok and "update 1" in msg and "mars" in msg
    assert ("at", "auv1", "poi1") not in kb.state.facts


def test_functions_assign_increase_decrease():
    kb = small_kb()
    assert kb.update(ADD_KNOWLEDGE, Knowledge.function("data", ["auv1"], 2, op=INCREASE))[0]
    assert kb.value(("data", "auv1")) == 2.0
    assert kb.update(ADD_KNOWLEDGE, Knowledge.function("energy", ["auv1"], 5, op=DECREASE))[0]
    assert kb.value(("energy", "auv1")) == 15.0
    ok, msg = kb.update(ADD_KNOWLEDGE, Knowledge.function("distance", ["poi1", "poi1"], 1, op=INCREASE))
    assert not ok and "no value" in msg


def test_goals_add_remove_and_achieved():
    kb = small_kb()
    assert kb.update(ADD_GOAL, Knowledge.fact("valve_turned", ["poi1"]))[0]
    assert len(kb.goals()) == 3
    assert kb.update(REMOVE_GOAL, Knowledge.fact("valve_turned", ["poi1"]))[0]
    assert kb.update(ADD_KNOWLEDGE, Knowledge.fact("image_taken", ["poi2"]))[0]
    assert kb.update(ADD_KNOWLEDGE, Knowledge.fact("structure_identified", ["poi2"]))[0]
    assert kb.goals_achieved()


def test_removing_an_instance_removes_what_names_it():
    kb = small_kb()
    assert kb.update(REMOVE_KNOWLEDGE, Knowledge.instance("poi2", ""))[0]
    assert not [f for f in kb.state.facts if "poi2" in f]
    assert not [g for _, g in kb.state.goals if "poi2" in g]
    assert not [k for k in kb.state.fluents if "poi2" in k]


def test_timed_initial_literals_and_advance_time():
    kb = small_kb()
    assert kb.update(ADD_KNOWLEDGE, Knowledge.fact("poi_available", ["poi2"], negative=True, time=50.0))[0]
    items = kb.timed_knowledge()
    assert len(items) == 1 and items[0].initial_time == 50.0 and items[0].is_negative
    assert kb.advance_time(10.0) == 0
    assert kb.holds(("poi_available", "poi2"))
    assert kb.advance_time(50.0) == 1
    assert not kb.holds(("poi_available", "poi2"))
    assert not kb.timed_knowledge()


def test_metric_add_and_remove():
    kb = small_kb()
    assert kb.update(REMOVE_METRIC, Knowledge(FACT))[0]
    assert kb.state.metric is None
    ok, msg = kb.update(ADD_METRIC, Knowledge(3, attribute_name="minimize", values=[("", "(total-time)")]))
    assert ok, msg
    assert kb.state.metric == ("minimize", ("total-time",))
    ok, msg = kb.update(ADD_METRIC, Knowledge(3, attribute_name="fastest", values=[("", "(total-time)")]))
    assert not ok and "minimize or maximize" in msg


def test_navigation_effects_at_start_and_end():
    kb = small_kb()
    ok, msg = kb.apply_action("navigation", ["auv1", "start", "poi2"], "start", 127.3)
    assert ok, msg
    assert not kb.holds(("at", "auv1", "start"))
    assert not kb.holds(("available", "auv1"))
    assert kb.value(("energy", "auv1")) == pytest.approx(20 - 191 * 0.01)
    assert not kb.holds(("at", "auv1", "poi2"))
    ok, msg = kb.apply_action("navigation", ["auv1", "start", "poi2"], "end", 127.3)
    assert ok, msg
    assert kb.holds(("at", "auv1", "poi2")) and kb.holds(("available", "auv1"))
    # energy is changed at start only
    assert kb.value(("energy", "auv1")) == pytest.approx(20 - 191 * 0.01)


def test_effects_assign_and_increase_and_goal():
    kb = small_kb()
    assert kb.apply_action("take_image", ["auv1", "poi2", "camera_auv1"], "end", 10)[0]
    assert kb.holds(("image_taken", "poi2"))
    assert kb.value(("data", "auv1")) == 1.0
    assert kb.apply_action("broadcast_data", ["auv1", "surface1"], "end", 10)[0]
    assert kb.value(("data", "auv1")) == 0.0


def test_ground_effects_order_deletes_before_adds():
    kb = small_kb()
    ups = ground_effects(kb.domain, "turn_valve", ["auv1", "poi1", "arm_auv1", "valve_closed", "valve_open"],
                         "start", 30, kb)
    assert [u.update_type for u in ups] == [REMOVE_KNOWLEDGE, REMOVE_KNOWLEDGE]
    ups = ground_effects(kb.domain, "turn_valve", ["auv1", "poi1", "arm_auv1", "valve_closed", "valve_open"],
                         "end", 30, kb)
    assert {(u.knowledge.attribute_name,) + u.knowledge.args() for u in ups} == {
        ("valve_in_state", "poi1", "valve_open"), ("valve_turned", "poi1"), ("available", "auv1")}


def test_apply_action_refuses_unknown_action_or_arity():
    kb = small_kb()
    ok, msg = kb.apply_action("teleport", ["auv1"], "end")
    assert not ok and "unknown action 'teleport'" in msg
    ok, msg = kb.apply_action("navigation", ["auv1"], "end")
    assert not ok and "takes 3 arguments" in msg


def test_clear_empties_everything():
    kb = small_kb()
    kb.clear()
    assert not kb.propositions() and not kb.functions() and not kb.goals() and not kb.instances()


def test_updates_from_problem_load_an_empty_kb_to_the_same_state():
    from dhrta.rosplan.kb import updates_from_problem
    kb = small_kb()
    kb.update(ADD_KNOWLEDGE, Knowledge.fact("poi_available", ["poi1"], negative=True, time=100.0))
    from dhrta.rosplan.problem_interface import build_problem
    prob = build_problem(kb.domain.name, kb.state, "p")
    fresh = KnowledgeBase(kb.domain)
    ok, msg = fresh.update_array(updates_from_problem(kb.domain, prob))
    assert ok, msg
    assert fresh.state.instances == kb.state.instances
    assert set(fresh.state.facts) == set(kb.state.facts)
    assert fresh.state.fluents == kb.state.fluents
    assert fresh.state.tils == kb.state.tils
    assert fresh.state.goals == kb.state.goals
    assert fresh.state.metric == kb.state.metric


def test_knowledge_messages_round_trip():
    convert = import_required("dhrta.rosplan.convert_ros", "dhrta_msgs (its Python modules)")
    k = Knowledge.function("energy", ["auv1"], 12.5, op=DECREASE, keys=["auv"])
    back = convert.msg_to_knowledge(convert.knowledge_to_msg(k))
    assert back == k


def test_failed_action_releases_only_its_locks():
    kb = small_kb()
    nav = ["auv1", "start", "poi2"]
    assert kb.apply_action("navigation", nav, "start", 127.3)[0]
    energy = kb.value(("energy", "auv1"))
    assert kb.apply_action("navigation", nav, "failed", 127.3)[0]
    assert kb.holds(("available", "auv1"))           # re-added: deleted at start, added at end
    assert not kb.holds(("at", "auv1", "start"))     # not re-added: the robot left
    assert not kb.holds(("at", "auv1", "poi2"))
    assert kb.value(("energy", "auv1")) == energy   # spent energy stays spent
    ups = ground_effects(kb.domain, "take_image", ["auv1", "poi2", "camera_auv1"], "failed", 10, kb)
    assert [(u.update_type, u.knowledge.attribute_name) for u in ups] == [(ADD_KNOWLEDGE, "available")]


def test_from_files_names_file_and_line_of_a_domain_error():
    from dhrta.pddl import PddlError
    from dhrta.rosplan.kb import KnowledgeError
    bad = os.path.join(HERE, "data", "rosplan", "bad_domain.pddl")
    with pytest.raises(PddlError, match=r"bad_domain.pddl:8:33: undefined predicate 'moved'"):
        KnowledgeBase.from_files(bad)
    kb = KnowledgeBase.from_files(DOMAIN, PROBLEM)
    assert kb.holds(("at", "auv1", "start"))
    other = os.path.join(ROOT, "dhrta", "test", "python", "data", "rosplan", "auv2_small.pddl")
    assert KnowledgeBase.from_files(DOMAIN, other).holds(("at", "auv2", "start"))
    with pytest.raises((PddlError, KnowledgeError)):
        KnowledgeBase.from_files(DOMAIN, bad)
