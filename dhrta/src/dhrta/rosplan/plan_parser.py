"""Parsing interface core: planner output -> ActionDispatch entries (no ROS inside).

A plan (IPC text, as :mod:`dhrta.planning` writes it) becomes a list of
:class:`Dispatch` — the plain mirror of ``dhrta_msgs/ActionDispatch`` — sorted by
start time (stable: ties keep the planner's order), numbered ``action_id``
0, 1, ... in that order. Parameters are ``(key, value)`` with the domain's
parameter names (without ``?``) as keys, as ROSPlan's parser fills them. Every
action is checked against the domain (known name, right number of arguments).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Sequence, Tuple

from dhrta.pddl.model import Domain
from dhrta.planning.plan import PlanParseError, TimedAction, parse_last_plan, parse_plan

__all__ = ["Dispatch", "PlanError", "dispatches_from_actions", "parse_dispatches"]


class PlanError(ValueError):
    """The plan text is malformed or does not fit the domain."""


@dataclass
class Dispatch:
    """Plain mirror of ``dhrta_msgs/ActionDispatch``."""

    action_id: int
    plan_id: int
    name: str
    parameters: List[Tuple[str, str]] = field(default_factory=list)
    duration: float = 0.0
    dispatch_time: float = 0.0

    @property
    def args(self) -> Tuple[str, ...]:
        return tuple(v for _, v in self.parameters)

    @property
    def end_time(self) -> float:
        return self.dispatch_time + self.duration

    def pddl(self) -> str:
        return "(" + " ".join((self.name,) + self.args) + ")"


def dispatches_from_actions(actions: Sequence[TimedAction], domain: Domain, plan_id: int = 0,
                            source: str = "<plan>") -> List[Dispatch]:
    """Dispatch entries of ``actions`` (checked against ``domain``)."""
    order = sorted(range(len(actions)), key=lambda i: (actions[i].start, i))
    out: List[Dispatch] = []
    for n, i in enumerate(order):
        a = actions[i]
        act = domain.action(a.name)
        if act is None:
            raise PlanError(f"{source}: step {i + 1} '{a.pddl()}': action {a.name!r} is not in "
                            f"domain {domain.name!r}")
        if len(a.args) != len(act.params):
            raise PlanError(f"{source}: step {i + 1} '{a.pddl()}': {a.name} takes {len(act.params)} "
                            f"arguments ({' '.join(act.param_names)}), got {len(a.args)}")
        keys = [p.lstrip("?") for p in act.param_names]
        out.append(Dispatch(action_id=n, plan_id=plan_id, name=a.name, parameters=list(zip(keys, a.args)),
                            duration=float(a.duration), dispatch_time=float(a.start)))
    return out


def parse_dispatches(text: str, domain: Domain, plan_id: int = 0, source: str = "<plan>",
                     last_block: bool = False) -> List[Dispatch]:
    """Dispatch entries of a plan text. ``last_block``: take the last block of
    steps (raw stdout of an anytime planner) instead of every step.

    Raises PlanError (``source:line: ...`` for a malformed step).
    """
    try:
        actions = parse_last_plan(text, source) if last_block else parse_plan(text, source)
    except PlanParseError as exc:
        raise PlanError(str(exc)) from exc
    return dispatches_from_actions(actions, domain, plan_id, source)
