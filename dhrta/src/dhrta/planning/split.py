"""Per-robot problems: the shared world, one robot with its own objects, and only
its goals, written in the allocation's visiting order (no ROS inside).

Pruned from robot ``r``'s problem:

* every other robot (object of the robot type);
* the *own objects* of other robots: an object every :init entry of which
  mentions one same other robot (its sensors, its arm, ...), and the helpers of
  other robots' teams (their drivers: :mod:`dhrta.alloc.teams`);
* every :init entry (fact, function value, timed initial literal) that mentions a
  pruned object; the metric if it mentions one.

Everything else (waypoints, distances, docks, surface points, valves, time
windows of the world) passes through unchanged.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Set, Tuple

from dhrta.pddl.model import Domain, Problem, check_name, function_terms, symbols_in
from dhrta.pddl.numbers import pddl_number
from dhrta.pddl.state import EffectError, StateView, apply_changes, effect_changes


def _flatten(t, out: List[str]) -> None:
    for x in t:
        if type(x) is tuple:
            _flatten(x, out)
        elif isinstance(x, str):
            out.append(x)


@functools.lru_cache(maxsize=1 << 20)
def _syms(entry) -> frozenset:
    """The symbols of one :init entry (cached: a problem of 100k distances is split
    for every robot and every sequenced batch)."""
    if isinstance(entry, str):
        return frozenset((entry,))
    out: List[str] = []
    _flatten(entry, out)
    return frozenset(out)


def _entry_syms(problem: Problem) -> List[frozenset]:
    """:func:`_syms` of every :init entry of ``problem``, computed once per :init
    and kept on the problem itself (the whole problem's index outlives every robot
    problem and batch made from it, so no entry is hashed again)."""
    got = problem.__dict__.get("_entry_syms")
    if got is not None and got[0] is problem.init:
        return got[1]
    syms = [_syms(e) for e in problem.init]
    problem.__dict__["_entry_syms"] = (problem.init, syms)
    return syms


def _without(problem: Problem, drop: Set[str]) -> Tuple[tuple, List[frozenset]]:
    """The entries of ``problem``'s :init that mention nothing of ``drop``, and their symbols."""
    kept = [(e, s) for e, s in zip(problem.init, _entry_syms(problem)) if s.isdisjoint(drop)]
    return tuple(e for e, _ in kept), [s for _, s in kept]


def _with_syms(problem: Problem, syms: List[frozenset]) -> Problem:
    problem.__dict__["_entry_syms"] = (problem.init, syms)
    return problem


def owners(problem: Problem, robots: Iterable[str],
           helpers: Optional[Dict[str, str]] = None) -> Dict[str, str]:
    """``{object: robot}`` for objects that only occur in :init entries with that robot,
    and for the ``helpers`` of its team (``Capabilities.helpers``: a truck's drivers)."""
    robots = set(robots)
    mentions: Dict[str, List[Set[str]]] = {}
    for e, syms in zip(problem.init, _entry_syms(problem)):
        rs = syms & robots
        for s in syms:
            if s in problem.objects and s not in robots:
                mentions.setdefault(s, []).append(rs)
    out = {}
    for o, lists in mentions.items():
        common = lists[0].intersection(*lists[1:]) if lists else set()
        if len(common) == 1:
            out[o] = next(iter(common))
    out.update(helpers or {})
    return out


def robot_problem(domain: Domain, problem: Problem, robot: str, robots: Sequence[str],
                  goals: Sequence[Tuple[str, ...]], name: Optional[str] = None,
                  own: Optional[Dict[str, str]] = None) -> Problem:
    """The problem of ``robot`` alone with ``goals`` (ground atoms, kept in this order);
    ``own`` is :func:`owners` of the problem when the caller already has it."""
    if robot not in robots:
        raise ValueError(f"{robot!r} is not one of the robots {list(robots)}")
    own = owners(problem, robots) if own is None else own
    keep_goal_syms = {s for g in goals for s in g[1:]}
    pruned = {r for r in robots if r != robot}
    pruned |= {o for o, r in own.items() if r != robot and o not in keep_goal_syms}
    objects = {o: t for o, t in problem.objects.items() if o not in pruned}
    init, syms = _without(problem, pruned)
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
    return _with_syms(Problem(name=pname, domain_name=problem.domain_name, requirements=problem.requirements,
                              objects=objects, init=init, goal=goal, metric=metric), syms)


def pruned_robot_problem(domain: Domain, problem: Problem, robot: str, robots: Sequence[str],
                         goals: Sequence[Tuple[str, ...]], info: Optional[LocationPruning],
                         own: Optional[Dict[str, str]] = None, name: Optional[str] = None) -> Problem:
    """``prune_locations(robot_problem(...))`` in one pass over the whole problem's
    :init: the locations to drop are found on the robot's facts alone (the function
    values, most of a large problem, never anchor a location), then every entry is
    kept or dropped once.  The same problem, about three times less work on a
    problem of 100k distances."""
    full = robot_problem(domain, Problem(name=problem.name, domain_name=problem.domain_name,
                                         requirements=problem.requirements, objects=problem.objects,
                                         init=(), goal=problem.goal, metric=problem.metric),
                         robot, robots, goals, name=name, own=owners(problem, robots) if own is None else own)
    pruned = set(problem.objects) - set(full.objects)
    syms = _entry_syms(problem)
    if info is not None:
        if info.distance_function and info.known is None:
            info.known = {(k[1], k[2]): v for k, v in problem.fluents().items()
                          if k[0] == info.distance_function and len(k) == 3}
        facts = [(e, sy) for e, sy in zip(problem.init, syms)
                 if not (isinstance(e, tuple) and e and (e[0] == "=" or (
                     e[0] == "at" and len(e) == 3 and isinstance(e[2], tuple)))) and sy.isdisjoint(pruned)]
        view = _with_syms(Problem(name=full.name, domain_name=full.domain_name, objects=full.objects,
                                  init=tuple(e for e, _ in facts), goal=full.goal), [sy for _, sy in facts])
        drop = dropped_locations(domain, view, robot, info)
        pruned |= drop
    kept = [(e, sy) for e, sy in zip(problem.init, syms) if sy.isdisjoint(pruned)]
    metric = problem.metric
    if metric is not None and set(symbols_in(metric)) & pruned:
        metric = None
    return _with_syms(Problem(name=full.name, domain_name=full.domain_name, requirements=full.requirements,
                              objects={o: t for o, t in full.objects.items() if o not in pruned},
                              init=tuple(e for e, _ in kept), goal=full.goal, metric=metric),
                      [sy for _, sy in kept])


def undoable_goals(domain: Domain, problem: Problem, goals: Sequence[Tuple[str, ...]]) -> List[Tuple[str, ...]]:
    """The ``goals`` that something can make false again once they hold: an atom
    whose predicate an action or a timed initial literal deletes, and every goal
    that is not a plain atom (a negation, a comparison).  The others stay true
    for good, so a later batch of the sequenced strategy need not repeat them."""
    from dhrta.pddl.model import effect_literals
    deleted = {lit[0] for a in domain.actions for pos, lit in effect_literals(a.effect) if not pos}
    deleted |= {lit[1][0] for _, lit in problem.tils()
                if isinstance(lit, tuple) and len(lit) == 2 and lit[0] == "not" and isinstance(lit[1], tuple)}
    plain = set(domain.predicates) - {"=", "not"}
    return [g for g in goals if not (isinstance(g, tuple) and g and g[0] in plain and g[0] not in deleted)]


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
        init.append(("=", tuple(key), pddl_number(v)))
    for e in problem.init:
        if isinstance(e, tuple) and len(e) == 3 and e[0] == "at" and isinstance(e[2], tuple):
            try:
                t = float(e[1])
            except ValueError:
                continue
            if t - time_offset > 1e-9:
                init.append(("at", pddl_number(t - time_offset), e[2]))
    goal = problem.goal if goals is None else ("and",) + tuple(tuple(g) for g in goals)
    return Problem(name=check_name(name or problem.name, "problem name"),
                   domain_name=problem.domain_name, requirements=problem.requirements,
                   objects=dict(problem.objects), init=tuple(init), goal=goal, metric=problem.metric)


def simulate(domain: Domain, problem: Problem, actions, until: Optional[float] = None,
             state: Optional[Tuple[set, dict]] = None, since: float = 0.0):
    """The state after executing ``actions`` (objects with ``start``, ``name``,
    ``args``, ``duration``, such as TimedAction) from ``problem``'s initial state,
    with the timed initial literals up to ``until`` (default: the plan's end).
    With ``state`` (``(facts, fluents)`` at time ``since``, every earlier action
    done): from that state instead, the timed literals after ``since`` only.

    Returns ``(facts, fluents)``.  Effects: add/delete, assign/increase/decrease/
    scale-up/scale-down (``?duration`` allowed), ``forall`` and ``when`` (the
    condition evaluated on the current state).  No check of preconditions: the
    plans come from a planner and are validated independently.
    """
    if state is not None:
        facts, fluents = set(state[0]), dict(state[1])
    else:
        facts = set(tuple(f) for f in problem.facts())
        fluents = dict(problem.fluents())
    events = []  # (time, order, index, kind, payload: the plan action or the TIL)
    for i, a in enumerate(actions):
        act = domain.action(a.name)
        if act is None:
            raise ValueError(f"plan action {a.name!r} is not in domain {domain.name!r}")
        if act.durative:
            events.append((a.start, 1, i, "start", a))
            events.append((a.start + a.duration, 0, i, "end", a))
        else:
            events.append((a.start, 1, i, "inst", a))
    end = max([e[0] for e in events], default=0.0)
    horizon = end if until is None else until
    for t, lit in problem.tils():
        if t <= horizon + 1e-9 and (state is None or t > since + 1e-9):
            events.append((t, -1, -1, "til", lit))
    events.sort(key=lambda e: (e[0], e[1], e[2]))

    view = _SimState(domain, problem, facts, fluents)
    for ev in events:
        kind = ev[3]
        if kind == "til":
            lit = ev[4]
            if lit[0] == "not":
                facts.discard(tuple(lit[1]))
            elif lit[0] == "=":
                fluents[tuple(lit[1])] = float(lit[2])
            else:
                facts.add(tuple(lit))
            continue
        a = ev[4]
        # start effects at start, end effects at end; deletes before adds at one instant
        try:
            apply_changes(effect_changes(domain, a.name, a.args, "end" if kind == "inst" else kind, a.duration,
                                         view), facts, fluents)
        except EffectError as exc:
            raise ValueError("%s: %s" % (a.pddl() if hasattr(a, "pddl") else a.name, exc)) from None
    return facts, fluents


class _SimState(StateView):
    """The state :func:`simulate` evolves, as effect evaluation reads it."""

    def __init__(self, domain: Domain, problem: Problem, facts, fluents):
        self.domain, self.problem, self.facts, self.fluents = domain, problem, facts, fluents

    def holds(self, atom) -> bool:
        return tuple(atom) in self.facts

    def value(self, key) -> float:
        if tuple(key) not in self.fluents:
            raise ValueError(f"undefined function value ({' '.join(key)})")
        return self.fluents[tuple(key)]

    def objects_of_type(self, type_: str):
        return self.problem.objects_of_type(self.domain, type_)


@dataclass
class LocationPruning:
    """What :func:`prune_locations` needs to know about the domain."""
    location_type: str
    support_predicates: Set[str]     # static predicates of the non-goal actions (docks, surface points)
    distance_function: Optional[str]
    #: helper -> robot (``Capabilities.helpers``): a robot's helpers anchor places as it does
    helpers: Dict[str, str] = field(default_factory=dict)
    #: the known distances, read once from the first problem pruned (they are
    #: static: every robot problem and batch of one run has the same)
    known: Optional[Dict[Tuple[str, str], float]] = field(default=None, repr=False)


def location_pruning(domain: Domain, caps) -> Optional[LocationPruning]:
    """How locations of a robot's problem may be pruned, or None when it is not safe:
    the mover action must need no static relation between locations (free movement
    between any two, as with a distance function; a ``(connected a b)`` graph would
    lose its paths)."""
    from dhrta.pddl.model import atoms_in, effect_literals
    from dhrta.alloc.positions import distance_function

    if not caps.mover_action or not caps.location_type:
        return None
    mover = domain.action(caps.mover_action)
    static = set(domain.predicates) - domain.effect_predicates()
    for atom in atoms_in(mover.condition):
        if atom[0] in static:
            return None
    goal_preds = {g.predicate for g in caps.goals}
    support: Set[str] = set()
    for a in domain.actions:
        if a.name == mover.name:
            continue
        if any(pos and lit[0] in goal_preds for pos, lit in effect_literals(a.effect)):
            continue
        support |= {atom[0] for atom in atoms_in(a.condition) if atom[0] in static}
    return LocationPruning(caps.location_type, support, distance_function(domain, caps.location_type, caps.mover_action),
                           dict(caps.helpers))


def prune_locations(domain: Domain, problem: Problem, robot: str, info: Optional[LocationPruning]) -> Problem:
    """``problem`` without the locations :func:`dropped_locations` names."""
    drop = dropped_locations(domain, problem, robot, info)
    return without_locations(problem, drop) if drop else problem


def without_locations(problem: Problem, drop: Set[str]) -> Problem:
    """``problem`` without the objects ``drop`` and every :init entry naming one."""
    objects = {o: t for o, t in problem.objects.items() if o not in drop}
    init, syms = _without(problem, drop)
    return _with_syms(Problem(name=problem.name, domain_name=problem.domain_name,
                              requirements=problem.requirements, objects=objects, init=init,
                              goal=problem.goal, metric=problem.metric), syms)


def dropped_locations(domain: Domain, problem: Problem, robot: str, info: Optional[LocationPruning]) -> Set[str]:
    """The locations that cannot matter to ``robot`` reaching its goals.  Kept
    are the goals' arguments, locations that share a fact with a goal argument or
    with the robot (its position, a point a target is visible from), the places
    of the support predicates (docks, surface points, calibration targets), and
    of the places a one-argument support predicate makes alike (docks, surface
    points) only the nearest one to each of the others (all of them when a
    distance is unknown).  A planner's work
    grows with the locations: on a 20-robot fleet's problem one batch with its 30
    docks and surface points took 15 times as long as with the 4 nearest.
    Nothing is dropped unless the distance function is known between every two
    kept locations.  Reads facts only (and the distances, once, into ``info``)."""
    from dhrta.pddl.model import conjuncts

    if info is None:
        return set()
    locs = set(problem.objects_of_type(domain, info.location_type))
    goal_syms = {s for g in conjuncts(problem.goal) if isinstance(g, tuple) for s in symbols_in(g)}
    keep = locs & goal_syms
    anchors = goal_syms | {robot} | {h for h, r in info.helpers.items() if r == robot}
    support: Dict[str, Set[str]] = {}
    for f, syms in zip(problem.init, _entry_syms(problem)):
        if not isinstance(f, tuple) or not f or f[0] == "=" or (
                f[0] == "at" and len(f) == 3 and isinstance(f[2], tuple)):
            continue  # facts only: function values and timed literals do not anchor
        if not syms.isdisjoint(anchors):
            keep |= syms & locs
        elif f[0] in info.support_predicates:
            if len(f) == 2:  # a property of the place alone (a dock): the places are alike
                support.setdefault(f[0], set()).update(syms & locs)
            else:  # a place of something (an instrument's calibration target): every one
                keep |= syms & locs
    if info.distance_function and info.known is None:
        info.known = {(k[1], k[2]): v for k, v in problem.fluents().items()
                      if k[0] == info.distance_function and len(k) == 3}
    known = info.known or {}

    def dist(a, b):
        return known.get((a, b), known.get((b, a)))

    core = sorted(keep)
    for places in support.values():
        places = sorted(places - keep)
        if not places:
            continue
        if not core or not info.distance_function or any(dist(a, b) is None for a in core for b in places):
            keep |= set(places)
            continue
        keep |= {min(places, key=lambda b: (dist(a, b), b)) for a in core}
    drop = locs - keep
    if drop and info.distance_function:
        for a in keep:
            for b in keep:
                if a != b and dist(a, b) is None:
                    return set()
    return drop


def plan_problem(domain: Domain, problem: Problem, actions) -> Problem:
    """``problem`` with only the function values that executing ``actions`` can read
    or change (and those of the goal and the metric): the ground instances of the
    function terms of each step's action (its parameters bound to the step's
    arguments).  A function that a term with any other variable mentions (under a
    quantifier), or one a timed literal sets, keeps every value.  The plan's
    validity is the same against it (no step sees the values left out); a
    validator that copies the numeric state at every happening is then as fast on
    a problem of 100k distances as on a small one."""
    from dhrta.pddl.model import is_var
    functions = domain.functions
    keep_all: Set[str] = {f for f, fn in functions.items() if not getattr(fn, "params", ())}
    schema: Dict[str, List[tuple]] = {}
    for a in domain.actions:
        terms: List[tuple] = []
        for part in (a.duration, a.condition, a.effect):
            function_terms(part, functions, terms)
        params = set(a.param_names)
        for t in terms:
            if any(is_var(x) and x not in params for x in t[1:]) or any(type(x) is tuple for x in t[1:]):
                keep_all.add(t[0])
        schema[a.name] = terms
    used: Set[tuple] = set()
    for part in (problem.goal, problem.metric):
        terms = []
        function_terms(part, functions, terms)
        for t in terms:
            if any(is_var(x) or type(x) is tuple for x in t[1:]):
                keep_all.add(t[0])
            used.add(t)
    for _, lit in problem.tils():
        if isinstance(lit, tuple) and lit and lit[0] == "=" and isinstance(lit[1], tuple):
            keep_all.add(lit[1][0])
    for step in actions:
        a = domain.action(step.name)
        if a is None:
            return problem  # the validators say what is wrong with it
        b = dict(zip(a.param_names, step.args))
        for t in schema[a.name]:
            used.add((t[0],) + tuple(b.get(x, x) for x in t[1:]))
    init = []
    for e in problem.init:
        if (isinstance(e, tuple) and len(e) == 3 and e[0] == "=" and isinstance(e[1], tuple)
                and e[1] and e[1][0] not in keep_all and e[1] not in used):
            continue
        init.append(e)
    if len(init) == len(problem.init):
        return problem
    return Problem(name=problem.name, domain_name=problem.domain_name, requirements=problem.requirements,
                   objects=dict(problem.objects), init=tuple(init), goal=problem.goal, metric=problem.metric)
