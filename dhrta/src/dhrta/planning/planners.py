"""Planner interface: Kairos, LPG-td, user command templates, and a portfolio.

No ROS inside. Every planner run is a child process started from an argv list
(never a shell) in its own session, with a hard deadline; on timeout the whole
process group is killed (see :mod:`dhrta.util.process`).

Planner specs accepted by :func:`make_planner`:

``portfolio`` (default)
    ``kairos-fast`` first with 80% of the budget (never leaves a robot without
    a plan when the fast strategy can find one; past its first 0.5 s,
    ``kairos-first`` gets 0.5 s before it goes on), then improvers (Kairos
    anytime search, stopping after 2 s without a better plan; LPG-td runs of
    improving plans) for up to 4x the time the fast run took; the valid plan
    with the smallest makespan wins. If the fast strategy fails the others
    are tried with the whole rest of the budget.
``portfolio-full``
    the same, but the improvers get the whole remaining budget.
``kairos``
    ``kairos solve`` with its default search, anytime (plans FILE.1, FILE.2, ...).
``kairos-fast``
    ``kairos solve --search goals --no-anytime``.
``kairos-first``
    ``kairos solve --no-anytime`` (kairos' default search, its first plan): the
    centralised baseline of ``plan_bench``.

Single-plan Kairos runs (``kairos-fast``, ``kairos-first``, the portfolio's
first step) go to warm worker processes that call kairos' Python API
(:mod:`dhrta.planning.workers`), with the same hard deadline.
``lpg`` / ``lpg-quality``
    LPG-td from the ``up-lpg`` package (``-n 1`` / ``-n 50``, a run of improving plans).
a command template
    e.g. ``"optic-clp -N {domain} {problem}"`` or ``"popf {domain} {problem}"``
    or ``"myplanner --out {plan} {domain} {problem}"``: split into words with
    :func:`shlex.split`, the placeholders substituted inside each word (a path
    with spaces or ``;`` stays one argv word), run without a shell. The plan is
    read from ``{plan}`` when the template names it, else the last plan block
    printed on stdout.

Determinism: Kairos runs with ``--threads 1 --seed 0`` by default (reproducible,
and two robots planning at once on a 2-core machine should not each ask for
every core); LPG-td with ``-seed 0``. ``make_planner("kairos", seed=None)``
gives the planner's own defaults.

What the Kairos ``goals`` search does with goal order (measured with
kairos-planner 1.0.6 on ``test/python/data/planning/p_order.pddl``, one robot
on a line, wb at -11, start at 0, wa at +10, wc at +30): it does NOT serialise
the goals in the order they are listed in ``:goal``. For each of the listings
``wb wa wc``, ``wc wa wb`` and ``wa wc wb`` it produced the same plan,
``w0 -> wa -> wc -> wb`` (travel 71): greedily the goal that is cheapest to
reach next from where the robot is, whatever the listing (the listed
``wb wa wc`` would travel 52). So writing a robot's goals in the allocation's
visiting order does not keep that order; the plan follows nearest-next instead
(``test_planners.py::test_goals_search_ignores_listed_order`` pins this).

Why the default portfolio improves only briefly (measured, 2-core machine,
``pddl/examples``): on experiment1.pddl (17 goals, 4 AUVs) ``kairos-fast``
found makespan 2117 in 0.06 s; Kairos' default anytime search reached only
3514 in 20 s (4107 when stopped after 1 s without improvement, 7 s), ``goals``
anytime found nothing better in 8 s, ``ff``/``ehc``/``lama-novelty`` 3775 /
3990 / 4107, ``lama``/``eager-lama``/``novelty`` nothing in 8 s, and LPG-td
nothing in 10 s; on small.pddl LPG-td's plan failed ``kairos validate``. An
improvement phase that always takes the whole budget would mostly buy time,
so ``portfolio`` bounds it by 4x the fast run's time and ``portfolio-full``
is there for who wants the whole budget spent.
"""
from __future__ import annotations

import glob
import importlib.util
import os
import re
import shlex
import shutil
import time
from abc import ABC, abstractmethod
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.util.fsutil import atomic_write
from dhrta.planning.plan import PlanParseError, TimedAction, format_plan, parse_last_plan, parse_plan, plan_makespan
from dhrta.util.process import ChildResult, run_child, tail
from dhrta.planning.validate import kairos_binary

__all__ = [
    "PlanResult",
    "Planner",
    "KairosPlanner",
    "LpgPlanner",
    "CommandPlanner",
    "PortfolioPlanner",
    "make_planner",
    "PLANNER_NAMES",
    "PlanJob",
    "plan_many",
    "lpg_binary",
]

SOLVED, TIMEOUT, UNSOLVABLE, ERROR = "solved", "timeout", "unsolvable", "error"
PLANNER_NAMES = ("portfolio", "portfolio-full", "kairos", "kairos-fast", "kairos-first", "lpg", "lpg-quality")
#: seconds a planner's own time limit is set below our hard deadline, so it
#: normally stops by itself and leaves only complete plan files
_SELF_STOP_MARGIN_S = 0.3


@dataclass
class PlanResult:
    """The outcome of one planner run (an expected failure is a status, not an exception)."""

    status: str  # "solved" | "timeout" | "unsolvable" | "error"
    actions: List[TimedAction] = field(default_factory=list)
    plan_file: Optional[str] = None
    makespan: float = 0.0
    time_s: float = 0.0
    planner: str = ""
    message: str = ""
    #: one entry per planner call: {"kind", "in_process", "wait_s", "load_s", "solve_s"} or {"kind", "process_s"}
    profile: List[dict] = field(default_factory=list)

    @property
    def solved(self) -> bool:
        return self.status == SOLVED


class Planner(ABC):
    """A temporal planner behind one small interface."""

    name: str = "planner"

    @abstractmethod
    def solve(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        """Plan ``problem``; on success write ``out_dir/plan.txt`` (IPC).

        Every temporary file stays inside ``out_dir``. Never raises for an
        expected failure (timeout, unsolvable, crash, missing binary).
        """


def call_profile(res: PlanResult) -> List[dict]:
    """The planner calls behind ``res``: its own profile, else one external process."""
    return list(res.profile) or [{"kind": res.planner, "in_process": False, "process_s": res.time_s}]


def _solved(actions: List[TimedAction], out_dir: str, elapsed: float, planner: str, message: str = "") -> PlanResult:
    path = os.path.join(out_dir, "plan.txt")
    atomic_write(path, format_plan(actions), sync=False)  # read back at once; the caller keeps its own copy
    return PlanResult(SOLVED, list(actions), path, plan_makespan(actions), elapsed, planner, message)


def _inner_timeout(timeout_s: float) -> float:
    return max(0.1, min(timeout_s - _SELF_STOP_MARGIN_S, timeout_s * 0.95))


def _numbered(base: str, pattern: str, regex: str) -> List[Tuple[int, str]]:
    found = []
    for path in glob.glob(pattern):
        m = re.search(regex, os.path.basename(path))
        if m:
            found.append((int(m.group(1)), path))
    return sorted(found)


_MAKESPAN_HEADER = re.compile(r"^\s*;\s*makespan\s*=\s*([-+0-9.eE]+)", re.M)


def _read_plan_file(path: str) -> Optional[List[TimedAction]]:
    try:
        with open(path, "r", encoding="utf-8", errors="replace") as f:
            text = f.read()
        actions = parse_plan(text, path)
    except (OSError, PlanParseError):
        return None
    return actions if actions else None


def _complete(path: str, actions: List[TimedAction], is_last: bool, killed: bool, killed_at: float) -> bool:
    """Whether a plan file is known to be completely written.

    A file that states its makespan (Kairos: ``; makespan = X``) is complete
    when its steps reach it. Otherwise: a planner that stopped by itself
    finished every file, and after a kill a file followed by a higher-numbered
    one is complete; the last one only if it had not been touched for a while
    before the kill.
    """
    try:
        with open(path, "r", encoding="utf-8", errors="replace") as f:
            text = f.read()
        mtime = os.path.getmtime(path)
    except OSError:
        return False
    m = _MAKESPAN_HEADER.search(text)
    if m:
        try:
            return abs(float(m.group(1)) - plan_makespan(actions)) < 1e-2 and text.endswith("\n")
        except ValueError:
            return False
    if not killed or not is_last:
        return True
    return text.endswith("\n") and mtime < killed_at - 0.5


def _best_plan(files: List[Tuple[int, str]], killed: bool, killed_at: float) -> Optional[List[TimedAction]]:
    best = None
    for i, (_, path) in enumerate(files):
        actions = _read_plan_file(path)
        if actions is None:
            continue
        if not _complete(path, actions, i == len(files) - 1, killed, killed_at):
            continue
        if best is None or plan_makespan(actions) <= plan_makespan(best) + 1e-9:
            best = actions
    return best


def _failure(res: ChildResult, planner: str, timeout_s: float, what: str) -> PlanResult:
    if res.error:
        return PlanResult(ERROR, time_s=res.time_s, planner=planner, message=res.error)
    if res.timed_out:
        return PlanResult(TIMEOUT, time_s=res.time_s, planner=planner,
                          message="%s: no plan within %.1f s (process group killed)" % (planner, timeout_s))
    return PlanResult(ERROR, time_s=res.time_s, planner=planner,
                      message="%s %s (exit %s): %s" % (planner, what, res.returncode, tail(res.stderr or res.stdout)))


class KairosPlanner(Planner):
    """``kairos solve`` (kairos-planner from PyPI)."""

    def __init__(self, name: str = "kairos", search: Optional[str] = None, anytime: bool = True,
                 threads: Optional[int] = 1, seed: Optional[int] = 0, no_improvement_s: Optional[float] = None,
                 binary: Optional[str] = None, extra: Sequence[str] = (), use_workers: bool = True):
        self.name = name
        self.search = search
        self.anytime = anytime
        self.threads = threads
        self.seed = seed
        self.no_improvement_s = no_improvement_s
        self.binary = binary
        self.extra = list(extra)
        self.use_workers = use_workers
        self.pool = None  # default: the process-wide pool of dhrta.planning.workers

    def _solve_in_worker(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        from dhrta.planning import workers
        pool = self.pool or workers.shared_pool()
        ans = pool.solve(domain, problem, self.search, _inner_timeout(timeout_s), seed=self.seed,
                         grace_s=max(0.0, timeout_s - _inner_timeout(timeout_s)))
        prof = {"kind": self.name, "in_process": True, "time_s": ans.get("time_s", 0.0),
                "wait_s": ans.get("wait_s", 0.0),
                "load_s": ans.get("load_s", 0.0), "solve_s": ans.get("solve_s", 0.0)}
        status = ans.get("status", ERROR)
        if status == SOLVED:
            # an empty plan is an answer: the goals hold from the start
            actions = [TimedAction(float(t), str(n).lower(), tuple(str(a).lower() for a in args), float(d))
                       for t, n, args, d in ans.get("plan") or []]
            res = _solved(actions, out_dir, ans["time_s"], self.name, "" if actions else "the goals hold already")
        else:
            msg = ans.get("message") or ("%s: no plan within %.1f s" % (self.name, timeout_s) if status == TIMEOUT
                                         else status)
            res = PlanResult(status if status in (TIMEOUT, UNSOLVABLE) else ERROR, time_s=ans["time_s"],
                             planner=self.name, message=msg)
        res.profile = [prof]
        return res

    def argv(self, domain: str, problem: str, output: str, timeout_s: float) -> List[str]:
        argv = [self.binary or kairos_binary(), "solve", os.path.abspath(domain), os.path.abspath(problem),
                "--timeout", "%.3f" % _inner_timeout(timeout_s), "--output", output]
        if self.search:
            argv += ["--search", self.search]
        argv.append("--anytime" if self.anytime else "--no-anytime")
        if self.threads:
            argv += ["--threads", str(self.threads)]
        if self.seed is not None:
            argv += ["--seed", str(self.seed)]
        if self.anytime and self.no_improvement_s:
            argv += ["--no-improvement", "%.3f" % self.no_improvement_s]
        return argv + self.extra

    def in_process(self) -> bool:
        """Whether this run goes to a warm worker (kairos' Python API) instead of a
        ``kairos solve`` process: a single-plan run of the installed kairos."""
        from dhrta.planning import workers
        return (self.use_workers and not self.anytime and not self.binary and not self.extra
                and workers.available())

    def solve(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        os.makedirs(out_dir, exist_ok=True)
        if self.in_process():
            return self._solve_in_worker(domain, problem, out_dir, timeout_s)
        base = os.path.join(out_dir, self.name + ".plan")
        for old in glob.glob(base + "*"):
            os.remove(old)
        res = run_child(self.argv(domain, problem, base, timeout_s), timeout_s, out_dir, label=self.name)
        killed_at = time.time()
        if res.error:
            return _failure(res, self.name, timeout_s, "failed")
        if self.anytime:
            files = _numbered(base, base + ".*", r"\.plan\.(\d+)$")
        else:
            files = [(1, base)] if os.path.isfile(base) else []
        best = _best_plan(files, res.timed_out, killed_at)
        if best is not None:
            return _solved(best, out_dir, res.time_s, self.name,
                           "%d plan(s) found" % len(files) if self.anytime else "")
        if res.timed_out or res.returncode == 11:
            return PlanResult(TIMEOUT, time_s=res.time_s, planner=self.name,
                              message="%s: no plan within %.1f s" % (self.name, timeout_s))
        if res.returncode == 10:
            return PlanResult(UNSOLVABLE, time_s=res.time_s, planner=self.name,
                              message=tail(res.stderr, 8) or "unsolvable")
        reasons = {12: "ran out of memory", 13: "does not support this PDDL", 14: "found no plan (not proved unsolvable)",
                   2: "rejected the input", 0: "exited without writing a plan"}
        return _failure(res, self.name, timeout_s, reasons.get(res.returncode, "failed"))


def lpg_binary() -> Optional[str]:
    """LPG-td shipped inside the ``up_lpg`` package (found without importing it), else ``lpg`` on PATH."""
    try:
        spec = importlib.util.find_spec("up_lpg")
    except (ImportError, ValueError):
        spec = None
    for loc in (spec.submodule_search_locations or []) if spec else []:
        path = os.path.join(loc, "lpg")
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return shutil.which("lpg")


class LpgPlanner(Planner):
    """LPG-td (``-n 1`` for a first plan, ``-n K`` for a run of improving plans)."""

    def __init__(self, name: str = "lpg", quality: bool = False, seed: Optional[int] = 0,
                 binary: Optional[str] = None, quality_plans: int = 50):
        self.name = name
        self.quality = quality
        self.quality_plans = quality_plans
        self.seed = seed
        self.binary = binary

    def solve(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        os.makedirs(out_dir, exist_ok=True)
        binary = self.binary or lpg_binary()
        if not binary:
            return PlanResult(ERROR, planner=self.name, message="LPG-td binary not found (install up-lpg)")
        base = os.path.join(out_dir, self.name + ".sol")
        for old in glob.glob(base + "*"):
            os.remove(old)
        argv = [binary, "-o", os.path.abspath(domain), "-f", os.path.abspath(problem), "-out", base,
                "-cputime", "%d" % max(1, int(_inner_timeout(timeout_s))), "-v", "off"]
        # "-quality" alone keeps only one plan; "-n K" writes base_1.SOL,
        # base_2.SOL, ... each better than the one before.
        argv += ["-n", str(self.quality_plans)] if self.quality else ["-n", "1"]
        if self.seed is not None:
            argv += ["-seed", str(self.seed)]
        res = run_child(argv, timeout_s, out_dir, label=self.name)
        killed_at = time.time()
        if res.error:
            return _failure(res, self.name, timeout_s, "failed")
        files = _numbered(base, base + "_*.SOL", r"_(\d+)\.SOL$")
        best = _best_plan(files, res.timed_out, killed_at)
        if best is not None:
            return _solved(best, out_dir, res.time_s, self.name, "%d plan(s) found" % len(files))
        if res.timed_out:
            return PlanResult(TIMEOUT, time_s=res.time_s, planner=self.name,
                              message="%s: no plan within %.1f s (process group killed)" % (self.name, timeout_s))
        text = res.stdout + res.stderr
        if re.search(r"unsolvable|no solution|can not be reached|not reachable", text, re.I) and res.returncode in (0, 1):
            return PlanResult(UNSOLVABLE, time_s=res.time_s, planner=self.name, message=tail(text, 8))
        if res.returncode == 0 and not res.stderr.strip():
            # LPG-td ends quietly with exit 0 when its -cputime runs out.
            return PlanResult(TIMEOUT, time_s=res.time_s, planner=self.name,
                              message="%s: no plan within %.1f s" % (self.name, timeout_s))
        return _failure(res, self.name, timeout_s, "found no plan")


class CommandPlanner(Planner):
    """Any external planner given as a command template with ``{domain} {problem}`` [``{plan}``]."""

    def __init__(self, template: str, name: Optional[str] = None):
        try:
            words = shlex.split(template)
        except ValueError as exc:
            raise ValueError("planner template %r cannot be split into words: %s" % (template, exc))
        if not words:
            raise ValueError("empty planner template")
        joined = " ".join(words)
        missing = [p for p in ("{domain}", "{problem}") if p not in joined]
        if missing:
            raise ValueError("planner template %r lacks %s" % (template, " and ".join(missing)))
        self.template = template
        self.words = words
        self.uses_plan_file = "{plan}" in joined
        self.name = name or os.path.basename(words[0])

    def argv(self, domain: str, problem: str, plan: str) -> List[str]:
        values = {"{domain}": os.path.abspath(domain), "{problem}": os.path.abspath(problem), "{plan}": plan}
        out = []
        for word in self.words:
            for key, value in values.items():
                word = word.replace(key, value)
            out.append(word)
        return out

    def solve(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        os.makedirs(out_dir, exist_ok=True)
        plan_path = os.path.join(out_dir, "command.plan")
        if os.path.exists(plan_path):
            os.remove(plan_path)
        res = run_child(self.argv(domain, problem, plan_path), timeout_s, out_dir, label="command")
        if res.error:
            return _failure(res, self.name, timeout_s, "failed")
        if res.timed_out:
            # Output of a killed planner may be half written: never used.
            return _failure(res, self.name, timeout_s, "timed out")
        actions: List[TimedAction] = []
        try:
            if self.uses_plan_file and os.path.isfile(plan_path):
                with open(plan_path, "r", encoding="utf-8", errors="replace") as f:
                    actions = parse_last_plan(f.read(), plan_path)
            if not actions:
                actions = parse_last_plan(res.stdout, "%s stdout" % self.name)
        except PlanParseError as exc:
            return PlanResult(ERROR, time_s=res.time_s, planner=self.name, message="unreadable plan: %s" % exc)
        if actions:
            return _solved(actions, out_dir, res.time_s, self.name)
        text = res.stdout + "\n" + res.stderr
        if res.returncode == 0 and re.search(r"unsolvable|no solution|no plan", text, re.I):
            return PlanResult(UNSOLVABLE, time_s=res.time_s, planner=self.name, message=tail(text, 8))
        return _failure(res, self.name, timeout_s, "printed no plan")


class PortfolioPlanner(Planner):
    """Fast first, then improve: never leaves a robot without a plan a fast strategy finds.

    1. ``fast`` (default ``kairos-fast``) gets ``fast_share`` (0.8) of the
       budget, at least ``min_fast_s``: the goals search is what solves these
       problems (on suite problem p06, 49 goals, it needed 20 s on a loaded
       machine; every fallback found nothing), so it gets most of the
       budget. A proof of unsolvability ends the run.  (Kairos' goals search is
       not complete: where it ends without a plan it proves nothing, and the
       improvers below get their turn; the first of them that proves the
       problem unsolvable ends the run too.)
       With a ``probe`` (default ``kairos-first``, Kairos' default search) the
       fast run is first given ``probe_after_s`` only; past that, the probe
       gets as long, and only if it finds nothing does the fast run start
       again with the rest of its budget.  The goals search can stall where
       the default search is immediate: a driver to leave its truck and walk
       home (DriverLog, 30 s without a plan against 0.04 s).  Where the goals
       search is the one that works, the cost is two probe windows.
    2. Then each improver (default Kairos anytime search, then LPG-td runs of
       improving plans) runs in turn with a fair share of the improvement
       window. After a solved fast run that window is
       ``min(remaining budget, improve_factor * fast run time, improve_cap_s)``
       (``improve_factor=None``: the whole remaining budget, the
       ``portfolio-full`` spec), and it is skipped when under ``min_improve_s``.
       If the fast strategy failed the improvers are the fallbacks and share
       the whole remaining budget.
    3. Every candidate is a complete plan its planner wrote, checked with
       ``kairos validate`` when ``validate`` is on and there is more than one
       (LPG-td prints plans that fail it on our domain: measured on
       pddl/examples/small.pddl); the valid plan with the smallest makespan
       wins, the earlier one on ties. A lone candidate is returned unchecked,
       and without any valid candidate the best unvalidated plan is returned
       and the message says so (the caller validates the final plan anyway).
    Each planner works in its own sub-directory of ``out_dir``.
    """

    def __init__(self, fast: Optional[Planner] = None, improvers: Optional[Sequence[Planner]] = None,
                 fast_share: float = 0.8, min_fast_s: float = 2.0, improve_factor: Optional[float] = 4.0,
                 improve_cap_s: Optional[float] = None, min_improve_s: float = 2.0, validate: bool = True,
                 name: str = "portfolio", probe: Optional[Planner] = None, probe_after_s: float = 0.5):
        self.name = name
        self.fast = fast or KairosPlanner("kairos-fast", search="goals", anytime=False)
        self.probe = probe
        self.probe_after_s = probe_after_s
        self.improvers = list(improvers) if improvers is not None else [
            KairosPlanner("kairos", anytime=True),
            LpgPlanner("lpg-quality", quality=True),
        ]
        self.fast_share = fast_share
        self.min_fast_s = min_fast_s
        self.improve_factor = improve_factor
        self.improve_cap_s = improve_cap_s
        self.min_improve_s = min_improve_s
        self.validate = validate

    def _check(self, domain: str, problem: str, res: PlanResult, end: float) -> Optional[bool]:
        if not (self.validate and res.solved and res.plan_file):
            return None
        from dhrta.planning.validate import validate_plan  # local: keeps the import graph flat
        return validate_plan(domain, problem, res.plan_file,
                             timeout_s=max(2.0, min(10.0, end - time.monotonic()))).valid

    def solve(self, domain: str, problem: str, out_dir: str, timeout_s: float) -> PlanResult:
        os.makedirs(out_dir, exist_ok=True)
        t0 = time.monotonic()
        end = t0 + timeout_s
        fast_budget = min(timeout_s, max(self.min_fast_s, self.fast_share * timeout_s))
        fast_dir = os.path.join(out_dir, self.fast.name)
        results = []
        if self.probe is not None and fast_budget > 3 * self.probe_after_s:
            first = self.fast.solve(domain, problem, fast_dir, self.probe_after_s)
            if first.status == TIMEOUT:
                results.append((first, None))
                first = self.probe.solve(domain, problem, os.path.join(out_dir, self.probe.name),
                                         self.probe_after_s)
                if not first.solved and first.status != UNSOLVABLE:
                    results.append((first, None))
                    first = self.fast.solve(domain, problem, fast_dir + ".2",
                                            t0 + fast_budget - time.monotonic())
        else:
            first = self.fast.solve(domain, problem, fast_dir, fast_budget)
        if first.status == UNSOLVABLE:  # proved: no other strategy can do better
            return PlanResult(UNSOLVABLE, time_s=time.monotonic() - t0, planner=first.planner,
                              message=first.message,
                              profile=[p for r, _ in results for p in call_profile(r)] + call_profile(first))
        results.append((first, None))
        if first.solved:
            window = end - time.monotonic()
            if self.improve_factor is not None:
                window = min(window, self.improve_factor * first.time_s)
            if self.improve_cap_s is not None:
                window = min(window, self.improve_cap_s)
            end = time.monotonic() + (window if window >= self.min_improve_s else 0.0)
        for i, planner in enumerate(self.improvers):
            remaining = end - time.monotonic()
            if remaining < self.min_improve_s:
                break
            share = remaining / (len(self.improvers) - i)  # split what is left fairly
            res = planner.solve(domain, problem, os.path.join(out_dir, planner.name), share)
            results.append((res, None))
            if res.status == UNSOLVABLE and not any(r.solved for r, _ in results):
                break  # a fallback proved what the incomplete fast search could not: no plan
        if sum(1 for r, _ in results if r.solved) > 1:
            # Validation only decides between candidates: a lone plan is returned
            # as it is (the caller validates the final plan anyway).
            results = [(r, self._check(domain, problem, r, t0 + timeout_s + 10.0)) for r, _ in results]
        elapsed = time.monotonic() - t0
        trail = "; ".join(
            "%s: %s%s%s" % (r.planner, r.status, " %.3f" % r.makespan if r.solved else "",
                            {True: " valid", False: " INVALID", None: ""}[v]) for r, v in results)
        solved = [(r, v) for r, v in results if r.solved]
        if solved:
            valid = [r for r, v in solved if v is not False]
            pool = valid or [r for r, _ in solved]
            best = min(pool, key=lambda r: r.makespan)  # min keeps the earlier one on ties
            note = "" if valid or len(solved) == 1 else " (no candidate passed kairos validate)"
            out = _solved(best.actions, out_dir, elapsed, best.planner, trail + note)
        else:
            statuses = {r.status for r, _ in results}
            status = (UNSOLVABLE if UNSOLVABLE in statuses else
                      TIMEOUT if statuses == {TIMEOUT} or (TIMEOUT in statuses and ERROR not in statuses) else ERROR)
            out = PlanResult(status, time_s=elapsed, planner=self.name,
                             message=trail + "\n" + "\n".join(r.message for r, _ in results if r.message))
        out.profile = [p for r, _ in results for p in call_profile(r)]
        return out


def make_planner(spec: str = "portfolio", seed: Optional[int] = 0) -> Planner:
    """A planner from a name in :data:`PLANNER_NAMES` or a command template.

    ``seed`` (default 0, with one Kairos thread) makes runs reproducible; None
    leaves the planners' own defaults. An unknown name raises ValueError naming
    it and listing the valid names.
    """
    spec = (spec or "portfolio").strip()
    threads = 1 if seed is not None else None
    if spec in ("portfolio", "portfolio-full"):
        return PortfolioPlanner(
            fast=KairosPlanner("kairos-fast", search="goals", anytime=False, threads=threads, seed=seed),
            improvers=[KairosPlanner("kairos", anytime=True, threads=threads, seed=seed, no_improvement_s=2.0),
                       LpgPlanner("lpg-quality", quality=True, seed=seed)],
            improve_factor=4.0 if spec == "portfolio" else None, name=spec,
            probe=KairosPlanner("kairos-first", anytime=False, threads=threads, seed=seed))
    if spec == "kairos":
        return KairosPlanner("kairos", anytime=True, threads=threads, seed=seed)
    if spec == "kairos-first":
        return KairosPlanner("kairos-first", anytime=False, threads=threads, seed=seed)
    if spec == "kairos-fast":
        return KairosPlanner("kairos-fast", search="goals", anytime=False, threads=threads, seed=seed)
    if spec == "lpg":
        return LpgPlanner("lpg", quality=False, seed=seed)
    if spec == "lpg-quality":
        return LpgPlanner("lpg-quality", quality=True, seed=seed)
    if "{domain}" in spec or "{problem}" in spec:
        return CommandPlanner(spec)
    raise ValueError("unknown planner %r: use one of %s, or a command template containing {domain} and "
                     "{problem} (and optionally {plan})" % (spec, ", ".join(PLANNER_NAMES)))


@dataclass
class PlanJob:
    name: str
    domain: str
    problem: str
    out_dir: str


def plan_many(jobs: Sequence[PlanJob], planner: Planner, timeout_s: float,
              workers: Optional[int] = None) -> Dict[str, PlanResult]:
    """Plan every job in a pool sized to the cores; each job in its own ``out_dir``.

    Threads drive the child processes (the planning itself is in the children).
    A planner that raises yields status "error" for that job only.
    """
    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ValueError("plan_many: job names must be unique")
    dirs = [os.path.abspath(j.out_dir) for j in jobs]
    if len(set(dirs)) != len(dirs):
        raise ValueError("plan_many: every job needs its own out_dir")
    if not jobs:
        return {}
    workers = workers or os.cpu_count() or 1
    workers = max(1, min(workers, len(jobs)))

    def run(job: PlanJob) -> PlanResult:
        t0 = time.monotonic()
        try:
            return planner.solve(job.domain, job.problem, job.out_dir, timeout_s)
        except Exception as exc:  # a bug in one planner run must not lose the others
            return PlanResult(ERROR, time_s=time.monotonic() - t0, planner=getattr(planner, "name", "?"),
                              message="%s: %s" % (type(exc).__name__, exc))

    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {job.name: pool.submit(run, job) for job in jobs}
        return {name: fut.result() for name, fut in futures.items()}
