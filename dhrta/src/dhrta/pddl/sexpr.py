"""S-expression lexer/reader for PDDL with line:column positions.

Everything is lower-cased (PDDL is case-insensitive); ``;`` starts a comment
that runs to the end of the line.  Atoms are :class:`Sym` (a ``str`` that
remembers where it came from), lists are :class:`SList`.  A ``-`` glued to a
name (``?g -goods``) is a token of its own, as in VAL's lexer; ``-1`` stays a
number.
"""
from __future__ import annotations

import re
from typing import List, Tuple, Union


class PddlError(Exception):
    """A PDDL syntax or semantic error; ``str()`` is ``FILE:LINE:COL: message``."""

    def __init__(self, message: str, source: str = "<string>", line: int = 0, col: int = 0):
        self.message = message
        self.source = source
        self.line = line
        self.col = col
        if line:
            super().__init__(f"{source}:{line}:{col}: {message}")
        else:
            super().__init__(f"{source}: {message}")

    def __reduce__(self):  # picklable across process pools with its position
        return (type(self), (self.message, self.source, self.line, self.col))


class PddlUnsupported(PddlError):
    """A construct beyond PDDL 2.1 with timed initial literals (PDDL 3 constraints and
    preferences, derived predicates, PDDL+ processes and events).

    ``str()`` is ``unsupported: CONSTRUCT (LANGUAGE) at FILE:LINE:COL``."""

    def __init__(self, construct: str, language: str, source: str = "<string>",
                 line: int = 0, col: int = 0):
        super().__init__(f"unsupported: {construct} ({language})", source, line, col)
        self.construct = construct
        self.language = language
        self.args = (f"unsupported: {construct} ({language}) at {source}:{line}:{col}",)

    def __str__(self) -> str:
        return self.args[0]

    def __reduce__(self):
        return (type(self), (self.construct, self.language, self.source, self.line, self.col))


class Sym(str):
    """An atom with its source position."""

    line: int
    col: int

    def __new__(cls, text: str, line: int = 0, col: int = 0):
        obj = super().__new__(cls, text)
        obj.line = line
        obj.col = col
        return obj


class SList(list):
    """A parenthesised list with the position of its '('."""

    def __init__(self, items=(), line: int = 0, col: int = 0):
        super().__init__(items)
        self.line = line
        self.col = col


SExpr = Union[Sym, SList]


_TOKEN = re.compile(r";[^\n]*|\n|[()]|[^\s();]+")
#: deeper nesting than this is refused (no PDDL file comes near it; the readers recurse)
MAX_DEPTH = 200


def tokenize(text: str, source: str = "<string>") -> List[Tuple[str, int, int]]:
    """Split ``text`` into ``(token, line, col)``; tokens are '(' ')' or lower-cased atoms."""
    tokens = []
    line, line_start = 1, 0
    for m in _TOKEN.finditer(text):
        tok = m.group()
        c = tok[0]
        if c == "\n":
            line += 1
            line_start = m.end()
        elif c != ";":
            col = m.start() - line_start + 1
            # a hyphen glued to a name is the typed-list '-': "-goods" -> "-" "goods"
            while len(tok) > 1 and tok[0] == "-" and not (tok[1].isdigit() or tok[1] == "."):
                tokens.append(("-", line, col))
                tok, col = tok[1:], col + 1
            tokens.append((tok.lower() if c not in "()" else tok, line, col))
    return tokens


def parse_sexprs(text: str, source: str = "<string>") -> List[SExpr]:
    """Read every top-level s-expression of ``text``."""
    stack: List[SList] = []
    top: List[SExpr] = []
    for tok, line, col in tokenize(text, source):
        if tok == "(":
            if len(stack) >= MAX_DEPTH:
                raise PddlError(f"lists nested more than {MAX_DEPTH} deep", source, line, col)
            stack.append(SList(line=line, col=col))
        elif tok == ")":
            if not stack:
                raise PddlError("unbalanced ')'", source, line, col)
            done = stack.pop()
            (stack[-1] if stack else top).append(done)
        else:
            (stack[-1] if stack else top).append(Sym(tok, line, col))
    if stack:
        s = stack[-1]
        raise PddlError("unclosed '(' (missing ')')", source, s.line, s.col)
    return top


_COMMENT = re.compile(r";[^\n]*")
_PLAIN_TOKEN = re.compile(r"[()]|[^\s()]+")
_GLUED_HYPHEN = re.compile(r"(?:^|[\s()])-[^\s().0-9]")


def parse_sexprs_plain(text: str) -> List:
    """:func:`parse_sexprs` without source positions: plain lists of plain
    (lower-cased) strings, faster on large problems.  Raises ``ValueError``
    where :func:`parse_sexprs` would raise a :class:`PddlError`; the caller then
    reads the text again with positions for the message."""
    text = _COMMENT.sub("", text) if ";" in text else text
    if text.isascii():  # ASCII lower-casing is per character: the whole text at once
        toks = _PLAIN_TOKEN.findall(text.lower())
    else:
        toks = [t.lower() for t in _PLAIN_TOKEN.findall(text)]
    if _GLUED_HYPHEN.search(text):
        split = []
        for t in toks:
            while len(t) > 1 and t[0] == "-" and not (t[1].isdigit() or t[1] == "."):
                split.append("-")
                t = t[1:]
            split.append(t)
        toks = split
    top: List = []
    cur = top
    stack: List[List] = []
    for t in toks:
        if t == "(":
            if len(stack) >= MAX_DEPTH:
                raise ValueError("nested too deep")
            new: List = []
            cur.append(new)
            stack.append(cur)
            cur = new
        elif t == ")":
            if not stack:
                raise ValueError("unbalanced ')'")
            cur = stack.pop()
        else:
            cur.append(t)
    if stack:
        raise ValueError("unclosed '('")
    return top


def to_text(e) -> str:
    """PDDL text of an s-expression or a tree (for messages)."""
    if isinstance(e, (list, tuple)):
        return "(" + " ".join(to_text(x) for x in e) + ")"
    return str(e)


def to_tree(e: SExpr):
    """Plain nested tuples of plain strings (positions dropped)."""
    if isinstance(e, list):
        return tuple(to_tree(x) for x in e)
    return str(e)
