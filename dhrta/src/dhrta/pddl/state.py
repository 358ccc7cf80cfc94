"""A grounded action's effects on a state (no dependencies): the one walker of
PDDL 2.1 effects, for the knowledge base (which turns them into updates) and
for plan simulation (which applies them to a set of facts and a dict of values).

:func:`effect_changes` evaluates the ``at start`` / ``at end`` effects of
``(name args...)`` on a :class:`StateView` — add, delete,
assign/increase/decrease/scale-up/scale-down with ``?duration``, ``forall``,
``when`` — into :class:`EffectChanges`: deletes, adds and numeric changes whose
values are all evaluated before any change.  :func:`apply_changes` applies
them, deletes before adds (PDDL 2.1: an atom both deleted and added at one
instant holds), then the numeric changes.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Dict, List, MutableMapping, MutableSet, Sequence, Tuple

from dhrta.pddl.model import ARITHMETIC, Domain, arithmetic, is_number

__all__ = ["Atom", "StateView", "EffectError", "EffectChanges", "NUMERIC_OPS", "effect_changes",
           "apply_changes", "numeric_update", "holds", "evaluate", "typed_vars"]

Atom = Tuple[str, ...]  # ("at", "auv1", "wp0")
NUMERIC_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")


class EffectError(ValueError):
    """The action or its effects cannot be applied (unknown action, arity, a division by zero)."""


class StateView:
    """What effect evaluation reads: facts, function values, objects of a type."""

    def holds(self, atom: Atom) -> bool:  # pragma: no cover - interface
        raise NotImplementedError

    def value(self, key: Atom) -> float:  # pragma: no cover - interface
        """The value of a function; raises a ValueError when it has none."""
        raise NotImplementedError

    def objects_of_type(self, type_: str) -> List[str]:  # pragma: no cover - interface
        raise NotImplementedError


@dataclass
class EffectChanges:
    deletes: List[Atom] = field(default_factory=list)
    adds: List[Atom] = field(default_factory=list)
    numeric: List[Tuple[str, Atom, float]] = field(default_factory=list)   # (op of NUMERIC_OPS, key, value)


def typed_vars(items) -> List[Tuple[str, str]]:
    """``(?a ?b - t ?c)`` -> ``[(?a, t), (?b, t), (?c, object)]``."""
    out, pending, i = [], [], 0
    items = list(items)
    while i < len(items):
        if items[i] == "-" and i + 1 < len(items):
            out += [(p, items[i + 1]) for p in pending]
            pending = []
            i += 2
            continue
        pending.append(items[i])
        i += 1
    return out + [(p, "object") for p in pending]


def evaluate(e, b: Dict[str, str], view: StateView) -> float:
    """The value of the numeric expression ``e`` under binding ``b``."""
    if isinstance(e, tuple):
        h = e[0]
        if h in ARITHMETIC:
            try:
                return arithmetic(h, [evaluate(x, b, view) for x in e[1:]])
            except ZeroDivisionError:
                raise EffectError("division by zero in (%s)" % " ".join(map(str, e))) from None
        return view.value(tuple(b.get(x, x) for x in e))
    s = b.get(e, e)
    if is_number(s):
        return float(s)
    return view.value((s,))


def holds(c, b: Dict[str, str], view: StateView) -> bool:
    """Whether the condition ``c`` holds under binding ``b`` (``at``/``over`` wrappers read as the bare condition)."""
    if c is None or c == ():
        return True
    h = c[0]
    if h == "and":
        return all(holds(x, b, view) for x in c[1:])
    if h == "or":
        return any(holds(x, b, view) for x in c[1:])
    if h == "not":
        return not holds(c[1], b, view)
    if h == "imply":
        return (not holds(c[1], b, view)) or holds(c[2], b, view)
    if h in ("at", "over") and len(c) == 3 and c[1] in ("start", "end", "all"):
        return holds(c[2], b, view)
    if h in ("<", "<=", ">", ">=") or (h == "=" and (isinstance(c[1], tuple) or is_number(c[1]))):
        x, y = evaluate(c[1], b, view), evaluate(c[2], b, view)
        return {"<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y, "=": abs(x - y) < 1e-9}[h]
    if h == "=":
        return b.get(c[1], c[1]) == b.get(c[2], c[2])
    return view.holds(tuple(b.get(x, x) for x in c))


def effect_changes(domain: Domain, name: str, args: Sequence[str], when: str, duration: float,
                   view: StateView) -> EffectChanges:
    """The ``when`` ("start" or "end") effects of ``(name args...)`` lasting
    ``duration``, evaluated on ``view``.  A non-durative action has all its
    effects at "end".  Raises EffectError for an unknown action or a wrong arity."""
    if when not in ("start", "end"):
        raise ValueError("when must be 'start' or 'end', not %r" % (when,))
    act = domain.action(name)
    if act is None:
        raise EffectError("unknown action %r" % name)
    if len(args) != len(act.params):
        raise EffectError("action %s takes %d arguments, got %d" % (name, len(act.params), len(args)))
    b = dict(zip(act.param_names, args))
    b["?duration"] = repr(float(duration))
    out = EffectChanges()

    def walk(eff, b, active: bool):
        if not isinstance(eff, tuple) or not eff:
            return
        h = eff[0]
        if h == "and":
            for x in eff[1:]:
                walk(x, b, active)
        elif h == "at" and len(eff) == 3 and eff[1] in ("start", "end"):
            walk(eff[2], b, eff[1] == when)
        elif h == "forall":
            typed = typed_vars(eff[1])
            pools = [view.objects_of_type(t) for _, t in typed]
            for combo in itertools.product(*pools):
                nb = dict(b)
                nb.update(zip([v for v, _ in typed], combo))
                walk(eff[2], nb, active)
        elif h == "when":
            if holds(eff[1], b, view):
                walk(eff[2], b, active)
        elif not active:
            return
        elif h == "not":
            out.deletes.append(tuple(b.get(x, x) for x in eff[1]))
        elif h in NUMERIC_OPS:
            lhs = eff[1] if isinstance(eff[1], tuple) else (eff[1],)
            out.numeric.append((h, tuple(b.get(x, x) for x in lhs), evaluate(eff[2], b, view)))
        else:
            out.adds.append(tuple(b.get(x, x) for x in eff))

    walk(act.effect, b, not act.durative and when == "end")
    return out


def numeric_update(op: str, current, value: float) -> float:
    """The new value of a function at ``current`` (None: it has none) after ``(op f value)``."""
    if op == "assign":
        return value
    if current is None:
        raise EffectError("%s of a function that has no value" % op)
    if op == "increase":
        return current + value
    if op == "decrease":
        return current - value
    if op == "scale-up":
        return current * value
    if op == "scale-down":
        if value == 0:
            raise EffectError("scale-down by 0")
        return current / value
    raise EffectError("unknown numeric effect %r" % op)


def apply_changes(changes: EffectChanges, facts: MutableSet[Atom], fluents: MutableMapping[Atom, float]) -> None:
    """Apply ``changes`` to ``facts`` and ``fluents``: deletes, then adds, then the numeric changes."""
    for a in changes.deletes:
        facts.discard(a)
    for a in changes.adds:
        facts.add(a)
    for op, key, v in changes.numeric:
        try:
            fluents[key] = numeric_update(op, fluents.get(key), v)
        except EffectError as exc:
            raise EffectError("(%s): %s" % (" ".join(key), exc)) from None
