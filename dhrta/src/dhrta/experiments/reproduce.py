"""reproduce: regenerate Experiments 1 and 2 of Carreno et al. (ICAPS 2020).

``rosrun dhrta reproduce --out DIR [--quick] [--timeout S] [--planners LIST]
[--planner-cmd TEMPLATE ...] [--seed S]``

* **Experiment 1** (the paper's Figure 5): ``experiment1`` (4 AUVs R1-R4 at the
  centre, 17 goals in 5 regions, 4 capability types, ~5 km^2; written afresh by
  :func:`dhrta.mission.problem_gen.make_experiment1`) planned by every centralised
  planner asked for and by DHRTA+TP. Per approach: distance travelled (sum of
  the ``distance`` of the plan's navigation steps), makespan, goals per robot,
  AUVs used, planning time, valid. A PNG with one panel per approach: goals
  coloured by the robot that achieves them in that plan, routes, starts.
* **Experiment 2** (Figure 6): the 12-problem 5-AUV suite of
  :func:`dhrta.mission.problem_gen.generate_suite` (``--seed``). Per approach and
  problem: planning time and makespan; a PNG (time top, makespan bottom;
  unsolved marked, never plotted as a number) and the count each approach
  solves within the time limit.

Every run goes through the ``dhrta_plan`` tool as a child process with a hard
deadline (:func:`dhrta.experiments.plan_bench.run_plan_tool`) and is judged by
:func:`dhrta.experiments.plan_bench.evaluate_run`: a number is reported only when the
merged plan exists, parses, the tool validated it AND an independent check by
VAL and by ``kairos validate`` accepts it (both verdicts are kept in the run's
``validation``); anything else is *unsolved* with its reason.

Results are written incrementally and atomically (``DIR/results.json`` after
every run; CSVs, PNGs and ``DIR/report.md`` after every run too), so an
interrupted run keeps what it had; ``--resume`` skips the runs already in
``DIR/results.json``.

No rospy here: ``scripts/reproduce`` only calls :func:`main`.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import io
import json
import math
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
from typing import Callable, Dict, List, Optional, Sequence

from dhrta.util.fsutil import atomic_write
from dhrta.experiments.plan_bench import _default_validator, _warn_if_val_missing, evaluate_run, find_problems, run_plan_tool
from dhrta.planning.plan import PlanParseError, parse_plan
from dhrta.util import cli

DHRTA_LABEL = "DHRTA+TP"
DEFAULT_PLANNERS = "kairos,kairos-fast,lpg"
FULL_TIMEOUT_S = 60.0
QUICK_TIMEOUT_S = 8.0
#: the problems --quick runs of Experiment 2 (every other one, small to large)
QUICK_PROBLEMS = ("p01", "p03", "p05", "p07", "p09", "p11")

QUICK_TEXT = ("--quick: planning budget %g s per run (instead of %g s) and Experiment 2 on %d of the "
              "12 problems (%s); same planners" % (QUICK_TIMEOUT_S, FULL_TIMEOUT_S, len(QUICK_PROBLEMS),
                                                    " ".join(QUICK_PROBLEMS)))

EPILOG = """\
approaches:
  every name of --planners (default %s) planned centralised (the whole
  problem with that planner: kairos = Kairos default anytime search, kairos-fast =
  Kairos --search goals --no-anytime, lpg = LPG-td of up-lpg; also portfolio,
  lpg-quality), every --planner-cmd template (e.g. "optic-clp -N {domain} {problem}")
  centralised, and DHRTA+TP (dhrta_plan --mode dhrta --planner DHRTA_PLANNER).

%s.
The paper gave every planner 30 CPU-minutes and 8 GB; here the budget is the
--timeout wall-clock seconds per run (for the whole problem, both modes) and no memory limit.

outputs (DIR):
  report.md                   the tables, the pictures, machine, date, command line
  results.json                every run (written after each one)
  experiment1.png/.csv/.md    Figure 5 and the per-approach table
  experiment2.png/.csv/.md    Figure 6, per problem and approach; solved counts
  experiment1/, suite/        the problems planned; runs/ the tool outputs

The report records the git revision of the sources (or $DHRTA_REVISION when they
are a snapshot without .git) and the dhrta_allocate used ($DHRTA_ALLOCATE, else
the devel space). Run it with the venv's python (or rosrun after make build).
""" % (DEFAULT_PLANNERS, QUICK_TEXT)

#: runner(domain, problem, waypoints, mode, planner, timeout_s, out_dir) -> tool summary dict
Runner = Callable[[str, str, Optional[str], str, str, float, str], dict]


# ---------------------------------------------------------------------------
# small helpers


def _num(x) -> Optional[float]:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return None
    return float(x)


def _fmt(x, spec: str = "%.1f", none: str = "-") -> str:
    x = _num(x)
    return none if x is None else spec % x


def reported(row: Optional[dict], key: str) -> Optional[float]:
    """``row[key]`` when the run's plan was validated, else None (unsolved: never a number)."""
    if not row or row.get("valid") is not True:
        return None
    return _num(row.get(key))


def machine_info() -> dict:
    """nproc, CPU model, memory, load, OS of this machine."""
    info = {"nproc": os.cpu_count(), "cpu": platform.processor() or platform.machine(), "memory_gb": None,
            "os": platform.platform(), "python": platform.python_version(), "load_avg": None}
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    info["cpu"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    info["memory_gb"] = round(int(line.split()[1]) / 1024.0 / 1024.0, 1)
                    break
    except (OSError, ValueError, IndexError):
        pass
    try:
        info["load_avg"] = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        pass
    return info


def _allocator_path() -> Optional[str]:
    try:
        from dhrta.alloc.allocator import find_allocator
        return find_allocator()
    except Exception:  # only recorded in the report
        return None


def git_revision(path: str) -> Optional[str]:
    try:
        out = subprocess.run(["git", "-C", path, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=10)
        return out.stdout.strip() or None if out.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


# ---------------------------------------------------------------------------
# approaches


def _template_label(template: str) -> str:
    try:
        words = shlex.split(template)
    except ValueError:
        words = template.split()
    return os.path.basename(words[0]) if words else "command"


def make_approaches(planners: Sequence[str], commands: Sequence[str] = (),
                    dhrta_planner: str = "portfolio") -> List[dict]:
    """``[{label, mode, planner}]``: the centralised planners, the templates, then DHRTA+TP."""
    out, labels = [], set()

    def add(label, mode, planner):
        base, n = label, 2
        while label in labels:
            label = "%s#%d" % (base, n)
            n += 1
        labels.add(label)
        out.append({"label": label, "mode": mode, "planner": planner})

    for p in planners:
        if p.strip():
            add(p.strip(), "centralised", p.strip())
    for c in commands:
        add(_template_label(c), "centralised", c)
    add(DHRTA_LABEL, "dhrta", dhrta_planner)
    return out


def planner_available(spec: str) -> Optional[str]:
    """None when ``spec`` can run here, else why not (a template's program not on PATH)."""
    from dhrta.planning.planners import PLANNER_NAMES, lpg_binary
    from dhrta.planning.validate import kairos_binary
    if spec in PLANNER_NAMES:
        if spec.startswith("lpg") and not lpg_binary():
            return "LPG-td (up-lpg) is not installed"
        if not (spec.startswith("lpg")) and not (os.path.isfile(kairos_binary()) or shutil.which(kairos_binary())):
            return "kairos is not installed"
        return None
    try:
        words = shlex.split(spec)
    except ValueError as exc:
        return "bad template: %s" % exc
    if not words:
        return "empty template"
    if not (shutil.which(words[0]) or os.access(words[0], os.X_OK)):
        return "%s not found on PATH" % words[0]
    return None


# ---------------------------------------------------------------------------
# one run


def run_approach(approach: dict, domain: str, problem: str, waypoints: Optional[str], timeout_s: float,
                 out_dir: str, runner: Runner = run_plan_tool, validator=_default_validator) -> dict:
    """Plan one problem with one approach; the row of :func:`dhrta.experiments.plan_bench.evaluate_run` plus
    the plan's actions (``plan``) when valid. Never raises for a planner's failure."""
    t0 = time.monotonic()
    why = planner_available(approach["planner"]) if approach["mode"] == "centralised" else None
    if why:
        return {"solved": False, "valid": False, "makespan": None, "time_s": None, "wall_s": 0.0,
                "message": "not run: " + why, "plan": None}
    if os.path.isdir(out_dir):
        shutil.rmtree(out_dir, ignore_errors=True)
    try:
        summary = runner(domain, problem, waypoints, approach["mode"], approach["planner"], timeout_s, out_dir)
    except Exception as exc:  # one broken run must not lose the experiment
        summary = {"_error": "%s: %s" % (type(exc).__name__, exc)}
    if not isinstance(summary, dict):
        summary = {"_error": "runner returned %r" % (summary,)}
    summary.setdefault("_wall_s", time.monotonic() - t0)
    try:
        row = evaluate_run(domain, problem, summary, out_dir, validator)
    except Exception as exc:
        row = {"solved": False, "valid": False, "makespan": None, "time_s": None,
               "wall_s": _num(summary.get("_wall_s")), "message": "evaluation failed: %s: %s" % (
                   type(exc).__name__, exc)}
    row["plan"] = None
    if not row.get("valid"):
        row["message"] = _failure_reason(row, summary, out_dir)
    if row.get("valid"):
        try:
            with open(os.path.join(out_dir, "plan.txt"), encoding="utf-8") as fh:
                row["plan"] = [[a.start, a.name, list(a.args), a.duration]
                               for a in parse_plan(fh.read(), "plan.txt")]
        except (OSError, PlanParseError) as exc:  # validated a moment ago: should not happen
            row.update(valid=False, makespan=None, message="plan unreadable after validation: %s" % exc)
    if not row.get("valid"):
        row["makespan"] = None
    row["message"] = str(row.get("message") or "")[-600:]
    return row


def _failure_reason(row: dict, summary: dict, out_dir: str) -> str:
    """Why a run has no reportable number: the evaluation's message, plus what the tool said."""
    parts = [str(row.get("message") or "no valid plan")]
    status = summary.get("status")
    if status and status != "solved":
        parts.append("status %s" % status)
    robots = summary.get("robots") if isinstance(summary.get("robots"), dict) else {}
    bad = ["%s %s" % (r, e.get("status")) for r, e in robots.items()
           if isinstance(e, dict) and e.get("status") not in ("solved", "idle", None)]
    if bad and summary.get("mode") == "dhrta":
        parts.append("robots: " + ", ".join(bad))
    msg = summary.get("message")
    if isinstance(msg, str) and msg.strip() and summary.get("mode") != "dhrta":
        last = [l.strip() for l in msg.splitlines() if l.strip()]
        if last and (status or "") not in ("timeout",):
            parts.append(last[-1][:200])
    if summary.get("unallocated"):
        parts.append("%d goal(s) unallocated" % len(summary["unallocated"]))
    if summary.get("_exit") not in (0, 3, None) or summary.get("error"):
        err = os.path.join(out_dir + ".log", "dhrta_plan.stderr")
        try:
            with open(err, encoding="utf-8", errors="replace") as fh:
                lines = [l.strip() for l in fh.read().splitlines() if l.strip()]
            if lines:
                parts.append("tool exit %s: %s" % (summary.get("_exit"), lines[-1][:300]))
        except OSError:
            parts.append("tool exit %s" % summary.get("_exit"))
    return "; ".join(parts)


# ---------------------------------------------------------------------------
# Experiment 1 analysis


class World:
    """What the analysis needs from one problem: robots, starts, goals, positions, distances."""

    def __init__(self, domain_file: str, problem_file: str, waypoints_csv: Optional[str]):
        from dhrta.alloc.capabilities import infer_capabilities
        from dhrta.pddl import read_domain, read_problem
        from dhrta.alloc.positions import distance_function, read_waypoints_csv
        self.domain = read_domain(domain_file)
        self.problem = read_problem(problem_file, self.domain)
        caps = infer_capabilities(self.domain, self.problem)
        self.robots = list(caps.robots)
        self.starts = caps.robot_start(self.problem)
        self.mover = caps.mover_action
        self.goals = [(g.literal, g.waypoint) for g in caps.goals]
        self.positions = read_waypoints_csv(waypoints_csv) if waypoints_csv else {}
        dfun = distance_function(self.domain, caps.location_type, caps.mover_action) if caps.location_type else None
        self.dists = {(k[1], k[2]): v for k, v in self.problem.fluents().items()
                      if dfun and k[0] == dfun and len(k) == 3}
        self.docks = sorted({f[1] for f in self.problem.facts() if f[0] == "recharge_at" and len(f) == 2})
        self.locations = set(self.positions) | {k[0] for k in self.dists} | {k[1] for k in self.dists}
        self.surface = sorted({f[1] for f in self.problem.facts() if f[0] == "surface_at" and len(f) == 2})

    def distance(self, a: str, b: str) -> float:
        if (a, b) in self.dists:
            return self.dists[(a, b)]
        pa, pb = self.positions.get(a), self.positions.get(b)
        if pa is None or pb is None:
            return 0.0
        return math.dist(pa, pb)

    def achieved(self, name: str, args: Sequence[str]) -> List[tuple]:
        """The goal literals a plan step adds (grounded add effects of its action)."""
        from dhrta.pddl.model import effect_literals
        act = self.domain.action(name)
        if act is None or len(act.param_names) != len(args):
            return []
        binding = dict(zip(act.param_names, args))
        added = {tuple(binding.get(x, x) for x in lit) for pos, lit in effect_literals(act.effect) if pos}
        return [lit for lit, _ in self.goals if tuple(lit) in added]


def _is_mover(world: "World", name: str) -> bool:
    if world.mover:
        return name == world.mover
    return any(w in name for w in ("nav", "move", "goto", "go_to", "travel"))


def analyse_plan(world: World, plan: Sequence[Sequence]) -> dict:
    """Distance, routes, who achieves which goal, from a (validated) plan ``[[start, name, args, dur]]``."""
    robots = set(world.robots)
    routes = {r: [world.starts.get(r)] if world.starts.get(r) else [] for r in world.robots}
    distance = {r: 0.0 for r in world.robots}
    goal_robot: Dict[str, str] = {}
    used = set()
    for start, name, args, _dur in sorted(plan, key=lambda s: s[0]):
        who = next((a for a in args if a in robots), None)
        if who is None:
            continue
        used.add(who)
        locs = [a for a in args if a in world.locations]
        if _is_mover(world, name) and len(locs) >= 2:
            a, b = locs[0], locs[-1]
            distance[who] += world.distance(a, b)
            if not routes[who] or routes[who][-1] != a:
                routes[who].append(a)
            routes[who].append(b)
        for lit in world.achieved(name, args):
            goal_robot.setdefault(" ".join(lit), who)
    goals_per = {r: sum(1 for v in goal_robot.values() if v == r) for r in world.robots}
    return {"distance_m": round(sum(distance.values()), 1),
            "distance_per_robot": {r: round(d, 1) for r, d in distance.items()},
            "routes": routes, "goal_robot": goal_robot, "goals_per_robot": goals_per,
            "auvs_used": sum(1 for r in world.robots if goals_per[r] > 0 or distance[r] > 0)}


# ---------------------------------------------------------------------------
# tables


def _count_steps(run: dict, words: Sequence[str]) -> Optional[int]:
    plan = run.get("plan")
    if not isinstance(plan, list):
        return None
    return sum(1 for step in plan if any(w in str(step[1]) for w in words))


def exp1_rows(results: dict) -> List[dict]:
    """Flat table rows of Experiment 1 (numbers only for valid plans)."""
    e1 = results.get("experiment1") or {}
    robots = e1.get("robots") or []
    rows = []
    for ap in results.get("approaches", []):
        run = (e1.get("runs") or {}).get(ap["label"])
        if run is None:
            continue
        an = run.get("analysis") if run.get("valid") is True else None
        row = {"approach": ap["label"], "mode": ap["mode"], "planner": ap["planner"],
               "valid": run.get("valid") is True,
               "distance_m": an["distance_m"] if an else None,
               "makespan_s": reported(run, "makespan"),
               "auvs_used": an["auvs_used"] if an else None,
               "recharges": _count_steps(run, ("refuel", "recharge")) if an else None,
               "broadcasts": _count_steps(run, ("broadcast",)) if an else None,
               "planning_time_s": reported(run, "time_s"),
               "wall_s": _num(run.get("wall_s")),
               "message": "" if run.get("valid") is True else (run.get("message") or "no valid plan")}
        for r in robots:
            row["goals_" + r] = an["goals_per_robot"].get(r, 0) if an else None
        rows.append(row)
    return rows


def exp2_rows(results: dict) -> List[dict]:
    e2 = results.get("experiment2") or {}
    rows = []
    for p in e2.get("problems", []):
        for ap in results.get("approaches", []):
            run = (e2.get("runs") or {}).get(p["name"], {}).get(ap["label"])
            if run is None:
                continue
            rows.append({"problem": p["name"], "goals": p.get("goals"), "approach": ap["label"],
                         "valid": run.get("valid") is True, "makespan_s": reported(run, "makespan"),
                         "planning_time_s": reported(run, "time_s"), "wall_s": _num(run.get("wall_s")),
                         "message": "" if run.get("valid") is True else (run.get("message") or "no valid plan")})
    return rows


def solved_counts(results: dict) -> Dict[str, dict]:
    """Per approach: problems run, solved with a valid plan within the limit."""
    e2 = results.get("experiment2") or {}
    out = {}
    for ap in results.get("approaches", []):
        runs = [(e2.get("runs") or {}).get(p["name"], {}).get(ap["label"]) for p in e2.get("problems", [])]
        runs = [r for r in runs if r is not None]
        out[ap["label"]] = {"run": len(runs), "solved_valid": sum(1 for r in runs if r.get("valid") is True)}
    return out


def to_csv(rows: List[dict]) -> str:
    if not rows:
        return ""
    fields = list(rows[0].keys())
    for r in rows[1:]:
        fields += [k for k in r if k not in fields]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    return buf.getvalue()


def _md_cell(x) -> str:
    return str(x).replace("|", "\\|").replace("\n", " ")


def md_table(header: Sequence[str], rows: Sequence[Sequence]) -> str:
    out = ["| " + " | ".join(_md_cell(h) for h in header) + " |",
           "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(_md_cell(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def exp1_markdown(results: dict) -> str:
    rows = exp1_rows(results)
    robots = (results.get("experiment1") or {}).get("robots") or []
    classes = (results.get("experiment1") or {}).get("classes") or {}
    head = (["approach", "valid", "distance (m)", "makespan (s)"] +
            ["goals %s%s" % (r, " (%s)" % classes[r] if r in classes else "") for r in robots] +
            ["AUVs used", "recharges", "broadcasts", "planning time (s)", "note"])
    body = []
    for r in rows:
        body.append([r["approach"], "yes" if r["valid"] else "**no (unsolved)**", _fmt(r["distance_m"]),
                     _fmt(r["makespan_s"])] + [_fmt(r["goals_" + x], "%d") for x in robots] +
                    [_fmt(r["auvs_used"], "%d"), _fmt(r["recharges"], "%d"), _fmt(r["broadcasts"], "%d"),
                     _fmt(r["planning_time_s"], "%.2f"),
                     (r["message"][:120] + ("..." if len(r["message"]) > 120 else ""))])
    return md_table(head, body)


def exp2_markdown(results: dict) -> str:
    e2 = results.get("experiment2") or {}
    aps = [a["label"] for a in results.get("approaches", [])]
    runs = e2.get("runs") or {}
    body = []
    for p in e2.get("problems", []):
        cells = [p["name"], _fmt(p.get("goals"), "%d")]
        for a in aps:
            run = runs.get(p["name"], {}).get(a)
            if run is None:
                cells.append("(not run)")
            elif run.get("valid") is True:
                cells.append("%s s / %s" % (_fmt(run.get("time_s"), "%.2f"), _fmt(run.get("makespan"))))
            else:
                cells.append("unsolved")
        body.append(cells)
    text = "Planning time (s, end-to-end tool time) / makespan (s) of the validated plan:\n\n"
    text += md_table(["problem", "goals"] + aps, body)
    counts = solved_counts(results)
    text += "\nSolved with a valid plan within %s s:\n\n" % _fmt(e2.get("timeout_s"), "%g")
    text += md_table(["approach", "solved", "of"], [[a, counts[a]["solved_valid"], counts[a]["run"]] for a in aps])
    reasons = []
    for p in e2.get("problems", []):
        for a in aps:
            run = runs.get(p["name"], {}).get(a)
            if run is not None and run.get("valid") is not True:
                reasons.append("- %s / %s: %s" % (p["name"], a, _md_cell((run.get("message") or "no valid plan")[:200])))
    if reasons:
        text += "\nWhy unsolved:\n\n" + "\n".join(reasons) + "\n"
    return text


def _geomean(values: Sequence[float]) -> Optional[float]:
    vals = [v for v in values if v is not None and v > 0]
    if not vals:
        return None
    return math.exp(sum(math.log(v) for v in vals) / len(vals))


def comparison(results: dict) -> List[dict]:
    """DHRTA+TP against every centralised approach on the suite problems both solved validly:
    geometric means of the makespan and planning-time ratios (DHRTA+TP / centralised)."""
    e2 = results.get("experiment2") or {}
    runs = e2.get("runs") or {}
    out = []
    for ap in results.get("approaches", []):
        if ap["mode"] != "centralised":
            continue
        ms, ts = [], []
        for p in e2.get("problems", []):
            d = runs.get(p["name"], {}).get(DHRTA_LABEL)
            c = runs.get(p["name"], {}).get(ap["label"])
            dm, cm, dt, ct = (reported(d, "makespan"), reported(c, "makespan"), reported(d, "time_s"),
                              reported(c, "time_s"))
            if None in (dm, cm, dt, ct) or cm <= 0 or ct <= 0:
                continue
            ms.append(dm / cm)
            ts.append(dt / ct)
        out.append({"centralised": ap["label"], "both_solved": len(ms), "geomean_makespan_ratio": _geomean(ms),
                    "geomean_time_ratio": _geomean(ts)})
    return out


def comparison_markdown(results: dict) -> str:
    rows = comparison(results)
    if not rows:
        return ""
    text = ("DHRTA+TP / centralised, geometric means over the suite problems both solved with a valid plan "
            "(< 1: DHRTA+TP shorter or faster):\n\n")
    text += md_table(["centralised approach", "problems both solved", "makespan ratio", "planning time ratio"],
                     [[r["centralised"], r["both_solved"], _fmt(r["geomean_makespan_ratio"], "%.3f"),
                       _fmt(r["geomean_time_ratio"], "%.3f")] for r in rows])
    return text


PAPER_TEXT = (
    "The paper (OPTIC as the per-robot planner of DHRTA+TP; benchmarks POPF, OPTIC, TFLAP; 30 CPU-minutes, "
    "8 GB, 150 attempts each, a 4 GHz machine) reports for Experiment 1 that DHRTA+TP distributes the goals "
    "over the AUVs by region and capability while POPF and OPTIC travel more (forcing recharges), and for "
    "Experiment 2 that DHRTA+TP solves all 12 problems in under 5 minutes, with the shortest planning time on "
    "every problem and the smallest makespan in most, while TFLAP solves 6, POPF 7 and OPTIC 8 of the 12. "
    "POPF, OPTIC and TFLAP are not installed on this machine; the centralised baselines here are the "
    "planners that install from PyPI (Kairos, LPG-td), and `--planner-cmd` adds any other. The suite is our "
    "own generator's (same shape: 5 AUVs of Table 1, 2-10 regions, 15-90 goals), not the paper's problem "
    "files, and a single seeded run is reported, not a mean of 150.")


# ---------------------------------------------------------------------------
# figures


ROBOT_COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
SERIES_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_experiment1(results: dict, path: str) -> None:
    """Figure 5: one panel per approach; goals coloured by the robot achieving them, routes, starts."""
    plt = _plt()
    e1 = results.get("experiment1") or {}
    aps = [a for a in results.get("approaches", []) if a["label"] in (e1.get("runs") or {})]
    if not aps:
        return
    pos = e1.get("positions") or {}
    robots = e1.get("robots") or []
    colour = {r: ROBOT_COLOURS[i % len(ROBOT_COLOURS)] for i, r in enumerate(robots)}
    goals = e1.get("goals") or []  # [[literal text, waypoint]]
    fig, axes = plt.subplots(1, len(aps), figsize=(4.2 * len(aps), 4.6), squeeze=False)
    for ax, ap in zip(axes[0], aps):
        run = e1["runs"][ap["label"]]
        an = run.get("analysis") if run.get("valid") is True else None
        xs = [p[0] for p in pos.values()]
        ys = [p[1] for p in pos.values()]
        ax.scatter(xs, ys, s=4, c="#cccccc", zorder=1)
        for d in e1.get("docks") or []:
            if d in pos:
                ax.scatter([pos[d][0]], [pos[d][1]], marker="s", s=45, facecolors="none", edgecolors="k",
                           zorder=3)
        if an:
            for r, route in an["routes"].items():
                pts = [pos[w] for w in route if w in pos]
                if len(pts) >= 2:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", lw=1.1, color=colour.get(r, "k"),
                            alpha=0.75, zorder=2)
        for lit, wp in goals:
            if wp not in pos:
                continue
            who = an["goal_robot"].get(lit) if an else None
            ax.scatter([pos[wp][0]], [pos[wp][1]], s=38, zorder=4, edgecolors="k", linewidths=0.5,
                       c=colour.get(who, "#ffffff") if who else "#ffffff")
        starts = e1.get("starts") or {}
        for r in robots:
            s = starts.get(r)
            if s in pos:
                ax.scatter([pos[s][0]], [pos[s][1]], marker="*", s=160, c="k", zorder=5)
        if an:
            sub = "makespan %s s, %s m, %d AUVs" % (_fmt(run.get("makespan"), "%.0f"), _fmt(an["distance_m"], "%.0f"),
                                                   an["auvs_used"])
        else:
            sub = "no valid plan (unsolved)"
            ax.text(0.5, 0.5, "unsolved", transform=ax.transAxes, ha="center", va="center", fontsize=16,
                    color="#aa0000", alpha=0.6)
        ax.set_title("%s\n%s" % (ap["label"], sub), fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x (m)", fontsize=8)
    axes[0][0].set_ylabel("y (m)", fontsize=8)
    from matplotlib.lines import Line2D
    classes = e1.get("classes") or {}
    handles = [Line2D([], [], marker="o", ls="-", color=colour[r],
                      label="%s (%s)" % (r, classes[r]) if r in classes else r) for r in robots]
    handles += [Line2D([], [], marker="*", ls="", color="k", markersize=10, label="start"),
                Line2D([], [], marker="s", ls="", mfc="none", color="k", label="dock"),
                Line2D([], [], marker="o", ls="", mfc="white", color="k", label="goal not achieved")]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle("Experiment 1: goal allocation and routes per approach (goal colour = robot achieving it)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write(path, buf.getvalue(), binary=True)


def plot_experiment2(results: dict, path: str) -> None:
    """Figure 6: planning time (top, log) and makespan (bottom) per problem, one series per approach.

    Unsolved runs are drawn as red crosses on the axis' top edge, never as a value."""
    plt = _plt()
    e2 = results.get("experiment2") or {}
    probs = e2.get("problems") or []
    runs = e2.get("runs") or {}
    aps = [a["label"] for a in results.get("approaches", [])]
    if not probs or not aps:
        return
    fig, (ax_t, ax_m) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    xs = list(range(len(probs)))
    width = 0.6 / max(1, len(aps))
    unsolved = []  # (x, colour, marker) drawn once the axis limits are fixed
    for i, a in enumerate(aps):
        off = (i - (len(aps) - 1) / 2.0) * width
        tx, ty, mx, my = [], [], [], []
        ux = []
        for x, p in zip(xs, probs):
            run = runs.get(p["name"], {}).get(a)
            if run is None:
                continue
            t, m = reported(run, "time_s"), reported(run, "makespan")
            if t is None or m is None:
                ux.append(x + off)
                continue
            tx.append(x + off)
            ty.append(max(t, 1e-3))
            mx.append(x + off)
            my.append(m)
        mk = SERIES_MARKERS[i % len(SERIES_MARKERS)]
        line = ax_t.plot(tx, ty, marker=mk, ls="-", lw=0.8, label=a)[0]
        ax_m.plot(mx, my, marker=mk, ls="-", lw=0.8, color=line.get_color(), label=a)
        unsolved.extend((x, line.get_color()) for x in ux)
    lim = _num(e2.get("timeout_s"))
    ax_t.set_yscale("log")
    if lim:
        ax_t.axhline(lim, color="#888888", ls="--", lw=0.8)
        ax_t.text(len(probs) - 0.5, lim, " budget %g s" % lim, va="bottom", ha="right", fontsize=7, color="#555555")
    for ax in (ax_t, ax_m):
        ax.set_xlim(-0.6, len(probs) - 0.4)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi * 1.8 if ax is ax_t else hi + 0.12 * (hi - lo))  # room for the crosses
        ax.autoscale(False)
        for x, c in unsolved:
            ax.plot([x], [0.96], marker="x", ls="", color=c, ms=8, mew=2, transform=ax.get_xaxis_transform())
    ax_t.set_ylabel("planning time (s, log)")
    ax_m.set_ylabel("makespan (s)")
    ax_m.set_xticks(xs)
    ax_m.set_xticklabels(["%s\n%s g" % (p["name"], p.get("goals", "?")) for p in probs], fontsize=8)
    ax_m.set_xlabel("problem (goals)")
    from matplotlib.lines import Line2D
    handles, labels = ax_t.get_legend_handles_labels()
    handles.append(Line2D([], [], marker="x", ls="", color="k", mew=2))
    labels.append("unsolved (no valid plan)")
    fig.legend(handles, labels, fontsize=8, ncol=min(len(labels), 6), loc="lower center", frameon=False)
    ax_t.set_title("Experiment 2: planning time (top) and makespan (bottom) per problem; "
                   "x at the top = unsolved", fontsize=9)
    ax_t.grid(alpha=0.3)
    ax_m.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write(path, buf.getvalue(), binary=True)


# ---------------------------------------------------------------------------
# report


def report_markdown(results: dict, img_prefix: str = "") -> str:
    m = results.get("machine") or {}
    cfg = results.get("config") or {}
    lines = ["# dhrta: reproduction of Experiments 1 and 2 (Carreno et al., ICAPS 2020)", ""]
    if cfg.get("quick"):
        lines += ["**This is a --quick run** (%s)." % QUICK_TEXT, ""]
    status = results.get("status", "running")
    lines += ["- command: `%s`" % results.get("command", "?"),
              "- started: %s, finished: %s (status: %s%s)" % (
                  results.get("started", "?"), results.get("finished") or "-", status,
                  ", %.1f min" % (results["duration_s"] / 60.0) if _num(results.get("duration_s")) else ""),
              "- machine: %s CPUs (nproc), %s, %s GB RAM, load average at start %s; %s" % (
                  m.get("nproc"), m.get("cpu"), m.get("memory_gb"), m.get("load_avg"), m.get("os")),
              "- git revision: %s; dhrta_allocate: `%s`" % (results.get("git") or "?", results.get("allocator"))]
    for h in results.get("history") or []:
        lines.append("- runs kept from an earlier invocation (see results.json): `%s`, started %s, finished %s, "
                     "git %s" % (h.get("command"), h.get("started"), h.get("finished"), h.get("git") or "?"))
    lines += [
              "- budget: %s s wall clock per run (DHRTA+TP: per robot), no memory limit; the paper gave "
              "30 CPU-minutes and 8 GB per planner run" % _fmt(cfg.get("timeout_s"), "%g"),
              "- suite seed: %s" % cfg.get("seed"), ""]
    lines += ["Approaches: " + "; ".join("**%s** = %s `%s`" % (a["label"], a["mode"], a["planner"])
                                         for a in results.get("approaches", [])), ""]
    lines += ["Every number below comes from a merged plan that `dhrta_plan` validated and that an "
              "independent check by VAL and by `kairos validate` accepted; an invalid, missing or late plan is *unsolved*, "
              "never a number. Planning time is the tool's end-to-end time (`time_s.total`: parsing, "
              "allocation, planning and validation inside the tool). Kairos' default search is anytime: "
              "it spends the whole budget improving, so its time is the budget; the tool's time can exceed the "
              "budget by its own parsing, grounding and validation, the planner itself is stopped at the budget.", ""]
    if results.get("experiment1"):
        e1 = results["experiment1"]
        lines += ["## Experiment 1 (Figure 5)", "",
                  "`%s`: %d AUVs (%s), %d goals; budget %s s." % (
                      e1.get("problem_name", "experiment1"), len(e1.get("robots") or []),
                      ", ".join(e1.get("robots") or []), len(e1.get("goals") or []), _fmt(e1.get("timeout_s"), "%g")),
                  "Distance = sum of the `distance` of the plan's navigation steps.", "",
                  "![Experiment 1](%sexperiment1.png)" % img_prefix, "", exp1_markdown(results)]
    if results.get("experiment2"):
        lines += ["## Experiment 2 (Figure 6)", "",
                  "The 12-problem 5-AUV suite of `make_problems --seed %s`%s." % (
                      cfg.get("seed"), " (quick: %s)" % " ".join(p["name"] for p in results["experiment2"].get("problems", []))
                      if cfg.get("quick") else ""), "",
                  "![Experiment 2](%sexperiment2.png)" % img_prefix, "", exp2_markdown(results),
                  comparison_markdown(results)]
    lines += ["## Against the paper", "", PAPER_TEXT, ""]
    if results.get("notes"):
        lines += ["## Notes", ""] + ["- " + n for n in results["notes"]] + [""]
    return "\n".join(lines).rstrip() + "\n"


def publish(results: dict, out: str, docs: str) -> List[str]:
    """Copy the figures and tables of ``out`` to ``docs/results/`` and write ``docs/results.md``
    (the report, pictures linked as ``results/*.png``)."""
    rdir = os.path.join(docs, "results")
    os.makedirs(rdir, exist_ok=True)
    copied = []
    for name in ("experiment1.png", "experiment1.csv", "experiment1.md", "experiment2.png", "experiment2.csv",
                 "experiment2.md", "results.json"):
        src = os.path.join(out, name)
        if os.path.isfile(src):
            with open(src, "rb") as fh:
                atomic_write(os.path.join(rdir, name), fh.read(), binary=True)
            copied.append(os.path.join(rdir, name))
    text = report_markdown(results, img_prefix="results/")
    text += ("\nPublished from `%s` with `reproduce --out %s --report-only --publish %s`; the CSVs and "
             "`results/results.json` (every run, with its reason when unsolved) are next to the pictures.\n"
             % (out, out, docs))
    atomic_write(os.path.join(docs, "results.md"), text)
    return copied + [os.path.join(docs, "results.md")]


def write_outputs(results: dict, out: str) -> List[str]:
    """Every table, figure and the report from ``results`` (each written atomically)."""
    written = []
    pub = results
    atomic_write(os.path.join(out, "results.json"), json.dumps(results, indent=1, sort_keys=True) + "\n")
    written.append("results.json")
    if results.get("experiment1"):
        atomic_write(os.path.join(out, "experiment1.csv"), to_csv(exp1_rows(pub)))
        atomic_write(os.path.join(out, "experiment1.md"), exp1_markdown(pub))
        written += ["experiment1.csv", "experiment1.md"]
        try:
            plot_experiment1(pub, os.path.join(out, "experiment1.png"))
            written.append("experiment1.png")
        except Exception as exc:  # a plotting problem must not lose the tables
            results.setdefault("plot_errors", {})["experiment1"] = "%s: %s" % (type(exc).__name__, exc)
    if results.get("experiment2"):
        atomic_write(os.path.join(out, "experiment2.csv"), to_csv(exp2_rows(pub)))
        atomic_write(os.path.join(out, "experiment2.md"), exp2_markdown(pub))
        written += ["experiment2.csv", "experiment2.md"]
        try:
            plot_experiment2(pub, os.path.join(out, "experiment2.png"))
            written.append("experiment2.png")
        except Exception as exc:
            results.setdefault("plot_errors", {})["experiment2"] = "%s: %s" % (type(exc).__name__, exc)
    atomic_write(os.path.join(out, "report.md"), report_markdown(pub))
    written.append("report.md")
    return written


# ---------------------------------------------------------------------------
# the experiments


def run_experiment1(results: dict, out: str, approaches: List[dict], timeout_s: float, runner: Runner,
                    validator, log, resume: bool = False, save=None) -> None:
    from dhrta.mission.problem_gen import domain_path, make_experiment1, save_problem
    pdir = os.path.join(out, "experiment1")
    os.makedirs(pdir, exist_ok=True)
    domain = os.path.join(pdir, "domain.pddl")
    shutil.copyfile(domain_path(), domain)
    pb = make_experiment1()
    problem, wps = save_problem(pb, pdir)
    world = World(domain, problem, wps)
    e1 = results.get("experiment1") if resume else None
    if not e1 or e1.get("timeout_s") != timeout_s:
        e1 = {"runs": {}}
    e1.update(problem_name="experiment1", classes={r.name: r.klass for r in pb.robots}, problem=os.path.relpath(problem, out), timeout_s=timeout_s,
              robots=world.robots, starts=world.starts, docks=world.docks, surface=world.surface,
              positions={k: list(v) for k, v in world.positions.items()},
              goals=[[" ".join(lit), wp] for lit, wp in world.goals])
    results["experiment1"] = e1
    for ap in approaches:
        if ap["label"] in e1["runs"]:
            log("experiment1 %-12s (kept from results.json)" % ap["label"])
            continue
        run = run_approach(ap, domain, problem, wps, timeout_s, os.path.join(out, "runs", "experiment1",
                                                                               _slug(ap["label"])), runner, validator)
        if run.get("valid") and run.get("plan") is not None:
            try:
                run["analysis"] = analyse_plan(world, run["plan"])
            except Exception as exc:  # the plan is valid; the analysis is ours
                run["analysis"] = None
                run["message"] = "analysis failed: %s: %s" % (type(exc).__name__, exc)
        e1["runs"][ap["label"]] = run
        log("experiment1 %-12s valid=%s makespan=%s time=%s %s" % (
            ap["label"], run.get("valid"), _fmt(run.get("makespan")), _fmt(run.get("time_s"), "%.2f"),
            "" if run.get("valid") else run.get("message", "")[:160]))
        if save:
            save()


def _slug(label: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in label)


def run_experiment2(results: dict, out: str, approaches: List[dict], timeout_s: float, seed: int,
                    problems: Optional[Sequence[str]], runner: Runner, validator, log, resume: bool = False,
                    save=None) -> None:
    from dhrta.mission.problem_gen import generate_suite
    sdir = os.path.join(out, "suite")
    generate_suite(sdir, seed)
    found = find_problems(sdir)
    if problems:
        found = [p for p in found if p["name"] in set(problems)]
    e2 = results.get("experiment2") if resume else None
    if not e2 or e2.get("timeout_s") != timeout_s or e2.get("seed") != seed:
        e2 = {"runs": {}}
    e2.update(seed=seed, timeout_s=timeout_s, suite=os.path.relpath(sdir, out),
              problems=[{"name": p["name"], "goals": p["goals"]} for p in found])
    results["experiment2"] = e2
    domain = os.path.join(sdir, "domain.pddl")
    for p in found:
        for ap in approaches:
            done = e2["runs"].setdefault(p["name"], {})
            if ap["label"] in done:
                continue
            run = run_approach(ap, domain, p["problem"], p["waypoints"], timeout_s,
                               os.path.join(out, "runs", "suite", p["name"], _slug(ap["label"])), runner, validator)
            run.pop("plan", None)  # the plan files stay in runs/; results.json keeps the numbers
            done[ap["label"]] = run
            log("%s %-12s valid=%s makespan=%s time=%s %s" % (
                p["name"], ap["label"], run.get("valid"), _fmt(run.get("makespan")), _fmt(run.get("time_s"), "%.2f"),
                "" if run.get("valid") else run.get("message", "")[:160]))
            if save:
                save()


def _json_line(args, stdout, out: str, results: dict) -> None:
    """--json: the run's summary as the last line of stdout."""
    if args.json:
        stdout.write(json.dumps({"out": out, "report": os.path.join(out, "report.md"),
                                 "status": results.get("status"),
                                 "solved": solved_counts(results) if results.get("experiment2") else None},
                                sort_keys=True) + "\n")
        stdout.flush()


def build_parser() -> argparse.ArgumentParser:
    ap = cli.make_parser(
        "reproduce", "Regenerate Experiments 1 and 2 of Carreno et al. (ICAPS 2020): centralised temporal "
                     "planners against DHRTA+TP; PNGs (Figures 5, 6), CSVs and DIR/report.md.",
        cli.exit_codes((cli.EXIT_OK, "the experiments asked for were run (whatever each run achieved: see the "
                                     "report)"),
                       (cli.EXIT_BAD_INPUT, "bad usage or bad input (--timeout <= 0, --experiments, an unwritable "
                                            "--out, an unreadable\nresults.json for --report-only)")),
        EPILOG, json_help="print {out, report, status, solved} as one JSON object, the last line of stdout")
    cli.add_out(ap, contents="report.md, results.json, the figures and CSVs (see below)")
    ap.add_argument("--quick", action="store_true", help=QUICK_TEXT)
    cli.add_timeout(ap, None, "each run (default %g, --quick %g)" % (FULL_TIMEOUT_S, QUICK_TIMEOUT_S))
    ap.add_argument("--planners", default=DEFAULT_PLANNERS,
                    help="comma-separated centralised planners (default %s)" % DEFAULT_PLANNERS)
    ap.add_argument("--planner-cmd", action="append", default=[], metavar="TEMPLATE",
                    help="also plan centralised with this command template ({domain} {problem} [{plan}]); repeatable")
    ap.add_argument("--dhrta-planner", default="portfolio", help="planner of DHRTA+TP's robots (default portfolio)")
    ap.add_argument("--seed", type=int, default=1, help="suite seed of Experiment 2 (default 1)")
    ap.add_argument("--problems", help="comma-separated subset of the suite (e.g. p01,p02); default all "
                                       "(--quick: %s)" % ",".join(QUICK_PROBLEMS))
    ap.add_argument("--experiments", default="1,2", help="which experiments to run (default 1,2)")
    ap.add_argument("--report-only", action="store_true",
                    help="only re-render the tables, figures and report from DIR/results.json")
    ap.add_argument("--publish", metavar="DOCS",
                    help="also write DOCS/results.md and DOCS/results/ (figures, CSVs) from the results")
    ap.add_argument("--rerun", metavar="LABELS",
                    help="with --resume: plan these approaches again (comma-separated labels, e.g. DHRTA+TP)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the runs already in DIR/results.json (same budget and seed) and do the rest")
    return ap


def main(argv: Optional[Sequence[str]] = None, runner: Runner = run_plan_tool, validator=_default_validator,
         stdout=None, stderr=None) -> int:
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    raw = cli.ros_free(argv)
    args = cli.parse(build_parser(), raw)
    timeout_s = args.timeout if args.timeout is not None else (QUICK_TIMEOUT_S if args.quick else FULL_TIMEOUT_S)
    if not timeout_s > 0:
        stderr.write("reproduce: --timeout must be > 0\n")
        return cli.EXIT_BAD_INPUT
    exps = {e.strip() for e in args.experiments.split(",") if e.strip()}
    if not exps or not exps <= {"1", "2"}:
        stderr.write("reproduce: --experiments takes 1, 2 or 1,2\n")
        return cli.EXIT_BAD_INPUT
    out = os.path.abspath(args.out)
    if validator is _default_validator and not args.report_only:
        _warn_if_val_missing(stderr, "reproduce")
    try:
        os.makedirs(out, exist_ok=True)
        atomic_write(os.path.join(out, ".probe"), "ok")
        os.unlink(os.path.join(out, ".probe"))
    except OSError as exc:
        stderr.write("reproduce: cannot write %s: %s\n" % (out, exc))
        return cli.EXIT_BAD_INPUT
    if args.report_only:
        try:
            with open(os.path.join(out, "results.json")) as fh:
                results = json.load(fh)
        except (OSError, ValueError) as exc:
            stderr.write("reproduce: cannot read %s: %s\n" % (os.path.join(out, "results.json"), exc))
            return cli.EXIT_BAD_INPUT
        write_outputs(results, out)
        if args.publish:
            publish(results, out, os.path.abspath(args.publish))
        stdout.write("report: %s\n" % os.path.join(out, "report.md"))
        _json_line(args, stdout, out, results)
        return 0
    problems = ([p.strip() for p in args.problems.split(",") if p.strip()] if args.problems else
                (list(QUICK_PROBLEMS) if args.quick else None))
    approaches = make_approaches(args.planners.split(","), args.planner_cmd, args.dhrta_planner)

    def log(line):
        stderr.write("reproduce: " + line + "\n")
        stderr.flush()

    results: dict = {}
    if args.rerun and not args.resume:
        stderr.write("reproduce: --rerun needs --resume\n")
        return cli.EXIT_BAD_INPUT
    if args.resume and os.path.isfile(os.path.join(out, "results.json")):
        try:
            with open(os.path.join(out, "results.json")) as fh:
                results = json.load(fh)
        except (OSError, ValueError) as exc:
            log("cannot resume (%s): starting afresh" % exc)
            results = {}
    if results:
        # the earlier run(s) whose results are kept
        results.setdefault("history", []).append(
            {k: results.get(k) for k in ("command", "started", "finished", "status", "git", "machine")})
        drop = {x.strip() for x in (args.rerun or "").split(",") if x.strip()}
        for exp in ("experiment1", "experiment2"):
            runs = (results.get(exp) or {}).get("runs") or {}
            for key in list(runs):
                if exp == "experiment1" and key in drop:
                    del runs[key]
                elif exp == "experiment2" and isinstance(runs[key], dict):
                    for label in drop & set(runs[key]):
                        del runs[key][label]
    if argv is not None:
        prog = "reproduce"
    elif os.path.basename(sys.argv[0]) == "reproduce":
        prog = "rosrun dhrta reproduce"
    else:
        prog = "python -m dhrta.experiments.reproduce"
    results.update(
        command=" ".join([prog] + [shlex.quote(a) for a in raw]),
        started=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        finished=None, status="running", machine=machine_info(),
        git=git_revision(os.path.dirname(os.path.abspath(__file__))) or os.environ.get("DHRTA_REVISION"),
        allocator=_allocator_path(),
        config={"quick": args.quick, "timeout_s": timeout_s, "seed": args.seed, "problems": problems,
                "planners": args.planners, "planner_cmd": args.planner_cmd, "dhrta_planner": args.dhrta_planner,
                "experiments": sorted(exps)},
        approaches=approaches)
    notes = []
    for a in approaches:
        why = planner_available(a["planner"]) if a["mode"] == "centralised" else None
        if why:
            notes.append("%s not run: %s (recorded as unsolved)" % (a["label"], why))
    results["notes"] = notes
    if not args.resume:
        results.pop("experiment1", None)
        results.pop("experiment2", None)

    def save():
        write_outputs(results, out)

    save()
    t0 = time.monotonic()
    try:
        if "1" in exps:
            run_experiment1(results, out, approaches, timeout_s, runner, validator, log, args.resume, save)
        if "2" in exps:
            run_experiment2(results, out, approaches, timeout_s, args.seed, problems, runner, validator, log,
                            args.resume, save)
        results["status"] = "complete"
    except KeyboardInterrupt:
        results["status"] = "interrupted"
        raise
    finally:
        results["finished"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
        results["duration_s"] = round(time.monotonic() - t0, 1)
        if results["status"] == "running":
            results["status"] = "failed"
        save()
    if results.get("experiment2"):
        counts = solved_counts(results)
        stdout.write("experiment 2 solved (valid) within %g s: %s\n" % (
            timeout_s, ", ".join("%s %d/%d" % (a, c["solved_valid"], c["run"]) for a, c in counts.items())))
    if args.publish:
        publish(results, out, os.path.abspath(args.publish))
    stdout.write("report: %s\n" % os.path.join(out, "report.md"))
    _json_line(args, stdout, out, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
