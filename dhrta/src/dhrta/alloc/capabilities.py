"""Capability inference: which robot can achieve which goal, and how long it takes,
read from the domain and problem themselves (no ROS).

For every goal literal:

* the *achieving actions* are those with a positive effect that unifies with it;
* the *capability* is what those actions require of the robot through STATIC
  predicates (never changed by an action effect), e.g. ``(equipped_for_imaging
  ?auv ?camera)`` or ``(can_sample ?r)``.  A robot ``r`` can do goal ``g`` iff
  some achieving action, with the robot parameter bound to ``r`` and the goal's
  arguments bound, has a binding of its remaining parameters (existential, e.g.
  over sensor objects) under which its precondition is not false in the initial
  state: static atoms are looked up in :init (and the facts timed initial
  literals add), numeric comparisons over static functions are evaluated, and
  non-static atoms that are false initially must be achievable by ``r`` itself
  (recursively, to a small depth: a valve can be turned only by a robot that can
  also inspect it);
* the *duration* is the achieving action's ``:duration`` evaluated in the initial
  state with that binding (for ``:duration-inequalities`` the lower bound).

Robot type heuristic (``robot_type`` overrides it): the type of the object that
a *mover* action relocates, i.e. an action that adds ``(P .. ?x .. ?to ..)`` and
deletes ``(P .. ?x .. ?from ..)`` (navigation); the moved parameter's type is the
robot type and the changing parameter's type is the location (waypoint) type.
Without a mover, the type that occurs as a parameter in the most goal-achieving
actions (ties: the one that is most often the first parameter).

Each class of goals (same achieving actions and same set of capable robots)
gets one capability label — the achieving action name(s), suffixed ``_2``,
``_3``... when goals of the same action have different capable robot sets —
and each robot gets the labels it can do: that is what the allocation core needs.

Goals that depend on each other (the achieving action of one needs another goal
literal, e.g. turning a valve needs it inspected) are grouped: a group goes to
one robot, in dependency order.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import threading
from typing import Dict, Iterable, List, Optional, Sequence, Set, Tuple

from dhrta.pddl.model import (ARITHMETIC, COMPARATORS, TIME_SPECS, Action, Domain, Problem, atoms_in,
                         arithmetic, conjuncts, effect_literals, is_number, is_var, strip_time,
                         substitute)
from dhrta.alloc.teams import form_teams, goal_team, team_members

Tree = object  # str | tuple of Tree (see dhrta.pddl.model)

MAX_SOLUTIONS = 16
RECURSION_DEPTH = 2


class CapabilityError(ValueError):
    """The domain/problem/override cannot be analysed (e.g. no robot type)."""


@dataclass
class GoalInfo:
    """One goal literal and what achieving it takes."""
    name: str                       # unique identifier, e.g. g03_image_taken_poi2
    literal: Tuple[str, ...]        # the ground atom
    actions: List[str] = field(default_factory=list)          # achieving action names
    robots: List[str] = field(default_factory=list)           # robots that can do it
    durations: Dict[str, float] = field(default_factory=dict)  # per capable robot
    capability: str = ""            # the label of its class
    waypoint: Optional[str] = None  # where it is achieved
    depends_on: List[str] = field(default_factory=list)       # names of goals needed first
    reason: str = ""                # why no robot can do it (when robots is empty)

    @property
    def predicate(self) -> str:
        return self.literal[0]

    @property
    def duration(self) -> float:
        """The shortest duration over the capable robots (0 when none)."""
        return min(self.durations.values()) if self.durations else 0.0


@dataclass
class Capabilities:
    """Result of :func:`infer_capabilities`."""
    robot_type: str
    robots: List[str]
    goals: List[GoalInfo]
    robot_capabilities: Dict[str, List[str]]
    location_type: Optional[str] = None
    at_predicate: Optional[str] = None      # (at ?robot ?location) style predicate
    at_positions: Tuple[int, int] = (0, 1)  # argument index of robot, location in it
    mover_action: Optional[str] = None
    other_goals: List[Tuple[Tree, str]] = field(default_factory=list)  # non-atomic goals + reason
    notes: List[str] = field(default_factory=list)
    #: helper agent -> the robot whose team it is in (:mod:`dhrta.alloc.teams`)
    helpers: Dict[str, str] = field(default_factory=dict)
    #: robot -> seconds before a helper reaches it (it cannot move earlier)
    ready: Dict[str, float] = field(default_factory=dict)

    def goal(self, name: str) -> GoalInfo:
        for g in self.goals:
            if g.name == name:
                return g
        raise KeyError(name)

    def groups(self) -> List[List[str]]:
        """Goal names grouped by dependency (each group in dependency order)."""
        parent = {g.name: g.name for g in self.goals}

        def find(x):
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        for g in self.goals:
            for d in g.depends_on:
                parent[find(g.name)] = find(d)
        order = _topo([g.name for g in self.goals], {g.name: g.depends_on for g in self.goals})
        out: Dict[str, List[str]] = {}
        for n in order:
            out.setdefault(find(n), []).append(n)
        return list(out.values())

    def robot_start(self, problem: Problem) -> Dict[str, Optional[str]]:
        """Start location of every robot: the ``(at r wp)`` of :init."""
        out: Dict[str, Optional[str]] = {r: None for r in self.robots}
        if not self.at_predicate:
            return out
        ri, li = self.at_positions
        for f in problem.facts():
            if f[0] == self.at_predicate and len(f) > max(ri, li) and f[1 + ri] in out:
                out[f[1 + ri]] = f[1 + li]
        return out


def _topo(names: List[str], deps: Dict[str, List[str]]) -> List[str]:
    out, seen = [], set()

    def visit(n, stack):
        if n in seen or n in stack:
            return
        stack.add(n)
        for d in deps.get(n, []):
            visit(d, stack)
        seen.add(n)
        out.append(n)

    for n in names:
        visit(n, set())
    return out


# ---------------------------------------------------------------------------
# the analysis


class _World:
    """Initial-state facts indexed for the relaxed satisfiability checks."""

    def __init__(self, domain: Domain, problem: Problem):
        self.domain = domain
        self.problem = problem
        self.static_preds = set(domain.predicates) - domain.effect_predicates()
        self.static_funcs = set(domain.functions) - domain.effect_functions()
        self.facts: Set[Tuple[str, ...]] = set(tuple(f) for f in problem.facts())
        self.til_preds: Set[str] = set()
        self.til_added: Set[Tuple[str, ...]] = set()
        for _, lit in problem.tils():
            if lit and lit[0] == "not":
                self.til_preds.add(lit[1][0])
            elif lit and lit[0] != "=":
                self.til_preds.add(lit[0])
                self.til_added.add(tuple(lit))
        self.by_pred: Dict[str, List[Tuple[str, ...]]] = {}
        self.by_arg: Dict[Tuple[str, int, str], List[Tuple[str, ...]]] = {}
        for f in sorted(self.facts | self.til_added):
            self.by_pred.setdefault(f[0], []).append(f)
            for i, v in enumerate(f[1:], start=1):
                self.by_arg.setdefault((f[0], i, v), []).append(f)
        self.fluents = problem.fluents()
        self.obj_type = dict(domain.constants)
        self.obj_type.update(problem.objects)

    def objects_of(self, t: str) -> List[str]:
        return self.problem.objects_of_type(self.domain, t)

    def type_ok(self, obj: str, t: str) -> bool:
        ot = self.obj_type.get(obj)
        return ot is not None and self.domain.is_subtype(ot, t)


def _unify(pattern: Sequence[str], ground: Sequence[str], binding: Dict[str, str]) -> Optional[Dict[str, str]]:
    if len(pattern) != len(ground) or pattern[0] != ground[0]:
        return None
    b = dict(binding)
    for p, g in zip(pattern[1:], ground[1:]):
        if is_var(p):
            if b.get(p, g) != g:
                return None
            b[p] = g
        elif p != g:
            return None
    return b


class ScalarOps:
    """The operations :func:`duration_of` needs, on floats with None for unknown."""
    unknown = None

    @staticmethod
    def known(v):
        return v is not None

    @staticmethod
    def fmax(x, y):
        return y if x is None else x if y is None else max(x, y)

    @staticmethod
    def where(cond, x, y):
        return x if cond else y


def duration_of(a: Action, number, ops=ScalarOps):
    """The duration of action ``a``: 0 for a plain action; else the exact value of
    ``(= ?duration e)``, else the largest lower bound (``>=``, ``>``), else 0 when
    it is only bounded above, else unknown.  ``number(e)`` evaluates an
    expression; ``ops`` are the operations on its values (:class:`ScalarOps`, or
    arrays with NaN for unknown: :class:`dhrta.alloc.travel` evaluates every pair
    of locations at once).  The one place of that rule."""
    if not a.durative:
        return 0.0
    exact = lower = upper = ops.unknown
    for c in conjuncts(a.duration):
        c = strip_time(c)
        if not isinstance(c, tuple) or len(c) != 3:
            continue
        v = number(c[2])
        if c[0] == "=":
            exact = v
        elif c[0] in (">=", ">"):
            lower = ops.fmax(lower, v)
        elif c[0] in ("<=", "<"):
            upper = v
    out = ops.where(ops.known(upper), 0.0, ops.unknown)
    out = ops.where(ops.known(lower), lower, out)
    return ops.where(ops.known(exact), exact, out)


_WORLDS: List[Tuple[Domain, Problem, Tuple, "_World"]] = []  # the last few, newest first
_WORLDS_LOCK = threading.Lock()


def _world(domain: Domain, problem: Problem) -> _World:
    """The indexed initial state of ``problem``, built once: the capability, travel,
    resource and chain analyses of one problem each make an Analyzer of it (on
    a 400-goal problem each index took a second).  Keyed by identity and by the
    identities of the problem's parts, so a changed problem gets a new one.  Each
    caller gets its own copy of the fluent values (an analysis may try another
    initial value); the indexes are shared and read only."""
    import copy
    key = (id(problem.init), len(problem.init), id(problem.objects), len(problem.objects))
    with _WORLDS_LOCK:
        found = next((w for d, p, k, w in _WORLDS if d is domain and p is problem and k == key), None)
    if found is None:
        found = _World(domain, problem)
        with _WORLDS_LOCK:
            _WORLDS.insert(0, (domain, problem, key, found))
            del _WORLDS[4:]
    w = copy.copy(found)
    w.fluents = dict(found.fluents)
    return w


class Analyzer:
    """Relaxed reachability of goal literals per robot (see the module doc)."""

    def __init__(self, domain: Domain, problem: Problem, robot_type: Optional[str] = None):
        self.domain = domain
        self.problem = problem
        self.world = _world(domain, problem)
        self.mover = _find_mover(domain)
        self._adds: Dict[str, List[Tuple[Action, Tuple[str, ...]]]] = {}
        for a in domain.actions:
            for pos, lit in effect_literals(a.effect):
                if pos:
                    self._adds.setdefault(lit[0], []).append((a, lit))
        if robot_type:
            if robot_type != "object" and robot_type not in domain.types:
                raise CapabilityError(f"robot type {robot_type!r} is not a type of domain {domain.name!r}")
            self.robot_type = robot_type
            self.heuristic = "given"
        elif self.mover:
            self.robot_type = self.mover[3]
            self.heuristic = f"type moved by action {self.mover[0]!r}"
        else:
            self.robot_type = self._robot_type_by_count()
            self.heuristic = "most common parameter type of goal-achieving actions"
        self.robots = self.world.objects_of(self.robot_type)
        self._memo: Dict[Tuple, bool] = {}
        self._static_atoms: Dict[str, List[Tuple[str, ...]]] = {}
        self._options: Dict[Tuple, List] = {}

    # -- robot type ---------------------------------------------------------
    def _robot_type_by_count(self) -> str:
        counts: Dict[str, List[int]] = {}
        for lit in conjuncts(self.problem.goal):
            if not isinstance(lit, tuple) or lit[0] not in self.domain.predicates:
                continue
            for a, _ in self._achievers(lit, {}):
                seen = set()
                for i, (_, t) in enumerate(a.params):
                    c = counts.setdefault(t, [0, 0])
                    if t not in seen:
                        c[0] += 1
                        seen.add(t)
                    if i == 0:
                        c[1] += 1
        counts = {t: c for t, c in counts.items() if self.world.objects_of(t)}
        if not counts:
            raise CapabilityError("cannot infer the robot type: no action achieves a goal "
                                  "(give --robot-type)")
        return max(counts, key=lambda t: (counts[t][0], counts[t][1], t))

    def robot_param(self, a: Action) -> Optional[str]:
        for p, t in a.params:
            if self.domain.is_subtype(t, self.robot_type):
                return p
        return None

    # -- achievers ----------------------------------------------------------
    def _achievers(self, atom: Tuple[str, ...], binding: Dict[str, str]):
        for a, lit in self._adds.get(atom[0], ()):
            b = _unify(lit, atom, binding)
            if b is not None:
                yield a, b

    # -- binding search over static atoms -------------------------------------
    def solutions(self, a: Action, binding: Dict[str, str],
                  limit: int = MAX_SOLUTIONS) -> Iterable[Dict[str, str]]:
        """Bindings extending ``binding`` that satisfy the action's positive static
        precondition atoms (top-level conjuncts), with parameter types checked
        (at most ``limit`` of them)."""
        w = self.world
        for v, o in binding.items():
            t = a.param_type(v)
            if t is not None and not w.type_ok(o, t):
                return
        static_atoms = self._static_atoms.get(a.name)
        if static_atoms is None:
            static_atoms = []
            for c in conjuncts(a.condition):
                c = strip_time(c)
                for cc in conjuncts(c):
                    cc = strip_time(cc)
                    if (isinstance(cc, tuple) and cc and cc[0] in w.static_preds
                            and cc[0] not in w.til_preds):
                        static_atoms.append(cc)
            self._static_atoms[a.name] = static_atoms
        count = [0]

        def rec(b, remaining):
            if count[0] >= limit:
                return
            if not remaining:
                count[0] += 1
                yield b
                return
            # the atom with the most bound arguments first
            remaining = sorted(remaining, key=lambda x: -sum(1 for t in x[1:] if not is_var(t) or t in b))
            atom, rest = remaining[0], remaining[1:]
            g = substitute(atom, b)
            pool = w.by_pred.get(atom[0], ())
            for i, t in enumerate(g[1:], start=1):
                if not is_var(t):
                    pool = w.by_arg.get((atom[0], i, t), ())
                    break
            for f in pool:
                nb = _unify(g, f, b)
                if nb is None:
                    continue
                ok = all(w.type_ok(nb[v], a.param_type(v)) for v in nb
                         if v not in b and a.param_type(v) is not None)
                if ok:
                    yield from rec(nb, rest)

        yield from rec(dict(binding), static_atoms)

    # -- Kleene evaluation: True / False / None (unknown, possibly true) -----
    def possible(self, f, b: Dict[str, str], robot: Optional[str], depth: int):
        w = self.world
        if f is None or f == ():
            return True
        if not isinstance(f, tuple):
            return None
        h = f[0]
        if h in ("at", "over") and len(f) == 3 and f[1] in TIME_SPECS:
            return self.possible(f[2], b, robot, depth)
        if h == "and":
            vals = [self.possible(x, b, robot, depth) for x in f[1:]]
            if False in vals:
                return False
            return True if all(v is True for v in vals) else None
        if h == "or":
            vals = [self.possible(x, b, robot, depth) for x in f[1:]]
            if True in vals:
                return True
            return False if all(v is False for v in vals) else None
        if h == "not":
            v = self.possible(f[1], b, robot, 0)
            return None if v is None else (not v)
        if h == "imply":
            a = self.possible(f[1], b, robot, 0)
            c = self.possible(f[2], b, robot, depth)
            if a is False or c is True:
                return True
            if a is True and c is False:
                return False
            return None
        if h in ("exists", "forall"):
            return None
        if h in COMPARATORS and not (h == "=" and not isinstance(f[1], tuple)
                                     and not is_number(f[1]) and f[1] not in self.domain.functions):
            x = self.number(f[1], b, static_only=True)
            y = self.number(f[2], b, static_only=True)
            if x is None or y is None:
                return None
            return {"<": x < y, "<=": x <= y, "=": abs(x - y) < 1e-9, ">=": x >= y, ">": x > y}[h]
        if h == "=":
            x, y = b.get(f[1], f[1]), b.get(f[2], f[2])
            if is_var(x) or is_var(y):
                return None
            return x == y
        # atom
        g = substitute(f, b)
        if any(is_var(t) for t in g[1:]):
            return None
        if g in w.facts:
            return True
        if h in w.static_preds:
            if h in w.til_preds:
                return None if g in w.til_added else False
            return False
        if depth > 0 and robot is not None:
            return None if self.can_achieve(robot, g, depth - 1) else False
        return None

    def number(self, e, b: Dict[str, str], static_only: bool = False) -> Optional[float]:
        if isinstance(e, tuple):
            h = e[0]
            if h in ARITHMETIC:
                vals = [self.number(x, b, static_only) for x in e[1:]]
                if any(v is None for v in vals):
                    return None
                try:
                    return arithmetic(h, vals)
                except ZeroDivisionError:
                    return None  # unknown, like an undefined fluent
            if static_only and h not in self.world.static_funcs:
                return None
            key = tuple(b.get(t, t) for t in e)
            if any(is_var(t) for t in key[1:]):
                return None
            return self.world.fluents.get(key)
        if is_number(e):
            return float(e)
        if e in self.domain.functions:
            if static_only and e not in self.world.static_funcs:
                return None
            return self.world.fluents.get((e,))
        return None

    def duration(self, a: Action, b: Dict[str, str]) -> Optional[float]:
        """The action's duration (lower bound for inequalities), 0 for plain actions."""
        return duration_of(a, lambda e: self.number(e, b))

    # -- per robot ------------------------------------------------------------
    def options(self, robot: Optional[str], atom: Tuple[str, ...], depth: int):
        """``(action, binding)`` by which ``robot`` may achieve ``atom`` (memoised)."""
        key = (robot, atom, depth)
        if key not in self._options:
            self._options[key] = list(self._options_gen(robot, atom, depth))
        return self._options[key]

    def _options_gen(self, robot: Optional[str], atom: Tuple[str, ...], depth: int):
        for a, b in self._achievers(atom, {}):
            rp = self.robot_param(a)
            if rp is not None and robot is not None:
                if b.get(rp, robot) != robot:
                    continue
                b = dict(b)
                b[rp] = robot
            for s in self.solutions(a, b):
                if self.possible(a.condition, s, robot, depth) is not False:
                    yield a, s

    def can_achieve(self, robot: str, atom: Tuple[str, ...], depth: int) -> bool:
        key = (robot, atom, depth)
        if key not in self._memo:
            self._memo[key] = False  # cycle guard
            self._memo[key] = any(True for _ in self._options_gen(robot, atom, depth))
        return self._memo[key]


def _find_mover(domain: Domain):
    """``(action, predicate, robot_index, robot_type, location_index, location_type)``
    of the first action that moves something, or None."""
    found = []
    for a in domain.actions:
        adds = [l for p, l in effect_literals(a.effect) if p]
        dels = [l for p, l in effect_literals(a.effect) if not p]
        for ad in adds:
            for de in dels:
                if ad[0] != de[0] or len(ad) != len(de) or len(ad) < 3:
                    continue
                same = [i for i in range(1, len(ad)) if ad[i] == de[i] and is_var(ad[i])]
                diff = [i for i in range(1, len(ad)) if ad[i] != de[i] and is_var(ad[i]) and is_var(de[i])]
                if len(same) == 1 and len(diff) == 1:
                    rt, lt = a.param_type(ad[same[0]]), a.param_type(ad[diff[0]])
                    if rt and lt and rt != lt:
                        found.append((a.name, ad[0], same[0] - 1, rt, diff[0] - 1, lt))
    return found[0] if found else None


def goal_name(index: int, literal: Tuple[str, ...]) -> str:
    """A unique identifier for a goal, e.g. ``g03_image_taken_poi2``."""
    return "g%02d_" % index + "_".join(literal)


def infer_capabilities(domain: Domain, problem: Problem, robot_type: Optional[str] = None,
                       overrides: Optional[dict] = None) -> Capabilities:
    """Analyse every goal of ``problem`` (see the module doc).

    ``overrides`` (the YAML of ``--capabilities``)::

        robot_type: auv                 # optional, like robot_type=
        goals:                          # per goal predicate
          image_taken: {duration: 12, robots: [auv1, auv2]}
          rock_sampled: {capability: rock}
        robots:                         # labels per robot, for goals.<p>.capability
          auv3: [rock]
    """
    overrides = overrides or {}
    if not isinstance(overrides, dict):
        raise CapabilityError("capabilities override must be a mapping")
    robot_type = robot_type or overrides.get("robot_type")
    an = Analyzer(domain, problem, robot_type)
    if not an.robots:
        raise CapabilityError(f"problem {problem.name!r} has no objects of robot type {an.robot_type!r}")
    caps = Capabilities(robot_type=an.robot_type, robots=list(an.robots), goals=[],
                        robot_capabilities={r: [] for r in an.robots})
    caps.notes.append(f"robot type {an.robot_type!r}: {an.heuristic}")
    if an.mover:
        caps.mover_action, caps.at_predicate = an.mover[0], an.mover[1]
        caps.at_positions = (an.mover[2], an.mover[4])
        caps.location_type = an.mover[5]
        caps.helpers, caps.ready = form_teams(domain, problem, an, caps)
        if caps.helpers:
            teams = {r: team_members(caps.helpers, r) for r in caps.robots}
            caps.notes.append("teams (the robots' movement needs them): " + "; ".join(
                r + " + " + ", ".join(m) for r, m in teams.items() if m))
    goal_over = overrides.get("goals") or {}
    robot_over = overrides.get("robots") or {}
    seen = set()
    literals = []
    for lit in conjuncts(problem.goal):
        if (isinstance(lit, tuple) and lit and lit[0] in domain.predicates
                and all(isinstance(x, str) for x in lit)):
            if lit not in seen:
                seen.add(lit)
                literals.append(lit)
        else:
            caps.other_goals.append((lit, "not a positive ground atom: cannot be allocated"))
    for i, lit in enumerate(literals):
        g = GoalInfo(name=goal_name(i, lit), literal=lit)
        actions = set()
        team = goal_team(caps.helpers, lit)
        for r in an.robots:
            if team is not None and r not in team:
                continue  # the goal names a helper of another team
            best = None
            for a, s in an.options(r, lit, RECURSION_DEPTH):
                actions.add(a.name)
                d = an.duration(a, s)
                if d is None:
                    d = 0.0
                if best is None or d < best:
                    best = d
                if g.waypoint is None:
                    g.waypoint = _waypoint_of(an, caps, a, s, lit)
            if best is not None:
                g.robots.append(r)
                g.durations[r] = best
        g.actions = sorted(actions) or sorted({a.name for a, _ in an._achievers(lit, {})})
        if g.waypoint is None:
            for a, b in an._achievers(lit, {}):
                g.waypoint = _waypoint_of(an, caps, a, b, lit)
                if g.waypoint:
                    break
        over = goal_over.get(lit[0]) or {}
        if over:
            _apply_goal_override(g, over, robot_over, an.robots)
        if not g.robots and team is not None and not team:
            g.reason = g.reason or ("names helpers of two teams: " + ", ".join(
                sorted(x for x in lit[1:] if x in caps.helpers)))
        if not g.robots:
            g.reason = g.reason or (
                f"no action achieves {_lit_text(lit)}" if not g.actions and not list(an._achievers(lit, {}))
                else f"no robot can achieve {_lit_text(lit)} (capabilities required by "
                     f"{', '.join(sorted({a.name for a, _ in an._achievers(lit, {})}))})")
        caps.goals.append(g)
    # dependencies: a non-static precondition of an achieving action is another goal;
    # not where an agent stands (an unload needs the truck where the truck must end,
    # but only while it unloads: the truck's final place is no goal to reach first)
    by_lit = {g.literal: g.name for g in caps.goals}
    ri, li = caps.at_positions
    agents = set(an.robots) | set(caps.helpers)

    def _position(at) -> bool:
        return (at[0] == caps.at_predicate and len(at) > max(ri, li) + 1 and at[1 + ri] in agents)

    for g in caps.goals:
        deps = set()
        for r in g.robots:
            for a, s in an.options(r, g.literal, RECURSION_DEPTH):
                for at in atoms_in(a.condition):
                    gat = substitute(at, s)
                    if (gat in by_lit and by_lit[gat] != g.name and gat not in an.world.facts
                            and not _position(gat)):
                        deps.add(by_lit[gat])
        g.depends_on = sorted(deps)
    # a group is done by one robot: intersect the capable sets
    for group in caps.groups():
        if len(group) < 2:
            continue
        common = set(an.robots)
        for n in group:
            common &= set(caps.goal(n).robots)
        for n in group:
            gi = caps.goal(n)
            gi.robots = [r for r in gi.robots if r in common]
            gi.durations = {r: d for r, d in gi.durations.items() if r in common}
            if not gi.robots and not gi.reason:
                gi.reason = ("no robot can achieve all of the dependent goals " +
                             ", ".join(_lit_text(caps.goal(m).literal) for m in group))
    _label(caps)
    return caps


def _lit_text(lit) -> str:
    return "(" + " ".join(lit) + ")"


def _waypoint_of(an: Analyzer, caps: Capabilities, a: Action, s: Dict[str, str], lit) -> Optional[str]:
    loc = caps.location_type
    if loc is None:
        return None
    for t in lit[1:]:
        if an.world.type_ok(t, loc):
            return t
    if caps.at_predicate:
        ri, li = caps.at_positions
        rp = an.robot_param(a)
        for at in atoms_in(a.condition):
            if at[0] == caps.at_predicate and len(at) > max(ri, li) + 1 and at[1 + ri] == rp:
                wp = s.get(at[1 + li], at[1 + li])
                if not is_var(wp):
                    return wp
    return None


def _apply_goal_override(g: GoalInfo, over: dict, robot_over: dict, robots: List[str]) -> None:
    if "robots" in over:
        want = [str(r).lower() for r in over["robots"] or []]
        unknown = [r for r in want if r not in robots]
        if unknown:
            raise CapabilityError(f"capabilities override for {g.predicate!r} names unknown robot(s) {unknown}")
        g.robots = [r for r in robots if r in want]
    elif "capability" in over:
        label = str(over["capability"])
        g.robots = [r for r in robots if label in (robot_over.get(r) or [])]
        g.capability = label
        if not g.robots:
            g.reason = f"no robot has capability {label!r} (capabilities override)"
    if "duration" in over:
        d = float(over["duration"])
        g.durations = {r: d for r in g.robots}
    else:
        fallback = g.duration
        g.durations = {r: g.durations.get(r, fallback) for r in g.robots}


def _label(caps: Capabilities) -> None:
    """One label per (achieving actions, capable robots) class; robots get theirs.
    A label is a PDDL identifier (the allocator takes no other name): the achieving
    actions' names joined by ``__``, numbered where two classes would share one."""
    classes: Dict[Tuple[str, frozenset], str] = {}
    used = {g.capability for g in caps.goals if g.robots and g.capability}
    for g in caps.goals:
        if not g.robots:
            continue
        if g.capability:  # from an override
            key = (g.capability, frozenset(g.robots))
            classes.setdefault(key, g.capability)
            continue
        base = "__".join(g.actions) if g.actions else g.predicate
        key = (base, frozenset(g.robots))
        if key not in classes:
            label, n = base, 1
            while label in used:
                n += 1
                label = f"{base}_{n}"
            used.add(label)
            classes[key] = label
        g.capability = classes[key]
    for (_, robots), label in classes.items():
        for r in robots:
            if label not in caps.robot_capabilities[r]:
                caps.robot_capabilities[r].append(label)
    for r in caps.robot_capabilities:
        caps.robot_capabilities[r].sort()


def robot_speeds(domain: Domain, problem: Problem, caps: Capabilities,
                 distances: Dict[Tuple[str, str], float]) -> Dict[str, float]:
    """Speed of every robot (metres per second) read off the mover action's
    duration: ``distance(a, b) / duration(move r a b)`` for a pair with a known
    distance.  1.0 where it cannot be told (no mover, constant duration)."""
    out = {r: 1.0 for r in caps.robots}
    a = domain.action(caps.mover_action) if caps.mover_action else None
    if a is None or not distances:
        return out
    an = Analyzer(domain, problem, caps.robot_type)
    add = next((l for p, l in effect_literals(a.effect) if p and l[0] == caps.at_predicate), None)
    dele = next((l for p, l in effect_literals(a.effect) if not p and l[0] == caps.at_predicate), None)
    if add is None or dele is None:
        return out
    ri, li = caps.at_positions
    rp, to_v, from_v = add[1 + ri], add[1 + li], dele[1 + li]
    (wa, wb), dist = max(distances.items(), key=lambda kv: kv[1])
    if dist <= 0:
        return out
    for r in caps.robots:
        d = an.duration(a, {rp: r, from_v: wa, to_v: wb})
        if d and d > 0:
            out[r] = dist / d
    return out
