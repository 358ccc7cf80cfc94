"""Travel costs read off the domain's movement actions (no ROS).

The *movers* of the robot type are the actions that delete ``(P .. ?r .. ?from ..)``
and add ``(P .. ?r .. ?to ..)`` for a robot parameter ``?r`` (navigate, fly and
zoom, turn_to, drive...).  For every robot and every ordered pair of locations
the direct edge exists when some mover's precondition can hold with that binding
(its static atoms are looked up in :init: ``can_traverse ?r ?x ?y``, ``visible ?x
?y``, ``link ?x ?y``; inequalities such as ``(not (= ?x ?y))`` are evaluated; the
other non-static atoms count as achievable), and costs the mover's duration
evaluated in the initial state (a constant, ``(slew_time ?a ?b)``, ``(/ (distance
?a ?b) (slow-speed ?r))``...).  With several movers the fastest one per edge
counts.  All-pairs shortest paths over those edges give each robot its own
travel-time matrix; a pair without a path is unreachable for that robot: a
capability constraint, not an error.

Where Robot Distribution needs points, :meth:`TravelModel.embedding` embeds the
cost matrix by classical MDS (:func:`dhrta.alloc.positions.classical_mds`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.pddl.model import Action, Domain, Problem, atoms_in, effect_literals, is_var, numeric_effects

Matrix = List[List[Optional[float]]]


@dataclass
class Mover:
    """A movement action of the robot type and the roles of its parameters."""
    action: str
    predicate: str      # the position predicate it changes, e.g. at / pointing
    robot_var: str
    from_var: str
    to_var: str


@dataclass
class TravelModel:
    """Per-robot travel times between the locations, from the domain's movers."""
    locations: List[str]
    time: Dict[str, Matrix]                        # per robot, seconds; None = unreachable
    movers: List[str]
    edges: Dict[str, Dict[Tuple[str, str], Tuple[float, str]]] = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)

    def __post_init__(self):
        self._idx = {n: i for i, n in enumerate(self.locations)}

    def cost(self, robot: str, a: str, b: str) -> Optional[float]:
        """Travel time of ``robot`` from ``a`` to ``b`` (0 when equal); None = unreachable
        or unknown location."""
        if a == b:
            return 0.0
        i, j = self._idx.get(a), self._idx.get(b)
        m = self.time.get(robot)
        if i is None or j is None or m is None:
            return None
        return m[i][j]

    def reachable(self, robot: str, a: str, b: str) -> bool:
        return self.cost(robot, a, b) is not None

    def matrix(self, robot: str) -> Matrix:
        return self.time[robot]

    def nearest(self, robot: str, a: str, among: Sequence[str]) -> Tuple[Optional[str], Optional[float]]:
        """The place of ``among`` ``robot`` reaches soonest from ``a``, with the time."""
        best, best_t = None, None
        for p in among:
            t = self.cost(robot, a, p)
            if t is not None and (best_t is None or t < best_t):
                best, best_t = p, t
        return best, best_t

    def mean_matrix(self) -> Matrix:
        """Over the robots: the mean travel time of each pair reachable by any robot."""
        n = len(self.locations)
        out: Matrix = [[None] * n for _ in range(n)]
        for i in range(n):
            for j in range(n):
                vals = [m[i][j] for m in self.time.values() if m[i][j] is not None]
                out[i][j] = sum(vals) / len(vals) if vals else None
        return out

    def embedding(self, dims: int = 3) -> Dict[str, Tuple[float, float, float]]:
        """Points whose Euclidean distances approximate the (robot-mean, symmetrised)
        travel times, by classical MDS; unreachable pairs count as twice the
        largest known time.  Only for clustering (Robot Distribution): the
        allocation's travel costs stay the matrices."""
        from dhrta.alloc.positions import classical_mds
        m = self.mean_matrix()
        known = [v for row in m for v in row if v is not None and v > 0]
        far = 2.0 * max(known) if known else 1.0
        n = len(self.locations)
        full = [[0.0 if i == j else (m[i][j] if m[i][j] is not None else far) for j in range(n)]
                for i in range(n)]
        for i in range(n):  # a one-way pair is as far as its known direction
            for j in range(n):
                if m[i][j] is None and m[j][i] is not None:
                    full[i][j] = m[j][i]
        X = classical_mds(full, dims)
        return {name: (float(X[i, 0]), float(X[i, 1]) if dims > 1 else 0.0,
                       float(X[i, 2]) if dims > 2 else 0.0)
                for i, name in enumerate(self.locations)}


def find_movers(domain: Domain, robot_type: str, predicate: Optional[str] = None) -> List[Mover]:
    """Every action that moves an object of ``robot_type`` from one location to
    another (deletes ``(P .. ?r .. ?from ..)``, adds ``(P .. ?r .. ?to ..)``),
    optionally only through the position predicate ``predicate``."""
    out: List[Mover] = []
    for a in domain.actions:
        adds = [l for p, l in effect_literals(a.effect) if p]
        dels = [l for p, l in effect_literals(a.effect) if not p]
        found = None
        for ad in adds:
            if predicate and ad[0] != predicate:
                continue
            for de in dels:
                if ad[0] != de[0] or len(ad) != len(de) or len(ad) < 3:
                    continue
                same = [i for i in range(1, len(ad)) if ad[i] == de[i] and is_var(ad[i])]
                diff = [i for i in range(1, len(ad)) if ad[i] != de[i] and is_var(ad[i]) and is_var(de[i])]
                if len(same) != 1 or len(diff) != 1:
                    continue
                rt = a.param_type(ad[same[0]])
                if rt and domain.is_subtype(rt, robot_type) or (rt and domain.is_subtype(robot_type, rt)):
                    found = Mover(a.name, ad[0], ad[same[0]], de[diff[0]], ad[diff[0]])
                    break
            if found:
                break
        if found:
            out.append(found)
    return out


def _mentions(tree, var: str) -> bool:
    if isinstance(tree, tuple):
        return any(_mentions(x, var) for x in tree)
    return tree == var


def _without_position(cond, mover: Mover):
    """The condition less the robot's own position atoms (the mover's state)."""
    if not isinstance(cond, tuple) or not cond:
        return cond
    if cond[0] == "and":
        return ("and",) + tuple(_without_position(c, mover) for c in cond[1:]
                                if not _is_position(c, mover))
    return () if _is_position(cond, mover) else cond


def _is_position(c, mover: Mover) -> bool:
    from dhrta.pddl.model import strip_time
    c = strip_time(c)
    return isinstance(c, tuple) and c and c[0] == mover.predicate and mover.robot_var in c


def infer_travel(domain: Domain, problem: Problem, analyzer, robots: Sequence[str],
                 location_type: str, position_predicate: Optional[str] = None,
                 max_locations: int = 400) -> Optional[TravelModel]:
    """The travel model of ``robots`` over the objects of ``location_type``
    (see the module doc); None when the robot type has no mover.
    ``analyzer`` is a :class:`dhrta.alloc.capabilities.Analyzer` of the problem."""
    import numpy as np

    movers = find_movers(domain, analyzer.robot_type, position_predicate)
    locs = problem.objects_of_type(domain, location_type)
    if not movers or not locs:
        return None
    if len(locs) > max_locations:
        return None
    idx = {n: i for i, n in enumerate(locs)}
    n = len(locs)
    edges: Dict[str, Dict[Tuple[str, str], Tuple[float, str]]] = {r: {} for r in robots}
    notes: List[str] = []
    unknown_duration = set()
    for mv in movers:
        a = domain.action(mv.action)
        cond = _without_position(a.condition, mv)
        robot_free = not _mentions(cond, mv.robot_var) and not _mentions(a.duration, mv.robot_var)
        shared: Optional[Dict[Tuple[str, str], float]] = None
        for r in robots:
            if robot_free and shared is not None:
                found = shared
            else:
                found = {}
                for s in analyzer.solutions(a, {mv.robot_var: r}, limit=n * n + 1):
                    froms = [s[mv.from_var]] if mv.from_var in s else locs
                    tos = [s[mv.to_var]] if mv.to_var in s else locs
                    for x in froms:
                        for y in tos:
                            if x == y or (x, y) in found or x not in idx or y not in idx:
                                continue
                            b = dict(s)
                            b[mv.from_var], b[mv.to_var] = x, y
                            if analyzer.possible(cond, b, r, 0) is False:
                                continue
                            d = analyzer.duration(a, b)
                            if d is None or not math.isfinite(d) or d < 0:
                                unknown_duration.add(mv.action)
                                continue
                            found[(x, y)] = d
                if robot_free:
                    shared = found
            er = edges[r]
            for key, d in found.items():
                if key not in er or d < er[key][0]:
                    er[key] = (d, mv.action)
    for name in sorted(unknown_duration):
        notes.append(f"mover {name!r}: some edges have no evaluable duration (left out)")
    time: Dict[str, Matrix] = {}
    cache: Dict[Tuple, Matrix] = {}
    for r in robots:
        key = tuple(sorted((k, v[0]) for k, v in edges[r].items()))
        if key in cache:
            time[r] = cache[key]
            continue
        D = np.full((n, n), np.inf)
        np.fill_diagonal(D, 0.0)
        for (x, y), (d, _) in edges[r].items():
            i, j = idx[x], idx[y]
            D[i, j] = min(D[i, j], d)
        for k in range(n):  # Floyd-Warshall, one row/column at a time
            D = np.minimum(D, D[:, k:k + 1] + D[k:k + 1, :])
        m = [[None if not math.isfinite(v) else float(v) for v in row] for row in D.tolist()]
        cache[key] = m
        time[r] = m
    return TravelModel(locations=list(locs), time=time, movers=[m.action for m in movers],
                       edges=edges, notes=notes)


def edge_consumption(domain: Domain, analyzer, model: TravelModel, robot: str,
                     function: str) -> Optional[float]:
    """Consumption of the robot's fluent ``function`` per second of travel on its
    direct edges (the mover's ``decrease`` over its duration, the largest over
    the edges: a safe estimate); None when the movers do not consume it."""
    rates = []
    movers = {m.action: m for m in find_movers(domain, analyzer.robot_type)}
    for (x, y), (d, name) in model.edges.get(robot, {}).items():
        mv = movers.get(name)
        a = domain.action(name)
        if mv is None or a is None or d <= 0:
            continue
        b = {mv.robot_var: robot, mv.from_var: x, mv.to_var: y}
        used = 0.0
        hit = False
        for op, lhs, expr in numeric_effects(a.effect):
            if op == "decrease" and isinstance(lhs, tuple) and lhs[0] == function:
                v = analyzer.number(expr, b)
                if v is not None:
                    used += v
                    hit = True
        if hit:
            rates.append(used / d)
    return max(rates) if rates else None
