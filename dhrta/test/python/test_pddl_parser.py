"""PDDL reader/writer: round trips, positions of errors, case and comments."""
import glob
import os

import pytest

from dhrta.pddl import (PddlError, parse_domain, parse_problem, read_domain, read_problem,
                        write_domain, write_problem)
from dhrta.pddl.model import Problem

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DATA = os.path.join(HERE, "data", "pddl")
OUR_DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "pddl", "examples", "*.pddl")))
STYLES = [("survey_domain.pddl", "survey_problem.pddl"), ("workshop_domain.pddl", "workshop_problem.pddl")]


def test_our_domain_round_trips():
    d = read_domain(OUR_DOMAIN)
    assert {a.name for a in d.actions} >= {"navigation", "take_image", "turn_valve"}
    again = parse_domain(write_domain(d), "written")
    assert again == d


@pytest.mark.parametrize("path", EXAMPLES, ids=os.path.basename)
def test_example_problems_round_trip(path):
    d = read_domain(OUR_DOMAIN)
    p = read_problem(path, d)
    assert p.goal_literals()
    again = parse_problem(write_problem(p), "written", d)
    assert again == p


@pytest.mark.parametrize("dom,prob", STYLES)
def test_style_variants_round_trip(dom, prob):
    d = read_domain(os.path.join(DATA, dom))
    p = read_problem(os.path.join(DATA, prob), d)
    assert parse_domain(write_domain(d)) == d
    assert parse_problem(write_problem(p), "w", d) == p


def test_case_comments_types_and_durations_are_read():
    d = read_domain(os.path.join(DATA, "survey_domain.pddl"))
    assert d.name == "survey"
    assert d.types["rover"] == "vehicle" and d.is_subtype("rover", "object")
    assert d.constants == {"base": "place"}
    drill = d.action("drill")
    assert drill.duration == ("and", (">=", "?duration", "20"), ("<=", "?duration", "40"))
    move = d.action("move")
    assert ("at", "end", ("decrease", ("battery", "?r"), ("*", "0.01", "?duration"))) in move.effect
    assert d.functions["photos_taken"].arity == 0
    p = read_problem(os.path.join(DATA, "survey_problem.pddl"), d)
    assert p.objects["r1"] == "rover"
    assert ("at", "r1", "base") in p.facts()
    assert p.fluents()[("photo_time", "cam3")] == 6.0
    assert p.tils() == [(50.0, ("soft_ground", "p2"))]
    assert p.metric == ("minimize", ("total-time",))


def test_timed_initial_literals_of_the_example():
    d = read_domain(OUR_DOMAIN)
    p = read_problem(os.path.join(ROOT, "pddl", "examples", "time_window.pddl"), d)
    tils = p.tils()
    assert (600.0, ("poi_available", "poi5")) in tils
    assert (1400.0, ("not", ("poi_available", "poi5"))) in tils


DOMAIN_TEXT = """(define (domain d)
  (:types thing)
  (:predicates (p ?x - thing) (q ?x ?y - thing))
  (:action a :parameters (?x - thing) :precondition (p ?x) :effect (q ?x ?x)))
"""


def _problem(body):
    return "(define (problem t) (:domain d)\n  (:objects o1 o2 - thing)\n" + body + ")\n"


def _err(text, domain=True):
    d = parse_domain(DOMAIN_TEXT, "d.pddl") if domain else None
    with pytest.raises(PddlError) as exc:
        parse_problem(text, "t.pddl", d)
    return str(exc.value)


def test_syntax_error_names_file_line_col():
    msg = _err("(define (problem t) (:domain d)\n  (:init (p o1)\n  (:goal (p o1)))\n")
    assert msg.startswith("t.pddl:1:1:") and "unclosed" in msg
    with pytest.raises(PddlError) as exc:
        parse_domain("(define (domain d))\n   )", "x.pddl")
    assert str(exc.value).startswith("x.pddl:2:4:")


def test_undefined_predicate_in_goal_has_its_position():
    msg = _err(_problem("  (:init (p o1))\n  (:goal (and (p o1)\n     (r o2)))"))
    assert msg.startswith("t.pddl:5:7:") and "undefined predicate 'r'" in msg


def test_undefined_object_and_arity_and_type_errors():
    assert "t.pddl:3:20: undefined object 'o3'" in _err(_problem("  (:init (p o1) (p o3))\n  (:goal (p o1))"))
    msg = _err(_problem("  (:init (q o1))\n  (:goal (p o1))"))
    assert msg.startswith("t.pddl:3:10:") and "takes 2 argument(s), given 1" in msg
    msg = _err("(define (problem t) (:domain d) (:objects o1 - gadget) (:goal (p o1)))")
    assert "undefined type 'gadget'" in msg
    msg = _err(_problem("  (:goal (p ?x))"))
    assert "undefined variable ?x" in msg


def test_domain_errors_have_positions():
    with pytest.raises(PddlError) as exc:
        parse_domain(DOMAIN_TEXT.replace(":effect (q ?x ?x)", ":effect (z ?x)"), "d.pddl")
    assert str(exc.value).startswith("d.pddl:4:") and "undefined predicate 'z'" in str(exc.value)
    with pytest.raises(PddlError) as exc:
        parse_domain(DOMAIN_TEXT.replace("(p ?x) :effect", "(p ?y) :effect"), "d.pddl")
    assert "undefined variable ?y" in str(exc.value)


def test_missing_file_is_a_pddl_error():
    with pytest.raises(PddlError) as exc:
        read_domain("/nonexistent/domain.pddl")
    assert "/nonexistent/domain.pddl" in str(exc.value)


def test_writer_refuses_invalid_names():
    p = Problem(name="t", domain_name="d", objects={"bad name": "thing"}, goal=("and",))
    with pytest.raises(ValueError) as exc:
        write_problem(p)
    assert "not a valid PDDL identifier" in str(exc.value)


def test_writer_refuses_invalid_names_in_facts_and_goals():
    p = Problem(name="t", domain_name="d", objects={"o1": "thing"}, init=(("p", "o1;x"),), goal=("and",))
    with pytest.raises(ValueError):
        write_problem(p)
    p = Problem(name="t", domain_name="d", objects={"o1": "thing"}, goal=("and", ("p", "o(1")))
    with pytest.raises(ValueError):
        write_problem(p)
