"""Knowledge base of one AUV, after ROSPlan's (no ROS inside).

Holds a PDDL 2.1 domain and the robot's state: instances (objects), facts,
function values, timed initial literals (TILs), goals and the metric. Every
update is checked against the domain: an unknown predicate, function or type,
a wrong number of arguments, an unknown object or one of the wrong type is
refused with a message (``KnowledgeError`` inside, ``(False, message)`` at the
public entry points) and leaves the state unchanged; a batch of updates is all
or nothing.

:func:`ground_effects` turns an executed action's ``at start`` / ``at end``
effects (add, delete, assign/increase/decrease/scale-up/scale-down with
``?duration``, ``forall``, ``when``) into ordinary updates, evaluated on a
:class:`StateView`, so an executor or the dispatcher can send them to a knowledge
base over its update services and the knowledge base stays the single owner of
the state. Deletes come before adds (PDDL 2.1: an atom both deleted and added at
one instant holds), numeric right-hand sides are evaluated before any change.

Field and code names mirror ROSPlan's KnowledgeItem / KnowledgeUpdateService.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.pddl.model import Domain, Problem, is_valid_name
from dhrta.pddl.numbers import pddl_number
from dhrta.pddl.state import EffectError, StateView, effect_changes, numeric_update  # noqa: F401 (StateView re-exported)

# KnowledgeItem.knowledge_type
INSTANCE, FACT, FUNCTION, EXPRESSION, INEQUALITY = 0, 1, 2, 3, 4
# KnowledgeUpdateService.update_type
ADD_KNOWLEDGE, ADD_GOAL, REMOVE_KNOWLEDGE, REMOVE_GOAL, ADD_METRIC, REMOVE_METRIC = 0, 1, 2, 3, 4, 5
# KnowledgeItem.assign_op
ASSIGN, INCREASE, DECREASE, SCALE_UP, SCALE_DOWN = 0, 1, 2, 3, 4
ASSIGN_OPS = {"assign": ASSIGN, "increase": INCREASE, "decrease": DECREASE,
              "scale-up": SCALE_UP, "scale-down": SCALE_DOWN}
OP_NAMES = {code: name for name, code in ASSIGN_OPS.items()}
UPDATE_NAMES = {ADD_KNOWLEDGE: "ADD_KNOWLEDGE", ADD_GOAL: "ADD_GOAL", REMOVE_KNOWLEDGE: "REMOVE_KNOWLEDGE",
                REMOVE_GOAL: "REMOVE_GOAL", ADD_METRIC: "ADD_METRIC", REMOVE_METRIC: "REMOVE_METRIC"}

Atom = Tuple[str, ...]  # ("at", "auv1", "wp0")

#: what a client can say of a refused update: ROSPlan's update services answer only
#: ``success``; the knowledge base node logs the reason (rosout)
REFUSED = "refused by the knowledge base (its log says why)"


class KnowledgeError(ValueError):
    """An update or query the domain does not allow; the message says why."""


class KnowledgeBaseUnavailable(RuntimeError):
    """A remote knowledge base did not answer (its client's calls raise it)."""


@dataclass
class Knowledge:
    """Plain mirror of ``dhrta_msgs/KnowledgeItem``."""

    knowledge_type: int
    instance_type: str = ""
    instance_name: str = ""
    attribute_name: str = ""
    values: List[Tuple[str, str]] = field(default_factory=list)  # (key, value)
    function_value: float = 0.0
    assign_op: int = ASSIGN
    is_negative: bool = False
    initial_time: float = 0.0

    @staticmethod
    def instance(name: str, type_: str) -> "Knowledge":
        return Knowledge(INSTANCE, instance_type=type_, instance_name=name)

    @staticmethod
    def fact(name: str, args: Sequence[str], keys: Optional[Sequence[str]] = None,
             negative: bool = False, time: float = 0.0) -> "Knowledge":
        keys = list(keys) if keys is not None else [""] * len(args)
        return Knowledge(FACT, attribute_name=name, values=list(zip(keys, args)), is_negative=negative,
                         initial_time=time)

    @staticmethod
    def function(name: str, args: Sequence[str], value: float, op: int = ASSIGN,
                 keys: Optional[Sequence[str]] = None) -> "Knowledge":
        keys = list(keys) if keys is not None else [""] * len(args)
        return Knowledge(FUNCTION, attribute_name=name, values=list(zip(keys, args)),
                         function_value=float(value), assign_op=op)

    def args(self) -> Tuple[str, ...]:
        return tuple(v for _, v in self.values)


@dataclass
class Update:
    """One ``(update_type, knowledge)`` pair of a KnowledgeUpdateService call."""

    update_type: int
    knowledge: Knowledge


@dataclass
class State:
    """A snapshot of a knowledge base's state (what a problem is written from)."""

    instances: Dict[str, str] = field(default_factory=dict)      # name -> type
    facts: Dict[Atom, None] = field(default_factory=dict)        # ordered set
    fluents: Dict[Atom, float] = field(default_factory=dict)     # (f, args...) -> value
    tils: List[Tuple[float, object]] = field(default_factory=list)  # (time, atom | ("not", atom))
    goals: List[Tuple[bool, Atom]] = field(default_factory=list)    # (positive, atom)
    metric: Optional[object] = None                               # ("minimize", expr) or None

    def copy(self) -> "State":
        """An independent copy (the entries are immutable tuples)."""
        return State(dict(self.instances), dict(self.facts), dict(self.fluents), list(self.tils),
                     list(self.goals), self.metric)


def _tuples(x):
    """JSON lists back to the tuples the state is made of (atoms, literals, expressions)."""
    return tuple(_tuples(y) for y in x) if isinstance(x, list) else x


def state_to_data(st: State) -> dict:
    """``st`` as plain JSON data (tuples become lists); :func:`state_from_data` reads it back."""
    return {"instances": dict(st.instances), "facts": [list(a) for a in st.facts],
            "fluents": [[list(k), v] for k, v in st.fluents.items()],
            "tils": [[t, lit] for t, lit in st.tils], "goals": [[p, list(a)] for p, a in st.goals],
            "metric": st.metric}


def state_from_data(data: dict) -> State:
    """The state :func:`state_to_data` wrote; KnowledgeError when ``data`` is not one."""
    try:
        return State(instances={str(k): str(v) for k, v in data["instances"].items()},
                     facts={_tuples(a): None for a in data["facts"]},
                     fluents={_tuples(k): float(v) for k, v in data["fluents"]},
                     tils=[(float(t), _tuples(lit)) for t, lit in data["tils"]],
                     goals=[(bool(p), _tuples(a)) for p, a in data["goals"]],
                     metric=_tuples(data["metric"]))
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise KnowledgeError("not a saved knowledge-base state: %s" % exc) from exc


def atom_text(atom) -> str:
    if isinstance(atom, tuple):
        return "(" + " ".join(atom_text(x) for x in atom) + ")"
    return str(atom)


class KnowledgeBase(StateView):
    """The state of one robot under one domain; see the module doc."""

    def __init__(self, domain: Domain):
        self.domain = domain
        self.state = State()

    @staticmethod
    def from_files(domain_path: str, problem_path: str = "") -> "KnowledgeBase":
        """A knowledge base of the domain file, with the state of the problem file if
        given. Raises PddlError (``FILE:LINE:COL: ...``) or KnowledgeError."""
        from dhrta.pddl.parser import read_domain, read_problem
        kb = KnowledgeBase(read_domain(domain_path))
        if problem_path:
            try:
                kb.load_problem(read_problem(problem_path, kb.domain))
            except KnowledgeError as exc:
                raise KnowledgeError(f"{problem_path}: {exc}") from exc
        return kb

    # -- persistence ----------------------------------------------------------------
    def save(self, path: str, tag: str = "") -> None:
        """Write the state to ``path`` atomically (temporary file, fsync, rename), with
        ``tag`` (whose run it is: :meth:`restore` takes only a state of the same tag)."""
        from dhrta.util.fsutil import atomic_write
        atomic_write(path, json.dumps({"domain": self.domain.name, "tag": tag, "state": state_to_data(self.state)},
                                      sort_keys=True) + "\n")

    def restore(self, path: str, tag: str = "") -> bool:
        """Take the state :meth:`save` wrote to ``path`` when it is of this domain and
        ``tag``; False (the state untouched) when there is none, or it is another's."""
        try:
            with open(path, encoding="utf-8") as f:
                data = json.load(f)
        except (OSError, ValueError):
            return False
        if not isinstance(data, dict) or data.get("domain") != self.domain.name or data.get("tag") != tag:
            return False
        self.state = state_from_data(data.get("state") or {})
        return True

    # -- loading ------------------------------------------------------------------
    def clear(self) -> None:
        """Forget every instance, fact, function value, TIL, goal and the metric."""
        self.state = State()

    def load_problem(self, problem: Problem) -> None:
        """Replace the state by ``problem``'s objects, :init, goal and metric.

        Raises KnowledgeError when the problem is not of this domain or its goal is
        not a conjunction of (possibly negated) atoms.
        """
        if problem.domain_name != self.domain.name:
            raise KnowledgeError(f"problem {problem.name!r} is for domain {problem.domain_name!r}, "
                                 f"not {self.domain.name!r}")
        st = State(instances=dict(problem.objects))
        for f in problem.facts():
            st.facts[tuple(f)] = None
        st.fluents = {tuple(k): float(v) for k, v in problem.fluents().items()}
        st.tils = [(float(t), lit) for t, lit in problem.tils()]
        for g in problem.goal_literals():
            if isinstance(g, tuple) and g and g[0] == "not" and isinstance(g[1], tuple):
                st.goals.append((False, tuple(g[1])))
            elif isinstance(g, tuple) and g and g[0] not in ("or", "imply", "exists", "forall", "not") \
                    and g[0] in self.domain.predicates:
                st.goals.append((True, tuple(g)))
            else:
                raise KnowledgeError(f"goal {atom_text(g)} of problem {problem.name!r} is not a "
                                     "(negated) atom; the knowledge base holds conjunctive goals only")
        st.metric = problem.metric
        self.state = st

    # -- updates ------------------------------------------------------------------
    def update(self, update_type: int, knowledge: Knowledge) -> Tuple[bool, str]:
        """One update; ``(success, message)``. A refused update changes nothing."""
        return self.update_array([Update(update_type, knowledge)])

    def update_array(self, updates: Sequence[Update]) -> Tuple[bool, str]:
        """Every update or none: ``(success, message)`` (message names the bad one)."""
        saved = self.state.copy()
        try:
            for i, u in enumerate(updates):
                try:
                    self._apply(u)
                except KnowledgeError as exc:
                    where = f"update {i} " if len(updates) > 1 else ""
                    raise KnowledgeError(f"{where}{UPDATE_NAMES.get(u.update_type, u.update_type)}: {exc}")
        except KnowledgeError as exc:
            self.state = saved
            return False, str(exc)
        return True, ""

    def _apply(self, u: Update) -> None:
        k = u.knowledge
        t = u.update_type
        if t in (ADD_METRIC, REMOVE_METRIC):
            self._metric(t, k)
            return
        if t not in (ADD_KNOWLEDGE, ADD_GOAL, REMOVE_KNOWLEDGE, REMOVE_GOAL):
            raise KnowledgeError(f"unknown update_type {t}")
        if k.knowledge_type == INSTANCE:
            if t in (ADD_GOAL, REMOVE_GOAL):
                raise KnowledgeError("a goal must be a FACT, not an INSTANCE")
            self._instance(t == ADD_KNOWLEDGE, k)
        elif k.knowledge_type == FACT:
            if t in (ADD_GOAL, REMOVE_GOAL):
                self._goal(t == ADD_GOAL, k)
            else:
                self._fact(t == ADD_KNOWLEDGE, k)
        elif k.knowledge_type == FUNCTION:
            if t in (ADD_GOAL, REMOVE_GOAL):
                raise KnowledgeError("numeric goals are not supported; a goal must be a FACT")
            self._function(t == ADD_KNOWLEDGE, k)
        else:
            raise KnowledgeError(f"knowledge_type {k.knowledge_type} is not supported here "
                                 "(INSTANCE, FACT, FUNCTION; EXPRESSION for the metric)")

    def _instance(self, add: bool, k: Knowledge) -> None:
        name = k.instance_name
        if add:
            if not is_valid_name(name):
                raise KnowledgeError(f"instance name {name!r} is not a valid PDDL identifier")
            t = k.instance_type
            if t != "object" and t not in self.domain.types:
                raise KnowledgeError(f"unknown type {t!r} for instance {name!r} (domain types: "
                                     f"{', '.join(sorted(self.domain.types))})")
            if name in self.domain.constants:
                raise KnowledgeError(f"{name!r} is a constant of the domain")
            old = self.state.instances.get(name)
            if old is not None and old != t:
                raise KnowledgeError(f"instance {name!r} already exists with type {old!r}")
            self.state.instances[name] = t
            return
        if not name:
            raise KnowledgeError("REMOVE of an instance needs instance_name")
        if name not in self.state.instances:
            raise KnowledgeError(f"unknown instance {name!r}")
        # as ROSPlan: removing an instance removes every fact, value, TIL and goal naming it
        st = self.state
        del st.instances[name]
        st.facts = {f: None for f in st.facts if name not in f[1:]}
        st.fluents = {f: v for f, v in st.fluents.items() if name not in f[1:]}
        st.tils = [(tm, lit) for tm, lit in st.tils if name not in _lit_atom(lit)[1:]]
        st.goals = [(p, g) for p, g in st.goals if name not in g[1:]]

    def _signature(self, k: Knowledge, kind: str):
        table = self.domain.predicates if kind == "predicate" else self.domain.functions
        sig = table.get(k.attribute_name)
        if sig is None:
            raise KnowledgeError(f"unknown {kind} {k.attribute_name!r}")
        return sig

    def _ground(self, k: Knowledge, kind: str, partial: bool = False) -> Tuple:
        """The atom ``(name, args...)``; with ``partial`` a pattern with None for the
        parameters not given (keys must then name the parameters)."""
        sig = self._signature(k, kind)
        names = [p.lstrip("?") for p, _ in sig.params]
        keys = [key.lstrip("?") for key, _ in k.values]
        if k.values and all(keys) and set(keys) <= set(names) and len(set(keys)) == len(keys):
            by_key = dict((key.lstrip("?"), v) for key, v in k.values)
            args = [by_key.get(n) for n in names]
            if not partial and None in args:
                missing = [n for n, a in zip(names, args) if a is None]
                raise KnowledgeError(f"{kind} {k.attribute_name} needs {len(names)} arguments "
                                     f"({', '.join(names)}); missing {', '.join(missing)}")
        else:
            bad = [key for key in keys if key and key not in names]
            if bad:
                raise KnowledgeError(f"{kind} {k.attribute_name} has no parameter {bad[0]!r} "
                                     f"(parameters: {', '.join(names) or 'none'})")
            args = [v for _, v in k.values]
            if partial and not args:
                args = [None] * len(names)
            if len(args) != len(names):
                raise KnowledgeError(f"{kind} {k.attribute_name} takes {len(names)} arguments "
                                     f"({', '.join(names) or 'none'}), got {len(args)}")
        for (pname, ptype), a in zip(sig.params, args):
            if a is None:
                continue
            ot = self.object_type(a)
            if ot is None:
                raise KnowledgeError(f"unknown object {a!r} in {kind} {k.attribute_name}")
            if not self.domain.is_subtype(ot, ptype):
                raise KnowledgeError(f"object {a!r} of type {ot!r} cannot be {pname} - {ptype} "
                                     f"of {kind} {k.attribute_name}")
        return (k.attribute_name,) + tuple(args)

    def _fact(self, add: bool, k: Knowledge) -> None:
        st = self.state
        if k.initial_time > 0:
            if not add:
                atom = self._ground(k, "predicate", partial=True)
                st.tils = [(tm, lit) for tm, lit in st.tils
                           if not (abs(tm - k.initial_time) < 1e-9 and _matches(_lit_atom(lit), atom))]
                return
            atom = self._ground(k, "predicate")
            lit = ("not", atom) if k.is_negative else atom
            if not math.isfinite(k.initial_time):
                raise KnowledgeError("initial_time is not finite")
            st.tils.append((float(k.initial_time), lit))
            st.tils.sort(key=lambda e: e[0])
            return
        if add and not k.is_negative:
            atom = self._ground(k, "predicate")
            st.facts[atom] = None
            return
        # REMOVE (or ADD of a negative fact): with partial arguments, every match
        atom = self._ground(k, "predicate", partial=not add)
        st.facts = {f: None for f in st.facts if not _matches(f, atom)}

    def _function(self, add: bool, k: Knowledge) -> None:
        st = self.state
        if k.initial_time > 0:
            raise KnowledgeError("timed function values are not PDDL 2.1")
        if not add:
            pattern = self._ground(k, "function", partial=True)
            st.fluents = {f: v for f, v in st.fluents.items() if not _matches(f, pattern)}
            return
        key = self._ground(k, "function")
        v = float(k.function_value)
        if not math.isfinite(v):
            raise KnowledgeError(f"value {v} of function {atom_text(key)} is not finite")
        op = OP_NAMES.get(k.assign_op)
        if op is None:
            raise KnowledgeError(f"unknown assign_op {k.assign_op}")
        if op != "assign" and key not in st.fluents:
            raise KnowledgeError(f"function {atom_text(key)} has no value to change")
        try:
            st.fluents[key] = numeric_update(op, st.fluents.get(key), v)
        except EffectError as exc:
            raise KnowledgeError(f"{atom_text(key)}: {exc}") from None

    def _goal(self, add: bool, k: Knowledge) -> None:
        st = self.state
        if add:
            atom = self._ground(k, "predicate")
            g = (not k.is_negative, atom)
            if g not in st.goals:
                st.goals.append(g)
            return
        pattern = self._ground(k, "predicate", partial=True)
        st.goals = [(p, g) for p, g in st.goals if not _matches(g, pattern)]

    def _metric(self, t: int, k: Knowledge) -> None:
        if t == REMOVE_METRIC:
            self.state.metric = None
            return
        from dhrta.pddl.sexpr import PddlError
        from dhrta.pddl.parser import parse_problem
        direction = k.attribute_name.strip().lower()
        if direction not in ("minimize", "maximize"):
            raise KnowledgeError(f"metric direction {k.attribute_name!r}: use minimize or maximize")
        if len(k.values) != 1:
            raise KnowledgeError("a metric needs one value: the PDDL expression, e.g. '(total-time)'")
        text = k.values[0][1]
        # parse it the way a problem's :metric is parsed (the checks included)
        probe = f"(define (problem m) (:domain {self.domain.name}) (:goal (and)) (:metric {direction} {text}))"
        try:
            prob = parse_problem(probe, "<metric>")
        except PddlError as exc:
            raise KnowledgeError(f"bad metric expression {text!r}: {exc}")
        self.state.metric = prob.metric

    # -- StateView -----------------------------------------------------------------
    def object_type(self, name: str) -> Optional[str]:
        return self.state.instances.get(name, self.domain.constants.get(name))

    def holds(self, atom: Atom) -> bool:
        return tuple(atom) in self.state.facts

    def value(self, key: Atom) -> float:
        key = tuple(key)
        if key not in self.state.fluents:
            raise KnowledgeError(f"function {atom_text(key)} has no value")
        return self.state.fluents[key]

    def objects_of_type(self, type_: str) -> List[str]:
        out = [o for o, t in self.domain.constants.items() if self.domain.is_subtype(t, type_)]
        out += [o for o, t in self.state.instances.items() if self.domain.is_subtype(t, type_) and o not in out]
        return out

    # -- queries (ROSPlan's state/... services) ------------------------------------
    def propositions(self, name: str = "") -> List[Knowledge]:
        return [self._fact_item(f) for f in self.state.facts if not name or f[0] == name]

    def functions(self, name: str = "") -> List[Knowledge]:
        out = []
        for key, v in self.state.fluents.items():
            if not name or key[0] == name:
                item = self._fact_item(key)
                out.append(Knowledge(FUNCTION, attribute_name=key[0], values=item.values, function_value=v))
        return out

    def goals(self, name: str = "") -> List[Knowledge]:
        out = []
        for positive, g in self.state.goals:
            if not name or g[0] == name:
                item = self._fact_item(g)
                item.is_negative = not positive
                out.append(item)
        return out

    def timed_knowledge(self, name: str = "") -> List[Knowledge]:
        out = []
        for tm, lit in self.state.tils:
            atom = _lit_atom(lit)
            if not name or atom[0] == name:
                item = self._fact_item(atom)
                item.initial_time = tm
                item.is_negative = lit[0] == "not"
                out.append(item)
        return out

    def instances(self, type_: str = "") -> List[Tuple[str, str]]:
        """``[(name, declared type)]`` of ``type_`` and its subtypes (all when empty)."""
        if type_ and type_ != "object" and type_ not in self.domain.types:
            raise KnowledgeError(f"unknown type {type_!r}")
        return [(o, t) for o, t in self.state.instances.items()
                if not type_ or self.domain.is_subtype(t, type_)]

    def _fact_item(self, atom: Atom) -> Knowledge:
        sig = self.domain.predicates.get(atom[0]) or self.domain.functions.get(atom[0])
        keys = [p.lstrip("?") for p, _ in sig.params] if sig is not None else [""] * (len(atom) - 1)
        return Knowledge(FACT, attribute_name=atom[0], values=list(zip(keys, atom[1:])))

    def goals_achieved(self) -> bool:
        """Every goal holds in the current state."""
        return all(self.holds(g) == positive for positive, g in self.state.goals)

    # -- time and executed actions -------------------------------------------------
    def advance_time(self, now: float) -> int:
        """Apply (and drop) the TILs due at or before ``now``; how many were applied."""
        due = [(tm, lit) for tm, lit in self.state.tils if tm <= now + 1e-9]
        self.state.tils = [(tm, lit) for tm, lit in self.state.tils if tm > now + 1e-9]
        for _, lit in due:
            if lit[0] == "not":
                self.state.facts.pop(tuple(lit[1]), None)
            else:
                self.state.facts[tuple(lit)] = None
        return len(due)

    def apply_action(self, name: str, args: Sequence[str], when: str,
                     duration: float = 0.0) -> Tuple[bool, str]:
        """Apply the ``when`` ("start" / "end" / "failed") effects of a grounded action."""
        try:
            updates = ground_effects(self.domain, name, args, when, duration, self)
        except KnowledgeError as exc:
            return False, str(exc)
        return self.update_array(updates)


def _lit_atom(lit) -> Atom:
    return tuple(lit[1]) if lit[0] == "not" else tuple(lit)


def _matches(atom: Atom, pattern: Tuple) -> bool:
    return (len(atom) == len(pattern) and atom[0] == pattern[0]
            and all(p is None or p == a for a, p in zip(atom[1:], pattern[1:])))


# -- effects of an executed action -------------------------------------------------

def ground_effects(domain: Domain, name: str, args: Sequence[str], when: str, duration: float,
                   view: StateView) -> List[Update]:
    """The updates that apply ``when`` ("start" or "end") effects of ``(name args)``
    (:func:`dhrta.pddl.state.effect_changes`): deletes first, then adds, then numeric
    changes (their values evaluated on ``view`` before any change).  Raises
    KnowledgeError for an unknown action, a wrong arity or a function without a value.

    ``when="failed"``: the action's start effects were applied and it failed; the
    updates re-add every atom it deletes at start and adds back at end (a lock such
    as ``available``: the action is over, so the robot is free again). Nothing else
    is undone: energy spent stays spent, and where a failed navigation left the
    robot is for its executor to tell the knowledge base.
    """
    if when == "failed":
        start = ground_effects(domain, name, args, "start", duration, view)
        end = ground_effects(domain, name, args, "end", duration, view)
        start_dels = [u.knowledge for u in start if u.update_type == REMOVE_KNOWLEDGE]
        end_adds = {(u.knowledge.attribute_name,) + u.knowledge.args()
                    for u in end if u.update_type == ADD_KNOWLEDGE and u.knowledge.knowledge_type == FACT}
        return [Update(ADD_KNOWLEDGE, k) for k in start_dels
                if (k.attribute_name,) + k.args() in end_adds]
    if when not in ("start", "end"):
        raise ValueError(f"when must be 'start', 'end' or 'failed', not {when!r}")
    try:
        ch = effect_changes(domain, name, args, when, duration, view)
    except EffectError as exc:
        raise KnowledgeError(str(exc)) from None
    out = [Update(REMOVE_KNOWLEDGE, _item(domain, FACT, a)) for a in ch.deletes]
    out += [Update(ADD_KNOWLEDGE, _item(domain, FACT, a)) for a in ch.adds]
    for op, key, v in ch.numeric:
        it = _item(domain, FUNCTION, key)
        it.function_value = v
        it.assign_op = ASSIGN_OPS[op]
        out.append(Update(ADD_KNOWLEDGE, it))
    return out


def _item(domain: Domain, kind: int, atom: Atom) -> Knowledge:
    sig = (domain.predicates if kind == FACT else domain.functions).get(atom[0])
    keys = [p.lstrip("?") for p, _ in sig.params] if sig is not None else [""] * (len(atom) - 1)
    return Knowledge(kind, attribute_name=atom[0], values=list(zip(keys, atom[1:])))


def updates_from_problem(domain: Domain, problem: Problem) -> List[Update]:
    """The updates that load ``problem`` into an empty knowledge base over its
    services (instances, facts, function values, TILs, goals, metric) — what a
    coordinator sends to ``update_array`` after ``clear``."""
    from dhrta.pddl.writer import sexpr
    kb = KnowledgeBase(domain)
    kb.load_problem(problem)  # checks the goal form
    out = [Update(ADD_KNOWLEDGE, Knowledge.instance(o, t)) for o, t in problem.objects.items()]
    out += [Update(ADD_KNOWLEDGE, k) for k in kb.propositions()]
    for k in kb.functions():
        k.assign_op = ASSIGN
        out.append(Update(ADD_KNOWLEDGE, k))
    out += [Update(ADD_KNOWLEDGE, k) for k in kb.timed_knowledge()]
    out += [Update(ADD_GOAL, k) for k in kb.goals()]
    if problem.metric is not None:
        out.append(Update(ADD_METRIC, Knowledge(EXPRESSION, attribute_name=problem.metric[0],
                                                values=[("expression", sexpr(problem.metric[1]))])))
    return out
