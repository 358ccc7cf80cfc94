"""Teams: a robot and the helper agents its movement needs (no ROS).

A robot whose every mover needs a fact about an agent of another mobile type
that does not hold initially cannot go anywhere alone: a truck moves only while
``(driving ?driver ?truck)`` holds, and no driver is driving at the start.  Such a
*helper type* is read off the movers (:meth:`dhrta.alloc.chains.ChainFinder.movement_needs`),
never from names.

Every object of a helper type joins the team of exactly one robot: the robot is
what the allocation sees, and the team is what its problem holds (the helpers of
other teams are pruned from it like their robots, so no two teams' plans use one
helper).  A goal that names a helper (a driver's final place) goes to its team.

Assignment, per helper type, greedy by the helper's own travel time from its
start to the robot's start (its movers' durations, :mod:`dhrta.alloc.travel`):

1. one helper per robot while both last, robots with goals of their own (their
   final position) first, the closest pair first;
2. every other helper to the robot it reaches soonest, the team with fewer
   helpers on a tie.

A robot left without a helper (fewer helpers than robots) keeps the need: goals
it would have to move for are not decomposable, as without teams.

A robot cannot move before a helper reaches it: its *ready* time is its nearest
helper's travel time to it, which the allocation counts before its first goal
(a truck whose driver walks for three minutes starts three minutes late).
"""
from __future__ import annotations

import math
from typing import Dict, List, Optional, Set, Tuple

from dhrta.pddl.model import Domain, Problem, conjuncts, effect_literals


def helper_types(analyzer, caps) -> Set[str]:
    """The agent types some robot's movement needs and does not have at the start."""
    from dhrta.alloc.chains import ChainFinder
    if not caps.at_predicate:
        return set()
    finder = ChainFinder(analyzer, caps)
    out: Set[str] = set()
    for r in caps.robots:
        out |= finder.movement_needs(r)
    return out


def _starts(domain: Domain, problem: Problem, movers) -> Dict[str, str]:
    """Where each object the movers' position atoms name starts, from :init (the
    helpers among them are looked up)."""
    out: Dict[str, str] = {}
    for mv in movers:
        a = domain.action(mv.action)
        add = next((l for p, l in effect_literals(a.effect) if p and l[0] == mv.predicate), None)
        if add is None:
            continue
        hi, li = add.index(mv.robot_var), add.index(mv.to_var)
        for f in problem.facts():
            if f[0] == mv.predicate and len(f) == len(add) and f[hi] not in out:
                out[f[hi]] = f[li]
    return out


def form_teams(domain: Domain, problem: Problem, analyzer, caps) -> Tuple[Dict[str, str], Dict[str, float]]:
    """``({helper: robot}, {robot: ready time})`` for every object of every helper
    type and every robot with a helper (see the module doc); empty when the robots
    move alone."""
    from dhrta.alloc.capabilities import Analyzer
    from dhrta.alloc.travel import find_movers, infer_travel
    types = helper_types(analyzer, caps)
    if not types:
        return {}, {}
    robot_starts = caps.robot_start(problem)
    own_goal = {x for g in conjuncts(problem.goal) if isinstance(g, tuple) for x in g[1:]
                if x in robot_starts}
    team: Dict[str, str] = {}
    ready: Dict[str, float] = {}
    for t in sorted(types):
        helpers = analyzer.world.objects_of(t)
        if not helpers:
            continue
        movers = find_movers(domain, t)
        starts = _starts(domain, problem, movers)
        travel = None
        if caps.location_type and movers:
            travel = infer_travel(domain, problem, Analyzer(domain, problem, t), helpers,
                                  caps.location_type, movers[0].predicate)

        def cost(h: str, r: str) -> float:
            a, b = starts.get(h), robot_starts.get(r)
            if a is None or b is None:
                return math.inf
            if a == b:
                return 0.0
            c = travel.cost(h, a, b) if travel is not None else None
            return math.inf if c is None else c

        pairs: List[Tuple[bool, float, str, str]] = sorted(
            (r not in own_goal, cost(h, r), h, r) for h in helpers for r in caps.robots)
        size = {r: 0 for r in caps.robots}
        for _, c, h, r in pairs:  # one helper per robot first
            if h in team or size[r] or c == math.inf:
                continue
            team[h] = r
            size[r] += 1
        for h in helpers:  # the rest: to the robot each reaches soonest
            if h in team:
                continue
            best = min(caps.robots, key=lambda r: (cost(h, r), size[r], r))
            team[h] = best
            size[best] += 1
        for r in caps.robots:  # the robot waits for its nearest helper of this type
            arrive = min((cost(h, r) for h in helpers if team.get(h) == r), default=None)
            if arrive is not None and math.isfinite(arrive):
                ready[r] = max(ready.get(r, 0.0), arrive)
    return team, ready


def team_members(helpers: Dict[str, str], robot: str) -> List[str]:
    """The helpers in ``robot``'s team, sorted."""
    return sorted(h for h, r in helpers.items() if r == robot)


def goal_team(helpers: Dict[str, str], literal: Tuple[str, ...]) -> Optional[Set[str]]:
    """The robots a goal may go to because of the helpers it names: None when it
    names none, else the teams of those helpers (empty when they are in two)."""
    teams = {helpers[x] for x in literal[1:] if x in helpers}
    if not teams:
        return None
    return teams if len(teams) == 1 else set()
