"""Timed plans: parsing, formatting and merging (no ROS inside).

Reads the plan text that temporal planners print (IPC 2008 style, as Kairos,
POPF, OPTIC and LPG-td write it)::

    ; comment
    0.000: (navigate auv1 wp0 wp1)  [10.000]
    0.0002:   (NAVIGATE AUV1 WP0 WP1) [30.0000])      <- LPG-td's plan file
    0.0000: (navigate r1 w0 w3) [D:30.00; C:1.00]      <- LPG-td's stdout

A line that starts with a number followed by ``:`` is a plan step and must be
well formed (otherwise :class:`PlanParseError` names ``source:line``); ``;``
comments and every other line (planner banners, statistics) are ignored.
Names are lower-cased.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Iterable, List, Mapping, Sequence, Tuple

__all__ = [
    "TimedAction",
    "PlanParseError",
    "parse_plan",
    "parse_last_plan",
    "format_plan",
    "PLAN_DECIMALS",
    "merge_plans",
    "plan_makespan",
]

_NUM = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
# A plan step starts with a time stamp and a colon.
_STEP_START = re.compile(r"^\s*(" + _NUM + r")\s*:(.*)$")
_ACTION = re.compile(r"^\s*\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)(.*)$")
_DURATION = re.compile(r"^\s*\[\s*(?:[dD]\s*:\s*)?(" + _NUM + r")\s*(?:;[^\]]*)?\]\s*\)?\s*(?:;.*)?$")
_NAME = re.compile(r"^[a-z][a-z0-9_\-]*$")


class PlanParseError(ValueError):
    """A malformed plan step; the message is ``SOURCE:LINE: problem``."""

    def __init__(self, source: str, line: int, problem: str):
        super().__init__("%s:%d: %s" % (source, line, problem))
        self.source = source
        self.line = line
        self.problem = problem


@dataclass(frozen=True)
class TimedAction:
    """One step of a temporal plan: ``start: (name args...) [duration]``."""

    start: float
    name: str
    args: Tuple[str, ...]
    duration: float

    @property
    def end(self) -> float:
        return self.start + self.duration

    def pddl(self) -> str:
        """The grounded action as PDDL text, e.g. ``(navigate r1 w0 w1)``."""
        return "(" + " ".join((self.name,) + tuple(self.args)) + ")"


def _parse_step(line: str, number: int, source: str):
    """Parse one plan step line; None when the line is not a plan step."""
    m = _STEP_START.match(line)
    if not m:
        return None
    try:
        start = float(m.group(1))
    except ValueError:  # pragma: no cover - regex guarantees a number
        raise PlanParseError(source, number, "bad time stamp %r" % m.group(1))
    if not math.isfinite(start) or start < 0:
        raise PlanParseError(source, number, "time stamp %s is negative or not finite" % m.group(1))
    rest = m.group(2)
    a = _ACTION.match(rest)
    if not a:
        raise PlanParseError(source, number, "expected '(action args...)' after the time stamp, got %r"
                             % rest.strip())
    name = a.group(1).lower()
    args = tuple(w.lower() for w in a.group(2).split())
    if not _NAME.match(name):
        raise PlanParseError(source, number, "bad action name %r" % a.group(1))
    tail = a.group(3)
    stripped = tail.strip()
    if stripped in ("", ")") or stripped.startswith(";"):
        duration = 0.0  # an instantaneous (classical) step
    else:
        d = _DURATION.match(tail)
        if not d:
            raise PlanParseError(source, number, "expected '[duration]' after the action, got %r" % stripped)
        duration = float(d.group(1))
        if not math.isfinite(duration) or duration < 0:
            raise PlanParseError(source, number, "duration %s is negative or not finite" % d.group(1))
    return TimedAction(start, name, args, duration)


def _strip_comment(line: str) -> str:
    # A ';' starts a comment unless it sits inside the '[D:..; C:..]' bracket.
    depth = 0
    for i, ch in enumerate(line):
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth = max(0, depth - 1)
        elif ch == ";" and depth == 0:
            return line[:i]
    return line


def parse_plan(text: str, source: str = "<plan>") -> List[TimedAction]:
    """Every plan step of ``text``, in the order written.

    Raises :class:`PlanParseError` (``source:line: problem``) on a malformed step.
    """
    actions: List[TimedAction] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = _strip_comment(raw)
        if not line.strip():
            continue
        step = _parse_step(line, number, source)
        if step is not None:
            actions.append(step)
    return actions


def parse_last_plan(text: str, source: str = "<plan>") -> List[TimedAction]:
    """The last block of consecutive plan steps in ``text``.

    Anytime planners (OPTIC, POPF, LPG) print several plans to stdout, each one
    better than the one before, separated by comment or banner lines; this
    returns the last (best) one. Blank lines do not separate blocks.
    """
    blocks: List[List[TimedAction]] = []
    current: List[TimedAction] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        if not raw.strip():
            continue
        line = _strip_comment(raw)
        step = _parse_step(line, number, source) if line.strip() else None
        if step is None:
            if current:
                blocks.append(current)
                current = []
            continue
        current.append(step)
    if current:
        blocks.append(current)
    return blocks[-1] if blocks else []


#: decimals written by :func:`format_plan`. Three are not enough: Kairos
#: separates dependent steps by 0.001 s, and rounding start and duration to
#: 0.001 each makes a step start before the one it needs ends (measured on
#: pddl/examples/experiment1.pddl: the rounded plan fails ``kairos validate``,
#: the 6-decimal one passes).
PLAN_DECIMALS = 6


def format_plan(actions: Sequence[TimedAction], decimals: int = PLAN_DECIMALS) -> str:
    """IPC text, one ``start: (name args) [duration]`` line per step.

    Numbers carry ``decimals`` decimals (default 6, as Kairos prints them;
    ``decimals=3`` gives the classic ``%.3f`` look).  The start and the *end* of a
    step are rounded, and the duration written is their difference: rounding is
    monotone, so a step that starts when (or after) another one ends still does
    in the text.  Rounding the start and the duration apart could put a step's
    printed start a microsecond before the printed end of the step it follows
    (18.0429105 + 4.5416667: a start at 22.584577 after an end at 22.584578).
    """
    fmt = "%%.%df: %%s [%%.%df]\n" % (decimals, decimals)
    out = []
    for a in actions:
        start = round(a.start, decimals)
        out.append(fmt % (start, a.pddl(), round(a.start + a.duration, decimals) - start))
    return "".join(out)


def merge_plans(plans: Mapping[str, Sequence[TimedAction]]) -> List[TimedAction]:
    """One plan from several robots' plans, by start time.

    Ties are broken by robot name, then by each plan's own order (stable).
    """
    keyed = []
    for robot in sorted(plans):
        for index, action in enumerate(plans[robot]):
            keyed.append((action.start, robot, index, action))
    keyed.sort(key=lambda k: (k[0], k[1], k[2]))
    return [k[3] for k in keyed]


def plan_makespan(actions: Iterable[TimedAction]) -> float:
    """Latest end time of the plan (0 for an empty plan)."""
    return max((a.end for a in actions), default=0.0)
