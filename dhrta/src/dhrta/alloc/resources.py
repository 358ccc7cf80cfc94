"""Resources that limit a robot, read off the domain as the allocation's model
(no ROS): energy or fuel and where it is restored, data buffers and where they
are emptied, unit stores that an action empties again, and the limiting numeric
fluents none of these models covers (reported, never silently dropped).

* Energy (:func:`infer_energy`): a fluent ``F(?robot)`` the mover decreases,
  restored by another action of the robot, either ``(assign (F ?r) CAP)``
  (refuel) or ``(increase (F ?r) ...)`` bounded by a precondition ``(<= (F ?r)
  CAP)`` (recharge).  The restoring places are the locations where that action's
  precondition can hold: static atoms (``(dock ?w)``) or fluent ones that hold
  initially or through timed literals (``in_sun``); without any location
  constraint, every location.  Consumption is per metre of the coordinates when
  the robots have positions, else per second of travel (the travel model's
  times, robot speed 1).
* Data (:func:`infer_data`): a fluent the goal actions increase, bounded by
  ``(< (D ?r) CAP)``, and set to 0 by another action at the places its
  precondition allows; also whether that action needs a fill threshold
  (``(>= (D ?r) T)``), uses each place once (deletes its place predicate), or
  hands over to a fixed station it must see.
* Unit stores (:func:`infer_stores`): a fact a goal step consumes (``empty ?s``)
  and another robot action restores (``drop``): the chain counts the restore.
* :func:`unmodelled_resources`: robot fluents some action decreases and a
  precondition bounds from below (or increases and bounds from above) that no
  model above covers.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Set, Tuple

from dhrta.alloc.capabilities import Analyzer, Capabilities
from dhrta.pddl.model import (COMPARATORS, TIME_SPECS, Domain, Problem, atoms_in, effect_literals,
                              numeric_effects)

Tree = object


@dataclass
class EnergyInfo:
    """A robot resource the mover consumes and some action refills (a battery)."""
    function: str                       # e.g. energy
    refill_action: str                  # e.g. refuel
    robots: Dict[str, Dict[str, float]]  # per robot: capacity, initial, per_metre, per_action_second
    recharge_points: List[Dict]          # {name, waypoint, rate}


def _refill(an: Analyzer, fname: str, arp: str, a) -> Optional[Tuple[str, Tree]]:
    """How action ``a`` restores ``(fname ?arp)``: ("assign", CAP) or ("increase", CAP)
    with CAP from its ``(<= (F ?r) CAP)`` precondition; None when it does not."""
    for o, l, e in numeric_effects(a.effect):
        if not (isinstance(l, tuple) and l == (fname, arp)):
            continue
        if o == "assign":
            return ("assign", e)
        if o == "increase":
            for c in atoms_in_comparisons(a.condition):
                if c[0] in ("<=", "<") and c[1] == (fname, arp):
                    return ("increase", c[2])
    return None


def _places(an: Analyzer, caps: Capabilities, a, arp: str, robot: str) -> List[str]:
    """Locations where ``robot`` can do ``a``: its position variable's values under
    the static precondition atoms; else the locations where every atom over that
    variable alone holds initially or by a timed literal (a fluent ``in_sun``);
    without any, every location."""
    ri, li = caps.at_positions
    loc_var = None
    for at in atoms_in(a.condition):
        if at[0] == caps.at_predicate and len(at) > max(ri, li) + 1 and at[1 + ri] == arp:
            loc_var = at[1 + li]
    if loc_var is None:
        return []
    points = set()
    for s in an.solutions(a, {arp: robot}, limit=100000):
        if loc_var in s:
            points.add(s[loc_var])
    if points:
        return sorted(points)
    unary = [at for at in atoms_in(a.condition) if at[1:] == (loc_var,)]
    w = an.world
    out = []
    for loc in an.world.objects_of(caps.location_type) if caps.location_type else []:
        if all((at[0], loc) in w.facts or (at[0], loc) in w.til_added for at in unary):
            out.append(loc)
    return out


def _with_fluent(an: Analyzer, key: Tuple[str, ...], value: float, fn):
    """``fn()`` evaluated with the initial value of fluent ``key`` replaced."""
    fl = an.world.fluents
    had = key in fl
    old = fl.get(key)
    fl[key] = value
    try:
        return fn()
    finally:
        if had:
            fl[key] = old
        else:
            del fl[key]


def infer_energy(domain: Domain, problem: Problem, caps: Capabilities,
                 distances: Dict[Tuple[str, str], float], travel=None) -> Optional[EnergyInfo]:
    """Read a battery or fuel model off the domain, when there is one: a fluent
    ``F(?robot)`` that a mover decreases, and that another action of the robot
    restores (``assign`` to a capacity, or ``increase`` up to the bound of its
    precondition).  ``per_metre`` is the mover's consumption over the distance of
    the farthest known pair when ``distances`` are given, else (with a
    :class:`dhrta.alloc.travel.TravelModel`) its consumption per second of
    travel, the largest over the robot's edges (the robots then have speed 1).
    The restoring action's places are the recharge points, at capacity over its
    duration from empty.  None when the domain has no such fluent."""
    from dhrta.alloc.travel import edge_consumption, find_movers
    if not caps.at_predicate or (not distances and travel is None):
        return None
    an = Analyzer(domain, problem, caps.robot_type)
    movers = find_movers(domain, caps.robot_type, caps.at_predicate)
    if distances:  # the coordinates' model: the mover the capability analysis found
        movers = [m for m in movers if m.action == caps.mover_action]
    for mv in movers:
        mover = domain.action(mv.action)
        rp, from_v, to_v = mv.robot_var, mv.from_var, mv.to_var
        for op, lhs, expr in numeric_effects(mover.effect):
            if op != "decrease" or not isinstance(lhs, tuple) or lhs[1:] != (rp,):
                continue
            fname = lhs[0]
            for a in domain.actions:
                arp = an.robot_param(a)
                if a.name == mover.name or arp is None:
                    continue
                refill = _refill(an, fname, arp, a)
                if refill is None:
                    continue
                robots = {}
                if distances:  # the longest leg, the same for every robot
                    (wa, wb), dist = max(distances.items(), key=lambda kv: kv[1])
                for r in caps.robots:
                    if distances:
                        used = an.number(expr, {rp: r, from_v: wa, to_v: wb}) if dist > 0 else None
                        per = None if used is None else used / dist
                    else:
                        per = edge_consumption(domain, an, travel, r, fname)
                    cap = an.number(refill[1], {arp: r})
                    init = an.world.fluents.get((fname, r))
                    if per is None or cap is None or cap <= 0 or init is None:
                        robots = {}
                        break
                    robots[r] = {"capacity": cap, "initial": min(max(init, 0.0), cap),
                                 "per_metre": per, "per_action_second": 0.0}
                if not robots:
                    continue
                points = _places(an, caps, a, arp, caps.robots[0])
                if not points:
                    continue
                # each robot's own rate: its capacity over a refill from empty
                for r in caps.robots:
                    dur = _with_fluent(an, (fname, r), 0.0, lambda: an.duration(a, {arp: r}))
                    if not dur or dur <= 0:
                        dur = an.duration(a, {arp: r}) or 60.0
                    robots[r]["recharge_rate"] = robots[r]["capacity"] / max(dur, 1e-6)
                rate = robots[caps.robots[0]]["recharge_rate"]  # the places' rate: the first robot's
                return EnergyInfo(fname, a.name, robots,
                                  [{"name": p, "waypoint": p, "rate": rate} for p in points])
    return None


@dataclass
class DataInfo:
    """A robot buffer the goal actions fill and some action empties (recorded data)."""
    function: str
    empty_action: str
    capacity: Dict[str, float]     # per robot
    usage: Dict[str, float]        # per goal name: units its achieving action adds
    points: List[str]              # locations where the buffer can be emptied
    empty_duration: float
    empty_threshold: Optional[float] = None  # emptying needs at least this much (a ">=" precondition)
    single_use: bool = False       # emptying deletes its place's predicate: each place once


def infer_data(domain: Domain, problem: Problem, caps: Capabilities) -> Optional[DataInfo]:
    """Read a data-buffer model off the domain, when there is one: a function
    ``D(?robot)`` that goal-achieving actions increase, bounded by a precondition
    ``(< (D ?robot) CAP)`` (or ``<=``), and that another action sets to 0 with
    ``(assign (D ?robot) 0)`` at the locations its static preconditions allow.
    None when the domain has no such function."""
    from dhrta.pddl.model import COMPARATORS, numeric_effects
    if not caps.at_predicate or not caps.goals:
        return None
    an = Analyzer(domain, problem, caps.robot_type)
    ri, li = caps.at_positions
    r0 = caps.robots[0]
    # candidate functions: increased by an achieving action of some goal
    usage_by_action: Dict[Tuple[str, str], float] = {}
    bound: Dict[str, Tree] = {}
    for g in caps.goals:
        for a_name in g.actions:
            a = domain.action(a_name)
            rp = an.robot_param(a)
            if rp is None:
                continue
            for op, lhs, expr in numeric_effects(a.effect):
                if op == "increase" and isinstance(lhs, tuple) and lhs[1:] == (rp,):
                    v = an.number(expr, {rp: r0})
                    if v is not None and v > 0:
                        usage_by_action[(a_name, lhs[0])] = v
            for c in atoms_in_comparisons(a.condition):
                if c[0] in ("<", "<=") and isinstance(c[1], tuple) and c[1][1:] == (rp,):
                    bound[c[1][0]] = (c[0], c[2], rp)
    for fname in sorted({f for _, f in usage_by_action}):
        if fname not in bound:
            continue
        op, cap_expr, rp = bound[fname]
        capacity = {}
        for r in caps.robots:
            v = an.number(cap_expr, {rp: r})
            if v is None or v <= 0:
                break
            capacity[r] = v
        if len(capacity) != len(caps.robots):
            continue
        for a in domain.actions:
            arp = an.robot_param(a)
            if arp is None or not any(o == "assign" and isinstance(l, tuple) and l == (fname, arp)
                                      and an.number(e, {}) == 0 for o, l, e in numeric_effects(a.effect)):
                continue
            loc_var = next((at[1 + li] for at in atoms_in(a.condition)
                            if at[0] == caps.at_predicate and len(at) > max(ri, li) + 1
                            and at[1 + ri] == arp), None)
            if loc_var is None:
                continue
            points = sorted({s[loc_var] for s in an.solutions(a, {arp: r0}) if loc_var in s})
            if not points:
                continue
            usage = {}
            for g in caps.goals:
                usage[g.name] = max([usage_by_action.get((n, fname), 0.0) for n in g.actions] or [0.0])
            threshold = None
            for c in atoms_in_comparisons(a.condition):
                if c[0] in (">=", ">") and c[1] == (fname, arp):
                    threshold = an.number(c[2], {arp: r0})
            place_preds = {at[0] for at in atoms_in(a.condition) if at[1:] == (loc_var,)}
            single = any(not pos and l[1:] == (loc_var,) and l[0] in place_preds
                         for pos, l in effect_literals(a.effect))
            return DataInfo(fname, a.name, capacity, usage, points,
                            an.duration(a, {arp: r0}) or 0.0, threshold, single)
    return None


def atoms_in_comparisons(f):
    """Every numeric comparison in a condition."""
    from dhrta.pddl.model import COMPARATORS
    if not isinstance(f, tuple) or not f:
        return
    h = f[0]
    if h in ("and", "or"):
        for x in f[1:]:
            yield from atoms_in_comparisons(x)
    elif h in ("at", "over") and len(f) == 3 and f[1] in TIME_SPECS:
        yield from atoms_in_comparisons(f[2])
    elif h in COMPARATORS and len(f) == 3:
        yield f


def unmodelled_resources(domain: Domain, caps: Capabilities, modelled: Sequence[str]) -> List[str]:
    """Robot fluents that limit a robot (some action decreases one a precondition
    bounds from below, or increases one a precondition bounds from above) and
    that are not in ``modelled``."""
    dec: Set[str] = set()
    inc: Set[str] = set()
    low: Set[str] = set()
    high: Set[str] = set()
    for a in domain.actions:
        robot_vars = {p for p, t in a.params if domain.is_subtype(t, caps.robot_type)}
        for op, lhs, _ in numeric_effects(a.effect):
            if isinstance(lhs, tuple) and set(lhs[1:]) & robot_vars:
                (dec if op == "decrease" else inc if op == "increase" else set()).add(lhs[0])
        for c in atoms_in_comparisons(a.condition):
            for side, other, flip in ((c[1], c[2], False), (c[2], c[1], True)):
                if not (isinstance(side, tuple) and set(side[1:]) & robot_vars):
                    continue
                op = c[0]
                if flip:
                    op = {"<": ">", "<=": ">=", ">": "<", ">=": "<="}.get(op, op)
                (low if op in (">", ">=") else high if op in ("<", "<=") else set()).add(side[0])
    limiting = (dec & low) | (inc & high)
    return sorted(limiting - set(modelled))


@dataclass
class DomainDataModel:
    """The data buffer as the domain alone says it (no problem needed): the
    units each goal predicate records and what emptying takes."""
    function: str
    units: Dict[str, float]   # goal predicate -> units its achieving action adds
    empty_action: str
    empty_duration: float


def domain_data_model(domain: Domain) -> Optional[DomainDataModel]:
    """A robot fluent that actions increase by a constant while adding a goal
    fact, bounded by a ``<``/``<=`` precondition, and that another action assigns
    0 in a constant time; None when the domain has none."""
    for fname in sorted(domain.functions):
        units: Dict[str, float] = {}
        bounded = False
        for a in domain.actions:
            inc = [e for o, l, e in numeric_effects(a.effect)
                   if o == "increase" and isinstance(l, tuple) and l[0] == fname]
            if not inc:
                continue
            bounded = bounded or any(c[0] in ("<", "<=") and isinstance(c[1], tuple) and c[1][0] == fname
                                     for c in atoms_in_comparisons(a.condition))
            try:
                v = float(inc[0])
            except (TypeError, ValueError):
                continue
            for pos, lit in effect_literals(a.effect):
                if pos:
                    units[lit[0]] = max(units.get(lit[0], 0.0), v)
        if not units or not bounded:
            continue
        for a in domain.actions:
            if any(o == "assign" and isinstance(l, tuple) and l[0] == fname and str(e) in ("0", "0.0")
                   for o, l, e in numeric_effects(a.effect)):
                dur = 0.0
                from dhrta.pddl.model import conjuncts, strip_time
                for c in conjuncts(a.duration):
                    c = strip_time(c)
                    if isinstance(c, tuple) and len(c) == 3 and c[0] == "=":
                        try:
                            dur = float(c[2])
                        except (TypeError, ValueError):
                            dur = 0.0
                return DomainDataModel(fname, units, a.name, dur)
    return None
