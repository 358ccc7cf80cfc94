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


def test_unknown_requirement_and_duplicate_object_are_named():
    msg = _err("(define (problem t) (:domain d) (:requirements :typing :foo-bar)\n  (:objects o1 - thing)"
               " (:goal (p o1)))")
    assert msg.startswith("t.pddl:1:56:") and "unknown requirement ':foo-bar'" in msg
    with pytest.raises(PddlError) as exc:
        parse_domain(DOMAIN_TEXT.replace("(:types thing)", "(:requirements :strips :typo)\n  (:types thing)"), "d.pddl")
    assert str(exc.value).startswith("d.pddl:2:") and "unknown requirement ':typo'" in str(exc.value)
    assert parse_domain(DOMAIN_TEXT.replace("(:types thing)", "(:requirements :STRIPS :Typing)\n  (:types thing)"),
                        "d.pddl").requirements == (":strips", ":typing")
    msg = _err("(define (problem t) (:domain d)\n  (:objects o1 o2 - thing\n    o1 - thing)\n  (:goal (p o1)))")
    assert msg.startswith("t.pddl:3:5:") and "duplicate object 'o1': declared twice" in msg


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


# -- the PDDL 2.1 (levels 1-3) + TIL constructs other people's files use ---------------------

EITHER_DOMAIN = """; a comment before the define
(define (domain Shop) ; comments anywhere
  (:requirements :typing :durative-actions :fluents :duration-inequalities)
  (:types Crate - (either box thing) thing box - object vehicle place) ; declared after use
  (:constants depot - place)
  (:predicates (at ?x - (either vehicle crate) ?p - place) (loaded ?c -crate ?v -vehicle)
               (free ?p))
  (:functions (load ?v - (either vehicle crate)) (speed) -number)
  (:durative-action Carry
    :parameters (?v - vehicle ?c -crate ?from ?to - place)
    :duration (and (>= ?duration 2) (<= ?duration (* 2.5 (speed))))
    :condition (and (at start (at ?v ?from)) (at start (>= (load ?v) ?duration))
                    (over all (free ?to)) (at end (> ?duration -1)))
    :effect (and (at start (not (at ?v ?from))) (at end (at ?v ?to))
                 (at end (assign (load ?c) ?duration)) (at start (scale-up (load ?v) 2))
                 (at end (scale-down (load ?v) 2)) (at end (decrease (load ?v) -1.5))
                 (increase (load ?c) (* #t 0.5)))))
"""

EITHER_PROBLEM = """(define (problem P1) (:domain SHOP)
  (:objects V1 - vehicle c1 - crate p1 p2 - place odd - (either vehicle place) loose)
  (:init (at v1 p1) (at c1 depot) (= (load v1) -2) (= (load c1) 0.5) (= (speed) 3)
         (FREE p2) (at 10 (not (free p2))))
  (:goal (and (at v1 p2)))
  (:metric minimize (+ (* 2 (total-time)) (load v1))))
"""


def test_either_types_everywhere_with_planner_side_semantics():
    d = parse_domain(EITHER_DOMAIN, "shop.pddl")
    assert d.name == "shop"
    assert d.types == {"crate": "(either box thing)", "thing": "object", "box": "object", "vehicle": "object",
                       "place": "object"}
    assert d.predicates["at"].params == (("?x", "(either vehicle crate)"), ("?p", "place"))
    assert d.functions["load"].params == (("?v", "(either vehicle crate)"),)
    # a crate is a box and a thing; an (either ...) parameter takes any of its types
    assert d.is_subtype("crate", "box") and d.is_subtype("crate", "thing")
    assert d.is_subtype("crate", "(either vehicle crate)") and d.is_subtype("vehicle", "(either vehicle crate)")
    assert not d.is_subtype("place", "(either vehicle crate)")
    p = parse_problem(EITHER_PROBLEM, "p1.pddl", d)
    assert p.objects == {"v1": "vehicle", "c1": "crate", "p1": "place", "p2": "place",
                         "odd": "(either vehicle place)", "loose": "object"}
    assert p.objects_of_type(d, "(either vehicle crate)") == ["v1", "c1", "odd"]
    assert p.objects_of_type(d, "place") == ["depot", "p1", "p2", "odd"]
    bad = EITHER_PROBLEM.replace("(at c1 depot)", "(at p1 depot)")
    with pytest.raises(PddlError) as exc:
        parse_problem(bad, "p1.pddl", d)
    assert str(exc.value).startswith("p1.pddl:3:25:") and "expects '(either vehicle crate)'" in str(exc.value)
    # written back, it reads to the same model
    assert parse_domain(write_domain(d)) == d
    assert parse_problem(write_problem(p), "w", d) == p


def test_glued_hyphen_negative_numbers_and_durations():
    d = parse_domain(EITHER_DOMAIN, "shop.pddl")
    assert d.predicates["loaded"].params == (("?c", "crate"), ("?v", "vehicle"))
    assert d.functions["speed"].type == "number"
    carry = d.action("carry")
    assert carry.params == (("?v", "vehicle"), ("?c", "crate"), ("?from", "place"), ("?to", "place"))
    assert carry.duration == ("and", (">=", "?duration", "2"), ("<=", "?duration", ("*", "2.5", ("speed",))))
    assert ("at", "end", (">", "?duration", "-1")) in carry.condition
    assert ("at", "end", ("assign", ("load", "?c"), "?duration")) in carry.effect
    assert ("at", "end", ("decrease", ("load", "?v"), "-1.5")) in carry.effect
    p = parse_problem(EITHER_PROBLEM, "p1.pddl", d)
    assert p.fluents()[("load", "v1")] == -2.0
    assert p.tils() == [(10.0, ("not", ("free", "p2")))]
    assert p.metric == ("minimize", ("+", ("*", "2", ("total-time",)), ("load", "v1")))


def test_names_that_look_like_numbers_are_not_numbers():
    from dhrta.pddl.model import is_number
    assert all(is_number(x) for x in ("3", "-1", "0.5", ".5", "-2.", "1e3"))
    assert not any(is_number(x) for x in ("inf", "nan", "infinity", "1_000", "-", "x1", ""))


def test_partly_typed_lists_and_untyped_domains():
    d = parse_domain("(define (domain u) (:predicates (p ?x ?y - t ?z)) (:types t)"
                     "(:action a :parameters (?a ?b) :precondition (p ?a ?b ?a) :effect (not (p ?a ?b ?a))))")
    assert d.predicates["p"].params == (("?x", "t"), ("?y", "t"), ("?z", "object"))
    assert d.action("a").params == (("?a", "object"), ("?b", "object"))
    p = parse_problem("(define (problem q) (:domain u) (:objects a b - t c) (:init (p a b c)) (:goal (p a b c)))",
                      "q", d)
    assert p.objects == {"a": "t", "b": "t", "c": "object"}


def test_a_type_under_two_parents_is_a_subtype_of_both():
    d = parse_domain("(define (domain m) (:types area - object area - surface other - place area - place)"
                     " (:predicates (p ?x - area)))")
    assert d.types["area"] == "(either surface place)"
    assert d.is_subtype("area", "surface") and d.is_subtype("area", "place") and d.types["surface"] == "object"
    assert parse_domain(write_domain(d)) == d


def _unsupported(text, kind="problem", domain=None):
    from dhrta.pddl.sexpr import PddlUnsupported
    with pytest.raises(PddlUnsupported) as exc:
        if kind == "domain":
            parse_domain(text, "x.pddl")
        else:
            parse_problem(text, "x.pddl", domain)
    return str(exc.value)


def test_constructs_beyond_pddl21_are_refused_with_their_position():
    d = parse_domain(DOMAIN_TEXT, "d.pddl")
    assert _unsupported(_problem("  (:init (p o1))\n  (:goal (p o1))\n  (:constraints (always (p o1)))"),
                        domain=d) == "unsupported: :constraints (PDDL 3) at x.pddl:5:3"
    text = _problem("  (:init (p o1))\n  (:goal (and (p o1) (preference g1 (q o1 o2))))")
    for dom in (d, None):  # also when the problem is read without its domain
        assert _unsupported(text, domain=dom) == "unsupported: (preference ...) (PDDL 3) at x.pddl:4:22"
    assert _unsupported(_problem("  (:goal (p o1))\n  (:metric minimize (is-violated g1))"), domain=d) \
        == "unsupported: (is-violated ...) (PDDL 3) at x.pddl:4:21"
    assert _unsupported(DOMAIN_TEXT.replace("(:action a", "(:derived (r ?x) (p ?x))\n  (:action a"),
                        "domain") == "unsupported: :derived (PDDL 2.2) at x.pddl:4:3"
    for sec in ("process", "event"):
        msg = _unsupported(DOMAIN_TEXT.replace("(:action a", "(:%s e :parameters ())\n  (:action a" % sec), "domain")
        assert msg == "unsupported: :%s (PDDL+) at x.pddl:4:3" % sec
    msg = _unsupported(DOMAIN_TEXT.replace(":precondition (p ?x)", ":precondition (preference z (p ?x))"), "domain")
    assert msg == "unsupported: (preference ...) (PDDL 3) at x.pddl:4:53"


@pytest.mark.parametrize("text,where,what", [
    ("(define (domain d) (:predicates (p ?x - (either))))", "1:41", "(either) needs at least one type"),
    ("(define (domain d) (:predicates (p ?x - (one two))))", "1:41", "expected a type name or (either ...)"),
    ("(define (domain d) (:predicates ((p) ?x)))", "1:34", "expected a predicate name"),
    ("(define (domain d) ((:types a)))", "1:21", "expected a section keyword"),
    ("(define (domain d) (:predicates (p)) (:action a :parameters () :effect (not ())))", "1:77",
     "expected an atom"),
    ("(define (domain d) (:functions (f)) (:action a :parameters () :effect (increase ((f)) 1)))", "1:82",
     "expected a function or an arithmetic operator, found (f)"),
    ("(define (domain d) (:types a) (:types b - (either a c)) (:predicates (p ?x - c)))", "", ""),
    ("(define (domain d)" + "(" * 300 + ")" * 301, "1:218", "nested more than 200 deep"),
])
def test_malformed_input_is_a_pddl_error_with_a_position(text, where, what):
    if not what:  # accepted: c is declared by its use as a parent
        assert parse_domain(text).types["c"] == "object"
        return
    with pytest.raises(PddlError) as exc:
        parse_domain(text, "m.pddl")
    assert str(exc.value).startswith("m.pddl:%s:" % where) and what in str(exc.value)


def test_latin1_comments_are_read(tmp_path):
    path = tmp_path / "d.pddl"
    path.write_bytes(b"; r\xe9sum\xe9 (Latin-1)\n(define (domain d) (:predicates (p)))\n")
    assert read_domain(str(path)).predicates["p"].arity == 0
    path.write_bytes(b"\xef\xbb\xbf(define (domain d) (:predicates (p)))\n")  # UTF-8 byte-order mark
    assert read_domain(str(path)).name == "d"


def test_errors_keep_their_position_through_pickling():
    import pickle
    from dhrta.pddl import PddlUnsupported
    e = pickle.loads(pickle.dumps(PddlUnsupported(":constraints", "PDDL 3", "p.pddl", 75, 3)))
    assert str(e) == "unsupported: :constraints (PDDL 3) at p.pddl:75:3" and (e.line, e.col) == (75, 3)
    e = pickle.loads(pickle.dumps(PddlError("bad", "d.pddl", 2, 4)))
    assert str(e) == "d.pddl:2:4: bad" and e.message == "bad"


def _large_problem(extra: str = "") -> str:
    """A problem of our domain longer than the plain-read threshold (distances
    padded in, a glued hyphen and mixed case kept), ``extra`` added to :init."""
    from dhrta.pddl.parser import PLAIN_READ_CHARS
    wps = ["wp%d" % i for i in range(60)]
    dists = "\n".join("    (= (DISTANCE %s %s) %d.5) ; padding" % (a, b, i + j)
                      for i, a in enumerate(wps) for j, b in enumerate(wps) if a != b)
    text = ("(define (problem Big) (:domain dhrta_auv)\n"
            "  (:objects %s -waypoint auv1 - auv)\n"
            "  (:init (at auv1 wp0)\n%s\n%s\n  )\n"
            "  (:goal (and (at auv1 wp3))))\n") % (" ".join(wps), extra, dists)
    assert len(text) > PLAIN_READ_CHARS
    return text


def test_large_problems_read_without_positions_give_the_same_problem():
    from dhrta.pddl import parser
    d = read_domain(OUR_DOMAIN)
    text = _large_problem()
    fast = parse_problem(text, "big.pddl", d)
    slow = parser._parse_problem(text, "big.pddl", d)
    assert fast == slow
    assert fast.objects["wp7"] == "waypoint"
    assert fast.fluents()[("distance", "wp1", "wp2")] == 3.5


def test_large_problems_still_name_the_line_and_column_of_an_error():
    d = read_domain(OUR_DOMAIN)
    text = _large_problem("    (at auv1 nowhere)")
    with pytest.raises(PddlError) as exc:
        parse_problem(text, "big.pddl", d)
    assert exc.value.line == 4 and exc.value.col == 14
    assert "nowhere" in str(exc.value)
