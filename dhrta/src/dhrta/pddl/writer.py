"""PDDL writer: domains and problems back to text that :mod:`.parser` reads to an
equal model.  Names of the problem, its objects and types are checked to be
valid PDDL identifiers before anything is written (ValueError otherwise).
"""
from __future__ import annotations

from typing import Dict, Iterable, List, Tuple

from dhrta.util.fsutil import atomic_write  # noqa: F401  (re-exported: dhrta.pddl.atomic_write)
from dhrta.pddl.model import Domain, Problem, check_name, is_var, type_alternatives

_WIDTH = 88


def sexpr(t) -> str:
    """One-line text of a tree."""
    if isinstance(t, tuple):
        return "(" + " ".join(sexpr(x) for x in t) + ")"
    return str(t)


def _flat_text(t) -> str:
    """:func:`sexpr` of a tree of at most two levels without recursion (an :init entry)."""
    return "(" + " ".join(x if type(x) is str else
                          ("(" + " ".join(x) + ")" if all(type(y) is str for y in x) else sexpr(x))
                          for x in t) + ")"


def pretty(t, indent: int = 0) -> str:
    """Indented text of a tree: one line when it fits, else children on lines."""
    flat = _flat_text(t) if type(t) is tuple else str(t)
    if not isinstance(t, tuple) or len(flat) + indent <= _WIDTH or len(t) < 2:
        return flat
    pad = " " * (indent + 2)
    head = sexpr(t[0]) if not isinstance(t[0], tuple) else pretty(t[0], indent + 1)
    # keep short leading atoms on the head line: (at start X), (forall (?x) X)
    lead = [head]
    rest = list(t[1:])
    while rest and not isinstance(rest[0], tuple) and len(rest) > 1:
        lead.append(sexpr(rest.pop(0)))
    lines = ["(" + " ".join(lead)]
    for x in rest:
        lines.append(pad + pretty(x, indent + 2))
    return "\n".join(lines) + ")"


def _check_type(t: str) -> str:
    """``t`` when it is a type name or ``(either a b)`` of type names (ValueError otherwise)."""
    for alt in type_alternatives(t):
        check_name(alt, "type")
    return t


def _typed(items: Iterable[Tuple[str, str]], check: bool, what: str) -> List[str]:
    """Group ``(name, type)`` by consecutive type: ``a b - t``."""
    out: List[str] = []
    group: List[str] = []
    cur = None
    for name, t in items:
        if check and not is_var(name):
            check_name(name, what)
        if check:
            _check_type(t)
        if cur is not None and t != cur:
            out.append(" ".join(group) + ("" if cur is None else f" - {cur}"))
            group = []
        cur = t
        group.append(name)
    if group:
        out.append(" ".join(group) + f" - {cur}")
    return out


def write_domain(dom: Domain) -> str:
    """Text of a domain."""
    check_name(dom.name, "domain name")
    lines = [f"(define (domain {dom.name})"]
    if dom.requirements:
        lines.append("  (:requirements " + " ".join(dom.requirements) + ")")
    if dom.types:
        lines.append("  (:types")
        for chunk in _typed(dom.types.items(), True, "type"):
            lines.append("    " + chunk)
        lines.append("  )")
    if dom.constants:
        lines.append("  (:constants")
        for chunk in _typed(dom.constants.items(), True, "constant"):
            lines.append("    " + chunk)
        lines.append("  )")
    if dom.predicates:
        lines.append("  (:predicates")
        for p in dom.predicates.values():
            lines.append("    (" + " ".join([check_name(p.name, "predicate")] +
                                           _typed(p.params, True, "variable")) + ")")
        lines.append("  )")
    if dom.functions:
        lines.append("  (:functions")
        for f in dom.functions.values():
            lines.append("    (" + " ".join([check_name(f.name, "function")] +
                                           _typed(f.params, True, "variable")) + f") - {_check_type(f.type)}")
        lines.append("  )")
    for a in dom.actions:
        kind = ":durative-action" if a.durative else ":action"
        lines.append(f"  ({kind} {check_name(a.name, 'action')}")
        lines.append("    :parameters (" + " ".join(_typed(a.params, True, "variable")) + ")")
        if a.durative:
            lines.append("    :duration " + pretty(a.duration, 14))
            if a.condition is not None:
                lines.append("    :condition " + pretty(a.condition, 15))
        elif a.condition is not None:
            lines.append("    :precondition " + pretty(a.condition, 18))
        if a.effect is not None:
            lines.append("    :effect " + pretty(a.effect, 12))
        lines.append("  )")
    lines.append(")")
    return "\n".join(lines) + "\n"


_OPERATORS = {"=", "<", "<=", ">", ">=", "+", "-", "*", "/"}


def _check_symbols(tree, what: str) -> None:
    from dhrta.pddl.model import is_number, symbols_in
    for sym in dict.fromkeys(symbols_in(tree)):  # each name once, in order: an :init repeats them
        if sym in _OPERATORS or is_number(sym) or (is_var(sym) and check_name(sym[1:], what)):
            continue
        check_name(sym, what)


def write_problem(prob: Problem, check: bool = True) -> str:
    """Text of a problem (object names checked to be PDDL identifiers; ``check=False``
    for a problem made of one whose names were checked: the per-robot batches)."""
    check_name(prob.name, "problem name")
    check_name(prob.domain_name, "domain name")
    lines = [f"(define (problem {prob.name})", f"  (:domain {prob.domain_name})"]
    if prob.requirements:
        lines.append("  (:requirements " + " ".join(prob.requirements) + ")")
    lines.append("  (:objects")
    by_type: Dict[str, List[str]] = {}
    for o, t in prob.objects.items():
        if check:
            check_name(o, "object")
            _check_type(t)
        by_type.setdefault(t, []).append(o)
    for t, objs in by_type.items():
        # objects in declaration order per type; keeps lines readable
        line = "   "
        for o in objs:
            if len(line) + len(o) > _WIDTH:
                lines.append(line)
                line = "   "
            line += " " + o
        lines.append(line + f" - {t}")
    lines.append("  )")
    if check:
        _check_symbols(prob.init, "name in :init")
        _check_symbols(prob.goal, "name in :goal")
    lines.append("  (:init")
    for e in prob.init:
        lines.append("    " + pretty(e, 4))
    lines.append("  )")
    lines.append("  (:goal " + pretty(prob.goal if prob.goal is not None else ("and",), 9) + ")")
    if prob.metric is not None:
        lines.append("  (:metric " + " ".join(sexpr(x) for x in prob.metric) + ")")
    lines.append(")")
    return "\n".join(lines) + "\n"


