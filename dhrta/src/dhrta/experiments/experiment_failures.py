"""``experiment_failures``: Experiment 3 of Carreno et al. (ICAPS 2020), Figure 7 (no rospy).

    rosrun dhrta experiment_failures [--sets 12] [--runs N] [--seed S] [--replan-success 0.2] [--replan-attempts 1]
                                     [--speed-factor F] [--jobs J] --out DIR [--resume]

Every mission runs in auv_sim's lock-step fast mode (``--speed-factor F`` paces
it instead; the results do not depend on it), up to ``--jobs`` (default: one
per core) at a time, each under its own roscore on its own loopback port.

Goals achieved when task execution fails at random times and a replanning
attempt succeeds with probability ``--replan-success`` (0.2 in the paper),
decentralised (DHRTA: only the failing AUV replans) against centralised (one
plan for the whole fleet; any failure replans everything).

1. ``--sets`` goal sets (seeded) over the world and fleet of
   ``pddl/missions/default.yaml`` (5 AUVs of Table 1, 6 BOP regions): set k has
   between ``--min-goals`` and ``--max-goals`` goals drawn from 2-4 regions,
   written to ``DIR/missions/setKK.yaml``;
2. for every set, run and mode a mission file
   ``DIR/missions/setKK-MODE-rR.yaml`` = the set + ``coordination: MODE`` +
   ``failures:`` (``--failures`` action failures at uniform random times within
   ``--window`` of the planned makespan, seeded per (set, run) and the same for
   both modes, so the two modes meet the same failures; ``planner:
   {replan_success, attempts}`` with ``--replan-attempts`` (default 1: the
   paper's "a replanning attempt succeeds with probability 0.2" read as one
   attempt per failure; the coordinator's own default is 3);
   ``central_node: {failure_probability}``), the schema of
   ``pddl/missions/README.md``.  The coordinator draws the robot a random
   action failure hits among the robots whose plan still runs at that time
   (``dhrta.coordinator.recovery.failure_schedule``), so the failure is never wasted on an
   idle robot;
3. runs each one as a real headless mission through ``run_mission`` (its own
   roscore; at most ``--jobs`` at a time) and reads goals achieved from its
   ``report.json``; a run that crashes or times out is recorded as such (goals
   achieved = what its report says, or 0 with the reason), never dropped;
4. after every run writes ``DIR/runs.json`` (atomic), ``DIR/results.csv``
   (per set and mode: mean and sample standard deviation of goals achieved over
   the runs, total goals, centralised whole-plan failures) and at the end
   ``DIR/figure7.png`` (mean and 95% confidence interval of the mean, Student's t,
   per set and mode); ``--resume`` keeps the runs ``runs.json`` has, so a later
   call with a larger ``--runs`` adds runs;
5. prints a one-line JSON summary last.

A *whole-plan failure* is a centralised run that ended with goals not
achieved (the single fleet plan was not recovered: a replanning that did not
succeed, a central-node failure, a crash or a timeout).  The same count for
the decentralised runs is reported as ``incomplete``.

The paper did 150 runs; the time per mission measured here and what 30 and
150 runs take are in docs/experiment3.md.
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import random
import signal
import statistics
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Callable, Dict, List, Optional, Sequence, TextIO, Tuple

import yaml

from dhrta.util.fsutil import atomic_write
from dhrta.util import paths
from dhrta.util import cli
from dhrta.util.process import run_logged

MODES = ("decentralised", "centralised")


def _default_base() -> Optional[str]:
    try:
        return os.path.join(paths.missions_dir(), "default.yaml")
    except paths.PackageNotFound:
        return None


#: $(find dhrta_pddl)/missions/default.yaml
DEFAULT_BASE = _default_base()


def mission_label(path: str) -> str:
    """``path`` as recorded in the outputs: relative to the folder holding the
    dhrta_pddl package (``pddl/missions/default.yaml`` in a source tree)."""
    try:
        return os.path.relpath(os.path.abspath(path), os.path.dirname(paths.package_path("dhrta_pddl")))
    except paths.PackageNotFound:
        return os.path.abspath(path)

#: keys of the configuration that must match for ``--resume`` to keep earlier runs
CONFIG_KEYS = ("base_mission", "sets", "seed", "min_goals", "max_goals", "failures", "window",
               "replan_success", "replan_attempts", "central_failure", "speed_factor", "modes")


# -- goal sets -----------------------------------------------------------------------------

def region_of(name: str) -> Optional[int]:
    """Region number of a default-mission waypoint (``bop3_v2``, ``rock3``: 3), else None."""
    digits = "".join(c for c in name.split("_")[0] if c.isdigit())
    if not digits or not any(name.startswith(p) for p in ("bop", "pipe", "rock", "soil")):
        return None
    return int(digits)


def goal_pool(base: dict) -> Dict[int, List[dict]]:
    """Every goal the base world allows, per region: a take-image at every region
    waypoint, identify-structure beside each BOP, inspect and manipulate (to the
    other state) each valve, rock and soil samples at the seabed points."""
    pool: Dict[int, List[dict]] = {}
    for w in base["waypoints"]:
        reg = region_of(w["name"])
        if reg is None:
            continue
        goals = pool.setdefault(reg, [])
        goals.append({"type": "take-image", "waypoint": w["name"]})
        if w["name"].startswith("rock"):
            goals.append({"type": "take-rock-sample", "waypoint": w["name"]})
        if w["name"].startswith("soil"):
            goals.append({"type": "take-soil-sample", "waypoint": w["name"]})
    for s in base["structures"]:
        reg = region_of(s["name"])
        if reg is None:
            continue
        goals = pool.setdefault(reg, [])
        goals.append({"type": "identify-structure", "waypoint": "%s_id" % s["name"], "structure": s["name"]})
        for v in s.get("valves", []):
            goals.append({"type": "inspect-valve", "valve": v["name"]})
            goals.append({"type": "manipulate-valve", "valve": v["name"],
                          "state": "open" if v["state"] == "closed" else "closed"})
    return pool


def set_size(index: int, sets: int, min_goals: int, max_goals: int) -> Tuple[int, int]:
    """(goals, regions) of goal set ``index`` (0-based): goals grow linearly from
    ``min_goals`` to ``max_goals`` over the sets; about 6 goals per region, 2 to 4 regions."""
    n = min_goals if sets <= 1 else int(round(min_goals + (max_goals - min_goals) * index / (sets - 1)))
    return n, max(2, min(4, int(math.ceil(n / 6.0))))


def make_goal_set(base: dict, index: int, sets: int, seed: int, min_goals: int, max_goals: int) -> List[dict]:
    """The goals of set ``index``: seeded choice of regions, then of goals among theirs
    (regions added while the pool is too small)."""
    rng = random.Random(seed * 7919 + index)
    pool = goal_pool(base)
    n, k = set_size(index, sets, min_goals, max_goals)
    order = sorted(pool)
    rng.shuffle(order)
    chosen = order[:k]
    while sum(len(pool[r]) for r in chosen) < n and len(chosen) < len(order):
        chosen.append(order[len(chosen)])
    cands = [g for r in sorted(chosen) for g in pool[r]]
    if len(cands) < n:
        raise ValueError("goal set %d: %d goals asked, the world offers %d" % (index + 1, n, len(cands)))
    picked = sorted(rng.sample(range(len(cands)), n))
    return [dict(cands[i], name="g%d" % (j + 1)) for j, i in enumerate(picked)]


def set_name(index: int) -> str:
    return "set%02d" % (index + 1)


def write_goal_sets(base_path: str, out_dir: str, sets: int, seed: int, min_goals: int,
                    max_goals: int) -> List[str]:
    """Write ``out_dir/setKK.yaml`` for every set (base world and fleet, new goals,
    mission name ``exp3_setKK``); returns the paths.  Each is checked with
    :func:`dhrta.mission.model.load_mission`."""
    from dhrta.mission.model import load_mission
    load_mission(base_path)     # a bad field is named in the user's file, not in a set made from it
    with open(base_path, encoding="utf-8") as fh:
        base = yaml.safe_load(fh)
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for i in range(sets):
        doc = dict(base)
        doc["mission"] = dict(base["mission"], name="exp3_%s" % set_name(i))
        doc["goals"] = make_goal_set(base, i, sets, seed, min_goals, max_goals)
        for k in ("coordination", "failures"):
            doc.pop(k, None)
        path = os.path.join(out_dir, "%s.yaml" % set_name(i))
        atomic_write(path, "# Experiment 3 goal set %d (seed %d), world and fleet of %s\n%s"
                     % (i + 1, seed, mission_label(base_path),
                        yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)))
        load_mission(path)
        paths.append(path)
    return paths


def run_seed(seed: int, index: int, run: int) -> int:
    """Failure seed of run ``run`` of set ``index``: the same for both modes."""
    return (seed * 1000003 + index * 1009 + run) % (2 ** 31)


def run_mission_text(set_path: str, mode: str, failure_seed: int, failures: int, window: Tuple[float, float],
                     replan_success: float, central_failure: float, replan_attempts: int = 1) -> str:
    """The set's mission with ``coordination`` and ``failures`` (pddl/missions/README.md);
    ``replan_attempts``: replanning attempts per failure (``planner: {attempts}``)."""
    with open(set_path, encoding="utf-8") as fh:
        doc = yaml.safe_load(fh)
    doc["coordination"] = mode
    doc["failures"] = {"seed": int(failure_seed),
                       "actions": {"count": int(failures), "window": [float(window[0]), float(window[1])]},
                       "planner": {"replan_success": float(replan_success), "attempts": int(replan_attempts)},
                       "central_node": {"failure_probability": float(central_failure)}}
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)


# -- one run -------------------------------------------------------------------------------

def run_key(index: int, mode: str, run: int) -> str:
    return "%s/%s/r%d" % (set_name(index), mode, run)


#: runner(mission_path, out_dir, speed_factor (<= 0: fast), timeout_s) -> (exit_code, wall_s, message)
Runner = Callable[[str, str, float, float], Tuple[int, float, str]]


class SubprocessRunner:
    """The :data:`Runner` of the experiment: ``run_mission`` as a child process (its
    own session); :meth:`stop_active` stops the ones running now (on a signal)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.procs: set = set()

    def __call__(self, mission: str, out: str, speed_factor: float, timeout_s: float) -> Tuple[int, float, str]:
        """Run the mission with ``run_mission --run-timeout timeout_s``; it is stopped (SIGTERM,
        then SIGKILL of its group) when it overruns that by 30 s.  Returns (exit code,
        wall s, last stderr line)."""
        os.makedirs(out, exist_ok=True)
        pace = ["--fast"] if speed_factor <= 0 else ["--speed-factor", "%g" % speed_factor]
        argv = [sys.executable, "-c", "import sys; from dhrta.system.run_mission import main; sys.exit(main())",
                "--mission", mission, "--out", out, "--run-timeout", "%g" % timeout_s,
                "--fresh"] + pace     # a run cut short is run again whole

        def track(p):
            with self.lock:
                self.procs.add(p)

        def untrack(p):
            with self.lock:
                self.procs.discard(p)

        code, wall, last = run_logged(argv, os.path.join(out, "run_mission.log"),
                                      os.path.join(out, "run_mission.stderr"), timeout_s + 30.0,
                                      ((signal.SIGTERM, 30.0), (signal.SIGKILL, 10.0)),
                                      started=track, ended=untrack)
        if code is None:
            return cli.EXIT_TIMEOUT, wall, "killed after %g s wall" % (timeout_s + 30.0)
        return code, wall, last

    def stop_active(self, sig: int = signal.SIGTERM) -> None:
        with self.lock:
            procs = list(self.procs)
        for p in procs:
            try:
                os.kill(p.pid, sig)   # run_mission stops its roscore and roslaunch itself
            except ProcessLookupError:
                pass


class GraphRunner:
    """The :data:`Runner` that keeps one ROS graph per job up between missions
    (:class:`dhrta.system.mission_graph.MissionGraph`: a coordinator per mission,
    the world reset in between), so a mission costs its planning and execution,
    not the start of some 35 processes. A graph that died, or whose mission ran
    out of time, is replaced by a new one for the next mission."""

    #: graph starts tried per mission before it is recorded as a crash
    STARTS = 3

    def __init__(self, world: str, out: str, start_timeout: float = 300.0):
        self.world = world
        self.out = out
        self.start_timeout = start_timeout
        self.lock = threading.Lock()
        self.local = threading.local()
        self.graphs: list = []
        self.count = 0
        self.stopped = False

    def _graph(self, speed_factor: float):
        from dhrta.system.mission_graph import MissionGraph
        g = getattr(self.local, "graph", None)
        if g is not None and g.alive():
            return g
        if g is not None:
            g.stop()
        with self.lock:
            self.count += 1
            n = self.count
        g = MissionGraph(self.world, os.path.join(self.out, "graph%d" % n), speed_factor)
        with self.lock:
            self.graphs.append(g)
        g.start(self.start_timeout)
        self.local.graph = g
        return g

    def __call__(self, mission: str, out: str, speed_factor: float, timeout_s: float) -> Tuple[int, float, str]:
        from dhrta.system.mission_graph import GraphError
        t0 = time.monotonic()
        why = ""
        for _ in range(self.STARTS):
            if self.stopped:
                return cli.EXIT_INTERRUPTED, time.monotonic() - t0, "stopped"
            try:
                g = self._graph(speed_factor)
                break
            except (GraphError, OSError) as exc:   # a slow machine: the graph again, not a result
                self.local.graph = None
                why = str(exc)
        else:
            return -1, time.monotonic() - t0, "graph: %s (%d starts)" % (why, self.STARTS)
        try:
            # a graph's first mission waits for its stacks to come up whole
            # report.json is all a run needs: no figures (a CPU second per mission)
            code, wall, msg = g.run(mission, out, timeout_s + (0.0 if g.missions else self.start_timeout),
                                    plots=False)
        except (GraphError, OSError) as exc:
            self.local.graph = None
            return (cli.EXIT_INTERRUPTED if self.stopped else -1), time.monotonic() - t0, "graph: %s" % exc
        if self.stopped and code != 0:
            return cli.EXIT_INTERRUPTED, wall, "stopped"
        if code == cli.EXIT_TIMEOUT:
            g.stop()     # a mission that hangs may have left the graph stuck: a fresh one next
            self.local.graph = None
        return code, wall, msg

    def stop_active(self, sig: int = signal.SIGTERM) -> None:
        """Stop every graph (and the mission running on it)."""
        self.stopped = True
        with self.lock:
            graphs = list(self.graphs)
        for g in graphs:
            g.stop()

    close = stop_active


def read_report(out: str) -> Optional[dict]:
    path = os.path.join(out, "report", "report.json")
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def make_record(index: int, mode: str, run: int, failure_seed: int, goals_total: int, exit_code: int,
                wall_s: float, message: str, report: Optional[dict]) -> dict:
    """What one run leaves in ``runs.json``: goals achieved from the report (0 with
    a reason when there is none), its status and the failure events it reports."""
    rec = {"set": index + 1, "mode": mode, "run": run, "failure_seed": failure_seed, "goals": goals_total,
           "exit_code": exit_code, "wall_s": round(wall_s, 2), "achieved": 0, "complete": False,
           "status": "", "reason": "", "events": {}, "failures_hit": 0, "failures_ignored": 0}
    if report is not None:
        totals = report.get("totals", {})
        rec["achieved"] = int(totals.get("achieved", 0))
        rec["goals"] = int(totals.get("goals", goals_total))
        rec["complete"] = bool(report.get("complete")) and rec["achieved"] == rec["goals"]
        rec["failed_goals"] = int(totals.get("failed", 0))
        rec["unachievable_goals"] = int(totals.get("unachievable", 0))
        kinds: Dict[str, int] = {}
        for ev in report.get("events", []) or []:
            k = str(ev.get("kind", "?"))
            kinds[k] = kinds.get(k, 0) + 1
        rec["events"] = kinds
        rec["failures_hit"] = kinds.get("action-failure", 0)        # hit a robot executing a plan
        rec["failures_ignored"] = kinds.get("action-failure-ignored", 0)   # robot idle / done / no plan
        rec["coordination_reported"] = report.get("coordination", "")
    if exit_code == cli.EXIT_TIMEOUT:
        rec["status"], rec["reason"] = "timeout", message or "wall-clock timeout"
    elif report is None:
        rec["status"], rec["reason"] = "crashed", message or ("no report (exit %d)" % exit_code)
    elif rec["complete"]:
        rec["status"] = "complete"
    else:
        rec["status"] = "incomplete"
        rec["reason"] = message
    return rec


def is_whole_plan_failure(rec: dict) -> bool:
    """A centralised run whose single fleet plan was not carried to the end."""
    return rec["mode"] == "centralised" and not rec["complete"]


# -- aggregation ---------------------------------------------------------------------------

def _mean(xs: Sequence[float]) -> Optional[float]:
    return statistics.fmean(xs) if xs else None


def _std(xs: Sequence[float]) -> Optional[float]:
    """Sample standard deviation; None for fewer than 2 runs."""
    return statistics.stdev(xs) if len(xs) >= 2 else None


#: Student's t, two-sided 95%, by degrees of freedom (1..30); beyond: the normal 1.96
_T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042)


def t95(df: int) -> float:
    if df < 1:
        raise ValueError("t95: degrees of freedom must be >= 1")
    if df <= len(_T95):
        return _T95[df - 1]
    return 1.96 + 2.4 / df   # within 0.002 of the exact value for df > 30


def _ci95(xs: Sequence[float]) -> Optional[float]:
    """Half-width of the 95% confidence interval of the mean; None for fewer than 2 runs."""
    return t95(len(xs) - 1) * statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) >= 2 else None


def aggregate(records: Sequence[dict]) -> List[dict]:
    """One row per (set, mode) present in ``records``, in set then mode order."""
    groups: Dict[Tuple[int, str], List[dict]] = {}
    for r in records:
        groups.setdefault((r["set"], r["mode"]), []).append(r)
    rows = []
    for (s, mode) in sorted(groups, key=lambda k: (k[0], MODES.index(k[1]) if k[1] in MODES else 9)):
        rs = sorted(groups[(s, mode)], key=lambda r: r["run"])
        ach = [float(r["achieved"]) for r in rs]
        rows.append({"set": s, "mode": mode, "goals": max(r["goals"] for r in rs), "runs": len(rs),
                     "mean_achieved": _mean(ach), "std_achieved": _std(ach), "ci95_achieved": _ci95(ach),
                     "min_achieved": min(ach), "max_achieved": max(ach),
                     "complete_runs": sum(1 for r in rs if r["complete"]),
                     "whole_plan_failures": sum(1 for r in rs if is_whole_plan_failure(r)),
                     "crashed_or_timeout": sum(1 for r in rs if r["status"] in ("crashed", "timeout")),
                     "runs_failure_hit": sum(1 for r in rs if r.get("failures_hit", 0) > 0),
                     "mean_wall_s": _mean([float(r["wall_s"]) for r in rs])})
    return rows


CSV_FIELDS = ("set", "mode", "goals", "runs", "mean_achieved", "std_achieved", "ci95_achieved", "min_achieved",
              "max_achieved",
              "complete_runs", "whole_plan_failures", "crashed_or_timeout", "runs_failure_hit", "mean_wall_s")


def to_csv(rows: Sequence[dict]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_FIELDS)
    for r in rows:
        w.writerow(["" if r[k] is None else ("%.3f" % r[k] if isinstance(r[k], float) else r[k])
                    for k in CSV_FIELDS])
    return buf.getvalue()


def summary(records: Sequence[dict], sets: int, runs: int) -> dict:
    """The one-line JSON: mean goals achieved per mode (over every run), the
    centralised whole-plan failure rate, runs, sets."""
    out = {"experiment": 3, "sets": sets, "runs": runs, "missions": len(records),
           "mean_goals": _mean([float(r["goals"]) for r in records if r["mode"] == MODES[0]]),
           "mean_goals_achieved": {}, "complete_rate": {}}
    for m in MODES:
        rs = [r for r in records if r["mode"] == m]
        out["mean_goals_achieved"][m] = None if not rs else round(_mean([float(r["achieved"]) for r in rs]), 3)
        out["complete_rate"][m] = None if not rs else round(sum(r["complete"] for r in rs) / len(rs), 3)
    cen = [r for r in records if r["mode"] == "centralised"]
    out["centralised_whole_plan_failure_rate"] = (
        None if not cen else round(sum(is_whole_plan_failure(r) for r in cen) / len(cen), 3))
    out["crashed_or_timeout"] = sum(1 for r in records if r["status"] in ("crashed", "timeout"))
    out["failure_hit_rate"] = {m: (None if not [r for r in records if r["mode"] == m] else round(
        sum(1 for r in records if r["mode"] == m and r.get("failures_hit", 0) > 0)
        / len([r for r in records if r["mode"] == m]), 3)) for m in MODES}
    return out


def plot_figure7(rows: Sequence[dict], path: str, title: str = "") -> None:
    """Goals achieved per goal set, both modes: bars of the mean, error bars of the
    95% confidence interval of the mean (none for a single run), total goals as a
    black tick (like Figure 7 of the paper)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sets = sorted({r["set"] for r in rows})
    fig, ax = plt.subplots(figsize=(9, 4.2))
    width = 0.38
    colours = {"decentralised": "#1f77b4", "centralised": "#d62728"}
    labels = {"decentralised": "decentralised (DHRTA+TP)", "centralised": "centralised"}
    for j, mode in enumerate(MODES):
        by = {r["set"]: r for r in rows if r["mode"] == mode}
        xs = [s + (j - 0.5) * width for s in sets if s in by]
        ys = [by[s]["mean_achieved"] for s in sets if s in by]
        es = [by[s].get("ci95_achieved") or 0.0 for s in sets if s in by]
        if xs:
            ax.bar(xs, ys, width, yerr=es, capsize=3, color=colours[mode], label=labels[mode])
    totals = {r["set"]: r["goals"] for r in rows}
    ax.scatter(sets, [totals[s] for s in sets], marker="_", s=400, color="black", label="goals in the set", zorder=3)
    from matplotlib.ticker import MaxNLocator
    ax.set_xticks(sets)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))   # goals are counted
    ax.set_ylim(bottom=0)
    ax.set_xlabel("goal set")
    ax.set_ylabel("goals achieved (mean, 95% CI)")
    ax.set_title(title or "Goals achieved with task failures at random times")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)


# -- the experiment ------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = cli.make_parser("experiment_failures", (
        "Experiment 3 of Carreno et al. (ICAPS 2020), Figure 7: goals achieved with task failures at random "
        "times, decentralised vs centralised, every run a real headless mission (run_mission). Writes "
        "DIR/missions/, DIR/runs.json, DIR/results.csv, DIR/figure7.png and prints a one-line JSON summary last. "
        "Missions run in lock-step fast mode, one per core at a time, each job on a ROS graph it keeps up; "
        "the paper did 150 runs."),
        cli.exit_codes((cli.EXIT_OK, "every planned run was run and recorded (whatever its missions achieved)"),
                       (cli.EXIT_BAD_INPUT, "bad usage or bad input (arguments, base mission, an --out made "
                                            "with other settings)"),
                       (cli.EXIT_INTERRUPTED, "interrupted: the runs recorded so far are kept (--resume does "
                                              "the rest)")),
        json_help="stdout is only the JSON summary (the progress lines go to stderr); without it the "
                  "progress, then the JSON summary as the last line")
    cli.add_out(p, contents="missions/, runs/, runs.json, results.csv, figure7.png")
    p.add_argument("--sets", type=int, default=12, help="goal sets (default 12, as the paper)")
    p.add_argument("--runs", type=int, default=1, help="runs per set and mode (default 1; the paper: 150 in all)")
    p.add_argument("--seed", type=int, default=1, help="seed of the goal sets and the failures (default 1)")
    p.add_argument("--replan-success", type=float, default=0.2,
                   help="P(a replanning attempt succeeds) (default 0.2, the paper; 1.0: real replanning always)")
    p.add_argument("--replan-attempts", type=int, default=1,
                   help="replanning attempts per failure, written as planner: {attempts} (default 1: the paper's "
                        "reading, one attempt that succeeds with --replan-success; the coordinator's default is 3)")
    p.add_argument("--central-failure", type=float, default=0.0,
                   help="centralised only: P(the central planning node fails) per (re)planning (default 0)")
    p.add_argument("--failures", type=int, default=1, help="action failures per run (default 1)")
    p.add_argument("--window", type=float, nargs=2, default=(0.2, 0.8), metavar=("LO", "HI"),
                   help="failure times: uniform within this fraction of the planned makespan (default 0.2 0.8)")
    p.add_argument("--min-goals", type=int, default=10, help="goals of the first set (default 10)")
    p.add_argument("--max-goals", type=int, default=21, help="goals of the last set (default 21)")
    p.add_argument("--speed-factor", type=float, default=0.0,
                   help="pace the simulator at this many simulated s per wall s (default 0: lock-step fast mode)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="missions at a time, each with its own roscore (default: one per core, %d here)"
                        % (os.cpu_count() or 1))
    cli.add_run_timeout(p, 150.0, "a mission takes 20-60 s here")
    p.add_argument("--modes", default=",".join(MODES), help="comma list (default decentralised,centralised)")
    p.add_argument("--base-mission", default=DEFAULT_BASE, help="world and fleet (default pddl/missions/default.yaml)")
    p.add_argument("--resume", action="store_true", help="keep the runs DIR/runs.json has; run the rest")
    p.add_argument("--graph-per-run", action="store_true",
                   help="start a whole ROS graph (run_mission) for every mission; by default each job keeps "
                        "one graph up and runs its missions on it, a coordinator each, the world reset between")
    return p


def _config(args) -> dict:
    return {"base_mission": mission_label(args.base_mission), "sets": args.sets,
            "seed": args.seed, "min_goals": args.min_goals, "max_goals": args.max_goals,
            "failures": args.failures, "window": [float(x) for x in args.window],
            "replan_success": args.replan_success, "replan_attempts": args.replan_attempts,
            "central_failure": args.central_failure,
            "speed_factor": args.speed_factor, "modes": list(args.modes)}


def load_runs(path: str) -> Optional[dict]:
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and isinstance(data.get("runs"), dict) else None


def pending_runs(sets: int, runs: int, modes: Sequence[str], done: Dict[str, dict]) -> List[Tuple[int, str, int]]:
    """(set index, mode, run) not in ``done``, run-major so an interrupted
    experiment has every set at some runs rather than some sets at every run."""
    return [(i, m, r) for r in range(runs) for i in range(sets) for m in modes if run_key(i, m, r) not in done]


def main(argv: Optional[Sequence[str]] = None, runner: Optional[Runner] = None,
         stdout: TextIO = sys.stdout, stderr: TextIO = sys.stderr) -> int:
    args = cli.parse(build_parser(), argv)
    report, stdout = stdout, (stderr if args.json else stdout)   # --json: only the JSON line on stdout
    args.modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    bad = [m for m in args.modes if m not in MODES]
    if (bad or not args.modes or args.sets < 1 or args.runs < 1 or args.jobs < 1 or args.failures < 0
            or args.replan_attempts < 1
            or not 0.0 <= args.replan_success <= 1.0 or not 0.0 <= args.central_failure <= 1.0
            or not 0.0 <= args.window[0] <= args.window[1] <= 1.0 or args.speed_factor < 0
            or not 1 <= args.min_goals <= args.max_goals or args.run_timeout <= 0):
        stderr.write("experiment_failures: bad arguments (modes %s, probabilities in [0, 1], "
                     "0 <= window lo <= hi <= 1, counts >= 1)\n" % ",".join(MODES))
        return cli.EXIT_BAD_INPUT
    if not args.base_mission:
        stderr.write("experiment_failures: no --base-mission and dhrta_pddl not found (source a setup.bash)\n")
        return cli.EXIT_BAD_INPUT
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    if runner is None:
        runner = SubprocessRunner() if args.graph_per_run else GraphRunner(args.base_mission, os.path.join(out, "graphs"))
    runs_path = os.path.join(out, "runs.json")
    config = _config(args)
    done: Dict[str, dict] = {}
    old = load_runs(runs_path)
    if old is not None and not args.resume:
        stderr.write("experiment_failures: %s exists; --resume to keep its runs, or another --out\n" % runs_path)
        return cli.EXIT_BAD_INPUT
    if old is not None:
        if {k: old.get("config", {}).get(k) for k in CONFIG_KEYS} != {k: config[k] for k in CONFIG_KEYS}:
            stderr.write("experiment_failures: --resume: %s was made with other settings %s\n"
                         % (runs_path, json.dumps(old.get("config"), sort_keys=True)))
            return cli.EXIT_BAD_INPUT
        done = dict(old["runs"])
    try:
        set_paths = write_goal_sets(args.base_mission, os.path.join(out, "missions"), args.sets, args.seed,
                                    args.min_goals, args.max_goals)
    except (OSError, ValueError) as exc:
        stderr.write("experiment_failures: goal sets: %s\n" % exc)
        return cli.EXIT_BAD_INPUT
    from dhrta.mission.model import load_mission
    totals = [len(load_mission(p).goals) for p in set_paths]
    todo = pending_runs(args.sets, args.runs, args.modes, done)
    stdout.write("experiment_failures: %d sets (%s goals), %d run(s) x %d mode(s): %d mission(s) to run, "
                 "%d kept; replan success %g x %d attempt(s), %d failure(s) per run, %s, %d job(s); "
                 "out %s\n"
                 % (args.sets, "-".join(str(x) for x in (min(totals), max(totals))), args.runs, len(args.modes),
                    len(todo), len(done), args.replan_success, args.replan_attempts, args.failures,
                    "fast (lock-step)" if args.speed_factor <= 0 else "speed factor %g" % args.speed_factor,
                    args.jobs, out))
    stdout.flush()
    lock = threading.Lock()
    t0 = time.monotonic()
    wall_before = float(old.get("wall_s", 0.0)) if old else 0.0

    def save() -> None:
        records = [done[k] for k in sorted(done)]
        atomic_write(runs_path, json.dumps({"config": config, "wall_s": round(wall_before + time.monotonic() - t0, 1),
                                            "runs": done}, indent=1, sort_keys=True) + "\n")
        atomic_write(os.path.join(out, "results.csv"), to_csv(aggregate(records)))

    stopping = threading.Event()

    def one(job: Tuple[int, str, int]) -> None:
        i, mode, r = job
        if stopping.is_set():
            return
        seed = run_seed(args.seed, i, r)
        name = "%s-%s-r%d" % (set_name(i), mode, r)
        mpath = os.path.join(out, "missions", name + ".yaml")
        atomic_write(mpath, run_mission_text(set_paths[i], mode, seed, args.failures, tuple(args.window),
                                             args.replan_success, args.central_failure, args.replan_attempts))
        rdir = os.path.join(out, "runs", name)
        try:
            code, wall, msg = runner(mpath, rdir, args.speed_factor, args.run_timeout)
        except Exception as exc:   # a runner bug is recorded like a crash, never dropped
            code, wall, msg = -1, 0.0, "runner error: %r" % (exc,)
        if stopping.is_set() and code in (cli.EXIT_INTERRUPTED, -signal.SIGTERM, -signal.SIGINT):
            return   # interrupted by us: not a result, --resume runs it again
        rec = make_record(i, mode, r, seed, totals[i], code, wall, msg, read_report(rdir))
        with lock:
            done[run_key(i, mode, r)] = rec
            save()
            stdout.write("  %-26s %-10s %2d/%2d goals  %5.1f s wall%s\n"
                         % (name, rec["status"], rec["achieved"], rec["goals"], rec["wall_s"],
                            ("  (%s)" % rec["reason"]) if rec["reason"] else ""))
            stdout.flush()

    def on_signal(signum, _frame):
        raise KeyboardInterrupt("signal %d" % signum)

    handlers = {}
    if threading.current_thread() is threading.main_thread():
        handlers = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGINT)}
    interrupted = False
    pool = ThreadPoolExecutor(max_workers=args.jobs)
    try:
        futures = [pool.submit(one, j) for j in todo]
        for f in futures:
            while not f.done():
                time.sleep(0.2)
            f.result()
    except KeyboardInterrupt:
        interrupted = True
        stopping.set()
        stderr.write("experiment_failures: interrupted; stopping the missions running, keeping what is recorded\n")
        stop = getattr(runner, "stop_active", None)
        if stop is not None:
            stop()
    finally:
        pool.shutdown(wait=True)
        close = getattr(runner, "close", None)
        if close is not None:
            close()
        for s, h in handlers.items():
            signal.signal(s, h)
    with lock:
        save()
    records = [done[k] for k in sorted(done)]
    rows = aggregate(records)
    if rows:
        plot_figure7(rows, os.path.join(out, "figure7.png"),
                     "Goals achieved, %d action failure(s) per run at random times\n"
                     "replan success %g x %d attempt(s), %d run(s) per set" % (args.failures, args.replan_success, args.replan_attempts,
                                                         args.runs))
    summ = summary(records, args.sets, args.runs)
    summ["replan_success"] = args.replan_success
    summ["replan_attempts"] = args.replan_attempts
    summ["wall_s"] = round(wall_before + time.monotonic() - t0, 1)
    summ["complete_experiment"] = not interrupted and len(records) == args.sets * args.runs * len(args.modes)
    stdout.write("results: %s\n" % os.path.join(out, "results.csv"))
    stdout.flush()
    report.write(json.dumps(summ, sort_keys=True) + "\n")
    report.flush()
    return cli.EXIT_INTERRUPTED if interrupted else cli.EXIT_OK
