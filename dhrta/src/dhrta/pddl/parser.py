"""PDDL 2.1 domain and problem reader (levels 1-3 and timed initial literals).

Errors raise :class:`PddlError` naming ``FILE:LINE:COL``: syntax errors, and, in
a problem read against its domain, undefined predicates, functions, objects and
types, and arity mismatches in :init and :goal.  Constructs of the languages
beyond (PDDL 3 constraints and preferences, PDDL 2.2 derived predicates, PDDL+
processes and events) raise :class:`PddlUnsupported` with their position.
"""
from __future__ import annotations

from typing import Dict, List, Optional, Set, Tuple

from dhrta.pddl.model import (ASSIGN_OPS, COMPARATORS, TIME_SPECS, Action, Domain, Function,
                    Predicate, Problem, either_type, is_number, is_var, type_alternatives)
from dhrta.pddl.sexpr import (PddlError, PddlUnsupported, SExpr, SList, Sym, parse_sexprs, parse_sexprs_plain,
                              to_text, to_tree)

#: PDDL 3 goal operators: preferences and the modal operators of :constraints
PDDL3_OPERATORS = ("preference", "always", "sometime", "within", "at-most-once", "sometime-after",
                   "sometime-before", "always-within", "hold-during", "hold-after")
#: sections of languages beyond PDDL 2.1 + TILs: (section, language)
UNSUPPORTED_SECTIONS = {":constraints": "PDDL 3", ":derived": "PDDL 2.2", ":process": "PDDL+",
                        ":event": "PDDL+"}


#: requirement flags of PDDL 1.2 - 3.1 (and the common extensions a domain file may carry):
#: anything else is a typo the planners would reject, refused here by name
KNOWN_REQUIREMENTS = frozenset(
    ":strips :typing :negative-preconditions :disjunctive-preconditions :equality "
    ":existential-preconditions :universal-preconditions :quantified-preconditions :conditional-effects "
    ":fluents :numeric-fluents :object-fluents :adl :durative-actions :duration-inequalities "
    ":continuous-effects :derived-predicates :timed-initial-literals :preferences :constraints "
    ":action-costs :time :domain-axioms :subgoals-through-axioms :safety-constraints :expression-evaluation "
    ":open-world :true-negation :ucpop :action-expansions :foreach-expansions :dag-expansions "
    ":non-deterministic :probabilistic-effects :rewards :multi-agent :unfactored-privacy :factored-privacy "
    ":hierarchy :method-preconditions".split())


def _requirements(sec, source: str) -> tuple:
    out = []
    for x in sec[1:]:
        r = str(_expect_sym(x, source, "a requirement"))
        if r not in KNOWN_REQUIREMENTS:
            raise _err(f"unknown requirement {r!r} (PDDL's are :strips, :typing, :durative-actions, "
                       f":fluents, ...)", x, source)
        out.append(r)
    return tuple(out)


def _err(msg: str, e, source: str) -> PddlError:
    return PddlError(msg, source, getattr(e, "line", 0), getattr(e, "col", 0))


def _expect_list(e, source: str, what: str) -> SList:
    if not isinstance(e, list):
        raise _err(f"expected '(' starting {what}, found {e!r}", e, source)
    return e


def _expect_sym(e, source: str, what: str) -> Sym:
    if isinstance(e, list):
        raise _err(f"expected {what}, found a list", e, source)
    return e


def _unsupported(construct: str, language: str, e, source: str) -> PddlUnsupported:
    return PddlUnsupported(construct, language, source, getattr(e, "line", 0), getattr(e, "col", 0))


def _read_file(path: str) -> str:
    with open(path, "rb") as fh:
        data = fh.read()
    try:
        return data.decode("utf-8-sig")  # a byte-order mark is not PDDL
    except UnicodeDecodeError:
        # IPC files carry Latin-1 in comments; every byte is a character there
        return data.decode("latin-1")


def _top(text: str, source: str, kind: str, plain: bool = False) -> Tuple[SList, Sym]:
    if plain:
        try:
            exprs = parse_sexprs_plain(text)
        except ValueError:
            raise PddlError("not readable without positions", source) from None
    else:
        exprs = parse_sexprs(text, source)
    if not exprs:
        raise PddlError(f"empty file: no (define ({kind} ...)) found", source, 1, 1)
    if len(exprs) > 1:
        x = exprs[1]
        raise _err("unexpected text after the (define ...) form", x, source)
    d = _expect_list(exprs[0], source, "(define ...)")
    if not d or d[0] != "define":
        raise _err("expected (define ...)", d, source)
    if len(d) < 2 or not isinstance(d[1], list) or len(d[1]) != 2 or d[1][0] != kind:
        got = d[1] if len(d) > 1 else d
        raise _err(f"expected ({kind} NAME) after define", got, source)
    return d, _expect_sym(d[1][1], source, f"{kind} name")


def _type_of(t: SExpr, source: str) -> Sym:
    """A type after ``-``: a name, or ``(either a b ...)`` as the string ``"(either a b)"``."""
    if isinstance(t, list):
        if not t or t[0] != "either":
            raise _err("expected a type name or (either ...) after '-'", t, source)
        alts = t[1:]
        if not alts:
            raise _err("(either) needs at least one type", t, source)
        for a in alts:
            if isinstance(a, list) or is_var(a) or a == "-":
                raise _err(f"expected a type name in (either ...), found {to_text(a)}", a, source)
        return Sym(either_type(alts), getattr(t, "line", 0), getattr(t, "col", 0))
    if is_var(t) or t == "-":
        raise _err(f"expected a type name after '-', found {t!r}", t, source)
    return t


def parse_typed_list(items: List[SExpr], source: str, vars_: bool,
                     default: str = "object") -> List[Tuple[Sym, Sym]]:
    """``a b - t c - (either u v) d`` -> ``[(a, t), (b, t), (c, "(either u v)"), (d, object)]``."""
    out: List[Tuple[Sym, Sym]] = []
    pending: List[Sym] = []
    i = 0
    while i < len(items):
        x = items[i]
        if isinstance(x, list):
            raise _err("unexpected list in a typed list", x, source)
        if x == "-":
            if i + 1 >= len(items):
                raise _err("'-' must be followed by a type", x, source)
            t = _type_of(items[i + 1], source)
            if not pending:
                raise _err("'-' with no names before it", x, source)
            out.extend((p, t) for p in pending)
            pending = []
            i += 2
            continue
        if vars_ and (not is_var(x) or len(x) < 2):
            raise _err(f"expected a variable (?name), found {x!r}", x, source)
        if not vars_ and (is_var(x) or is_number(x)):
            raise _err(f"expected a name, found {x!r}", x, source)
        pending.append(x)
        i += 1
    out.extend((p, Sym(default)) for p in pending)
    return out


# ---------------------------------------------------------------------------
# domain


class _DomainChecker:
    """Checks action formulas refer to declared predicates/functions and bound variables."""

    def __init__(self, dom: Domain, source: str):
        self.dom = dom
        self.source = source

    def term(self, t, scope: Set[str]):
        if isinstance(t, list):
            raise _err("expected a term, found a list", t, self.source)
        if is_var(t):
            if t not in scope and t != "?duration":
                raise _err(f"undefined variable {t}", t, self.source)
        elif t not in self.dom.constants:
            raise _err(f"undefined constant {t!r}", t, self.source)

    def head(self, f: SList, what: str) -> Sym:
        """The operator or predicate name that starts ``f`` (an error for a list or a variable)."""
        h = f[0]
        if isinstance(h, list) or is_var(h) or is_number(h):
            raise _err(f"expected {what}, found {to_text(h)}", h, self.source)
        return h

    def atom(self, a: SList, scope: Set[str]):
        if not isinstance(a, list) or not a:
            raise _err(f"expected an atom (predicate ...), found {to_text(a)}", a, self.source)
        name = self.head(a, "a predicate name")
        p = self.dom.predicates.get(name)
        if p is None:
            if name in PDDL3_OPERATORS:
                raise _unsupported(f"({name} ...)", "PDDL 3", a, self.source)
            raise _err(f"undefined predicate {name!r}", name, self.source)
        if len(a) - 1 != p.arity:
            raise _err(f"predicate {name!r} takes {p.arity} argument(s), given {len(a) - 1}",
                       a, self.source)
        for t in a[1:]:
            self.term(t, scope)

    def num(self, e, scope: Set[str], metric: bool = False):
        """A numeric expression; ``metric`` also allows ``(total-time)`` and refuses
        PDDL 3's ``(is-violated ...)`` with its position."""
        if isinstance(e, list):
            if not e:
                raise _err("empty numeric expression", e, self.source)
            h = self.head(e, "a function or an arithmetic operator")
            if h in ("+", "-", "*", "/"):
                if len(e) < 2 or h != "-" and len(e) < 3:
                    raise _err(f"'{h}' needs {'arguments' if h == '-' else 'two arguments'}",
                               e, self.source)
                for x in e[1:]:
                    self.num(x, scope, metric)
                return
            if metric and h == "total-time" and len(e) == 1:
                return
            if metric and h == "is-violated":
                raise _unsupported("(is-violated ...)", "PDDL 3", e, self.source)
            f = self.dom.functions.get(h)
            if f is None:
                raise _err(f"undefined function {h!r}", h, self.source)
            if len(e) - 1 != f.arity:
                raise _err(f"function {h!r} takes {f.arity} argument(s), given {len(e) - 1}",
                           e, self.source)
            for t in e[1:]:
                self.term(t, scope)
            return
        if is_number(e) or e in ("?duration", "#t") or metric and e == "total-time":
            return
        if e in self.dom.functions and self.dom.functions[e].arity == 0:
            return
        raise _err(f"expected a number or a function term, found {e!r}", e, self.source)

    def cond(self, f, scope: Set[str], timed: bool):
        if not isinstance(f, list):
            raise _err(f"expected a condition, found {f!r}", f, self.source)
        if not f:
            return
        h = self.head(f, "a condition")
        if h == "and" or h == "or":
            for x in f[1:]:
                self.cond(x, scope, timed)
        elif h == "not":
            if len(f) != 2:
                raise _err("(not ...) takes one argument", f, self.source)
            self.cond(f[1], scope, timed)
        elif h == "imply":
            if len(f) != 3:
                raise _err("(imply ...) takes two arguments", f, self.source)
            self.cond(f[1], scope, timed)
            self.cond(f[2], scope, timed)
        elif h in ("exists", "forall"):
            if len(f) != 3 or not isinstance(f[1], list):
                raise _err(f"({h} (vars) formula) expected", f, self.source)
            vs = parse_typed_list(f[1], self.source, vars_=True)
            self._types(vs)
            self.cond(f[2], scope | {v for v, _ in vs}, timed)
        elif h == "preference" and h not in self.dom.predicates:
            raise _unsupported("(preference ...)", "PDDL 3", f, self.source)
        elif timed and h in ("at", "over") and len(f) == 3 and f[1] in TIME_SPECS:
            self.cond(f[2], scope, False)
        elif h in COMPARATORS and not (h == "=" and len(f) == 3 and not isinstance(f[1], list)
                                       and not isinstance(f[2], list) and
                                       not is_number(f[1]) and not is_number(f[2]) and
                                       f[1] not in self.dom.functions):
            if len(f) != 3:
                raise _err(f"comparison '{h}' takes two arguments", f, self.source)
            self.num(f[1], scope)
            self.num(f[2], scope)
        elif h == "=":
            self.term(f[1], scope)
            self.term(f[2], scope)
        else:
            self.atom(f, scope)

    def effect(self, e, scope: Set[str], timed: bool):
        if not isinstance(e, list):
            raise _err(f"expected an effect, found {e!r}", e, self.source)
        if not e:
            return
        h = self.head(e, "an effect")
        if h == "and":
            for x in e[1:]:
                self.effect(x, scope, timed)
        elif timed and h == "at" and len(e) == 3 and e[1] in ("start", "end"):
            self.effect(e[2], scope, False)
        elif h == "not":
            if len(e) != 2 or not isinstance(e[1], list):
                raise _err("(not (atom)) expected", e, self.source)
            self.atom(e[1], scope)
        elif h == "forall":
            if len(e) != 3 or not isinstance(e[1], list):
                raise _err("(forall (vars) effect) expected", e, self.source)
            vs = parse_typed_list(e[1], self.source, vars_=True)
            self._types(vs)
            self.effect(e[2], scope | {v for v, _ in vs}, timed)
        elif h == "when":
            if len(e) != 3:
                raise _err("(when condition effect) expected", e, self.source)
            self.cond(e[1], scope, timed)
            self.effect(e[2], scope, timed)
        elif h in ASSIGN_OPS:
            if len(e) != 3 or not isinstance(e[1], list) and e[1] not in self.dom.functions:
                raise _err(f"({h} (function ...) expression) expected", e, self.source)
            if isinstance(e[1], list) and e[1] and e[1][0] in ("+", "-", "*", "/"):
                raise _err(f"({h} ...) changes a function, not an expression", e[1], self.source)
            self.num(e[1], scope)
            self.num(e[2], scope)
        else:
            self.atom(e, scope)

    def duration(self, d, scope: Set[str]):
        if not isinstance(d, list):
            raise _err("expected a duration constraint", d, self.source)
        if not d:
            return
        if d and d[0] == "and":
            for x in d[1:]:
                self.duration(x, scope)
            return
        if d and d[0] in ("at",) and len(d) == 3 and d[1] in ("start", "end"):
            self.duration(d[2], scope)
            return
        if len(d) != 3 or d[0] not in ("=", "<=", ">=", "<", ">") or d[1] != "?duration":
            raise _err("expected (= ?duration EXPR), (<= ?duration EXPR) or (>= ?duration EXPR)",
                       d, self.source)
        self.num(d[2], scope)

    def _types(self, typed):
        for _, t in typed:
            check_types_declared(self.dom, t, self.source)


def check_types_declared(dom: Domain, t: Sym, source: str) -> None:
    """``t`` (or every alternative of an ``(either ...)``) is ``object`` or a declared type."""
    for alt in type_alternatives(t):
        if alt != "object" and alt not in dom.types:
            raise _err(f"undefined type {alt!r}", t, source)


def parse_domain(text: str, source: str = "<domain>") -> Domain:
    """Read a domain from ``text`` (``source`` names it in errors)."""
    d, name = _top(text, source, "domain")
    dom = Domain(name=str(name))
    actions_raw = []
    for sec in d[2:]:
        sec = _expect_list(sec, source, "a domain section")
        if not sec:
            raise _err("empty section", sec, source)
        key = sec[0]
        if isinstance(key, list):
            raise _err("expected a section keyword (:predicates, ...), found a list", key, source)
        if key in UNSUPPORTED_SECTIONS:
            raise _unsupported(str(key), UNSUPPORTED_SECTIONS[key], sec, source)
        if key == ":requirements":
            dom.requirements = _requirements(sec, source)
        elif key == ":types":
            for t, parent in parse_typed_list(sec[1:], source, vars_=False):
                if t == "object":  # the root is implicit
                    continue
                prev = dom.types.get(str(t))
                if prev is None or prev == "object":
                    dom.types[str(t)] = str(parent)
                elif parent != "object" and parent != prev:
                    # declared under two parents: a subtype of both
                    alts = list(type_alternatives(prev))
                    alts += [x for x in type_alternatives(parent) if x not in alts]
                    dom.types[str(t)] = either_type(alts)
        elif key == ":constants":
            for c, t in parse_typed_list(sec[1:], source, vars_=False):
                dom.constants[str(c)] = str(t)
        elif key == ":predicates":
            for p in sec[1:]:
                p = _expect_list(p, source, "a predicate")
                if not p:
                    raise _err("empty predicate", p, source)
                pn = _expect_sym(p[0], source, "a predicate name")
                params = parse_typed_list(p[1:], source, vars_=True)
                dom.predicates[str(pn)] = Predicate(str(pn), tuple((str(a), str(b)) for a, b in params))
        elif key == ":functions":
            items = sec[1:]
            i = 0
            while i < len(items):
                f = _expect_list(items[i], source, "a function")
                if not f:
                    raise _err("empty function", f, source)
                ftype = "number"
                if i + 1 < len(items) and items[i + 1] == "-":
                    if i + 2 >= len(items):
                        raise _err("'-' must be followed by a type", items[i + 1], source)
                    ftype = str(_type_of(items[i + 2], source))
                    step = 3
                else:
                    step = 1
                fname = _expect_sym(f[0], source, "a function name")
                params = parse_typed_list(f[1:], source, vars_=True)
                dom.functions[str(fname)] = Function(str(fname), tuple((str(a), str(b)) for a, b in params), ftype)
                i += step
        elif key in (":action", ":durative-action"):
            actions_raw.append(sec)
        else:
            raise _err(f"unknown domain section {key!r}", key, source)
    # a parent never declared itself (or declared later) is a type under object
    for t, parent in list(dom.types.items()):
        for alt in type_alternatives(parent):
            if alt != "object" and alt not in dom.types:
                dom.types[alt] = "object"
    chk = _DomainChecker(dom, source)
    for sec in actions_raw:
        dom.actions.append(_parse_action(sec, source, chk))
    return dom


def _parse_action(sec: SList, source: str, chk: _DomainChecker) -> Action:
    durative = sec[0] == ":durative-action"
    if len(sec) < 2:
        raise _err("action without a name", sec, source)
    name = _expect_sym(sec[1], source, "an action name")
    fields: Dict[str, SExpr] = {}
    i = 2
    while i < len(sec):
        k = sec[i]
        if isinstance(k, list) or not k.startswith(":"):
            raise _err(f"expected an action keyword (:parameters, ...), found {to_text(k)}", k, source)
        if i + 1 >= len(sec):
            raise _err(f"{k} has no value", k, source)
        allowed = ((":parameters", ":duration", ":condition", ":effect") if durative
                   else (":parameters", ":precondition", ":effect"))
        if k not in allowed:
            raise _err(f"unexpected {k} in {'a durative action' if durative else 'an action'}", k, source)
        fields[str(k)] = sec[i + 1]
        i += 2
    params = []
    if ":parameters" in fields:
        plist = _expect_list(fields[":parameters"], source, ":parameters")
        params = parse_typed_list(plist, source, vars_=True)
        chk._types(params)
    scope = {str(p) for p, _ in params}
    act = Action(name=str(name), params=tuple((str(a), str(b)) for a, b in params), durative=durative)
    if durative:
        if ":duration" not in fields:
            raise _err(f"durative action {name!r} has no :duration", sec, source)
        chk.duration(fields[":duration"], scope)
        act.duration = to_tree(fields[":duration"])
    cond = fields.get(":condition" if durative else ":precondition")
    if cond is not None:
        chk.cond(cond, scope, timed=durative)
        act.condition = to_tree(cond)
    eff = fields.get(":effect")
    if eff is not None:
        chk.effect(eff, scope, timed=durative)
        act.effect = to_tree(eff)
    return act


def read_domain(path: str) -> Domain:
    """Read a domain file (errors name ``path``)."""
    try:
        text = _read_file(path)
    except OSError as exc:
        raise PddlError(f"cannot read domain: {exc.strerror}", path) from exc
    return parse_domain(text, path)


# ---------------------------------------------------------------------------
# problem


class _ProblemChecker(_DomainChecker):
    """Checks :init and :goal against the domain and the problem's objects."""

    def __init__(self, dom: Domain, objects: Dict[str, str], source: str):
        super().__init__(dom, source)
        self.objects = objects

    def term(self, t, scope: Set[str]):
        if isinstance(t, list):
            raise _err("expected an object, found a list", t, self.source)
        if is_var(t):
            if t not in scope:
                raise _err(f"undefined variable {t}", t, self.source)
        elif t not in self.objects and t not in self.dom.constants:
            raise _err(f"undefined object {t!r}", t, self.source)

    def typed_atom(self, a: SList, scope: Set[str]):
        self.atom(a, scope)
        p = self.dom.predicates[a[0]]
        for t, (_, want) in zip(a[1:], p.params):
            if is_var(t):
                continue
            have = self.objects.get(t, self.dom.constants.get(t))
            if have is not None and not self.dom.is_subtype(have, want):
                raise _err(f"object {t!r} is of type {have!r}, predicate {a[0]!r} expects {want!r}",
                           t, self.source)

    def atom(self, a: SList, scope: Set[str]):  # type: ignore[override]
        super().atom(a, scope)

    def init_entry(self, e):
        if not isinstance(e, list) or not e:
            raise _err("expected an initial fact", e, self.source)
        h = e[0]
        if h == "=":
            if len(e) != 3:
                raise _err("(= (function ...) NUMBER) expected", e, self.source)
            self.num(e[1], set())
            if not is_number(e[2]):
                raise _err(f"expected a number, found {to_text(e[2])}", e[2], self.source)
            return
        if h == "at" and len(e) == 3 and is_number(e[1]) and isinstance(e[2], list):
            lit = e[2]
            if lit and lit[0] == "not":
                if len(lit) != 2 or not isinstance(lit[1], list):
                    raise _err("(not (atom)) expected", lit, self.source)
                self.typed_atom(lit[1], set())
            elif lit and lit[0] == "=":
                self.init_entry(lit)
            else:
                self.typed_atom(lit, set())
            return
        if h == "not":
            raise _err("negative literals are not allowed in :init (closed world)", e, self.source)
        self.typed_atom(e, set())

    def cond(self, f, scope: Set[str], timed: bool):
        if isinstance(f, list) and f and not isinstance(f[0], list) \
                and f[0] not in ("and", "or", "not", "imply", "exists", "forall") \
                and f[0] not in COMPARATORS and f[0] in self.dom.predicates:
            self.typed_atom(f, scope)
            return
        super().cond(f, scope, timed)


def _refuse_pddl3(e, source: str) -> None:
    """PDDL 3 preferences and their ``is-violated`` anywhere in ``e`` (also when no
    domain is given to check it against)."""
    todo = [e]
    while todo:
        x = todo.pop()
        if isinstance(x, list) and x:
            if x[0] in ("preference", "is-violated"):
                raise _unsupported(f"({x[0]} ...)", "PDDL 3", x, source)
            todo.extend(x)


#: problems longer than this are read without source positions first (3-4 times
#: faster: a 4 MB problem of 100k distances); only when that finds an error is the
#: text read again with positions, so every message still names FILE:LINE:COL
PLAIN_READ_CHARS = 1 << 16


def parse_problem(text: str, source: str = "<problem>", domain: Optional[Domain] = None) -> Problem:
    """Read a problem; with ``domain`` also check :init and :goal against it."""
    if len(text) > PLAIN_READ_CHARS:
        try:
            return _parse_problem(text, source, domain, plain=True)
        except Exception:  # noqa: BLE001 -- read again with positions: the same error, with its line and column
            pass
    return _parse_problem(text, source, domain)


def _parse_problem(text: str, source: str, domain: Optional[Domain], plain: bool = False) -> Problem:
    d, name = _top(text, source, "problem", plain)
    prob = Problem(name=str(name), domain_name="")
    init_raw = goal_raw = metric_raw = None
    seen_domain = False
    for sec in d[2:]:
        sec = _expect_list(sec, source, "a problem section")
        if not sec:
            raise _err("empty section", sec, source)
        key = sec[0]
        if isinstance(key, list):
            raise _err("expected a section keyword (:objects, ...), found a list", key, source)
        if key in UNSUPPORTED_SECTIONS:
            raise _unsupported(str(key), UNSUPPORTED_SECTIONS[key], sec, source)
        if key == ":domain":
            if len(sec) != 2:
                raise _err("(:domain NAME) expected", sec, source)
            prob.domain_name = str(_expect_sym(sec[1], source, "a domain name"))
            seen_domain = True
            if domain is not None and prob.domain_name != domain.name:
                raise _err(f"problem is for domain {prob.domain_name!r}, not {domain.name!r}",
                           sec[1], source)
        elif key == ":requirements":
            prob.requirements = _requirements(sec, source)
        elif key == ":objects":
            for o, t in parse_typed_list(sec[1:], source, vars_=False):
                if domain is not None:
                    check_types_declared(domain, t, source)
                if str(o) in prob.objects:
                    same = "" if prob.objects[str(o)] == str(t) else " with different types"
                    raise _err(f"duplicate object {o!r}: declared twice{same}", o, source)
                prob.objects[str(o)] = str(t)
        elif key == ":init":
            init_raw = sec
        elif key == ":goal":
            if len(sec) != 2:
                raise _err("(:goal FORMULA) expected", sec, source)
            goal_raw = sec[1]
        elif key == ":metric":
            if len(sec) != 3 or sec[1] not in ("minimize", "maximize"):
                raise _err("(:metric minimize|maximize EXPR) expected", sec, source)
            metric_raw = sec[2]
            prob.metric = to_tree(SList(sec[1:]))
        else:
            raise _err(f"unknown problem section {key!r}", key, source)
    if not seen_domain:
        raise _err("problem has no (:domain NAME)", d, source)
    if goal_raw is None:
        raise _err("problem has no :goal", d, source)
    chk = _ProblemChecker(domain, prob.objects, source) if domain is not None else None
    if init_raw is not None:
        for e in init_raw[1:]:
            if chk is not None:
                chk.init_entry(e)
            elif not isinstance(e, list):
                raise _err("expected an initial fact", e, source)
        prob.init = tuple(to_tree(e) for e in init_raw[1:])
    _refuse_pddl3(goal_raw, source)
    if chk is not None:
        chk.cond(goal_raw, set(), timed=False)
    prob.goal = to_tree(goal_raw)
    if metric_raw is not None:
        _refuse_pddl3(metric_raw, source)
        if chk is not None:
            chk.num(metric_raw, set(), metric=True)
    return prob


def read_problem(path: str, domain: Optional[Domain] = None) -> Problem:
    """Read a problem file (errors name ``path``)."""
    try:
        text = _read_file(path)
    except OSError as exc:
        raise PddlError(f"cannot read problem: {exc.strerror}", path) from exc
    return parse_problem(text, path, domain)
