"""Plain data model of a PDDL 2.1 domain and problem.

Formulas, effects, durations and numeric expressions are kept as nested tuples
of lower-case strings, exactly as written (``("at", "start", ("at", "?r", "?wp"))``),
so models compare equal after a write/read round trip.  Helpers below interpret
them where the rest of the package needs to.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Optional, Sequence, Tuple

Tree = object  # str | tuple of Tree

_NAME_RE = re.compile(r"^[a-z][a-z0-9_\-]*$")
COMPARATORS = ("<", "<=", "=", ">=", ">")
ASSIGN_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")
TIME_SPECS = ("start", "end", "all")


def is_valid_name(name: str) -> bool:
    """True when ``name`` is a valid (lower-case) PDDL identifier."""
    return isinstance(name, str) and bool(_NAME_RE.match(name))


def check_name(name: str, what: str = "name") -> str:
    """Return ``name`` lower-cased, or raise ValueError if it is not a PDDL identifier."""
    low = str(name).lower()
    if not is_valid_name(low):
        raise ValueError(f"{what} {name!r} is not a valid PDDL identifier "
                         "(a letter followed by letters, digits, '-' or '_')")
    return low


ARITHMETIC = ("+", "-", "*", "/")


def arithmetic(op: str, values: Sequence[float]) -> float:
    """The value of the PDDL arithmetic expression ``(op v1 v2 ...)``: ``+`` and ``*``
    fold, ``-`` is unary minus or left-to-right subtraction, ``/`` divides left to
    right.  Raises ZeroDivisionError on a division by zero (callers decide what that
    means: an error, or an unknown value)."""
    if op == "+":
        return sum(values)
    if op == "-":
        return -values[0] if len(values) == 1 else values[0] - sum(values[1:])
    if op == "*":
        out = 1.0
        for v in values:
            out *= v
        return out
    if op == "/":
        out = values[0]
        for v in values[1:]:
            if v == 0:
                raise ZeroDivisionError("division by zero")
            out /= v
        return out
    raise ValueError(f"not an arithmetic operator: {op!r}")


_NUMBER_RE = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


def is_number(s) -> bool:
    """True for a PDDL number (``3``, ``-1``, ``0.5``); names such as ``inf`` are not."""
    return isinstance(s, str) and bool(_NUMBER_RE.match(s))


def either_type(alternatives: Sequence[str]) -> str:
    """The type string of ``(either a b ...)``: ``"(either a b)"``; one alternative is
    that type itself."""
    alts = tuple(alternatives)
    return alts[0] if len(alts) == 1 else "(either " + " ".join(alts) + ")"


def type_alternatives(t: str) -> Tuple[str, ...]:
    """``"(either a b)"`` -> ``("a", "b")``; a plain type ``t`` -> ``(t,)``."""
    if isinstance(t, str) and t.startswith("(either ") and t.endswith(")"):
        return tuple(t[len("(either "):-1].split())
    return (t,)


def is_var(s) -> bool:
    return isinstance(s, str) and s.startswith("?")


Param = Tuple[str, str]  # (name, type)


@dataclass
class Predicate:
    name: str
    params: Tuple[Param, ...] = ()

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass
class Function:
    name: str
    params: Tuple[Param, ...] = ()
    type: str = "number"

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass
class Action:
    """A durative action (``durative=True``) or a plain STRIPS/ADL action."""
    name: str
    params: Tuple[Param, ...] = ()
    durative: bool = True
    duration: Optional[Tree] = None   # the :duration constraint, as written
    condition: Optional[Tree] = None  # :condition or :precondition
    effect: Optional[Tree] = None

    @property
    def param_names(self) -> Tuple[str, ...]:
        return tuple(p for p, _ in self.params)

    def param_type(self, var: str) -> Optional[str]:
        for p, t in self.params:
            if p == var:
                return t
        return None


@dataclass
class Domain:
    name: str
    requirements: Tuple[str, ...] = ()
    types: Dict[str, str] = field(default_factory=dict)      # type -> parent
    constants: Dict[str, str] = field(default_factory=dict)  # name -> type
    predicates: Dict[str, Predicate] = field(default_factory=dict)
    functions: Dict[str, Function] = field(default_factory=dict)
    actions: List[Action] = field(default_factory=list)
    # type -> its ancestors, for as many types as ``types`` had (the parser only adds them)
    _ancestors: Dict[str, List[str]] = field(default_factory=dict, init=False, repr=False, compare=False)
    _ancestors_of: int = field(default=-1, init=False, repr=False, compare=False)

    def ancestors(self, t: str) -> List[str]:
        """``t`` and its super types, nearest first (always ends in 'object').

        An ``(either a b)`` type (of an object, or as a parent) has the ancestors of
        every alternative: the object may be used as an ``a`` and as a ``b``.
        Kept per type (the capability analysis asks thousands of times)."""
        if self._ancestors_of != len(self.types):
            self._ancestors, self._ancestors_of = {}, len(self.types)
        got = self._ancestors.get(t)
        if got is None:
            got = self._ancestors[t] = self._find_ancestors(t)
        return got

    def _find_ancestors(self, t: str) -> List[str]:
        out, seen = [], set()
        todo = [t]
        while todo:
            t = todo.pop(0)
            if not t or t in seen:
                continue
            seen.add(t)
            alts = type_alternatives(t)
            if len(alts) > 1:
                todo.extend(alts)
                continue
            out.append(t)
            if t != "object":
                todo.append(self.types.get(t, "object"))
        if "object" not in out:
            out.append("object")
        return out

    def is_subtype(self, t: str, of: str) -> bool:
        """True when an object of type ``t`` may be used where ``of`` is expected:
        ``of = (either a b)`` accepts a subtype of ``a`` or of ``b``; an object of
        type ``(either a b)`` counts as an ``a`` and as a ``b`` (as planners ground it)."""
        anc = self.ancestors(t)
        return t == of or any(alt in anc for alt in type_alternatives(of))

    def action(self, name: str) -> Optional[Action]:
        for a in self.actions:
            if a.name == name:
                return a
        return None

    def effect_predicates(self) -> set:
        """Names of predicates some action adds or deletes."""
        out = set()
        for a in self.actions:
            for _, lit in effect_literals(a.effect):
                out.add(lit[0])
        return out

    def effect_functions(self) -> set:
        """Names of functions some action changes."""
        out = set()
        for a in self.actions:
            for op, lhs, _ in numeric_effects(a.effect):
                if isinstance(lhs, tuple):
                    out.add(lhs[0])
        return out


@dataclass
class Problem:
    name: str
    domain_name: str
    requirements: Tuple[str, ...] = ()
    objects: Dict[str, str] = field(default_factory=dict)  # name -> type
    init: Tuple[Tree, ...] = ()
    goal: Optional[Tree] = None
    metric: Optional[Tree] = None

    # -- views of :init -------------------------------------------------------
    def _views(self):
        """``(facts, fluents, tils)`` of :init, computed once per :init tuple (a
        problem of 100k distances is read by several analyses; each view is a
        copy, so a caller may change what it gets)."""
        cache = self.__dict__.get("_init_views")
        if cache is None or cache[0] is not self.init:
            facts, fluents, tils = [], {}, []
            for e in self.init:
                if _is_fluent_init(e):
                    head = e[1] if isinstance(e[1], tuple) else (e[1],)
                    fluents[tuple(head)] = float(e[2])
                elif _is_til(e):
                    tils.append((float(e[1]), e[2]))
                else:
                    facts.append(e)
            cache = (self.init, facts, fluents, tils)
            self.__dict__["_init_views"] = cache
        return cache[1:]

    def facts(self) -> List[Tuple[str, ...]]:
        """Ground atoms true in the initial state."""
        return list(self._views()[0])

    def fluents(self) -> Dict[Tuple[str, ...], float]:
        """``{(f, args...): value}`` of the ``(= (f ..) v)`` entries."""
        return dict(self._views()[1])

    def tils(self) -> List[Tuple[float, Tree]]:
        """Timed initial literals ``[(time, literal)]``."""
        return list(self._views()[2])

    def goal_literals(self) -> List[Tree]:
        """The top-level conjuncts of the goal."""
        return list(conjuncts(self.goal))

    def objects_of_type(self, domain: Domain, t: str) -> List[str]:
        """Objects and domain constants of type ``t`` or a subtype of it."""
        out = [o for o, ot in domain.constants.items() if domain.is_subtype(ot, t)]
        out += [o for o, ot in self.objects.items() if domain.is_subtype(ot, t) and o not in out]
        return out

    def object_type(self, domain: Domain, name: str) -> Optional[str]:
        return self.objects.get(name, domain.constants.get(name))


def _is_fluent_init(e) -> bool:
    return isinstance(e, tuple) and len(e) == 3 and e[0] == "=" and is_number(e[2])


def _is_til(e) -> bool:
    return (isinstance(e, tuple) and len(e) == 3 and e[0] == "at" and is_number(e[1])
            and isinstance(e[2], tuple))


# -- formula helpers -------------------------------------------------------------

def conjuncts(f) -> Iterator[Tree]:
    """Top-level conjuncts of ``f`` (flattening nested ``and``)."""
    if f is None:
        return
    if isinstance(f, tuple) and f and f[0] == "and":
        for x in f[1:]:
            yield from conjuncts(x)
    elif f == ():
        return
    else:
        yield f


def strip_time(f):
    """``(at start X)``/``(over all X)`` -> ``X``; anything else unchanged."""
    if (isinstance(f, tuple) and len(f) == 3 and f[0] in ("at", "over")
            and f[1] in TIME_SPECS):
        return f[2]
    return f


def effect_literals(eff) -> Iterator[Tuple[bool, Tuple[str, ...]]]:
    """``(positive, atom)`` for every add/delete in an effect (through
    and, timed, forall, when)."""
    if eff is None or eff == ():
        return
    if not isinstance(eff, tuple):
        return
    head = eff[0]
    if head == "and":
        for x in eff[1:]:
            yield from effect_literals(x)
    elif head in ("at", "over") and len(eff) == 3 and eff[1] in TIME_SPECS:
        yield from effect_literals(eff[2])
    elif head == "forall":
        yield from effect_literals(eff[2])
    elif head == "when":
        yield from effect_literals(eff[2])
    elif head == "not":
        if isinstance(eff[1], tuple):
            yield (False, eff[1])
    elif head in ASSIGN_OPS:
        return
    else:
        yield (True, eff)


def numeric_effects(eff) -> Iterator[Tuple[str, Tree, Tree]]:
    """``(op, fluent, expression)`` for every numeric effect."""
    if not isinstance(eff, tuple) or not eff:
        return
    head = eff[0]
    if head == "and":
        for x in eff[1:]:
            yield from numeric_effects(x)
    elif head in ("at", "over") and len(eff) == 3 and eff[1] in TIME_SPECS:
        yield from numeric_effects(eff[2])
    elif head in ("forall", "when"):
        yield from numeric_effects(eff[2])
    elif head in ASSIGN_OPS:
        yield (head, eff[1], eff[2])


def atoms_in(f) -> Iterator[Tuple[str, ...]]:
    """Every predicate atom occurring in a condition formula."""
    if not isinstance(f, tuple) or not f:
        return
    head = f[0]
    if head in ("and", "or"):
        for x in f[1:]:
            yield from atoms_in(x)
    elif head in ("not",):
        yield from atoms_in(f[1])
    elif head == "imply":
        yield from atoms_in(f[1])
        yield from atoms_in(f[2])
    elif head in ("exists", "forall"):
        yield from atoms_in(f[2])
    elif head in ("at", "over") and len(f) == 3 and f[1] in TIME_SPECS:
        yield from atoms_in(f[2])
    elif head in COMPARATORS:
        return
    else:
        yield f


def function_terms(t, functions, out: Optional[List[tuple]] = None) -> List[tuple]:
    """The function terms ``(f a b ..)`` of ``functions`` in the tree ``t``, outermost
    and leftmost first, appended to ``out`` (a new list when None), which is returned."""
    out = [] if out is None else out
    if type(t) is not tuple or not t:
        return out
    if isinstance(t[0], str) and t[0] in functions:
        out.append(t)
    for x in t[1:] if isinstance(t[0], str) else t:
        function_terms(x, functions, out)
    return out


def symbols_in(t) -> Iterator[str]:
    """Every string leaf of a tree."""
    if isinstance(t, tuple):
        for x in t:
            yield from symbols_in(x)
    elif isinstance(t, str):
        yield t


def substitute(t, binding: Dict[str, str]):
    """Replace variables of ``t`` by their bindings."""
    if isinstance(t, tuple):
        # a list, not a generator: the analysis substitutes tens of thousands of atoms
        return tuple([substitute(x, binding) if isinstance(x, tuple) else binding.get(x, x) for x in t])
    return binding.get(t, t)
