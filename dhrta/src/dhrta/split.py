"""Per-robot problems: the shared world, one robot with its own objects, and only
its goals, written in the allocation's visiting order (no ROS inside).

Pruned from robot ``r``'s problem:

* every other robot (object of the robot type);
* the *own objects* of other robots: an object every :init entry of which
  mentions one same other robot (its sensors, its arm, ...);
* every :init entry (fact, function value, timed initial literal) that mentions a
  pruned object; the metric if it mentions one.

Everything else (waypoints, distances, docks, surface points, valves, time
windows of the world) passes through unchanged.
"""
from __future__ import annotations

from typing import Dict, Iterable, List, Optional, Sequence, Set, Tuple

from .pddl.model import Domain, Problem, check_name, symbols_in


def owners(problem: Problem, robots: Iterable[str]) -> Dict[str, str]:
    """``{object: robot}`` for objects that only occur in :init entries with that robot."""
    robots = set(robots)
    mentions: Dict[str, List[Set[str]]] = {}
    for e in problem.init:
        syms = set(symbols_in(e))
        rs = syms & robots
        for s in syms:
            if s in problem.objects and s not in robots:
                mentions.setdefault(s, []).append(rs)
    out = {}
    for o, lists in mentions.items():
        common = set.intersection(*lists) if lists else set()
        if len(common) == 1:
            out[o] = next(iter(common))
    return out


def robot_problem(domain: Domain, problem: Problem, robot: str, robots: Sequence[str],
                  goals: Sequence[Tuple[str, ...]], name: Optional[str] = None) -> Problem:
    """The problem of ``robot`` alone with ``goals`` (ground atoms, kept in this order)."""
    if robot not in robots:
        raise ValueError(f"{robot!r} is not one of the robots {list(robots)}")
    own = owners(problem, robots)
    keep_goal_syms = {s for g in goals for s in g[1:]}
    pruned = {r for r in robots if r != robot}
    pruned |= {o for o, r in own.items() if r != robot and o not in keep_goal_syms}
    objects = {o: t for o, t in problem.objects.items() if o not in pruned}
    init = tuple(e for e in problem.init if not (set(symbols_in(e)) & pruned))
    metric = problem.metric
    if metric is not None and set(symbols_in(metric)) & pruned:
        metric = None
    pname = check_name(name or f"{problem.name}_{robot}", "problem name")
    for g in goals:
        for s in g[1:]:
            if s not in objects and s not in domain.constants:
                raise ValueError(f"goal ({' '.join(g)}) of {robot!r} mentions {s!r}, "
                                 "which is not an object of its problem")
    goal = ("and",) + tuple(tuple(g) for g in goals)
    return Problem(name=pname, domain_name=problem.domain_name, requirements=problem.requirements,
                   objects=objects, init=init, goal=goal, metric=metric)


def with_init_state(problem: Problem, facts: Iterable[Tuple[str, ...]],
                    fluents: Dict[Tuple[str, ...], float], time_offset: float = 0.0,
                    goals: Optional[Sequence[Tuple[str, ...]]] = None,
                    name: Optional[str] = None) -> Problem:
    """A copy of ``problem`` whose initial state is ``facts`` + ``fluents`` (the end
    state of an earlier plan), its timed initial literals shifted back by
    ``time_offset`` (those already past dropped, their effect kept in ``facts``),
    and optionally other goals.  Used to plan a robot's goals in ordered batches."""
    init: List = [tuple(f) for f in facts]
    for key, v in fluents.items():
        init.append(("=", tuple(key), _num(v)))
    for e in problem.init:
        if isinstance(e, tuple) and len(e) == 3 and e[0] == "at" and isinstance(e[2], tuple):
            try:
                t = float(e[1])
            except ValueError:
                continue
            if t - time_offset > 1e-9:
                init.append(("at", _num(t - time_offset), e[2]))
    goal = problem.goal if goals is None else ("and",) + tuple(tuple(g) for g in goals)
    return Problem(name=check_name(name or problem.name, "problem name"),
                   domain_name=problem.domain_name, requirements=problem.requirements,
                   objects=dict(problem.objects), init=tuple(init), goal=goal, metric=problem.metric)


def _num(v: float) -> str:
    v = float(v)
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(round(v, 6))
