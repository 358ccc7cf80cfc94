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

The condition and the duration are evaluated for all (from, to) pairs at once
(beyond :data:`dhrta.alloc.positions.SMALL_GRAPH` locations; below it pair by pair,
which costs less than importing numpy), over numpy arrays (:class:`_Grid`: the same Kleene values and numbers as the
per-pair calls), once per binding of the static atoms, and robots with the same
static bindings and the same facts and fluents read by the condition and the
duration share their edges.

Where Robot Distribution needs points, :meth:`TravelModel.embedding` embeds the
cost matrix by classical MDS (:func:`dhrta.alloc.positions.classical_mds`).
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.pddl.model import (ARITHMETIC, COMPARATORS, TIME_SPECS, Action, Domain, Problem, effect_literals,
                              is_number, is_var, numeric_effects)

from dhrta.alloc.positions import SMALL_GRAPH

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
        return {name: (X[i][0], X[i][1] if dims > 1 else 0.0, X[i][2] if dims > 2 else 0.0)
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


def _heads(tree, var: str, out: set) -> set:
    """Heads of the atoms and fluent terms of ``tree`` that have ``var`` as an argument."""
    if isinstance(tree, tuple) and tree:
        if isinstance(tree[0], str) and var in tree[1:]:
            out.add(tree[0])
        for x in tree[1:]:
            _heads(x, var, out)
    return out


def _signature(analyzer, mv: Mover, robot: str, sols, cond, duration) -> Optional[Tuple]:
    """What the mover's edges of ``robot`` depend on, with the robot renamed: its
    bindings of the static atoms and every fact and fluent of a predicate or
    function the condition or the duration applies to the robot; None when the
    robot's name itself matters (an equality, a binding to it)."""
    w = analyzer.world
    # the condition reads facts, and only the static fluents (a fluent the movers
    # change, such as the battery, is unknown there); the duration reads every fluent
    cond_heads = _heads(cond, mv.robot_var, set())
    heads = cond_heads | _heads(duration, mv.robot_var, set())
    if "=" in heads:
        return None
    fluent_heads = {h for h in cond_heads if h in w.static_funcs} | _heads(duration, mv.robot_var, set())

    def ren(t):
        return tuple("?self" if x == robot else x for x in t)

    out = []
    for s in sols:
        if any(v == robot for k, v in s.items() if k != mv.robot_var):
            return None
        out.append(tuple(sorted((k, v) for k, v in s.items() if k != mv.robot_var)))
    facts = []
    for h in sorted(heads):
        for f in w.by_pred.get(h, ()):
            if robot in f[1:]:
                facts.append(ren(f))
    fl = []
    for k, v in w.fluents.items():
        if k[0] in fluent_heads and robot in k[1:]:
            fl.append((ren(k), v))
    return (tuple(out), tuple(sorted(facts)), tuple(sorted(fl)))


_FALSE, _UNKNOWN, _TRUE = 0, 1, 2   # Kleene values, ordered: and = min, or = max


class _Unsupported(Exception):
    pass


class _Grid:
    """:meth:`Analyzer.possible` (depth 0) and :meth:`Analyzer.duration` of a mover
    evaluated at once over every (from, to) pair of locations, with numpy arrays:
    the same Kleene values and numbers as the per-pair calls."""

    def __init__(self, analyzer, mv: Mover, locs: Sequence[str], idx: Dict[str, int]):
        self.an, self.mv, self.locs, self.idx = analyzer, mv, list(locs), idx
        self._terms: Dict[Tuple, object] = {}

    def edges(self, cond, a: Action, s: Dict[str, str], robot: str,
              found: Dict[Tuple[str, str], float]) -> bool:
        """Add to ``found`` the edges the solution ``s`` allows (the first duration
        per edge counts, as in the per-pair loop); False when some possible edge
        has no evaluable duration."""
        mv = self.mv
        if (mv.from_var in s and s[mv.from_var] not in self.idx) or \
                (mv.to_var in s and s[mv.to_var] not in self.idx):
            return True
        if (mv.from_var in s and mv.to_var in s) or len(self.locs) <= SMALL_GRAPH:
            # one edge, or a few locations: cheaper without arrays (and without importing numpy)
            return self._per_pair(cond, a, s, robot, found)
        import numpy as np
        rows = [self.idx[s[mv.from_var]]] if mv.from_var in s else list(range(len(self.locs)))
        cols = [self.idx[s[mv.to_var]]] if mv.to_var in s else list(range(len(self.locs)))
        b = {k: v for k, v in s.items() if k not in (mv.from_var, mv.to_var)}
        self.rows, self.cols = np.array(rows), np.array(cols)
        self.b, self.robot = b, robot
        self._rows_t, self._cols_t = tuple(rows), tuple(cols)
        shape = (len(rows), len(cols))
        try:
            ok = np.broadcast_to(self.truth(cond), shape)
            dur = np.broadcast_to(self.duration(a), shape)
        except _Unsupported:
            return self._per_pair(cond, a, s, robot, found)
        possible = (ok != _FALSE) & (self.rows[:, None] != self.cols[None, :])
        good = possible & np.isfinite(dur) & (dur >= 0)
        locs = self.locs
        complete = all((locs[rows[i]], locs[cols[j]]) in found for i, j in zip(*np.nonzero(possible & ~good)))
        ii, jj = np.nonzero(good)
        pairs = self._pairs(rows, cols)
        keys = [pairs[f] for f in (ii * len(cols) + jj).tolist()]
        vals = dur[ii, jj].tolist()
        if not found:
            found.update(zip(keys, vals))  # the first solution's edges: all of them, at C speed
        else:
            for k, v in zip(keys, vals):
                if k not in found:
                    found[k] = v
        return complete

    def _pairs(self, rows, cols) -> List[Tuple[str, str]]:
        """``(from, to)`` names of every cell of the grid, row by row (made once per grid)."""
        key = (tuple(rows), tuple(cols))
        got = getattr(self, "_pair_cache", None)
        if got is None or got[0] != key:
            locs = self.locs
            got = (key, [(locs[i], locs[j]) for i in rows for j in cols])
            self._pair_cache = got
        return got[1]

    def _per_pair(self, cond, a, s, robot, found) -> bool:
        mv, an, complete = self.mv, self.an, True
        froms = [s[mv.from_var]] if mv.from_var in s else self.locs
        tos = [s[mv.to_var]] if mv.to_var in s else self.locs
        for x in froms:
            for y in tos:
                if x == y or (x, y) in found or x not in self.idx or y not in self.idx:
                    continue
                b = dict(s)
                b[mv.from_var], b[mv.to_var] = x, y
                if an.possible(cond, b, robot, 0) is False:
                    continue
                d = an.duration(a, b)
                if d is None or not math.isfinite(d) or d < 0:
                    complete = False
                    continue
                found[(x, y)] = d
        return complete

    def _grid_vars(self, tree) -> bool:
        return _mentions(tree, self.mv.from_var) or _mentions(tree, self.mv.to_var)

    def _objects(self, t):
        """An object term as an array of location indices or a name (or a free variable)."""
        if t == self.mv.from_var:
            return self.rows[:, None]
        if t == self.mv.to_var:
            return self.cols[None, :]
        return self.b.get(t, t)

    # -- Kleene values, as arrays of _FALSE/_UNKNOWN/_TRUE -------------------
    def truth(self, f):
        import numpy as np
        if not self._grid_vars(f):
            v = self.an.possible(f, self.b, self.robot, 0)
            return _TRUE if v is True else _FALSE if v is False else _UNKNOWN
        h = f[0]
        if h in ("at", "over") and len(f) == 3 and f[1] in TIME_SPECS:
            return self.truth(f[2])
        if h == "and":
            out = _TRUE
            for x in f[1:]:
                out = np.minimum(out, self.truth(x))
            return out
        if h == "or":
            out = _FALSE
            for x in f[1:]:
                out = np.maximum(out, self.truth(x))
            return out
        if h == "not":
            return _TRUE - np.asarray(self.truth(f[1]))
        if h == "imply":
            return np.maximum(_TRUE - np.asarray(self.truth(f[1])), self.truth(f[2]))
        if h in ("exists", "forall"):
            return _UNKNOWN
        an = self.an
        if h in COMPARATORS and not (h == "=" and not isinstance(f[1], tuple)
                                     and not is_number(f[1]) and f[1] not in an.domain.functions):
            x = np.asarray(self.number(f[1], True), dtype=float)
            y = np.asarray(self.number(f[2], True), dtype=float)
            with np.errstate(invalid="ignore"):
                val = {"<": x < y, "<=": x <= y, "=": np.abs(x - y) < 1e-9, ">=": x >= y, ">": x > y}[h]
            return np.where(np.isnan(x) | np.isnan(y), _UNKNOWN, np.where(val, _TRUE, _FALSE))
        if h == "=":
            x, y = self._objects(f[1]), self._objects(f[2])
            if (isinstance(x, str) and is_var(x)) or (isinstance(y, str) and is_var(y)):
                return _UNKNOWN
            x = x if not isinstance(x, str) else self.idx.get(x, -1)
            y = y if not isinstance(y, str) else self.idx.get(y, -1)
            return np.where(np.asarray(x) == np.asarray(y), _TRUE, _FALSE)
        if not isinstance(h, str) or any(isinstance(t, tuple) for t in f[1:]):
            raise _Unsupported(h)
        return self._atom(f)

    def _atom(self, f):
        """An atom over the grid: true where a fact; else false for a static
        predicate (unknown where a timed literal adds it), unknown otherwise."""
        import numpy as np
        w = self.an.world
        g = tuple(self.b.get(t, t) for t in f)
        mv = self.mv
        if any(is_var(t) and t not in (mv.from_var, mv.to_var) for t in g[1:]):
            return _UNKNOWN
        h = g[0]
        static = h in w.static_preds
        base = _FALSE if static else _UNKNOWN
        out = np.full((len(self.rows), len(self.cols)), base, dtype=np.int8)
        rpos = {r: i for i, r in enumerate(self.rows.tolist())}
        cpos = {c: j for j, c in enumerate(self.cols.tolist())}

        def mark(pool, value):
            for fact in pool:
                if len(fact) != len(g):
                    continue
                vals: Dict[str, str] = {}
                ok = True
                for p, o in zip(g[1:], fact[1:]):
                    if p in (mv.from_var, mv.to_var):
                        if vals.setdefault(p, o) != o:
                            ok = False
                            break
                    elif p != o:
                        ok = False
                        break
                if not ok:
                    continue
                i = rpos.get(self.idx.get(vals[mv.from_var], -1)) if mv.from_var in vals else None
                j = cpos.get(self.idx.get(vals[mv.to_var], -1)) if mv.to_var in vals else None
                if (mv.from_var in vals and i is None) or (mv.to_var in vals and j is None):
                    continue
                out[slice(None) if i is None else i, slice(None) if j is None else j] = value
        if static and h in w.til_preds:
            mark([x for x in w.til_added if x[0] == h], _UNKNOWN)
        mark([x for x in w.by_pred.get(h, ()) if x in w.facts], _TRUE)
        return out

    # -- numbers, as float arrays with NaN for unknown ------------------------
    def number(self, e, static_only: bool = False):
        import numpy as np
        an = self.an
        if not self._grid_vars(e):
            v = an.number(e, self.b, static_only)
            return math.nan if v is None else v
        if not isinstance(e, tuple):
            raise _Unsupported(e)
        h = e[0]
        if h in ARITHMETIC:
            vals = [np.asarray(self.number(x, static_only), dtype=float) for x in e[1:]]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                if h == "+":
                    return sum(vals[1:], vals[0])
                if h == "-":
                    return -vals[0] if len(vals) == 1 else vals[0] - sum(vals[2:], vals[1])
                if h == "*":
                    out = vals[0]
                    for v in vals[1:]:
                        out = out * v
                    return out
                out = vals[0]
                for v in vals[1:]:  # a division by zero is unknown, as in Analyzer.number
                    out = np.where(v == 0, math.nan, out / np.where(v == 0, 1.0, v))
                return out
        if static_only and h not in an.world.static_funcs:
            return math.nan
        if any(isinstance(t, tuple) for t in e[1:]):
            raise _Unsupported(h)
        key = tuple(self.b.get(t, t) for t in e)
        mv = self.mv
        if any(is_var(t) and t not in (mv.from_var, mv.to_var) for t in key[1:]):
            return math.nan
        ck = (key, self._rows_t if mv.from_var in key else None, self._cols_t if mv.to_var in key else None)
        got = self._terms.get(ck)
        if got is not None:  # the fluents of the initial state: the same for every robot
            return got
        fl = an.world.fluents
        rows = self.rows.tolist() if mv.from_var in key else [None]
        cols = self.cols.tolist() if mv.to_var in key else [None]
        locs = self.locs
        out = np.full((len(rows), len(cols)), math.nan)
        for i, r in enumerate(rows):
            for j, c in enumerate(cols):
                k = tuple(locs[r] if t == mv.from_var else locs[c] if t == mv.to_var else t for t in key)
                v = fl.get(k)
                if v is not None:
                    out[i, j] = v
        self._terms[ck] = out
        return out

    def duration(self, a: Action):
        """:meth:`Analyzer.duration` over the grid (NaN: none)."""
        from dhrta.alloc.capabilities import duration_of
        return duration_of(a, lambda e: self.number(e), _ArrayOps)


class _ArrayOps:
    """:class:`dhrta.alloc.capabilities.ScalarOps` over numpy arrays, NaN for unknown."""
    unknown = math.nan

    @staticmethod
    def known(v):
        import numpy as np
        return ~np.isnan(np.asarray(v, dtype=float))

    @staticmethod
    def fmax(x, y):
        import numpy as np
        return np.fmax(np.asarray(x, dtype=float), np.asarray(y, dtype=float))

    @staticmethod
    def where(cond, x, y):
        import numpy as np
        return np.where(cond, x, y)


def infer_travel(domain: Domain, problem: Problem, analyzer, robots: Sequence[str],
                 location_type: str, position_predicate: Optional[str] = None,
                 max_locations: int = 400) -> Optional[TravelModel]:
    """The travel model of ``robots`` over the objects of ``location_type``
    (see the module doc); None when the robot type has no mover.
    ``analyzer`` is a :class:`dhrta.alloc.capabilities.Analyzer` of the problem."""
    from dhrta.alloc.positions import shortest_paths

    movers = find_movers(domain, analyzer.robot_type, position_predicate)
    locs = problem.objects_of_type(domain, location_type)
    if not movers or not locs:
        return None
    if len(locs) > max_locations:
        return None
    idx = {n: i for i, n in enumerate(locs)}
    n = len(locs)
    notes: List[str] = []
    unknown_duration = set()
    # per robot, the edge sets of its movers; robots with the same sets share one
    # edge table and one matrix (the classes of a fleet, not every robot)
    per_robot: Dict[str, List[Tuple[str, Dict[Tuple[str, str], float]]]] = {r: [] for r in robots}
    for mv in movers:
        a = domain.action(mv.action)
        cond = _without_position(a.condition, mv)
        robot_free = not _mentions(cond, mv.robot_var) and not _mentions(a.duration, mv.robot_var)
        grid = _Grid(analyzer, mv, locs, idx)
        shared: Dict[Tuple, Dict[Tuple[str, str], float]] = {}
        for r in robots:
            # robots whose static facts give the same bindings and whose fluents
            # read by the condition and the duration are equal share the edges
            sols = list(analyzer.solutions(a, {mv.robot_var: r}, limit=n * n + 1))
            key = None if robot_free else _signature(analyzer, mv, r, sols, cond, a.duration)
            if robot_free or key is not None:
                key = ("free",) if robot_free else key
                found = shared.get(key)
            else:
                found = None
            if found is None:
                found = {}
                for s in sols:
                    if grid.edges(cond, a, s, r, found) is False:
                        unknown_duration.add(mv.action)
                if key is not None:
                    shared[key] = found
            per_robot[r].append((mv.action, found))
    for name in sorted(unknown_duration):
        notes.append(f"mover {name!r}: some edges have no evaluable duration (left out)")
    edges: Dict[str, Dict[Tuple[str, str], Tuple[float, str]]] = {}
    time: Dict[str, Matrix] = {}
    groups: Dict[Tuple[int, ...], str] = {}  # identities of a robot's edge sets -> first robot with them
    scalable: List[Tuple[str, tuple]] = []  # robots whose shortest paths were computed, with their edges
    for r in robots:
        gk = tuple(id(f) for _, f in per_robot[r])
        first = groups.get(gk)
        if first is not None:
            edges[r], time[r] = edges[first], time[first]
            continue
        groups[gk] = r
        er: Dict[Tuple[str, str], Tuple[float, str]] = {}
        for name, found in per_robot[r]:  # the fastest mover per edge
            if not er:
                er = {k: (d, name) for k, d in found.items()}
                continue
            for k, d in found.items():
                if k not in er or d < er[k][0]:
                    er[k] = (d, name)
        edges[r] = er
        scaled = _scaled(er, scalable)
        if scaled is not None:
            # the same edges as an earlier robot's, every duration times one factor
            # (a speed of its own): its shortest paths are theirs times that factor
            first, c = scaled
            time[r] = [[None if v is None else v * c for v in row] for row in time[first]]
            continue
        scalable.append((r, _edge_lists(er)))
        D = [[math.inf] * n for _ in range(n)]
        for i in range(n):
            D[i][i] = 0.0
        for (x, y), (d, _) in er.items():
            i, j = idx[x], idx[y]
            D[i][j] = min(D[i][j], d)
        time[r] = shortest_paths(D)
    return TravelModel(locations=list(locs), time=time, movers=[m.action for m in movers],
                       edges=edges, notes=notes)


def _scaled(er: Dict[Tuple[str, str], Tuple[float, str]], earlier: List[Tuple[str, tuple]]):
    """``(robot, factor)`` of an earlier robot whose edges are these, each by the same
    mover, every duration ``factor`` times as long; None when there is none.
    ``earlier``: ``(robot, (edge keys, durations, movers))`` as :func:`_edge_lists` gives."""
    if not er:
        return None
    keys = durs = names = None
    for r0, (k0, d0, n0) in earlier:
        if len(k0) != len(er):
            continue
        if keys is None:
            keys, durs, names = _edge_lists(er)
        if keys != k0 or names != n0 or d0[0] <= 0 or durs[0] <= 0:
            continue
        c = durs[0] / d0[0]
        if len(durs) > 4096 and "numpy" in sys.modules:  # large grids imported it already
            import numpy as np
            a, b = np.asarray(durs), np.asarray(d0) * c
            ok = bool(np.all(np.abs(a - b) <= 1e-9 * np.maximum(1.0, a)))
        else:
            ok = all(abs(x * c - y) <= 1e-9 * max(1.0, y) for x, y in zip(d0, durs))
        if ok:
            return r0, c
    return None


def _edge_lists(er: Dict[Tuple[str, str], Tuple[float, str]]) -> tuple:
    """``(keys, durations, movers)`` of an edge table, in its order."""
    return list(er), [d for d, _ in er.values()], [n for _, n in er.values()]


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
