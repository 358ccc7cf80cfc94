"""The one effect walker (dhrta.pddl.state) and the one number formatter (dhrta.pddl.numbers)."""
import pytest

from dhrta.pddl import parse_domain
from dhrta.pddl.numbers import pddl_number
from dhrta.pddl.state import EffectError, StateView, apply_changes, effect_changes

DOMAIN = """
(define (domain t)
  (:requirements :typing :durative-actions :fluents :conditional-effects)
  (:types robot place)
  (:predicates (at ?r - robot ?p - place) (lit ?p - place) (busy ?r - robot))
  (:functions (level ?r - robot) (count))
  (:durative-action go
    :parameters (?r - robot ?a - place ?b - place)
    :duration (= ?duration 4)
    :condition (at start (at ?r ?a))
    :effect (and (at start (not (at ?r ?a))) (at start (busy ?r))
                 (at end (not (busy ?r))) (at end (busy ?r))
                 (at end (at ?r ?b))
                 (at end (forall (?p - place) (when (lit ?p) (not (lit ?p)))))
                 (at end (assign (count) (level ?r)))
                 (at end (increase (level ?r) (* 2 ?duration))))))
"""


class Sets(StateView):
    def __init__(self, facts, fluents, objects):
        self.facts, self.fluents, self.objects = facts, fluents, objects

    def holds(self, atom):
        return tuple(atom) in self.facts

    def value(self, key):
        if tuple(key) not in self.fluents:
            raise ValueError("no value")
        return self.fluents[tuple(key)]

    def objects_of_type(self, t):
        return [o for o, ot in self.objects.items() if ot == t]


def test_effects_of_start_and_end_apply_deletes_before_adds_and_values_before_changes():
    d = parse_domain(DOMAIN)
    facts = {("at", "r1", "a"), ("lit", "a"), ("lit", "b")}
    fluents = {("level", "r1"): 1.0}
    view = Sets(facts, fluents, {"r1": "robot", "a": "place", "b": "place"})
    apply_changes(effect_changes(d, "go", ["r1", "a", "b"], "start", 4.0, view), facts, fluents)
    assert facts == {("busy", "r1"), ("lit", "a"), ("lit", "b")}
    ch = effect_changes(d, "go", ["r1", "a", "b"], "end", 4.0, view)
    apply_changes(ch, facts, fluents)
    # (busy r1) is both deleted and added at end: it holds; every lit place is unlit
    assert facts == {("busy", "r1"), ("at", "r1", "b")}
    # (count) takes the level from before the increase
    assert fluents == {("level", "r1"): 9.0, ("count",): 1.0}


def test_bad_actions_and_numeric_updates_are_effect_errors():
    d = parse_domain(DOMAIN)
    view = Sets(set(), {}, {})
    with pytest.raises(EffectError, match="unknown action 'fly'"):
        effect_changes(d, "fly", [], "end", 1.0, view)
    with pytest.raises(EffectError, match="takes 3 arguments"):
        effect_changes(d, "go", ["r1"], "end", 1.0, view)
    ch = effect_changes(d, "go", ["r1", "a", "b"], "start", 1.0, view)
    ch.numeric.append(("increase", ("level", "r2"), 1.0))
    with pytest.raises(EffectError, match=r"\(level r2\): increase of a function that has no value"):
        apply_changes(ch, set(), {})


@pytest.mark.parametrize("value,digits,text", [
    (2.0, None, "2"), (0.1 + 0.2, None, "0.3"), (-0.0, None, "0"), (1.5e16, None, "15000000000000000"),
    (1e-12, None, "0"), (12.345, 1, "12.3"), (12.96, 1, "13"), (0.0125, 4, "0.0125"), (1.0 / 3, 6, "0.333333"),
    (-2.5, None, "-2.5")])
def test_pddl_numbers_are_fixed_point_without_trailing_zeros(value, digits, text):
    assert pddl_number(value, digits) == text
