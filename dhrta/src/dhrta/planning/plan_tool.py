"""dhrta_plan: plan a multi-robot PDDL 2.1 problem the DHRTA way (allocate the
goals, then every robot plans its own goals, in parallel) or centralised.

Usage (also ``python -m dhrta.planning.plan_tool``)::

  dhrta_plan --domain D --problem P --out DIR [--waypoints W.csv]
             [--mode dhrta|centralised] [--planner NAME|TEMPLATE] [--timeout S]
             [--gamma G] [--robot-type T] [--capabilities YAML]
             [--strategy sequenced|whole] [--batch N] [--json]

No ROS inside; the script ``dhrta/scripts/dhrta_plan`` calls :func:`main`.

dhrta mode: capabilities, durations, robot type, battery and data-buffer models
are read from the domain (:mod:`dhrta.alloc.capabilities`); waypoint positions come
from ``--waypoints`` or from the distance function by MDS (:mod:`dhrta.alloc.positions`);
``dhrta_allocate`` distributes the goals (:mod:`dhrta.alloc.allocator`); every robot
gets its own problem (:mod:`dhrta.planning.split`), planned in a pool sized to the cores;
every per-robot plan is validated against its problem and the merged plan
against the input problem by VAL and ``kairos validate`` (both must accept;
``"validation": {"val": ..., "kairos": ...}`` in the JSON).

Per-robot planning keeps the allocation's visiting order: Kairos' ``goals``
search does not keep the order goals are listed in (it goes nearest-next, see
:mod:`dhrta.planning.planners`), so ``--strategy sequenced`` plans the goals one
batch at a time in the allocation's order, each batch from the simulated end
state of the previous ones (time windows shifted), with only the locations that
matter to that batch; ``best`` (default) also plans all the robot's goals in
one call and keeps the shorter plan.  Measured with kairos-fast, 60 s, on this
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
import sys
import time
from typing import Dict, List, Optional, Sequence, TextIO, Tuple

from dhrta.alloc.allocator import AllocationError, build_mission, find_allocator, run_allocator
from dhrta.alloc.capabilities import CapabilityError, infer_capabilities, robot_speeds
from dhrta.alloc.model import infer_model
from dhrta.pddl import PddlError, read_domain, read_problem, write_problem
from dhrta.pddl.model import Domain, Problem, check_name, is_valid_name
from dhrta.pddl.writer import atomic_write
from dhrta.alloc.positions import (PositionError, distance_function, distance_matrix,
                        positions_from_distances, read_waypoints_csv)
from dhrta.planning.split import location_pruning, prune_locations, robot_problem
from dhrta.util.cli import add_version

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT, EXIT_PARTIAL = 0, 1, 2, 3

EPILOG = """\
outputs (DIR):
  allocation.yaml         the goals of every robot, in visiting order, and the unallocated ones
  <robot>/problem.pddl    that robot's problem (dhrta mode)
  <robot>/plan.txt        that robot's plan, written as soon as it is found
  plan.txt                the merged plan, IPC format "t: (action args) [d]"
  summary.json            mode, planner, solved, valid, makespan, goals, unallocated,
                          robots {goals, makespan, plan_time, status, valid}, time_s
  With --json the summary is also printed as the last line of stdout.

exit status:
  0  every robot with goals has a plan, each valid, and the merged plan is valid
     for the input problem
  1  a tool failed (dhrta_allocate not built, crashed or rejected its input)
  2  bad input: PDDL syntax error (FILE:LINE:COL), undefined predicate/object/type
     in :init or :goal, arity mismatch, bad waypoints CSV or capabilities YAML,
     unwritable output directory (checked before any planning)
  3  partial: some goals unallocated, or a robot unsolved (timeout, unsolvable,
     planner crash: its stderr tail is in the summary) or its plan invalid, or the
     merged plan invalid, or (centralised) no valid plan; everything that was
     planned is still written
"""


class InputError(Exception):
    """Bad input: exit status 2."""


class ToolError(Exception):
    """A tool failed: exit status 1."""


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="dhrta_plan", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan a multi-robot PDDL 2.1 problem: DHRTA allocation, per-robot "
                    "problems planned in parallel, merged and validated plan "
                    "(Carreno et al., ICAPS 2020, DHRTA+TP); or the centralised baseline.",
        epilog=EPILOG)
    add_version(p)
    p.add_argument("--domain", required=True, help="PDDL domain file")
    p.add_argument("--problem", required=True, help="PDDL problem file (all robots, all goals)")
    p.add_argument("--out", required=True, help="output directory (created)")
    p.add_argument("--waypoints", help="CSV name,x,y,z of the waypoints (default: recovered "
                                       "from the problem's distance function by MDS)")
    p.add_argument("--mode", choices=("dhrta", "centralised", "centralized"), default="dhrta")
    p.add_argument("--planner", default="portfolio",
                   help="portfolio (default), portfolio-full, kairos, kairos-fast, lpg, lpg-quality, "
                        "or a command template with {domain} {problem} [{plan}]")
    p.add_argument("--timeout", type=float, default=60.0,
                   help="planning budget in seconds, per robot (dhrta) or for the whole problem")
    p.add_argument("--gamma", type=float, default=None,
                   help="DHRTA weight of makespan vs distance (default: the allocation core's)")
    p.add_argument("--seed", type=int, default=None, help="allocation (k-means) seed (default: the core's)")
    p.add_argument("--no-improve", action="store_true", help="skip the allocation improvement phase")
    p.add_argument("--improve-budget", type=float, default=1.0,
                   help="wall-clock safety net of the allocation improvement, s (default 1; the "
                        "phase normally stops earlier at a local optimum or its move cap, so the "
                        "result does not depend on machine load)")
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
    p.add_argument("--json", action="store_true", help="print the summary as the last stdout line")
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


def _yaml_dump(data) -> str:
    import yaml
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False)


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
        self.summary: Dict = {}

    def log(self, msg: str) -> None:
        print("dhrta_plan: " + msg, file=self.stderr, flush=True)

    # ------------------------------------------------------------------
    def load(self):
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
        except ValueError as exc:
            raise InputError(str(exc)) from exc
        overrides = _load_yaml(a.capabilities) if a.capabilities else None
        try:
            self.caps = infer_capabilities(self.domain, self.problem,
                                           robot_type=a.robot_type.lower() if a.robot_type else None,
                                           overrides=overrides)
        except CapabilityError as exc:
            raise InputError(str(exc)) from exc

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
            v = validate_plan(self.domain_path, self.problem_path, os.path.join(self.out, "plan.txt"))
            valid, vmsg, verdicts = v.valid, v.message, v.to_json()
        else:
            self.log(f"centralised planning {res.status}: {res.message}")
        robots = {}
        for r in caps.robots:
            acts = [x for x in res.actions if r in x.args]
            robots[r] = {"goals": [], "actions": len(acts),
                         "makespan": round(max((x.end for x in acts), default=0.0), 6),
                         "plan_time": round(res.time_s, 6),
                         "status": res.status if acts or not res.solved else "idle", "valid": valid}
        self.summary = {
            "mode": "centralised", "planner": self.args.planner, "solved": res.solved, "valid": valid,
            "makespan": round(res.makespan, 6) if res.solved else None,
            "goals": len(caps.goals) + len(caps.other_goals), "unallocated": [],
            "robots": robots, "status": res.status, "message": res.message or vmsg,
            "validation": verdicts, "validation_message": vmsg,
            "time_s": {"allocation": 0.0, "planning": round(planning, 6),
                       "total": round(time.monotonic() - self.t0, 6)},
        }
        self.write_summary()
        return EXIT_OK if res.solved and valid else EXIT_PARTIAL

    # ------------------------------------------------------------------
    def positions(self):
        caps, prob, dom = self.caps, self.problem, self.domain
        loc_type = caps.location_type
        names = prob.objects_of_type(dom, loc_type) if loc_type else []
        dfun = distance_function(dom, loc_type)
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
            raise InputError("no waypoint positions: give --waypoints W.csv (the problem has no "
                             "distance function to recover them from)")
        return pos, names, matrix, source, dfun

    def dhrta(self) -> int:
        from dhrta.planning import PlanJob, format_plan, merge_plans, plan_makespan, plan_many, validate_plan
        caps, prob, dom, args = self.caps, self.problem, self.domain, self.args
        t_alloc = time.monotonic()
        dfun = distance_function(dom, caps.location_type)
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
                                                                   else None))
        binary = find_allocator(self.env)
        if binary is None:
            raise ToolError("dhrta_allocate is not built: run `make build` (or set DHRTA_ALLOCATE, "
                            "or source a devel space)")
        try:
            alloc = run_allocator(mission, binary, workdir=self.out)
        except AllocationError as exc:
            raise ToolError(str(exc)) from exc
        allocation_s = time.monotonic() - t_alloc
        # the estimate is a target for the per-robot plans only when the goal
        # durations were not inflated by the data-offload share
        inflated = False
        for mg in mission["goals"]:
            members = [caps.goal(m) for m in groups[mg["name"]]]
            common = set(members[-1].robots)
            base = sum(min(g.durations[r] for r in common) for g in members)
            inflated = inflated or mg["duration"] > base + 1e-6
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
            "robots": {r: {"capabilities": caps.robot_capabilities.get(r, []),
                           "start": starts.get(r), "speed": round(speeds.get(r, 1.0), 6),
                           "goals": [_lit(caps.goal(g).literal) for g in robot_goals[r]]}
                       for r in caps.robots},
            "unallocated": [{"goal": u["literal"], "reason": u["reason"]} for u in unallocated],
        }
        atomic_write(os.path.join(self.out, "allocation.yaml"), _yaml_dump(alloc_yaml))
        # per-robot problems
        jobs, problems = [], {}
        pruning = None if args.no_prune else location_pruning(dom, caps)
        for r in caps.robots:
            if not robot_goals[r]:
                continue
            check_name(r, "robot")
            rdir = os.path.join(self.out, r)
            os.makedirs(rdir, exist_ok=True)
            rp = robot_problem(dom, prob, r, caps.robots, [caps.goal(g).literal for g in robot_goals[r]])
            rp = prune_locations(dom, rp, r, pruning)
            path = os.path.join(rdir, "problem.pddl")
            atomic_write(path, write_problem(rp))
            problems[r] = (rp, path)
            jobs.append(PlanJob(r, self.domain_path, path, rdir))
        t_plan = time.monotonic()
        if args.strategy in ("sequenced", "best") and jobs:
            results = plan_sequenced_many(jobs, {r: problems[r][0] for r in problems}, dom,
                                          self.planner, args.timeout, batch=max(1, args.batch),
                                          log=self.log, pruning=pruning,
                                          also_whole=args.strategy == "best",
                                          targets=None if inflated else
                                          {r: ra.makespan for r, ra in alloc.robots.items()
                                           if ra.makespan > 0})
        else:
            results = plan_many(jobs, self.planner, args.timeout)
        planning = time.monotonic() - t_plan
        robots, plans = {}, {}
        all_ok = True
        for r, res in results.items():
            if res.solved:
                plan_file = os.path.join(self.out, r, "plan.txt")
                if not os.path.isfile(plan_file) or res.plan_file != plan_file:
                    atomic_write(plan_file, format_plan(res.actions))
                plans[r] = res.actions
        merged = merge_plans(plans)
        merged_file = os.path.join(self.out, "plan.txt")
        atomic_write(merged_file, format_plan(merged))
        # the per-robot plans and the merged one are validated at once (pool sized to the cores)
        t_val = time.monotonic()
        from concurrent.futures import ThreadPoolExecutor
        with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            checks = {r: pool.submit(validate_plan, self.domain_path, problems[r][1],
                                     os.path.join(self.out, r, "plan.txt")) for r in plans}
            merged_check = pool.submit(validate_plan, self.domain_path, self.problem_path, merged_file)
            checks = {r: f.result() for r, f in checks.items()}
            v = merged_check.result()
        validation = time.monotonic() - t_val
        for r in caps.robots:
            entry = {"goals": [_lit(caps.goal(g).literal) for g in robot_goals[r]],
                     "makespan": 0.0, "plan_time": 0.0, "status": "idle", "valid": True}
            res = results.get(r)
            if res is not None:
                entry.update(status=res.status, plan_time=round(res.time_s, 6),
                             planner=res.planner)
                if res.solved:
                    entry.update(makespan=round(res.makespan, 6), valid=checks[r].valid,
                                 validation=checks[r].to_json())
                    if res.message:
                        entry["message"] = res.message
                    if not checks[r].valid:
                        entry["message"] = checks[r].message
                        all_ok = False
                else:
                    entry.update(valid=False, message=res.message)
                    self.log(f"{r}: planning {res.status}: {res.message}")
                    all_ok = False
            robots[r] = entry
        solved = all(robots[r]["status"] in ("solved", "idle") for r in robots)
        self.summary = {
            "mode": "dhrta", "planner": args.planner, "strategy": args.strategy,
            "solved": solved, "valid": v.valid,
            "makespan": round(plan_makespan(merged), 6) if plans else None,
            "goals": len(caps.goals) + len(caps.other_goals), "unallocated": unallocated,
            "robots": robots, "validation": v.to_json(), "validation_message": v.message,
            "estimated_makespan": round(alloc.estimated_makespan, 6),
            "positions": pos_source,
            "unmodelled_resources": list(model.unmodelled),
            "not_decomposable": [c.to_dict() for c in model.cooperation],
            "allocation_model": model.summary(),
            "time_s": {"allocation": round(allocation_s, 6), "planning": round(planning, 6),
                       "validation": round(validation, 6),
                       "total": round(time.monotonic() - self.t0, 6)},
        }
        self.write_summary()
        if solved and all_ok and v.valid and not unallocated:
            return EXIT_OK
        return EXIT_PARTIAL


SEQ_GAP_S = 0.01  # seconds between the end of one batch's plan and the next one's start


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
                   batch: int = 1, log=None, pruning=None):
    """Plan a robot's goals in the order listed in ``rproblem`` (the allocation's
    visiting order), ``batch`` goals at a time (goals at one location together): each batch is planned from the end
    state of the previous ones (simulated, timed initial literals shifted), and
    the plans are concatenated.  When a batch fails it is retried together with
    the previous batch; when that fails too, all the goals are planned at once
    from the initial state.  Returns a PlanResult (plan in ``job.out_dir/plan.txt``)."""
    from dhrta.pddl.model import conjuncts
    from dhrta.planning import format_plan, plan_makespan
    from dhrta.planning.planners import PlanResult
    from dhrta.planning.plan import TimedAction
    from dhrta.planning.split import prune_locations, simulate, with_init_state

    t0 = time.monotonic()
    deadline = t0 + timeout_s
    goals = [tuple(g) for g in conjuncts(rproblem.goal)]
    chunks = _chunks(goals, batch, rproblem, pruning.location_type if pruning else None)
    seq_dir = os.path.join(job.out_dir, "sequenced")
    os.makedirs(seq_dir, exist_ok=True)
    history = []  # per done chunk: (actions so far, offset) before it
    actions: List = []
    offset = 0.0
    calls = 0
    i = 0
    merged_retry = False
    name = getattr(planner, "name", "?")

    def step(goal_list, acts, off, tag):
        nonlocal calls
        calls += 1
        facts, fluents = simulate(domain, rproblem, acts, until=off) if acts else (
            set(rproblem.facts()), rproblem.fluents())
        p = with_init_state(rproblem, sorted(facts), fluents, off, goal_list)
        p = prune_locations(domain, p, job.name, pruning)
        sdir = os.path.join(seq_dir, tag)
        os.makedirs(sdir, exist_ok=True)
        path = os.path.join(sdir, "problem.pddl")
        atomic_write(path, write_problem(p))
        left = deadline - time.monotonic()
        if left <= 0.05:
            return None
        return planner.solve(job.domain, path, sdir, left)

    while i < len(chunks):
        res = step(chunks[i], actions, offset, "b%02d" % i)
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
        left = deadline - time.monotonic()
        if left <= 0.05:
            return PlanResult("timeout", time_s=time.monotonic() - t0, planner=name,
                              message="no time left for the fallback")
        out = planner.solve(job.domain, job.problem, job.out_dir, left)
        out.time_s = time.monotonic() - t0
        out.message = (out.message + "; " if out.message else "") + "sequenced failed, planned whole"
        return out
    plan_file = os.path.join(job.out_dir, "plan.txt")
    atomic_write(plan_file, format_plan(actions))
    return PlanResult("solved", actions=actions, plan_file=plan_file, makespan=plan_makespan(actions),
                      time_s=time.monotonic() - t0, planner=name,
                      message=f"sequenced: {calls} planner calls")


def _best_of_both(job, rproblem, domain, planner, timeout_s, batch, log, pruning, target=None):
    from dhrta.planning import format_plan
    t0 = time.monotonic()
    wdir = os.path.join(job.out_dir, "whole")
    os.makedirs(wdir, exist_ok=True)
    whole = planner.solve(job.domain, job.problem, wdir, timeout_s * 0.5)
    plan_file = os.path.join(job.out_dir, "plan.txt")
    if whole.solved:
        atomic_write(plan_file, format_plan(whole.actions))  # nothing planned is lost
    left = timeout_s - (time.monotonic() - t0)
    seq = None
    good_enough = whole.solved and target is not None and whole.makespan <= target * 1.001 + 1e-6
    if left > 0.1 and not good_enough:
        sjob = type(job)(job.name, job.domain, job.problem, os.path.join(job.out_dir, "seq"))
        os.makedirs(sjob.out_dir, exist_ok=True)
        seq = plan_sequenced(sjob, rproblem, domain, planner, left, batch, log, pruning)
    cands = [r for r in (whole, seq) if r is not None and r.solved]
    elapsed = time.monotonic() - t0
    if not cands:
        res = seq if seq is not None else whole
        res.time_s = elapsed
        return res
    best = min(cands, key=lambda r: r.makespan)
    atomic_write(plan_file, format_plan(best.actions))
    best.plan_file = plan_file
    best.time_s = elapsed
    tag = "sequenced" if best is seq else "whole"
    other = [f"{'sequenced' if r is seq else 'whole'} {r.makespan:.1f}" for r in cands if r is not best]
    best.message = f"best: {tag} {best.makespan:.1f}" + (f" (vs {other[0]})" if other else "")
    return best


def plan_sequenced_many(jobs, problems: Dict[str, Problem], domain: Domain, planner,
                        timeout_s: float, batch: int = 1, log=None, workers: Optional[int] = None,
                        pruning=None, also_whole: bool = False,
                        targets: Optional[Dict[str, float]] = None):
    """:func:`plan_sequenced` for every job, in a pool sized to the cores.  With
    ``also_whole`` each robot is first planned in one call (half the budget at
    most, the plan written at once), then sequenced with the rest of the budget,
    and the plan with the smaller makespan is kept; the sequenced run is skipped
    when the one-call plan is already as short as ``targets[robot]`` (the
    allocation's estimate of that robot's makespan)."""
    from concurrent.futures import ThreadPoolExecutor
    from dhrta.planning.planners import PlanResult

    def run(job):
        t0 = time.monotonic()
        try:
            if not also_whole:
                return plan_sequenced(job, problems[job.name], domain, planner, timeout_s, batch, log, pruning)
            return _best_of_both(job, problems[job.name], domain, planner, timeout_s, batch, log, pruning,
                                 (targets or {}).get(job.name))
        except Exception as exc:  # one robot's failure must not lose the others
            return PlanResult("error", time_s=time.monotonic() - t0, planner=getattr(planner, "name", "?"),
                              message=f"{type(exc).__name__}: {exc}")

    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs) or 1))
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futs = {j.name: pool.submit(run, j) for j in jobs}
        return {n: f.result() for n, f in futs.items()}


def main(argv: Optional[Sequence[str]] = None, stdout: Optional[TextIO] = None,
         stderr: Optional[TextIO] = None, env=None) -> int:
    """Entry point; returns the exit status (see ``--help``)."""
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    args = build_parser().parse_args(None if argv is None else list(argv))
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
    if args.json:
        if not run.summary:
            run.summary = {"mode": args.mode, "planner": args.planner, "solved": False,
                           "valid": False, "error": True}
        run.summary["exit_status"] = code
        print(json.dumps(run.summary, separators=(",", ":")), file=stdout, flush=True)
    return code


if __name__ == "__main__":
    sys.exit(main())
