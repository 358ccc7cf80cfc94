"""Achievement chains: how one robot reaches a goal through the facts it must
produce first, read by regression over the domain's actions (no ROS).

A goal such as ``(communicated_soil_data w2)`` is produced by an action that
needs ``(have_soil_analysis ?r w2)``, which another action of the *same robot*
produces at ``w2`` (with ``equipped_for_soil_analysis ?r`` and an empty store).
For every goal and capable robot, :func:`goal_chains` finds the cheapest such
chain (a small depth bound) and says:

* its steps in execution order, each with the place the robot must be at (the
  robot's position atom in the step's precondition);
* ``work``: the steps' durations, plus the action that restores a consumed unit
  resource (a store that ``drop`` empties again: a precondition fact that the
  step deletes and another action of the robot adds back);
* ``travel``: the travel the chain implies beyond reaching its first place
  (e.g. from the sample to a point visible from the lander), from the robot's
  travel matrix.

It also says which goals need another agent (:class:`Cooperation`):

* a step's action has no robot parameter but a *performer* parameter of another
  type (the first parameter of several actions: a hoist, a driver);
* the robot's own movement needs a fact about an agent of another mobile type
  that does not hold initially (a truck needs ``(driving ?driver ?truck)``).

Those goals are not decomposable by robot: the planning side plans them centrally.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Set, Tuple

from dhrta.pddl.model import conjuncts, effect_literals, is_var, strip_time, substitute

CHAIN_DEPTH = 3
CHAIN_OPTIONS = 64


@dataclass
class Step:
    action: str
    args: Tuple[str, ...]          # the action's parameters, ground where known
    duration: float
    place: Optional[str] = None    # where the robot must be; None = anywhere


@dataclass
class Chain:
    """One robot's way to one goal."""
    robot: str
    steps: List[Step]                 # execution order; the goal's achiever last
    work: float = 0.0                 # durations of the steps and the restores
    travel: float = 0.0               # travel between the steps' places, s
    restores: List[str] = field(default_factory=list)  # e.g. ["drop"]
    final: bool = False               # the goal is a position of the robot (keep it last)

    @property
    def places(self) -> List[str]:
        return [s.place for s in self.steps if s.place is not None]

    @property
    def first_place(self) -> Optional[str]:
        p = self.places
        return p[0] if p else None

    @property
    def total(self) -> float:
        return self.work + self.travel

    def to_dict(self) -> dict:
        return {"robot": self.robot, "work": round(self.work, 6), "travel": round(self.travel, 6),
                "final": self.final, "restores": list(self.restores),
                "steps": [{"action": s.action, "args": list(s.args), "duration": s.duration,
                           "place": s.place} for s in self.steps]}


@dataclass
class Cooperation:
    """A goal one robot cannot achieve alone."""
    goal: str                  # goal name
    literal: Tuple[str, ...]
    agent_types: List[str]     # the robot type and the other agents' types
    reason: str

    def to_dict(self) -> dict:
        return {"goal": self.goal, "literal": "(" + " ".join(self.literal) + ")",
                "agent_types": list(self.agent_types), "reason": self.reason}


def _positive_atoms(f):
    """Positive atoms of a condition's conjunction (through timing specifiers)."""
    for c in conjuncts(f):
        c = strip_time(c)
        if isinstance(c, tuple) and c and c[0] == "and":
            yield from _positive_atoms(c)
        elif isinstance(c, tuple) and c and c[0] not in ("not", "or", "imply", "exists", "forall",
                                                         "<", "<=", "=", ">=", ">"):
            yield c


def performer_types(domain) -> Set[str]:
    """Types that are the first parameter of at least two actions (agents that act)."""
    count: Dict[str, int] = {}
    for a in domain.actions:
        if a.params:
            count[a.params[0][1]] = count.get(a.params[0][1], 0) + 1
    return {t for t, c in count.items() if c >= 2}


def mobile_types(domain) -> Set[str]:
    """Types some action moves (its object changes place: a mover pattern)."""
    from dhrta.alloc.travel import find_movers
    out = set()
    for t in set(domain.types) | {"object"}:
        for m in find_movers(domain, t):
            a = domain.action(m.action)
            rt = a.param_type(m.robot_var) if a else None
            if rt:
                out.add(rt)
    return out


class ChainFinder:
    """Regression of goal literals per robot (see the module doc)."""

    def __init__(self, analyzer, caps, travel=None, goal_literals: Sequence[Tuple[str, ...]] = ()):
        self.an = analyzer
        self.caps = caps
        self.travel = travel
        self.domain = analyzer.domain
        self.world = analyzer.world
        self.goal_set = set(goal_literals)
        self.performers = performer_types(self.domain)
        self.mobile = mobile_types(self.domain)
        self._memo: Dict[Tuple, Optional[Tuple]] = {}
        self._restore: Dict[str, Optional[Tuple[str, float]]] = {}
        self.mover_needs: Dict[str, Set[str]] = {}
        # facts of no robot that a step holds for its duration (deleted, then added
        # back): a lock every robot shares, e.g. a lander's free channel
        self.shared: Dict[Tuple[str, ...], Set[str]] = {}

    # -- helpers ------------------------------------------------------------
    def _types(self, a, atom) -> List[str]:
        out = []
        for t in atom[1:]:
            ty = a.param_type(t) if is_var(t) else self.world.obj_type.get(t)
            if ty:
                out.append(ty)
        return out

    def _other_agent(self, a, atom, robot_type: str) -> Optional[str]:
        """The type of another mobile agent the atom names, if any."""
        for ty in self._types(a, atom):
            if ty == robot_type or self.domain.is_subtype(ty, robot_type):
                continue
            if ty in self.mobile and ty != self.caps.location_type:
                return ty
        return None

    def movement_needs(self, robot: str) -> Set[str]:
        """Agent types the robot's movement needs and does not have at the start."""
        if robot in self.mover_needs:
            return self.mover_needs[robot]
        from dhrta.alloc.travel import find_movers
        need: Set[str] = set()
        for mv in find_movers(self.domain, self.an.robot_type, self.caps.at_predicate):
            a = self.domain.action(mv.action)
            alone = True
            kinds = set()
            for at in _positive_atoms(a.condition):
                if at[0] in self.world.static_preds or at[0] == mv.predicate:
                    continue
                other = self._other_agent(a, at, self.an.robot_type)
                if other is None:
                    continue
                g = substitute(at, {mv.robot_var: robot})
                holds = any(self._matches(g, f) for f in self.world.by_pred.get(g[0], ()))
                if not holds:
                    alone = False
                    kinds.add(other)
            if alone:
                need = set()
                break
            need |= kinds
        # what the robot's team brings is not needed from elsewhere
        team = [self.world.obj_type.get(h) for h, r in self.caps.helpers.items() if r == robot]
        need = {t for t in need if not any(ht and self.domain.is_subtype(ht, t) for ht in team)}
        self.mover_needs[robot] = need
        return need

    @staticmethod
    def _matches(pattern, fact) -> bool:
        return len(pattern) == len(fact) and all(is_var(p) or p == f for p, f in zip(pattern, fact))

    def restore_of(self, predicate: str) -> Optional[Tuple[str, float]]:
        """(action, duration) of a robot action that adds ``predicate`` back and is
        no goal's achiever (e.g. ``drop`` for ``empty``)."""
        if predicate in self._restore:
            return self._restore[predicate]
        best = None
        goal_preds = {g[0] for g in self.goal_set}
        for a in self.domain.actions:
            if self.an.robot_param(a) is None:
                continue
            adds = [l for p, l in effect_literals(a.effect) if p]
            if not any(l[0] == predicate for l in adds) or any(l[0] in goal_preds for l in adds):
                continue
            d = self.an.duration(a, {self.an.robot_param(a): self.caps.robots[0]}) or 0.0
            if best is None or d < best[1]:
                best = (a.name, d)
        self._restore[predicate] = best
        return best

    def _bind_from_facts(self, a, s: Dict[str, str]) -> Dict[str, str]:
        """Bind variables of non-static precondition atoms that hold initially
        (the person's city in ``board``)."""
        b = dict(s)
        rp = self.an.robot_param(a)
        for at in _positive_atoms(a.condition):
            g = substitute(at, b)
            if not any(is_var(t) for t in g[1:]) or at[0] in self.world.static_preds:
                continue
            if at[0] == self.caps.at_predicate and rp is not None and rp in at:
                continue
            for f in self.world.by_pred.get(g[0], ()):
                if self._matches(g, f):
                    for p, v in zip(g[1:], f[1:]):
                        if is_var(p):
                            b[p] = v
                    break
        return b

    def _place(self, a, b: Dict[str, str], robot: str) -> Optional[str]:
        ap = self.caps.at_predicate
        rp = self.an.robot_param(a)
        if ap is None or rp is None:
            return None
        ri, li = self.caps.at_positions
        for at in _positive_atoms(a.condition):
            if at[0] == ap and len(at) > max(ri, li) + 1 and at[1 + ri] == rp:
                v = b.get(at[1 + li], at[1 + li])
                if not is_var(v):
                    return v
        return None

    def _cost(self, robot: str, places: List[str]) -> Optional[float]:
        t = 0.0
        for x, y in zip(places, places[1:]):
            if self.travel is None:
                continue
            c = self.travel.cost(robot, x, y)
            if c is None:
                return None
            t += c
        return t

    # -- regression ---------------------------------------------------------
    def best(self, robot: str, atom: Tuple[str, ...], depth: int = CHAIN_DEPTH,
             stack: Tuple = ()) -> Optional[Tuple]:
        """``(steps, work, restores, needs, produced)`` of the cheapest chain, or None."""
        key = (robot, atom, depth)
        if key in self._memo:
            return self._memo[key]
        if atom in stack:
            return None
        self._memo[key] = None
        best = None
        best_cost = None
        for a, b in self.an._achievers(atom, {}):
            rp = self.an.robot_param(a)
            if rp is not None:
                if b.get(rp, robot) != robot:
                    continue
                b = dict(b)
                b[rp] = robot
            for s in self.an.solutions(a, b, limit=CHAIN_OPTIONS):
                if self.an.possible(a.condition, s, robot, 0) is False:
                    continue
                s = self._bind_from_facts(a, s)
                got = self._expand(robot, a, s, depth, stack + (atom,))
                if got is None:
                    continue
                steps, work, restores, needs, _ = got
                c = self._cost(robot, [p.place for p in steps if p.place])
                if c is None:
                    continue
                # a chain needing no other agent always wins
                cost = (1 if needs else 0, work + c)
                if best_cost is None or cost < best_cost:
                    best, best_cost = got, cost
        self._memo[key] = best
        return best

    def _expand(self, robot, a, s, depth, stack):
        steps: List[Step] = []
        work = 0.0
        restores: List[str] = []
        needs: Set[str] = set()
        produced: Set[Tuple[str, ...]] = set()
        rp = self.an.robot_param(a)
        if rp is None:
            # no robot acts: another agent does (a hoist, a driver walking)
            for p, t in a.params:
                lit_objs = set(stack[-1][1:]) if stack else set()
                if (t in self.performers and s.get(p) not in lit_objs
                        and t != self.caps.location_type):
                    needs.add(t)
                    break
            if needs:  # not the robot's to do: no deeper regression
                d = self.an.duration(a, s) or 0.0
                return [Step(a.name, tuple(s.get(p, p) for p, _ in a.params), d, None)], d, [], needs, set()
        deleted = {l for pos, l in effect_literals(a.effect) if not pos}
        added = {l for pos, l in effect_literals(a.effect) if pos}
        for at in _positive_atoms(a.condition):
            g = substitute(at, s)
            if at[0] == self.caps.at_predicate and rp is not None and rp in at:
                continue  # the robot's position: the step's place
            if at[0] in self.world.static_preds:
                continue
            if any(is_var(t) for t in g[1:]):
                other = self._other_agent(a, at, self.an.robot_type)
                if other and not any(self._matches(g, f) for f in self.world.by_pred.get(g[0], ())):
                    needs.add(other)
                continue
            if (g in self.world.facts and at in deleted and at in added
                    and robot not in g[1:] and g not in self.goal_set):
                self.shared.setdefault(g, set()).add(a.name)
            if g in self.world.facts or g in produced:
                # consumed here and restored by another action of the robot: a unit store
                if at in deleted and at not in added and g not in self.goal_set:
                    r = self.restore_of(at[0])
                    if r is not None and r[0] != a.name and r[0] not in restores:
                        restores.append(r[0])
                        work += r[1]
                continue
            if g in self.goal_set:
                continue  # another goal: a dependency, grouped with it
            other = self._other_agent(a, at, self.an.robot_type)
            if other:
                needs.add(other)
                continue
            if depth <= 0 or g in produced:
                continue  # beyond the depth bound: assume it can be had; or made already
            sub = self.best(robot, g, depth - 1, stack)
            if sub is None:
                return None
            steps.extend(sub[0])
            work += sub[1]
            restores.extend(x for x in sub[2] if x not in restores)
            needs |= sub[3]
            produced |= sub[4]
        d = self.an.duration(a, s)
        d = 0.0 if d is None else d
        steps.append(Step(a.name, tuple(s.get(p, p) for p, _ in a.params), d, self._place(a, s, robot)))
        produced |= {substitute(l, s) for l in added}
        return steps, work + d, restores, needs, produced


def goal_chains(analyzer, caps, travel=None,
                shared: Optional[Dict[Tuple[str, ...], Set[str]]] = None
                ) -> Tuple[Dict[str, Dict[str, Chain]], List[Cooperation]]:
    """Per goal name and capable robot its cheapest :class:`Chain`, and the goals
    that need another agent.  A position goal of the robot (its ``at``-style
    predicate: a final pointing or parking) is a chain with no work, marked final.
    ``shared``, when given, receives the locks the chains' steps hold (fact ->
    action names): facts of no robot a step deletes and adds back."""
    finder = ChainFinder(analyzer, caps, travel, [g.literal for g in caps.goals])
    if shared is not None:
        finder.shared = shared
    chains: Dict[str, Dict[str, Chain]] = {}
    coop: List[Cooperation] = []
    starts = caps.robot_start(analyzer.problem)  # one pass over :init, not one per goal
    for g in caps.goals:
        per: Dict[str, Chain] = {}
        needs_all: Set[str] = set()
        ri, li = caps.at_positions
        position_goal = (g.predicate == caps.at_predicate and len(g.literal) > max(ri, li) + 1
                         and (g.literal[1 + ri] in caps.robots or g.literal[1 + ri] in caps.helpers))
        # a position goal of a helper is its team's: where that team ends
        whose = caps.helpers.get(g.literal[1 + ri], g.literal[1 + ri]) if position_goal else None
        for r in caps.robots:
            if position_goal:
                if whose == r:
                    place = g.literal[1 + li]
                    per[r] = Chain(r, [Step("(position)", (r, place), 0.0, place)], 0.0, 0.0, final=True)
                continue
            got = finder.best(r, g.literal)
            if got is None:
                continue
            steps, work, restores, needs, _ = got
            move_needs = finder.movement_needs(r)
            if move_needs and len({s.place for s in steps if s.place} | {starts.get(r)}) > 1:
                needs = set(needs) | move_needs
            if needs:
                needs_all |= needs
                continue
            ch = Chain(r, steps, work, 0.0, list(restores))
            anchor = g.waypoint or ch.first_place
            places = ([anchor] if anchor else []) + ch.places
            t = finder._cost(r, places)
            start = starts.get(r)
            if t is None or (anchor and start and travel is not None
                             and travel.cost(r, start, anchor) is None):
                continue  # a place of the chain is out of the robot's reach
            ch.travel = t
            per[r] = ch
        if position_goal:
            for r in list(per):
                if finder.movement_needs(r):
                    needs_all |= finder.movement_needs(r)
                    del per[r]
        if not per and not needs_all:
            # no chain at all: achieved by actions no robot performs (a hoist's drop)
            for a, b in analyzer._achievers(g.literal, {}):
                if analyzer.robot_param(a) is None:
                    needs_all |= {t for _, t in a.params if t in finder.performers}
        if needs_all and not per:
            coop.append(Cooperation(g.name, g.literal, [caps.robot_type] + sorted(needs_all),
                                    "needs " + " and ".join(sorted(needs_all)) + " besides a " +
                                    caps.robot_type))
        chains[g.name] = per
    return chains, coop
