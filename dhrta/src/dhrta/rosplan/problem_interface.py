"""Problem interface core: a PDDL problem from a knowledge base's state (no ROS inside).

The ROS node (:mod:`.problem_interface_ros`) fills a :class:`~.kb.State` from the
knowledge base's services and calls :func:`build_problem` and
:func:`write_problem_file`; tests and the offline tools call them on a
:class:`~.kb.KnowledgeBase`'s state directly.
"""
from __future__ import annotations

import os
from typing import Iterable, Optional, Tuple

from dhrta.pddl.model import Problem, check_name
from dhrta.pddl.writer import atomic_write, write_problem
from dhrta.pddl.numbers import pddl_number
from dhrta.rosplan.kb import Knowledge, State

__all__ = ["ProblemError", "build_problem", "write_problem_file", "state_from_items"]

#: decimals of the numbers a problem is written with from a knowledge base
KB_DIGITS = 6


class ProblemError(ValueError):
    """The state cannot be written as a problem (no goals, a bad name)."""


def build_problem(domain_name: str, state: State, name: str, now: float = 0.0,
                  requirements: Tuple[str, ...] = (), allow_no_goals: bool = False) -> Problem:
    """The problem of ``state``: its instances, facts, function values and the TILs
    still to come, shifted so that ``now`` is time 0 (TILs at or before ``now``
    are dropped: the knowledge base applies them when their time comes), its
    goals and metric.

    Raises ProblemError when there is no goal (unless ``allow_no_goals``) or a
    name is not a PDDL identifier.
    """
    try:
        pname = check_name(name, "problem name")
        dname = check_name(domain_name, "domain name")
        for o, t in state.instances.items():
            check_name(o, "object")
            check_name(t, "type")
    except ValueError as exc:
        raise ProblemError(str(exc)) from exc
    if not state.goals and not allow_no_goals:
        raise ProblemError("the knowledge base has no goals: nothing to plan")
    init = [tuple(f) for f in state.facts]
    init += [("=", tuple(k), pddl_number(v, KB_DIGITS)) for k, v in state.fluents.items()]
    for t, lit in sorted(state.tils, key=lambda e: e[0]):
        if t - now > 1e-9:
            init.append(("at", pddl_number(t - now, KB_DIGITS), lit))
    goal = ("and",) + tuple(g if positive else ("not", g) for positive, g in state.goals)
    return Problem(name=pname, domain_name=dname, requirements=tuple(requirements),
                   objects=dict(state.instances), init=tuple(init), goal=goal, metric=state.metric)


def write_problem_file(problem: Problem, path: str) -> str:
    """Write ``problem`` to ``path`` atomically (directories made); its text."""
    try:
        text = write_problem(problem)
    except ValueError as exc:
        raise ProblemError(str(exc)) from exc
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    atomic_write(path, text)
    return text


def state_from_items(instances: Iterable[Tuple[str, str]], facts: Iterable[Knowledge],
                     functions: Iterable[Knowledge], goals: Iterable[Knowledge],
                     timed: Iterable[Knowledge] = (), metric: Optional[object] = None) -> State:
    """A State from the answers of the knowledge base's query services."""
    st = State(instances=dict(instances))
    for k in facts:
        if not k.is_negative:
            st.facts[(k.attribute_name,) + k.args()] = None
    for k in functions:
        st.fluents[(k.attribute_name,) + k.args()] = float(k.function_value)
    for k in goals:
        st.goals.append((not k.is_negative, (k.attribute_name,) + k.args()))
    for k in timed:
        atom = (k.attribute_name,) + k.args()
        st.tils.append((float(k.initial_time), ("not", atom) if k.is_negative else atom))
    st.metric = metric
    return st
