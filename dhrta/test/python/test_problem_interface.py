"""Problem interface core: the problem written from a knowledge base reads back equal."""
import os

import pytest
from support import small_kb

from dhrta.pddl import read_domain, read_problem
from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, KnowledgeBase
from dhrta.rosplan.problem_interface import ProblemError, build_problem, state_from_items, write_problem_file

HERE = os.path.dirname(os.path.abspath(__file__))
DOMAIN = os.path.join(HERE, "..", "..", "..", "pddl", "dhrta_auv.pddl")
PROBLEM = os.path.join(HERE, "data", "rosplan", "auv1_small.pddl")




def test_round_trip_through_the_writer(tmp_path):
    kb = small_kb()
    path = str(tmp_path / "auv1" / "problem.pddl")
    text = write_problem_file(build_problem(kb.domain.name, kb.state, "auv1_problem"), path)
    assert open(path).read() == text
    back = read_problem(path, kb.domain)
    orig = read_problem(PROBLEM, kb.domain)
    assert back.objects == orig.objects
    assert set(back.facts()) == set(orig.facts())
    assert back.fluents() == orig.fluents()
    assert set(back.goal_literals()) == set(orig.goal_literals())
    assert back.metric == orig.metric
    # atomic write leaves no temporary file behind
    assert os.listdir(str(tmp_path / "auv1")) == ["problem.pddl"]


def test_changed_state_is_what_is_written(tmp_path):
    kb = small_kb()
    assert kb.apply_action("navigation", ["auv1", "start", "poi2"], "start", 1.0)[0]
    assert kb.apply_action("navigation", ["auv1", "start", "poi2"], "end", 1.0)[0]
    back = read_problem(write_problem_file(build_problem(kb.domain.name, kb.state, "p"),
                                           str(tmp_path / "p.pddl")) and str(tmp_path / "p.pddl"), kb.domain)
    assert ("at", "auv1", "poi2") in back.facts()
    assert ("at", "auv1", "start") not in back.facts()
    assert back.fluents()[("energy", "auv1")] == pytest.approx(20 - 1.91)


def test_tils_are_shifted_to_now_and_past_ones_dropped():
    kb = small_kb()
    assert kb.update(ADD_KNOWLEDGE, Knowledge.fact("poi_available", ["poi1"], negative=True, time=100.0))[0]
    assert kb.update(ADD_KNOWLEDGE, Knowledge.fact("poi_available", ["poi2"], negative=True, time=20.0))[0]
    prob = build_problem(kb.domain.name, kb.state, "p", now=30.0)
    assert prob.tils() == [(70.0, ("not", ("poi_available", "poi1")))]


def test_no_goals_is_an_error_not_an_empty_problem():
    kb = small_kb()
    kb.state.goals = []
    with pytest.raises(ProblemError, match="no goals"):
        build_problem(kb.domain.name, kb.state, "p")


def test_bad_problem_name_is_refused():
    kb = small_kb()
    with pytest.raises(ProblemError, match="problem name"):
        build_problem(kb.domain.name, kb.state, "auv 1; rm")


def test_state_from_query_answers_equals_the_kb_state():
    kb = small_kb()
    kb.update(ADD_KNOWLEDGE, Knowledge.fact("poi_available", ["poi1"], negative=True, time=100.0))
    st = state_from_items(kb.instances(), kb.propositions(), kb.functions(), kb.goals(), kb.timed_knowledge(),
                          kb.state.metric)
    a = build_problem(kb.domain.name, st, "p")
    b = build_problem(kb.domain.name, kb.state, "p")
    assert a == b
