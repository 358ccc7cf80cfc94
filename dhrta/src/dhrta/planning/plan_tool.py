"""dhrta_plan: plan a multi-robot PDDL 2.1 problem the DHRTA way (allocate the
goals, then every robot plans its own goals, in parallel) or centralised.

Usage (also ``python -m dhrta.planning.plan_tool``)::

  dhrta_plan --domain D --problem P --out DIR [--waypoints W.csv]
             [--mode dhrta|centralised] [--planner NAME|TEMPLATE] [--timeout S]
             [--gamma G] [--robot-type T] [--capabilities YAML]
             [--strategy best|sequenced|whole] [--batch N] [--fallback-planner P]
             [--profile] [--json]

No ROS inside; the script ``dhrta/scripts/dhrta_plan`` calls :func:`main`.

dhrta mode: capabilities, durations, robot type, travel, battery and data-buffer
models are read from the domain (:mod:`dhrta.alloc.model`); waypoint positions come
from ``--waypoints``, from the distance function by MDS (:mod:`dhrta.alloc.positions`)
or from the movement actions' travel times; ``dhrta_allocate`` distributes the goals
(:mod:`dhrta.alloc.allocator`); every robot gets its own problem
(:mod:`dhrta.planning.split`), written and planned in threads as many as the
cores, the planner calls going to warm kairos workers (:mod:`dhrta.planning.workers`).
The merged plan is validated once against the input problem by VAL and ``kairos
validate`` (both must accept; ``"validation": {"val": ..., "kairos": ...}`` in
the JSON); the per-robot plans only when it fails, to find the culprit.

Never a worse answer than it had, within one budget (``--timeout``, counted from
the first robot's problem, the same as the centralised planner gets):

1. the per-robot plans, in the first 30% of the budget, the robots with the
   most goals first, each with a fair share of what is left;
2. robots whose own plans are valid but clash over a shared resource in the
   merged plan (one lander channel) wait for it, step by step;
3. a robot left without a valid plan has its goals reallocated to the others by
   the Goal Allocation cost and those robots replan (until 40%); a replan that
   fails keeps the robot's earlier plan;
4. what is still unsolved (goals no robot can be given alone: "not
   decomposable", and the rest) makes the whole problem be planned centrally
   (``--fallback-planner``, default ``--planner``) with a whole budget of its
   own, the one ``--mode centralised`` gets, and that plan is kept when it is
   valid: no problem the centralised mode solves is lost, at the price of up to
   40% more time on the problems that needed it.  A problem whose goals cannot be
   allocated at all (no robot type, no travel model) is planned centrally from
   the start with the whole budget.

``--profile`` prints, per robot, the time spent writing PDDL, sequencing,
queued for a thread, waiting for a planner worker, in planner calls by kind
(in-process or a process), and validating; ``summary.json`` has it as ``profile``
and ``time_s`` (with ``startup``: the interpreter's start and imports).

Per-robot planning keeps the allocation's visiting order: Kairos' ``goals``
search does not keep the order goals are listed in (it goes nearest-next, see
:mod:`dhrta.planning.planners`), so ``--strategy sequenced`` plans the goals one
batch at a time in the allocation's order, each batch from the simulated end
state of the previous ones (time windows shifted), with only the locations that
matter to that batch, and keeping the goals of the earlier batches (a state goal
such as a satellite's final ``pointing`` still holds at the end); ``best``
(default) plans the sequenced strategy first (when the robot has more than one
batch), then all the robot's goals in one call for no longer than the batches took
(the planner's own order can be shorter; on robots of dozens of goals one call
takes far longer than the batches and is cut short), then (with
``--fallback-planner``) the same problem briefly with the central planner's
search, and keeps the shortest plan that passes kairos' validator.  Measured before the warm workers with kairos-fast, 60 s, on this
2-core machine (dhrta / centralised, geometric means over the 9 problems of the
seed-1 ``make_problems`` suite that centralised planning solved; dhrta solved
and validated 12/12 with each strategy): best 0.64x makespan, 0.42x time
(``plan_bench``); whole 0.66x, sequenced 0.67x.  On experiment1.pddl the order
matters: whole 2249, sequenced and best 1876 (the allocation's estimate),
centralised 2117.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import threading
import time
from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, TextIO, Tuple

from dhrta.util.cli import (EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, EXIT_PARTIAL, EXIT_USAGE, add_out, add_timeout,
                            exit_codes, make_parser, parse)
from dhrta.util.fsutil import atomic_write
from dhrta.util import yaml_text

if TYPE_CHECKING:
    from dhrta.pddl.model import Domain, Problem

# The reader, the allocation and the planners are imported where they are first
# needed, so that --help and bad arguments answer at once.

# this module's names for the shared statuses
EXIT_FAILURE, EXIT_BAD_INPUT = EXIT_FAILED, EXIT_USAGE

EXIT_CODES = exit_codes(
    (EXIT_OK, "every robot with goals has a plan, each valid, and the merged plan is valid\n"
              "for the input problem; or the central fallback's plan is valid"),
    (EXIT_FAILURE, "a tool failed (dhrta_allocate not built, crashed or rejected its input)"),
    (EXIT_BAD_INPUT, "bad usage or bad input: PDDL syntax error (FILE:LINE:COL), undefined\n"
                     "predicate/object/type in :init or :goal, arity mismatch, bad waypoints CSV or\n"
                     "capabilities YAML, unwritable output folder (checked before any planning)"),
    (EXIT_PARTIAL, "partial: some goals unallocated, or a robot unsolved (timeout, unsolvable,\n"
                   "planner crash: its stderr tail is in the summary) or its plan invalid, or the\n"
                   "merged plan invalid, or (centralised) no valid plan; everything that was\n"
                   "planned is still written"),
    (EXIT_INTERRUPTED, "interrupted (SIGINT/SIGTERM); the planners were stopped"),
)

EPILOG = """\
outputs (DIR):
  allocation.yaml         the goals of every robot, in visiting order, and the unallocated ones;
                          a robot's team (the drivers of a truck that moves only when driven)
  <robot>/problem.pddl    that robot's problem (dhrta mode): with its team, without the others
  <robot>/plan.txt        that robot's plan, written as soon as it is found
  plan.txt                the merged plan, IPC format "t: (action args) [d]" (or the
                          central fallback's plan when that was needed)
  centralised/            the central fallback's work (dhrta mode, when used)
  validation_problem.pddl (problems of over 20000 :init entries) the problem kairos validates
                          the plan against: the input without the function values no step,
                          the goal or the metric can read (VAL reads the input itself)
  summary.json            mode, planner, solved (every goal is in a plan that was found and
                          passed its checks), valid, makespan, goals, goals_planned, unallocated,
                          not_decomposable {goals, reasons, details}, reallocated,
                          fallback {used, reason, status, valid, makespan},
                          robots {goals, makespan, plan_time, status, valid},
                          profile {robot: ...}, time_s
  With --json the summary is also printed as the last line of stdout.
"""


class InputError(Exception):
    """Bad input: exit status 2."""


class ToolError(Exception):
    """A tool failed: exit status 1."""


class NotDecomposable(Exception):
    """The goals cannot be allocated to robots: the whole problem is planned centrally."""


def _process_age() -> float:
    """Seconds since this process started (interpreter start-up and imports), 0 if unknown."""
    try:
        with open("/proc/self/stat") as fh:
            start = int(fh.read().rsplit(")", 1)[1].split()[19]) / os.sysconf("SC_CLK_TCK")
        with open("/proc/uptime") as fh:
            return max(0.0, float(fh.read().split()[0]) - start)
    except (OSError, ValueError, IndexError):
        return 0.0


def _uses_workers(planner) -> bool:
    """Whether ``planner`` (or a part of a portfolio) plans in the warm kairos workers."""
    parts = [planner] + [getattr(planner, "fast", None)] + list(getattr(planner, "improvers", []))
    return any(getattr(p, "in_process", lambda: False)() for p in parts if p is not None)


def _goal_count(problem: Problem) -> int:
    from dhrta.pddl.model import conjuncts
    return len(list(conjuncts(problem.goal)))


def build_parser() -> argparse.ArgumentParser:
    p = make_parser(
        "dhrta_plan", "Plan a multi-robot PDDL 2.1 problem: DHRTA allocation, per-robot "
                      "problems planned in parallel, merged and validated plan "
                      "(Carreno et al., ICAPS 2020, DHRTA+TP); or the centralised baseline.",
        EXIT_CODES, EPILOG, json_help="print the summary as one JSON object, the last line of stdout "
                                      "(without it: a short human summary)")
    p.add_argument("--domain", required=True, help="PDDL domain file")
    p.add_argument("--problem", required=True, help="PDDL problem file (all robots, all goals)")
    add_out(p, contents="the plans, the allocation and summary.json (see below)")
    p.add_argument("--waypoints", help="CSV name,x,y,z of the waypoints (default: recovered "
                                       "from the problem's distance function by MDS)")
    p.add_argument("--mode", choices=("dhrta", "centralised", "centralized"), default="dhrta")
    p.add_argument("--planner", default="portfolio",
                   help="portfolio (default), portfolio-full, kairos, kairos-fast, kairos-first, lpg, lpg-quality, "
                        "or a command template with {domain} {problem} [{plan}]")
    add_timeout(p, 60.0, "both modes (dhrta: the per-robot plans get up to 30%% of it, reallocation "
                         "the next 10%%; a central fallback gets a whole budget of its own)")
    p.add_argument("--gamma", type=float, default=None,
                   help="DHRTA weight of makespan vs distance (default: the allocation core's)")
    p.add_argument("--seed", type=int, default=None, help="allocation (k-means) seed (default: the core's)")
    p.add_argument("--no-improve", action="store_true", help="skip the allocation improvement phase")
    p.add_argument("--improve-budget", type=float, default=1.0,
                   help="safety net of the allocation improvement, s of its CPU time (default 1; "
                        "the phase normally stops earlier at a local optimum or its move cap; CPU "
                        "time, so that a loaded machine gives the same allocation, later)")
    p.add_argument("--no-energy", action="store_true",
                   help="do not give the allocation the battery model read from the domain")
    p.add_argument("--no-data", action="store_true",
                   help="do not give the allocation the data-buffer model read from the domain "
                        "(buffer capacities, data per goal, surface points for the broadcast detours)")
    p.add_argument("--robot-type", help="the type of the robots (default: inferred)")
    p.add_argument("--capabilities", help="YAML overriding capabilities/durations per goal predicate")
    p.add_argument("--strategy", choices=("best", "sequenced", "whole"), default="best",
                   help="per-robot planning: 'sequenced' plans the goals in the allocation's "
                        "order in batches, chaining the end state (falls back to 'whole' when a "
                        "batch fails); 'whole' plans all the robot's goals in one call (the "
                        "planner picks the order); 'best' (default) does both and keeps the "
                        "plan with the smaller makespan")
    p.add_argument("--batch", type=int, default=1, help="goals per batch of the sequenced strategy")
    p.add_argument("--no-prune", action="store_true",
                   help="keep every location in the per-robot problems (default: drop those "
                        "that cannot matter to the robot, when movement is free between any two)")
    p.add_argument("--fallback-planner",
                   help="planner of the central fallback (default: --planner); plan_bench gives it "
                        "the centralised baseline's planner")
    p.add_argument("--profile", action="store_true",
                   help="print the time breakdown per robot on stderr (PDDL writing, sequencing, "
                        "queueing, waiting for a planner worker, planner calls by kind, validation); "
                        "it is in the summary's 'profile' either way")
    return p


def check_writable(out: str) -> str:
    """Create ``out`` and check a file can be written in it (before any planning)."""
    out = os.path.abspath(out)
    try:
        os.makedirs(out, exist_ok=True)
        probe = os.path.join(out, ".dhrta_write_probe")
        with open(probe, "w") as fh:
            fh.write("ok")
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"output directory {out} is not writable: {exc.strerror or exc}") from exc
    return out


def _lit(lit) -> str:
    return "(" + " ".join(lit) + ")"


def _load_yaml(path: str):
    import yaml
    try:
        with open(path, encoding="utf-8") as fh:
            return yaml.safe_load(fh) or {}
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else path
        raise InputError(f"{where}: bad YAML: {getattr(exc, 'problem', exc)}") from exc


class Run:
    """One dhrta_plan invocation (inputs passed in; no globals)."""

    def __init__(self, args, stdout: TextIO, stderr: TextIO, env=None):
        self.args = args
        self.stdout = stdout
        self.stderr = stderr
        self.env = os.environ if env is None else env
        self.t0 = time.monotonic()
        self.startup_s = _process_age()
        self.validation_s = 0.0
        self.summary: Dict = {}

    def log(self, msg: str) -> None:
        print("dhrta_plan: " + msg, file=self.stderr, flush=True)

    # ------------------------------------------------------------------
    def load(self):
        from dhrta.alloc.capabilities import CapabilityError, infer_capabilities
        from dhrta.pddl import PddlError, read_domain, read_problem
        from dhrta.pddl.model import is_valid_name
        a = self.args
        self.out = check_writable(a.out)
        self.domain_path = os.path.abspath(a.domain)
        self.problem_path = os.path.abspath(a.problem)
        try:
            self.domain = read_domain(a.domain)
            self.problem = read_problem(a.problem, self.domain)
        except PddlError as exc:
            raise InputError(str(exc)) from exc
        bad = [o for o in list(self.problem.objects) + [self.problem.name]
               if not is_valid_name(o)]
        if bad:
            raise InputError(f"{a.problem}: name(s) {', '.join(map(repr, bad[:5]))} are not valid PDDL "
                             "identifiers (a letter, then letters, digits, '-' or '_')")
        if a.timeout <= 0:
            raise InputError("--timeout must be > 0")
        if a.gamma is not None and not 0.0 <= a.gamma <= 1.0:
            raise InputError("--gamma must be in [0, 1]")
        from dhrta.planning import make_planner
        try:
            self.planner = make_planner(a.planner)
            self.fallback_planner = make_planner(a.fallback_planner) if a.fallback_planner else self.planner
        except ValueError as exc:
            raise InputError(str(exc)) from exc
        overrides = _load_yaml(a.capabilities) if a.capabilities else None
        self.caps, self.caps_error = None, ""
        try:
            self.caps = infer_capabilities(self.domain, self.problem,
                                           robot_type=a.robot_type.lower() if a.robot_type else None,
                                           overrides=overrides)
        except CapabilityError as exc:
            if overrides or a.robot_type:
                raise InputError(str(exc)) from exc
            # no robots to allocate to: the problem is planned centrally
            self.caps_error = str(exc)

    def validate(self, plan_file: str, actions):
        """Both validators on a plan of the whole problem.  On a problem of many
        function values kairos checks the same problem without the values no step
        of the plan can read (:func:`dhrta.planning.split.plan_problem`; the same
        verdict: kairos copies every value at every happening, 11 s of CPU for 800
        steps on 100k distances); VAL always reads the problem as it is."""
        from dhrta.planning import validate_plan
        kproblem = None
        if len(self.problem.init) > PLAN_PROBLEM_ENTRIES:
            from dhrta.pddl import write_problem
            from dhrta.planning.split import plan_problem
            small = plan_problem(self.domain, self.problem, actions)
            if small is not self.problem:
                kproblem = os.path.join(self.out, "validation_problem.pddl")
                atomic_write(kproblem, write_problem(small), sync=False)
        return validate_plan(self.domain_path, self.problem_path, plan_file, kairos_problem=kproblem)

    def write_summary(self) -> None:
        atomic_write(os.path.join(self.out, "summary.json"), json.dumps(self.summary, indent=2) + "\n")

    # ------------------------------------------------------------------
    def centralised(self) -> int:
        from dhrta.planning import validate_plan
        caps = self.caps
        t_plan = time.monotonic()
        work = os.path.join(self.out, "centralised")
        os.makedirs(work, exist_ok=True)
        res = self.planner.solve(self.domain_path, self.problem_path, work, self.args.timeout)
        planning = time.monotonic() - t_plan
        valid, vmsg, verdicts = False, "", None
        if res.solved:
            from dhrta.planning import format_plan
            atomic_write(os.path.join(self.out, "plan.txt"), format_plan(res.actions))
            v = self.validate(os.path.join(self.out, "plan.txt"), res.actions)
            valid, vmsg, verdicts = v.valid, v.message, v.to_json()
        else:
            self.log(f"centralised planning {res.status}: {res.message}")
        n_goals = _goal_count(self.problem) if caps is None else len(caps.goals) + len(caps.other_goals)
        robots = {}
        for r in (caps.robots if caps else []):
            acts = [x for x in res.actions if r in x.args]
            robots[r] = {"goals": [], "actions": len(acts),
                         "makespan": round(max((x.end for x in acts), default=0.0), 6),
                         "plan_time": round(res.time_s, 6),
                         "status": res.status if acts or not res.solved else "idle", "valid": valid}
        self.summary = {
            "mode": "centralised", "planner": self.args.planner, "solved": res.solved, "valid": valid,
            "makespan": round(res.makespan, 6) if res.solved else None,
            "goals": n_goals, "goals_planned": n_goals if res.solved and valid else 0,
            "unallocated": [],
            "robots": robots, "status": res.status, "message": res.message or vmsg,
            "validation": verdicts, "validation_message": vmsg,
            "time_s": {"allocation": 0.0, "planning": round(planning, 6),
                       "total": round(time.monotonic() - self.t0, 6)},
        }
        self.write_summary()
        return EXIT_OK if res.solved and valid else EXIT_PARTIAL

    # ------------------------------------------------------------------
    def positions(self):
        from dhrta.alloc.positions import (PositionError, distance_function, distance_matrix,
                                           positions_from_distances, read_waypoints_csv)
        caps, prob, dom = self.caps, self.problem, self.domain
        loc_type = caps.location_type
        names = prob.objects_of_type(dom, loc_type) if loc_type else []
        dfun = distance_function(dom, loc_type, caps.mover_action)
        needed = {g.waypoint for g in caps.goals if g.waypoint}
        needed |= {w for w in caps.robot_start(prob).values() if w}
        matrix = distance_matrix(prob, names, dfun) if dfun and names else None
        if matrix is not None and not any(v for row in matrix for v in row if v):
            matrix = None
        if self.args.waypoints:
            try:
                pos = read_waypoints_csv(self.args.waypoints)
            except PositionError as exc:
                raise InputError(str(exc)) from exc
            missing = sorted(needed - set(pos))
            if missing:
                raise InputError(f"{self.args.waypoints}: no position for waypoint(s) "
                                 f"{', '.join(missing)} of the problem")
            source = "csv"
        elif names and dfun:
            try:
                pos = positions_from_distances(prob, names, dfun)
            except PositionError as exc:
                raise InputError(str(exc)) from exc
            source = "mds"
        elif self.model.travel is not None:
            # travel read off the movement actions: points for Robot Distribution only
            pos = self.model.travel.embedding()
            names, matrix, source = list(self.model.travel.locations), None, "domain"
        else:
            raise NotDecomposable("no waypoint positions (give --waypoints W.csv; the problem has no "
                                  "distance function to recover them from)")
        return pos, names, matrix, source, dfun

    def dhrta(self) -> int:
        """Allocate and plan per robot; where that is impossible, plan centrally."""
        from dhrta.alloc.allocator import AllocationError
        try:
            if self.caps is None:
                raise NotDecomposable(self.caps_error)
            self.warm_workers()
            return self.dhrta_decomposed()
        except NotDecomposable as exc:
            return self.plan_centrally(str(exc))
        except AllocationError as exc:
            # the goals are still there to be planned: whatever went wrong in the
            # allocation, the problem is planned as the centralised mode would
            return self.plan_centrally(f"allocation failed, planned centrally: {exc}", not_decomposable=False)

    def warm_workers(self) -> None:
        """Start the planner workers now: they import kairos while the goals are allocated."""
        from dhrta.planning import workers
        if _uses_workers(self.planner) and workers.available():
            workers.shared_pool().warm(min(len(self.caps.robots), os.cpu_count() or 1))

    def plan_centrally(self, reason: str, not_decomposable: bool = True) -> int:
        """The whole problem centrally with the whole budget, reported as not decomposable
        (or, without ``not_decomposable``, as planned centrally for ``reason``)."""
        self.log(f"{'not decomposable' if not_decomposable else 'warning'}: {reason}")
        self.planner = self.fallback_planner
        code = self.centralised()
        n = (self.summary.get("goals") or 0) if not_decomposable else 0
        self.summary.update(mode="dhrta", strategy=self.args.strategy,
                            not_decomposable={"goals": n, "reasons": [reason] if not_decomposable else []},
                            fallback={"used": True, "reason": reason, "status": self.summary.get("status"),
                                      "valid": self.summary.get("valid"), "makespan": self.summary.get("makespan")})
        self.write_summary()
        return code

    def dhrta_decomposed(self) -> int:
        from dhrta.alloc.allocator import build_mission, find_allocator, run_allocator
        from dhrta.alloc.capabilities import robot_speeds
        from dhrta.alloc.model import infer_model
        from dhrta.alloc.positions import distance_function
        from dhrta.alloc.teams import team_members
        from dhrta.planning.split import location_pruning, owners
        from dhrta.planning import plan_makespan
        caps, prob, dom, args = self.caps, self.problem, self.domain, self.args
        t_alloc = time.monotonic()
        dfun = distance_function(dom, caps.location_type, caps.mover_action)
        dists = {}
        if dfun:
            dists = {(k[1], k[2]): v for k, v in prob.fluents().items()
                     if k[0] == dfun and len(k) == 3}
        self.model = model = infer_model(dom, prob, caps, dists or None, energy=not args.no_energy,
                                         data=not args.no_data)
        pos, names, matrix, pos_source, dfun = self.positions()
        domain_travel = pos_source == "domain"
        speeds = ({r: 1.0 for r in caps.robots} if domain_travel
                  else robot_speeds(dom, prob, caps, dists))
        starts = caps.robot_start(prob)
        energy, data = model.energy, model.data
        if model.unmodelled:
            self.log("warning: resource(s) %s limit the robots but are not modelled by the "
                     "allocation" % ", ".join(model.unmodelled))
        if model.cooperation:
            self.log("not decomposable: %d goals (%s)" % (
                len(model.cooperation), "; ".join(c.to_dict()["literal"] + " " + c.reason
                                                  for c in model.cooperation[:5])))
        fl = prob.fluents() if data is not None else {}
        data_initial = {r: fl.get((data.function, r), 0.0) for r in caps.robots} if data is not None else None
        mission, groups, skipped = build_mission(caps, pos, starts, speeds,
                                                 names if (matrix is not None or domain_travel) else None,
                                                 matrix,
                                                 gamma=args.gamma, improve=not args.no_improve,
                                                 energy=energy, data=data,
                                                 improve_budget_s=args.improve_budget,
                                                 data_initial=data_initial, seed=args.seed,
                                                 travel_durations=(model.travel.time if domain_travel
                                                                   else None),
                                                 chains=model.chains)
        binary = find_allocator(self.env)
        if binary is None:
            raise ToolError("dhrta_allocate is not built: run `make build` (or set DHRTA_ALLOCATE, "
                            "or source a devel space)")
        alloc = run_allocator(mission, binary, workdir=self.out)  # AllocationError: planned centrally
        allocation_s = time.monotonic() - t_alloc
        unallocated = [dict(u, literal=_lit(caps.goal(u["goal"]).literal)) for u in skipped]
        for u in alloc.unallocated:
            for m in groups.get(u["goal"], [u["goal"]]):
                unallocated.append({"goal": m, "literal": _lit(caps.goal(m).literal),
                                    "reason": u.get("reason", "")})
        for lit, reason in caps.other_goals:
            unallocated.append({"goal": None, "literal": str(lit), "reason": reason})
        # per-robot goal lists, groups expanded in dependency order
        robot_goals: Dict[str, List[str]] = {}
        for r in caps.robots:
            ra = alloc.robots.get(r)
            lst = []
            for gname in (ra.goals if ra else []):
                lst.extend(groups.get(gname, [gname]))
            robot_goals[r] = lst
        # the allocation's estimate of each robot's makespan, for its own goals
        self.estimates = {r: ra.makespan for r, ra in alloc.robots.items() if ra.goals and ra.makespan > 0}
        alloc_yaml = {
            "mode": "dhrta", "domain": self.domain_path, "problem": self.problem_path,
            "robot_type": caps.robot_type, "positions": pos_source,
            "gamma": (alloc.raw.get("settings") or {}).get("gamma", args.gamma),
            "energy_model": (None if energy is None else
                             {"function": energy.function, "refill_action": energy.refill_action,
                              "recharge_points": [p["waypoint"] for p in energy.recharge_points]}),
            "data_model": (None if data is None else
                           {"function": data.function, "empty_action": data.empty_action,
                            "points": data.points}),
            "estimated_makespan": round(alloc.estimated_makespan, 3),
            "estimated_makespan_before_improvement": round(alloc.estimated_makespan_before_improvement, 3),
            "robots": {r: dict({"capabilities": caps.robot_capabilities.get(r, []),
                                "start": starts.get(r), "speed": round(speeds.get(r, 1.0), 6),
                                "goals": [_lit(caps.goal(g).literal) for g in robot_goals[r]]},
                               **({"team": team_members(caps.helpers, r)} if caps.helpers else {}))
                       for r in caps.robots},
            "unallocated": [{"goal": u["literal"], "reason": u["reason"]} for u in unallocated],
        }
        atomic_write(os.path.join(self.out, "allocation.yaml"), yaml_text.dump(alloc_yaml), sync=False)
        # the weight the allocator used (its answer names it; the default lives in its config);
        # none when there was nothing to allocate (then nothing is reallocated either)
        self.gamma = (alloc.raw.get("settings") or {}).get("gamma", args.gamma)
        # per-robot problems
        self.pruning = None if args.no_prune else location_pruning(dom, caps)
        self.robot_goals = robot_goals
        self.profile = {r: _new_profile() for r in caps.robots}
        self.checks: Dict = {}
        self.owners = None
        t_plan = time.monotonic()
        self.owners = owners(prob, caps.robots, caps.helpers)
        jobs = {r: ([caps.goal(g).literal for g in robot_goals[r]], r) for r in caps.robots if robot_goals[r]}
        # the budget counts from here, as the centralised planner's starts with its call
        self.deadline = time.monotonic() + args.timeout
        t_budget = self.deadline - args.timeout
        fallback = None
        reallocated: List[Dict] = []
        if unallocated:
            # goals no robot can be given alone: the robots' plans could not be the
            # answer, so the whole problem is planned centrally first, with the whole
            # budget; the robots plan only if that fails (a partial answer)
            fallback = self.central_fallback("not decomposable: %d goals" % len(unallocated))
        if fallback is not None and fallback["valid"]:
            results, merged, v, bad = {}, [], fallback["_check"], set()
        else:
            results = self.plan_robots(jobs, max(time.monotonic(), t_budget + PHASE_ROBOTS * args.timeout)
                                       if fallback is None else self.deadline)
            merged, v = self.merge_and_validate(results)
            bad = self.bad_robots(results, v)
            if not v.valid and not bad:
                merged, v = self.repair_interactions(
                    results, merged, v, max(t_budget + PHASE_REALLOC * args.timeout, time.monotonic() + REPAIR_MIN_S))
            if bad and time.monotonic() < t_budget + PHASE_REALLOC * args.timeout:
                reallocated = self.reallocate(bad, results, pos, speeds, starts,
                                              t_budget + PHASE_REALLOC * args.timeout)
                if reallocated:
                    merged, v = self.merge_and_validate(results)
                    bad = self.bad_robots(results, v)
                    if not v.valid and not bad:
                        merged, v = self.repair_interactions(
                            results, merged, v, max(t_budget + PHASE_REALLOC * args.timeout,
                                                    time.monotonic() + REPAIR_MIN_S))
        planning = time.monotonic() - t_plan
        if fallback is None and not (v.valid and not bad and not unallocated):
            fallback = self.central_fallback("unsolved robots: " + ", ".join(sorted(bad)) if bad else
                                             "unallocated goals" if unallocated else "merged plan invalid")
        robots = {}
        all_ok = True
        for r in caps.robots:
            entry = {"goals": [_lit(caps.goal(g).literal) for g in robot_goals[r]],
                     "makespan": 0.0, "plan_time": 0.0, "status": "idle", "valid": True}
            if r in self.estimates:
                entry["estimate"] = round(self.estimates[r], 6)
            res = results.get(r)
            if res is not None:
                entry.update(status=res.status, plan_time=round(res.time_s, 6), planner=res.planner)
                if res.solved:
                    ok = self.checks[r].valid if r in self.checks else v.valid
                    entry.update(makespan=round(res.makespan, 6), valid=ok,
                                 validation=(self.checks[r] if r in self.checks else v).to_json())
                    if res.message:
                        entry["message"] = res.message
                    if not ok:
                        entry["message"] = self.checks[r].message
                        all_ok = False
                else:
                    entry.update(valid=False, message=res.message)
                    self.log(f"{r}: planning {res.status}: {res.message}")
                    all_ok = False
            robots[r] = entry
        # planned: the goals of a robot whose plan was found and passed its checks;
        # solved only when that is every goal of the problem (nothing unallocated)
        n_goals = len(caps.goals) + len(caps.other_goals)
        planned = sum(len(e["goals"]) for e in robots.values() if e["status"] == "solved" and e["valid"])
        solved = planned == n_goals and not unallocated
        makespan = round(plan_makespan(merged), 6) if merged else None
        valid = v.valid
        if fallback is not None:
            fallback.pop("_check", None)
        if fallback is not None and fallback["valid"]:
            solved, valid, all_ok, makespan, planned = True, True, True, fallback["makespan"], n_goals
        for r in caps.robots:
            self.profile[r] = _round_profile(self.profile[r])
        self.summary = {
            "mode": "dhrta", "planner": args.planner, "strategy": args.strategy,
            "solved": solved, "valid": valid,
            "makespan": makespan,
            "goals": n_goals, "goals_planned": planned, "unallocated": unallocated,
            "not_decomposable": _not_decomposable(unallocated, model.cooperation),
            "reallocated": reallocated, "fallback": fallback,
            "robots": robots, "validation": v.to_json(), "validation_message": v.message,
            "estimated_makespan": round(alloc.estimated_makespan, 6),
            "positions": pos_source,
            "unmodelled_resources": list(model.unmodelled),
            "allocation_model": model.summary(),
            "profile": self.profile,
            "time_s": {"startup": round(self.startup_s, 6), "allocation": round(allocation_s, 6),
                       "planning": round(planning, 6),
                       "validation": round(self.validation_s, 6),
                       "fallback": round(fallback["time_s"], 6) if fallback else 0.0,
                       "total": round(time.monotonic() - self.t0, 6)},
        }
        self.write_summary()
        if args.profile:
            self.print_profile()
        if valid and (fallback is not None or (solved and all_ok and not unallocated)):
            return EXIT_OK
        return EXIT_PARTIAL

    # ------------------------------------------------------------------
    def robot_job(self, r: str, goals: List[Tuple[str, ...]], tag: str):
        """Write robot ``r``'s problem with ``goals`` (in this order) to OUT/tag/."""
        from dhrta.planning import PlanJob
        from dhrta.pddl import write_problem
        from dhrta.pddl.model import check_name
        from dhrta.planning.split import pruned_robot_problem
        t = time.monotonic()
        check_name(r, "robot")
        rdir = os.path.join(self.out, tag)
        os.makedirs(rdir, exist_ok=True)
        rp = pruned_robot_problem(self.domain, self.problem, r, self.caps.robots, goals, self.pruning,
                                  own=self.owners)
        path = os.path.join(rdir, "problem.pddl")
        atomic_write(path, write_problem(rp), sync=False)
        self.profile[r]["pddl_write_s"] += time.monotonic() - t
        return PlanJob(r, self.domain_path, path, rdir), rp

    def plan_robots(self, jobs: Dict, phase_end: float) -> Dict:
        """Write and plan every robot's problem (robot -> (goals, directory under OUT))
        in threads as many as the planner workers, so one robot's problem is written
        while another plans; nothing runs past ``phase_end``."""
        from concurrent.futures import ThreadPoolExecutor
        from dhrta.planning.planners import PlanResult
        args = self.args
        submitted = time.monotonic()
        workers = max(1, min(os.cpu_count() or 1, len(jobs)))
        # the robots with the most goals first; each gets a share of what is left of
        # the phase in proportion to its goals, so that one slow robot cannot starve
        # those queued behind it
        order = sorted(jobs, key=lambda r: -len(jobs[r][0]))
        waiting = [len(order), sum(max(1, len(jobs[r][0])) for r in order)]  # robots, their goals
        lock = threading.Lock()

        def run(r):
            prof = self.profile[r]
            t0 = time.monotonic()
            prof["queued_s"] += t0 - submitted
            job, rp = self.robot_job(r, *jobs[r])
            t1 = time.monotonic()
            with lock:
                # what is left of the phase, times the threads, split by goal counts
                mine = max(1, len(jobs[r][0]))
                share = (phase_end - t1) * min(workers, waiting[0]) * mine / max(1, waiting[1])
                waiting[0] -= 1
                waiting[1] -= mine
            budget = min(args.timeout, share)
            if budget <= 0.05:
                res = PlanResult("timeout", planner=getattr(self.planner, "name", "?"),
                                 message="no time left in the per-robot phase")
            else:
                try:
                    res = plan_robot(job, rp, self.domain, self.planner, budget, args.strategy,
                                     max(1, args.batch), self.log, self.pruning, prof,
                                     None if self.fallback_planner is self.planner else self.fallback_planner)
                except Exception as exc:  # one robot's failure must not lose the others
                    res = PlanResult("error", time_s=time.monotonic() - t0,
                                     planner=getattr(self.planner, "name", "?"),
                                     message=f"{type(exc).__name__}: {exc}")
            res.problem_file = job.problem
            return res

        if not jobs:
            return {}
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futs = {r: pool.submit(run, r) for r in order}
            return {r: futs[r].result() for r in jobs}

    def merge_and_validate(self, results: Dict):
        """Write the per-robot plans and the merged one; validate the merged plan once."""
        from dhrta.planning import format_plan, merge_plans, validate_plan
        plans = {}
        for r, res in results.items():
            if res.solved:
                plan_file = os.path.join(self.out, r, "plan.txt")
                if res.plan_file != plan_file:
                    atomic_write(plan_file, format_plan(res.actions), sync=False)
                    res.plan_file = plan_file
                plans[r] = res.actions
        merged = merge_plans(plans)
        merged_file = os.path.join(self.out, "plan.txt")
        atomic_write(merged_file, format_plan(merged))
        t = time.monotonic()
        v = self.validate(merged_file, merged)
        self.validation_s += time.monotonic() - t
        self.checks = {}
        return merged, v

    def repair_interactions(self, results: Dict, merged, v, until: float):
        """Robots whose own plans are valid but clash in the merged plan over a shared
        resource (one lander channel, one dock): the robot of the first failing step
        waits, from that step on, until the other robots' steps under way then have
        ended; repeated while the merged plan fails that way and time is left.  Each
        try is checked by ``kairos validate``, the result by every validator."""
        from dhrta.planning import format_plan, merge_plans, validate_plan
        from dhrta.planning.plan import TimedAction
        from dhrta.planning import workers
        from dhrta.planning.validate import validate_with_kairos

        def quick(text, path):
            # kairos' validator in a warm worker (milliseconds), else as a process
            if workers.available():
                ans = workers.shared_pool().validate(self.domain_path, self.problem_path, text)
                if ans is not None:
                    return ans
            k = validate_with_kairos(self.domain_path, self.problem_path, path)
            return {"valid": k.valid, "message": k.message}

        robots = set(self.caps.robots)
        acts = {r: list(res.actions) for r, res in results.items() if res.solved}
        message = v.message
        merged_file = os.path.join(self.out, "plan.txt")
        tries, shifted = 0, 0
        limit = 4 * sum(len(a) for a in acts.values())
        while tries < limit and time.monotonic() < until:
            tries += 1
            step = _failing_step(message)
            if step is None:
                break
            name, args, t = step
            owner = next((a for a in args if a in robots), None)
            if owner not in acts:
                break
            failing = [a for a in acts[owner] if a.name == name and tuple(a.args) == args
                       and (abs(a.start - t) < 2e-3 or abs(a.start + a.duration - t) < 2e-3)]
            if not failing:
                break
            a0 = failing[0]
            busy = [b.start + b.duration for r, lst in acts.items() if r != owner for b in lst
                    if b.start < a0.start + a0.duration - 1e-9 and b.start + b.duration > a0.start - 2e-3]
            if not busy:
                break  # not a clash with a step under way (or just ending): nothing to wait for
            # up to the first end among them; if another one holds the resource the
            # next check says so and the robot waits again
            delay = max(0.0, min(busy) - a0.start) + SEQ_GAP_S
            acts[owner] = [TimedAction(a.start + delay, a.name, a.args, a.duration)
                           if a.start >= a0.start - 1e-9 else a for a in acts[owner]]
            shifted += 1
            text = format_plan(merge_plans(acts))
            atomic_write(merged_file, text, sync=False)
            t0 = time.monotonic()
            k = quick(text, merged_file)
            self.validation_s += time.monotonic() - t0
            if k["valid"]:
                break
            message = k["message"]
        if not shifted:
            return merged, v
        t0 = time.monotonic()
        v2 = self.validate(merged_file, merge_plans(acts))
        self.validation_s += time.monotonic() - t0
        if not v2.valid:
            atomic_write(merged_file, format_plan(merged), sync=False)  # keep what was there
            return merged, v
        from dhrta.planning import plan_makespan
        for r, lst in acts.items():
            res = results[r]
            res.actions, res.makespan = lst, plan_makespan(lst)
            atomic_write(os.path.join(self.out, r, "plan.txt"), format_plan(lst), sync=False)
            res.message = (res.message + "; " if res.message else "") + "waits for shared resources"
        self.log(f"merged plan repaired: {shifted} wait(s) for shared resources")
        return merge_plans(acts), v2

    def bad_robots(self, results: Dict, merged_check) -> set:
        """Robots without a plan, and, when the merged plan is invalid, those whose own
        plan fails validation against their own problem (checked in parallel)."""
        from concurrent.futures import ThreadPoolExecutor
        from dhrta.planning import validate_plan
        bad = {r for r, res in results.items() if not res.solved}
        if merged_check.valid:
            return bad
        solved = [r for r, res in results.items() if res.solved]
        t = time.monotonic()
        with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            futs = {r: pool.submit(validate_plan, self.domain_path,
                                   getattr(results[r], "problem_file", os.path.join(self.out, r, "problem.pddl")),
                                   results[r].plan_file) for r in solved}
            self.checks = {r: f.result() for r, f in futs.items()}
        spent = time.monotonic() - t
        self.validation_s += spent
        for r in solved:
            self.profile[r]["validation_s"] += spent / max(1, len(solved))
        return bad | {r for r, c in self.checks.items() if not c.valid}

    def reallocate(self, bad: set, results: Dict, pos, speeds, starts, phase_end: float) -> List[Dict]:
        """Give the goals of the ``bad`` robots to the others by the Goal Allocation cost
        (gamma * makespan + (1 - gamma) * distance, greedily in the failed robot's order)
        and replan the robots that got goals; a robot whose replan fails keeps its
        earlier plan (never a worse answer), and its new goals stay unsolved."""
        caps, gamma = self.caps, self.gamma
        ok = [r for r in caps.robots if r not in bad]
        span = {r: (results[r].makespan if r in results else 0.0) for r in ok}
        last = {}
        for r in ok:
            goals = self.robot_goals[r]
            wps = [caps.goal(g).waypoint for g in goals if caps.goal(g).waypoint]
            last[r] = wps[-1] if wps else starts.get(r)

        def dist(a, b):
            if a is None or b is None or a not in pos or b not in pos:
                return 0.0
            return sum((x - y) ** 2 for x, y in zip(pos[a], pos[b])) ** 0.5

        moved: Dict[str, List[str]] = {}
        out = []
        for b in sorted(bad):
            for g in self.robot_goals[b]:
                info = caps.goal(g)
                best = None
                for r in ok:
                    if r not in info.robots:
                        continue
                    d = dist(last[r], info.waypoint)
                    ms = span[r] + d / max(1e-9, speeds.get(r, 1.0)) + info.durations.get(r, 0.0)
                    cost = gamma * ms + (1.0 - gamma) * d
                    if best is None or cost < best[0]:
                        best = (cost, r, ms)
                if best is None:
                    out.append({"goal": _lit(info.literal), "from": b, "to": None})
                    continue
                _, r, ms = best
                span[r], last[r] = ms, info.waypoint or last[r]
                moved.setdefault(r, []).append(g)
                out.append({"goal": _lit(info.literal), "from": b, "to": r})
        if not moved:
            return out
        self.log("reallocating %d goal(s) of %s" % (sum(map(len, moved.values())), ", ".join(sorted(bad))))
        jobs = {r: ([caps.goal(g).literal for g in self.robot_goals[r] + gs], os.path.join(r, "realloc"))
                for r, gs in moved.items()}
        new = self.plan_robots(jobs, phase_end)
        for r, res in new.items():
            if res.solved:
                self.robot_goals[r] = self.robot_goals[r] + moved[r]
                results[r] = res
                for e in out:
                    if e["to"] == r:
                        e["replanned"] = True
            else:
                for e in out:
                    if e["to"] == r:
                        e["replanned"] = False
        for b in bad:
            gone = {g for r, gs in moved.items() if new.get(r) is not None and new[r].solved for g in gs}
            self.robot_goals[b] = [g for g in self.robot_goals[b] if g not in gone]
            if not self.robot_goals[b]:
                results.pop(b, None)
        return out

    def central_fallback(self, reason: str) -> Optional[Dict]:
        """Plan the whole problem centrally with the whole budget, the one ``--mode
        centralised`` gets (however much of it the robots used): so a problem the
        centralised mode solves is not lost because dhrta tried its robots first."""
        from dhrta.planning import format_plan, validate_plan
        left = max(self.deadline - time.monotonic(), self.args.timeout)
        t = time.monotonic()
        self.log(f"{reason}: planning the whole problem centrally ({left:.1f} s)")
        work = os.path.join(self.out, "centralised")
        res = self.fallback_planner.solve(self.domain_path, self.problem_path, work, left)
        out = {"used": True, "reason": reason, "status": res.status, "planner": res.planner,
               "valid": False, "makespan": None, "message": res.message}
        if res.solved:
            plan_file = os.path.join(work, "plan.txt")
            tv = time.monotonic()
            v = self.validate(plan_file, res.actions)
            self.validation_s += time.monotonic() - tv
            out.update(valid=v.valid, validation=v.to_json(), validation_message=v.message, _check=v)
            if v.valid:
                out["makespan"] = round(res.makespan, 6)
                atomic_write(os.path.join(self.out, "plan.txt"), format_plan(res.actions))
        out["time_s"] = time.monotonic() - t
        return out

    def print_profile(self) -> None:
        """The per-robot time breakdown, on stderr."""
        t = self.summary["time_s"]
        print("dhrta_plan profile (s): " + ", ".join(f"{k} {v:.3f}" for k, v in t.items()), file=self.stderr)
        print("%-10s %7s %7s %7s %7s %7s  %s" % ("robot", "pddl", "seq", "queued", "wait", "valid",
                                                "planner calls (kind: n, s)"), file=self.stderr)
        for r, p in self.summary["profile"].items():
            calls = "; ".join(f"{k}: {n}, {p['planner_s'].get(k, 0.0):.3f}" for k, n in p["calls"].items())
            print("%-10s %7.3f %7.3f %7.3f %7.3f %7.3f  %s" % (r, p["pddl_write_s"], p["sequencing_s"],
                                                          p["queued_s"], p["wait_s"], p["validation_s"], calls),
                  file=self.stderr)


#: :init entries above which kairos validates against the problem without the
#: function values the plan cannot read (see Run.validate)
PLAN_PROBLEM_ENTRIES = 20000
#: shares of the budget: the per-robot phase ends at PHASE_ROBOTS, reallocation at
#: PHASE_REALLOC; the central fallback then gets a whole budget of its own
PHASE_ROBOTS, PHASE_REALLOC = 0.3, 0.4
#: the merge repair (waits for a shared resource) runs at least this long, even
#: when the robots' plans came late: it takes milliseconds a try, the central
#: fallback it may spare takes a whole budget
REPAIR_MIN_S = 5.0


_KAIROS_STEP = re.compile(r"step \d+ \(([^()]+)\) at ([-+0-9.eE]+):")
# two steps that may not happen at once: the second one waits
_KAIROS_PAIR = re.compile(r"and the (?:start|end) of step \d+ \(([^()]+)\) at ([-+0-9.eE]+)")
_VAL_STEP = re.compile(r"\(([^()]+)\) - (?:start|end) has an unsatisfied precondition at time ([-+0-9.eE]+)")


def _failing_step(message: str):
    """``(action, args, time)`` of the first failing step a validator names, or None."""
    for rx in (_KAIROS_PAIR, _KAIROS_STEP, _VAL_STEP):
        m = rx.search(message or "")
        if m:
            words = m.group(1).lower().split()
            try:
                return words[0], tuple(words[1:]), float(m.group(2))
            except ValueError:
                return None
    return None


def _new_profile() -> Dict:
    return {"pddl_write_s": 0.0, "sequencing_s": 0.0, "queued_s": 0.0, "wait_s": 0.0, "validation_s": 0.0,
            "calls": {}, "planner_s": {}}


def _round_profile(p: Dict) -> Dict:
    return {k: (round(v, 6) if isinstance(v, float) else
                {kk: round(vv, 6) for kk, vv in v.items()} if k == "planner_s" else v) for k, v in p.items()}


def _account(prof: Dict, res) -> None:
    from dhrta.planning.planners import call_profile
    for c in call_profile(res):
        kind = c["kind"] + ("" if c.get("in_process") else " (process)")
        prof["calls"][kind] = prof["calls"].get(kind, 0) + 1
        spent = c.get("time_s", c.get("process_s", 0.0)) - c.get("wait_s", 0.0)
        prof["planner_s"][kind] = prof["planner_s"].get(kind, 0.0) + spent
        prof["wait_s"] += c.get("wait_s", 0.0)


class _Profiled:
    """A planner whose calls are accounted in one robot's profile."""

    def __init__(self, planner, prof: Optional[Dict]):
        self.planner, self.prof = planner, prof
        self.name = getattr(planner, "name", "?")

    def solve(self, domain, problem, out_dir, timeout_s):
        res = self.planner.solve(domain, problem, out_dir, timeout_s)
        if self.prof is not None:
            _account(self.prof, res)
        return res


def _not_decomposable(unallocated: List[Dict], cooperation=()) -> Dict:
    """The goals no single robot can be given: those that need agents to cooperate
    (``details``: which goals, which agent types) and the other unallocated ones."""
    details = [c.to_dict() for c in cooperation]
    n = max(len(unallocated), len(details))
    return {"goals": n, "reasons": sorted({u.get("reason", "") for u in unallocated}), "details": details}


def plan_robot(job, rproblem: Problem, domain: Domain, planner, timeout_s: float, strategy: str = "best",
               batch: int = 1, log=None, pruning=None, profile: Optional[Dict] = None, other=None):
    """One robot's plan by ``strategy`` (whole, sequenced or best)."""
    planner = _Profiled(planner, profile)
    other = _Profiled(other, profile) if other is not None else None
    if strategy == "whole":
        return planner.solve(job.domain, job.problem, job.out_dir, timeout_s)
    if strategy == "sequenced":
        return plan_sequenced(job, rproblem, domain, planner, timeout_s, batch, log, pruning, profile=profile)
    return _best_of_both(job, rproblem, domain, planner, timeout_s, batch, log, pruning, profile, other)


SEQ_GAP_S = 0.01  # seconds between the end of one batch's plan and the next one's start
#: of a robot's budget, the most ``best`` gives its sequenced plan: one call of all
#: its goals is slower than the batches wherever that matters (under load the
#: batches need the time); the rest is for one call when a batch failed
SEQ_SHARE = 0.85


def _chunks(goals, batch: int, problem: Problem, location_type: Optional[str]):
    """Consecutive batches of ``batch`` goals; consecutive goals at one same location
    (an argument of the location type) always share a batch: no order is lost and
    the planner is called fewer times."""
    def place(g):
        if location_type is None:
            return None
        return next((a for a in g[1:] if problem.objects.get(a) == location_type), None)

    out: List[List] = []
    for g in goals:
        if out and (len(out[-1]) < batch or (place(g) is not None and place(g) == place(out[-1][-1]))):
            out[-1].append(g)
        else:
            out.append([g])
    return out


def plan_sequenced(job, rproblem: Problem, domain: Domain, planner, timeout_s: float,
                   batch: int = 1, log=None, pruning=None, profile: Optional[Dict] = None,
                   whole_fallback: bool = True):
    """Plan a robot's goals in the order listed in ``rproblem`` (the allocation's
    visiting order), ``batch`` goals at a time (goals at one location together): each batch is planned from the end
    state of the previous ones (simulated, timed initial literals shifted), and
    the plans are concatenated.  Every batch keeps the goals of the earlier ones that
    something can undo, so a state goal that a later batch undoes (a satellite
    turned away from its final ``pointing``) is restored before the end; goals no
    action deletes (an image taken) are not repeated.  When a batch fails it is retried together with
    the previous batch; when that fails too, all the goals are planned at once
    from the initial state (with ``whole_fallback``; else the failure is returned:
    the caller plans them at once itself).  Returns a PlanResult (plan in ``job.out_dir/plan.txt``)."""
    from dhrta.pddl import write_problem
    from dhrta.pddl.model import conjuncts
    from dhrta.planning import format_plan, plan_makespan
    from dhrta.planning.planners import PlanResult
    from dhrta.planning.plan import TimedAction
    from dhrta.planning.split import (dropped_locations, simulate, undoable_goals, with_init_state,
                                      without_locations)

    t0 = time.monotonic()
    deadline = t0 + timeout_s
    goals = [tuple(g) for g in conjuncts(rproblem.goal)]
    chunks = _chunks(goals, batch, rproblem, pruning.location_type if pruning else None)
    undo = set(undoable_goals(domain, rproblem, goals))
    if pruning is not None and pruning.known is None:
        dropped_locations(domain, rproblem, job.name, pruning)  # reads the distances once
    seq_dir = os.path.join(job.out_dir, "sequenced")
    os.makedirs(seq_dir, exist_ok=True)
    history = []  # per done chunk: (actions so far, offset) before it
    actions: List = []
    offset = 0.0
    calls = 0
    i = 0
    merged_retry = False
    name = getattr(planner, "name", "?")

    # the end state of every prefix of the plan that was kept: (actions, offset) -> (facts, fluents),
    # each from the one before (the batches before it have ended by its offset)
    states: Dict[Tuple[int, float], Tuple[set, dict]] = {(0, 0.0): (set(rproblem.facts()), rproblem.fluents())}

    def state_at(acts, off):
        key = (len(acts), off)
        if key not in states:
            prev = max(k for k in states if k[0] <= len(acts) and k[1] <= off)
            states[key] = simulate(domain, rproblem, acts[prev[0]:], until=off, state=states[prev], since=prev[1])
        return states[key]

    def step(goal_list, acts, off, tag):
        nonlocal calls
        calls += 1
        t = time.monotonic()
        facts, fluents = state_at(acts, off)
        facts = sorted(facts)
        # which locations the batch needs is read off its facts and goals; the
        # function values of the others (most of the distances) are never written
        drop = dropped_locations(domain, with_init_state(rproblem, facts, {}, off, goal_list), job.name, pruning)
        if drop:
            fluents = {k: v for k, v in fluents.items() if drop.isdisjoint(k[1:])}
        p = with_init_state(rproblem, facts, fluents, off, goal_list)
        if drop:
            p = without_locations(p, drop)
        t1 = time.monotonic()
        sdir = os.path.join(seq_dir, tag)
        os.makedirs(sdir, exist_ok=True)
        path = os.path.join(sdir, "problem.pddl")
        atomic_write(path, write_problem(p, check=False), sync=False)  # names checked in the robot's problem
        if profile is not None:
            profile["sequencing_s"] += t1 - t
            profile["pddl_write_s"] += time.monotonic() - t1
        left = deadline - time.monotonic()
        if left <= 0.05:
            return None
        return planner.solve(job.domain, path, sdir, left)

    while i < len(chunks):
        # the earlier goals that a later step could undo (a monotone goal stays achieved)
        earlier = [g for c in chunks[:i] for g in c if g in undo]
        res = step(earlier + chunks[i], actions, offset, "b%02d" % i)
        if res is not None and res.solved:
            history.append((list(actions), offset))
            shifted = [TimedAction(a.start + offset, a.name, a.args, a.duration) for a in res.actions]
            actions = actions + shifted
            offset = (plan_makespan(actions) + SEQ_GAP_S) if actions else offset
            i += 1
            merged_retry = False
            continue
        if history and not merged_retry:
            # retry the previous batch and this one together from the earlier state
            actions, offset = history.pop()
            for k in [k for k in states if k[0] > len(actions)]:
                del states[k]  # of the batch given up
            i -= 1
            chunks[i] = chunks[i] + chunks[i + 1]
            del chunks[i + 1]
            merged_retry = True
            if log:
                log(f"{job.name}: batch failed ({res.status if res else 'no time'}); "
                    "retrying it with the previous batch")
            continue
        if log:
            log(f"{job.name}: sequenced planning failed at batch {i} "
                f"({res.message if res else 'no time left'}); planning all goals at once")
        if not whole_fallback:
            return PlanResult(res.status if res is not None else "timeout", time_s=time.monotonic() - t0,
                              planner=name, message="sequenced failed at batch %d: %s" % (
                                  i, res.message if res is not None else "no time left"))
        left = deadline - time.monotonic()
        if left <= 0.05:
            return PlanResult("timeout", time_s=time.monotonic() - t0, planner=name,
                              message="no time left for the fallback")
        out = planner.solve(job.domain, job.problem, job.out_dir, left)
        out.time_s = time.monotonic() - t0
        out.message = (out.message + "; " if out.message else "") + "sequenced failed, planned whole"
        return out
    plan_file = os.path.join(job.out_dir, "plan.txt")
    atomic_write(plan_file, format_plan(actions), sync=False)
    return PlanResult("solved", actions=actions, plan_file=plan_file, makespan=plan_makespan(actions),
                      time_s=time.monotonic() - t0, planner=name,
                      message=f"sequenced: {calls} planner calls")


def _quick_check(domain: str, problem: str, plan_file: str) -> bool:
    """kairos' validator in a warm worker (milliseconds) to choose between candidate
    plans; every validator judges the merged plan later.  Without workers, every
    validator here too."""
    from dhrta.planning import validate_plan, workers
    if workers.available():
        with open(plan_file, encoding="utf-8") as fh:
            ans = workers.shared_pool().validate(domain, problem, fh.read())
        if ans is not None:
            return bool(ans["valid"])
    return validate_plan(domain, problem, plan_file).valid


def _best_of_both(job, rproblem, domain, planner, timeout_s, batch, log, pruning, profile=None, other=None):
    """The sequenced plan in the allocation's order first, with most of the budget
    (unless the robot has one batch only: then one call is that plan); then all the
    robot's goals in one call, for no longer than the sequenced plan took (the
    planner's own order can still be shorter; where it needs longer than the
    batches together, as on robots of dozens of goals, it does not pay), or with
    what is left when a batch failed; then the ``other`` planner (the central
    fallback's, when it differs) on the same problem for a short while.  Of the
    plans the shortest one that passes validation against the robot's problem is
    kept: never an invalid plan when another candidate is valid."""
    from dhrta.planning import format_plan
    from dhrta.pddl.model import conjuncts
    t0 = time.monotonic()
    plan_file = os.path.join(job.out_dir, "plan.txt")
    goals = [tuple(g) for g in conjuncts(rproblem.goal)]
    one_batch = len(_chunks(goals, batch, rproblem, pruning.location_type if pruning else None)) <= 1
    seq = whole = alt = None
    if not one_batch:
        sjob = type(job)(job.name, job.domain, job.problem, os.path.join(job.out_dir, "seq"))
        os.makedirs(sjob.out_dir, exist_ok=True)
        # a batch that cannot be planned must leave the one-call plan some time
        seq = plan_sequenced(sjob, rproblem, domain, planner, SEQ_SHARE * timeout_s, batch, log, pruning,
                             profile=profile, whole_fallback=False)
        if seq.solved:
            atomic_write(plan_file, format_plan(seq.actions), sync=False)  # nothing planned is lost
    left = timeout_s - (time.monotonic() - t0)
    if one_batch or not seq.solved:
        cap = left
    else:
        cap = min(left, max(0.1, seq.time_s))
    if cap > 0.05:
        wdir = os.path.join(job.out_dir, "whole")
        os.makedirs(wdir, exist_ok=True)
        whole = planner.solve(job.domain, job.problem, wdir, cap)
    left = timeout_s - (time.monotonic() - t0)
    ref = whole if whole is not None and whole.solved else seq
    if left > 0.1 and other is not None and ref is not None and ref.solved:
        # the other planner's search on the robot's whole problem, briefly
        adir = os.path.join(job.out_dir, "whole-" + getattr(other, "name", "other"))
        alt = other.solve(job.domain, job.problem, adir, min(left * 0.5, 0.1 + 2.0 * ref.time_s))
    cands = sorted([r for r in (seq, whole, alt) if r is not None and r.solved], key=lambda r: r.makespan)
    if len(cands) > 1:
        # the shortest plan that passes validation (one check when the shortest does)
        t = time.monotonic()
        keep = None
        for c in cands:
            if _quick_check(job.domain, job.problem, c.plan_file):
                keep = c
                break
            if log:
                log(f"{job.name}: a plan of makespan {c.makespan:.1f} failed validation")
        cands = [keep] if keep is not None else cands
        if profile is not None:
            profile["validation_s"] += time.monotonic() - t
    elapsed = time.monotonic() - t0
    if not cands:
        res = whole if whole is not None else seq
        if res is None:
            from dhrta.planning.planners import PlanResult
            res = PlanResult("timeout", planner=getattr(planner, "name", "?"), message="no time left")
        res.time_s = elapsed
        return res
    best = cands[0]
    atomic_write(plan_file, format_plan(best.actions), sync=False)
    best.plan_file = plan_file
    best.time_s = elapsed

    def tag(r):
        return "sequenced" if r is seq else ("whole " + r.planner) if r is alt else "whole"

    rest = [f"{tag(r)} {r.makespan:.1f}" for r in (seq, whole, alt) if r is not None and r.solved and r is not best]
    best.message = f"best: {tag(best)} {best.makespan:.1f}" + (f" (vs {', '.join(rest)})" if rest else "")
    return best


def summary_lines(summary: dict, out: str) -> List[str]:
    """The short human summary of a run (stdout, before the JSON line of --json)."""
    def num(x, fmt="%.1f"):
        return fmt % x if isinstance(x, (int, float)) and not isinstance(x, bool) else "-"

    goals = summary.get("goals")
    unalloc = summary.get("unallocated") or []
    lines = ["dhrta_plan: %s, planner %s: %s, %s; makespan %s; %s goals%s; %s s" % (
        summary.get("mode", "?"), summary.get("planner", "?"),
        "solved" if summary.get("solved") else "not solved", "valid" if summary.get("valid") else "not valid",
        num(summary.get("makespan")), goals if goals is not None else "?",
        (", %d unallocated" % len(unalloc)) if unalloc else "",
        num((summary.get("time_s") or {}).get("total"), "%.2f"))]
    for name, r in sorted((summary.get("robots") or {}).items()):
        g = r.get("goals")
        lines.append("  %-10s %3s goals  makespan %8s  %s%s" % (
            name, len(g) if isinstance(g, list) else (g if g is not None else "?"), num(r.get("makespan")),
            r.get("status") or "-", "" if r.get("valid", True) else " (invalid)"))
    fb = summary.get("fallback") or {}
    if fb.get("used"):
        lines.append("  central fallback: %s (%s)" % (fb.get("status") or "-", fb.get("reason") or "-"))
    lines.append("plan: %s" % os.path.join(out, "plan.txt"))
    return lines


def main(argv: Optional[Sequence[str]] = None, stdout: Optional[TextIO] = None,
         stderr: Optional[TextIO] = None, env=None) -> int:
    """Entry point; returns the exit status (see ``--help``)."""
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    args = parse(build_parser(), argv)
    if threading.current_thread() is threading.main_thread():
        import signal
        # SIGTERM (a benchmark's deadline) exits through atexit: the planner workers go too
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(EXIT_INTERRUPTED))
    run = Run(args, stdout, stderr, env)
    try:
        run.load()
        code = run.centralised() if args.mode.startswith("centrali") else run.dhrta()
    except InputError as exc:
        print(f"dhrta_plan: error: {exc}", file=stderr)
        code = EXIT_BAD_INPUT
    except ToolError as exc:
        print(f"dhrta_plan: error: {exc}", file=stderr)
        code = EXIT_FAILURE
    if run.summary and code in (EXIT_OK, EXIT_PARTIAL):
        stdout.write("\n".join(summary_lines(run.summary, os.path.abspath(args.out))) + "\n")
        stdout.flush()
    if args.json:
        if not run.summary:
            run.summary = {"mode": args.mode, "planner": args.planner, "solved": False,
                           "valid": False, "error": True}
        run.summary["exit_status"] = code
        print(json.dumps(run.summary, separators=(",", ":")), file=stdout, flush=True)
    return code


if __name__ == "__main__":
    from dhrta.util.cli import run_main
    run_main(main, fast_exit=True)
