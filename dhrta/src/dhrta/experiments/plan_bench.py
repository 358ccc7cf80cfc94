"""plan_bench: DHRTA+TP against centralised temporal planning on a problem suite.

``rosrun dhrta plan_bench DIR [--planner P] [--central-planner C] [--timeout S] [--out OUT] [--json]``

DIR holds ``domain.pddl`` and either ``pNN.pddl`` with ``pNN_waypoints.csv`` (as
written by ``make_problems``; also any ``NAME.pddl`` with its ``NAME_waypoints.csv``)
or, in the IPC layout, ``instances/instance-N.pddl``. For every problem both
modes run, one after the other (never at the same time, so neither steals the
other's cores), under the same budget ``S``, through the ``dhrta_plan`` tool as a
child process::

    <python> -m dhrta.planning.plan_tool --domain D --problem P --out OUT [--waypoints W]
             --mode dhrta --planner P --fallback-planner C --timeout S --json
    <python> -m dhrta.planning.plan_tool ... --mode centralised --planner C --timeout S --json

The centralised baseline ``C`` (default ``kairos-first``: ``kairos solve
--no-anytime``) is also dhrta's planner for the goals it plans centrally (not
decomposable, or left unsolved by the robots). ``kairos-first`` runs Kairos on
one thread (``--threads 1 --seed 0``, reproducible), while dhrta plans two
robots at once on a 2-core machine; Kairos on every core is a template, e.g.
``--central-planner "kairos solve {domain} {problem} --no-anytime --threads 2
--seed 0 --timeout 57"`` (docs/foreign_domains.md compares both).

whose last stdout line is its JSON summary. A run counts as *solved* only
when the tool says so and its merged plan ``OUT/plan.txt`` exists and parses;
*valid* only when, in addition, the tool says it is valid and an independent
check of ``OUT/plan.txt`` against the input problem by VAL and by ``kairos
validate`` agrees (both verdicts are in the row's ``validation``). The
makespan is read from that plan file and reported only for valid runs (an
invalid or missing plan counts as unsolved, never as a number).

The time of a run is the tool's own end-to-end ``time_s.total``; the wall time
of the child (interpreter start-up included) is reported next to it.

Output: a table, then as the LAST stdout line one JSON object::

    {"planner", "central_planner", "timeout_s", "problems", "modes": {mode: {"solved", "valid"}},
     "both_valid", "geomean_makespan_ratio", "geomean_time_ratio",
     "geomean_wall_ratio", "total_wall_s": {mode: S}, "total_wall_ratio",
     "not_decomposable": {"problems", "goals", "central_fallback_used"}, "per_problem": [...]}

ratios being dhrta / centralised, geometric means over the problems that both
modes solved validly (null when there is none); the total wall ratio is over
every problem, and every row has its own wall ratio. Exit status: 0 when the
benchmark ran (whatever the planners did), 2 for bad input.

No rospy here: the script in ``scripts/`` only calls :func:`main`.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import threading
import tempfile
import time
from typing import Callable, Dict, List, Optional, Sequence

from dhrta.util.fsutil import atomic_write
from dhrta.util.paths import package_parent
from dhrta.planning.plan import PlanParseError, parse_plan, plan_makespan
from dhrta.util.process import run_child, tail
from dhrta.planning.validate import validate_plan
from dhrta.util import cli

MODES = ("dhrta", "centralised")
_PROBLEM = re.compile(r"^p(\d+)\.pddl$")

#: runner(domain, problem, waypoints_or_None, mode, planner, timeout_s, out_dir) -> dict
Runner = Callable[[str, str, Optional[str], str, str, float, str], dict]
#: validator(domain, problem, plan_file) -> (valid, message[, {"val": ..., "kairos": ...}])
Validator = Callable[[str, str, str], "tuple"]


def _package_root() -> str:
    """Directory that contains the ``dhrta`` package (for the child's PYTHONPATH)."""
    return package_parent()


def tool_deadline(timeout_s: float) -> float:
    """Hard deadline for one ``dhrta_plan`` run with planner budget ``timeout_s``.

    The tool plans robots in a pool sized to the cores, so several budgets may
    pass one after the other; the deadline only guards against a hung tool.
    """
    return 6.0 * timeout_s + 60.0


def run_plan_tool(domain: str, problem: str, waypoints: Optional[str], mode: str, planner: str,
                  timeout_s: float, out_dir: str, fallback_planner: Optional[str] = None) -> dict:
    """The default runner: ``dhrta_plan`` as a child process with a hard deadline.

    Returns the tool's JSON summary plus ``_wall_s``, ``_exit`` and, when the
    summary is missing, ``_error`` (with the stderr tail).
    """
    argv = [sys.executable, "-m", "dhrta.planning.plan_tool", "--domain", domain, "--problem", problem,
            "--out", out_dir, "--mode", mode, "--planner", planner, "--timeout", repr(float(timeout_s)), "--json"]
    if fallback_planner and mode == "dhrta":
        argv[-1:-1] = ["--fallback-planner", fallback_planner]
    if waypoints:
        argv[argv.index("--mode"):argv.index("--mode")] = ["--waypoints", waypoints]
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([_package_root()] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    log_dir = out_dir + ".log"
    res = run_child(argv, tool_deadline(timeout_s), log_dir, label="dhrta_plan", env=env)
    summary: dict = {}
    lines = [l for l in res.stdout.splitlines() if l.strip()]
    if lines:
        try:
            parsed = json.loads(lines[-1])
            if isinstance(parsed, dict):
                summary = parsed
        except ValueError:
            pass
    if not summary:
        why = res.error or ("timed out after %.0f s" % tool_deadline(timeout_s) if res.timed_out else
                            "no JSON summary on the last stdout line (exit %s)" % res.returncode)
        summary["_error"] = why + (": " + tail(res.stderr, 10) if res.stderr.strip() else "")
    summary["_wall_s"] = res.time_s
    summary["_exit"] = res.returncode
    return summary


def _default_validator(domain: str, problem: str, plan_file: str):
    """``(valid, message, {"val": ..., "kairos": ...})``: VAL and kairos must both accept."""
    v = validate_plan(domain, problem, plan_file, timeout_s=120.0)
    return v.valid, v.message, v.to_json()


def _warn_if_val_missing(stderr, prog: str) -> None:
    """Say loudly, before anything runs, that without VAL no plan will count as valid."""
    from dhrta.planning.validate import VAL_MISSING, val_bin_dir
    if val_bin_dir() is None:
        stderr.write("%s: WARNING: %s; every plan will count as unsolved\n" % (prog, VAL_MISSING % sys.executable))


_INSTANCE = re.compile(r"^instance-(\d+)\.pddl$")


def find_problems(suite_dir: str) -> List[dict]:
    """The suite's problems with waypoints and goal counts: in the IPC layout
    ``instances/instance-N.pddl`` (numeric order); else ``pNN.pddl`` and any
    ``NAME.pddl`` that has a ``NAME_waypoints.csv`` (``make_problems --robots``)."""
    inst = os.path.join(suite_dir, "instances")
    if os.path.isdir(inst):
        found = []
        for name in os.listdir(inst):
            m = _INSTANCE.match(name)
            if m:
                found.append({"name": name[:-5], "index": int(m.group(1)), "problem": os.path.join(inst, name),
                              "waypoints": None, "goals": None})
        return sorted(found, key=lambda p: p["index"])
    goals: Dict[str, int] = {}
    meta = os.path.join(suite_dir, "suite.json")
    if os.path.isfile(meta):
        try:
            with open(meta) as f:
                for entry in json.load(f).get("problems", []):
                    goals[entry["problem"]] = int(entry["goals"])
        except (OSError, ValueError, KeyError, TypeError):
            pass
    found = []
    for name in os.listdir(suite_dir):
        m = _PROBLEM.match(name)
        stem = name[:-5]
        wp = os.path.join(suite_dir, stem + "_waypoints.csv")
        if m or (name.endswith(".pddl") and name != "domain.pddl" and os.path.isfile(wp)):
            found.append({"name": stem, "index": int(m.group(1)) if m else 10 ** 9,
                          "problem": os.path.join(suite_dir, name),
                          "waypoints": wp if os.path.isfile(wp) else None, "goals": goals.get(name)})
    return sorted(found, key=lambda p: (p["index"], p["name"]))


def _goal_count(summary: dict) -> Optional[int]:
    g = summary.get("goals")
    if isinstance(g, bool):
        return None
    if isinstance(g, int):
        return g
    if isinstance(g, (list, dict)):
        return len(g)
    return None


def _number(x) -> Optional[float]:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return None
    return float(x)


def evaluate_run(domain: str, problem: str, summary: dict, out_dir: str, validator: Validator) -> dict:
    """One mode's row: solved/valid/makespan/time, checked against the plan file itself."""
    nd = summary.get("not_decomposable")
    fb = summary.get("fallback")
    row = {"solved": False, "valid": False, "makespan": None, "time_s": None, "wall_s": _number(summary.get("_wall_s")),
           "tool_makespan": _number(summary.get("makespan")), "exit": summary.get("_exit"), "message": "",
           "not_decomposable": nd.get("goals", 0) if isinstance(nd, dict) else 0,
           "fallback": bool(isinstance(fb, dict) and fb.get("used") and fb.get("valid"))}
    times = summary.get("time_s")
    if isinstance(times, dict):
        row["time_s"] = _number(times.get("total"))
    elif _number(times) is not None:
        row["time_s"] = _number(times)
    if "_error" in summary:
        row["message"] = summary["_error"]
        return row
    plan_file = os.path.join(out_dir, "plan.txt")
    actions = None
    if summary.get("solved") is True and os.path.isfile(plan_file):
        try:
            with open(plan_file, encoding="utf-8", errors="replace") as f:
                actions = parse_plan(f.read(), plan_file)
        except (OSError, PlanParseError) as exc:
            row["message"] = "unreadable merged plan: %s" % exc
    elif summary.get("solved") is True:
        row["message"] = "tool says solved but wrote no %s" % plan_file
    else:
        row["message"] = "not solved" + (": %s" % summary["unallocated"] if summary.get("unallocated") else "")
    if not actions:
        if actions == []:
            row["message"] = "empty merged plan"
        return row
    row["solved"] = True
    if summary.get("valid") is not True:
        row["message"] = "the tool did not validate its merged plan"
        return row
    verdict = validator(domain, problem, plan_file)
    ok, message = verdict[0], verdict[1]
    if len(verdict) > 2:
        row["validation"] = verdict[2]
    if not ok:
        row["message"] = "validation rejects the merged plan: %s" % tail(message, 3)
        return row
    row["valid"] = True
    row["makespan"] = plan_makespan(actions)
    return row


def _geomean(values: Sequence[float]) -> Optional[float]:
    vals = [v for v in values if v is not None and v > 0 and math.isfinite(v)]
    if not vals or len(vals) != len(values):
        return None
    return math.exp(sum(math.log(v) for v in vals) / len(vals))


def _ratio(a: Optional[float], b: Optional[float]) -> Optional[float]:
    if a is None or b is None or b <= 0 or a <= 0:
        return None
    return a / b


def summarise(rows: List[dict], planner: str, timeout_s: float, central_planner: Optional[str] = None) -> dict:
    """The final JSON object from the per-problem rows."""
    both = [r for r in rows if all(r[m]["valid"] for m in MODES)]
    for r in rows:
        ok = r in both
        r["makespan_ratio"] = _ratio(r["dhrta"]["makespan"], r["centralised"]["makespan"]) if ok else None
        r["time_ratio"] = _ratio(r["dhrta"]["time_s"], r["centralised"]["time_s"]) if ok else None
        r["wall_ratio"] = _ratio(r["dhrta"]["wall_s"], r["centralised"]["wall_s"])
    walls = {m: sum(r[m]["wall_s"] or 0.0 for r in rows) for m in MODES}
    return {
        "planner": planner,
        "central_planner": central_planner or planner,
        "timeout_s": timeout_s,
        "total_wall_s": walls,
        "total_wall_ratio": _ratio(walls["dhrta"], walls["centralised"]),
        "not_decomposable": {"problems": sum(1 for r in rows if r["dhrta"].get("not_decomposable")),
                             "goals": sum(r["dhrta"].get("not_decomposable") or 0 for r in rows),
                             "central_fallback_used": sum(1 for r in rows if r["dhrta"].get("fallback"))},
        "problems": len(rows),
        "modes": {m: {"solved": sum(1 for r in rows if r[m]["solved"]),
                      "valid": sum(1 for r in rows if r[m]["valid"])} for m in MODES},
        "both_valid": len(both),
        "geomean_makespan_ratio": _geomean([r["makespan_ratio"] for r in both]),
        "geomean_time_ratio": _geomean([r["time_ratio"] for r in both]),
        "geomean_wall_ratio": _geomean([r["wall_ratio"] for r in both]),
        "per_problem": rows,
    }


def _fmt(x, spec="%.1f") -> str:
    return "-" if x is None else spec % x


def format_table(rows: List[dict]) -> str:
    fmt = "%-11s %5s | %-10s %8s %7s %6s %5s %8s | %-10s %8s %7s %6s %5s | %6s %6s %6s"
    head = fmt % ("problem", "goals", "dhrta ms", "time", "wall", "solved", "valid", "fallback",
                  "central ms", "time", "wall", "solved", "valid", "ms x", "time x", "wall x")
    out = [head, "-" * len(head)]
    for r in rows:
        cells = []
        for m in MODES:
            c = r[m]
            cells += [_fmt(c["makespan"]), _fmt(c["time_s"], "%.2f"), _fmt(c["wall_s"], "%.2f"),
                      "yes" if c["solved"] else "no", "yes" if c["valid"] else "no"]
            if m == "dhrta":
                nd = c.get("not_decomposable") or 0
                cells.append(("nd %d" % nd if nd else "central") if c.get("fallback") else ("nd %d" % nd if nd else "-"))
        out.append(fmt % tuple(
            [r["problem"], _fmt(r.get("goals"), "%d")] + cells +
            [_fmt(r.get("makespan_ratio"), "%.3f"), _fmt(r.get("time_ratio"), "%.3f"),
             _fmt(r.get("wall_ratio"), "%.3f")]))
    return "\n".join(out)


def run_bench(suite_dir: str, planner: str = "portfolio", timeout_s: float = 60.0, work_dir: Optional[str] = None,
              runner: Runner = run_plan_tool, validator: Validator = _default_validator,
              problems: Optional[Sequence[str]] = None, log=None, central_planner: Optional[str] = None) -> dict:
    """Run both modes on every problem of ``suite_dir``; returns the summary object.
    dhrta plans with ``planner``; centralised (and dhrta's central fallback, so that
    both have the same planner for the whole problem) with ``central_planner``
    (default: ``planner``)."""
    central_planner = central_planner or planner
    if runner is run_plan_tool:
        import functools
        runner = functools.partial(run_plan_tool, fallback_planner=central_planner)
    domain = os.path.join(suite_dir, "domain.pddl")
    found = find_problems(suite_dir)
    if problems:
        found = [p for p in found if p["name"] in set(problems)]
    work_dir = work_dir or tempfile.mkdtemp(prefix="plan_bench-")
    rows = []
    for p in found:
        row = {"problem": p["name"], "goals": p["goals"]}
        for mode in MODES:
            out_dir = os.path.join(work_dir, p["name"], mode)
            t0 = time.monotonic()
            try:
                summary = runner(domain, p["problem"], p["waypoints"], mode,
                                 planner if mode == "dhrta" else central_planner, timeout_s, out_dir)
            except Exception as exc:  # one broken run must not lose the benchmark
                summary = {"_error": "%s: %s" % (type(exc).__name__, exc)}
            if not isinstance(summary, dict):
                summary = {"_error": "runner returned %r" % (summary,)}
            summary.setdefault("_wall_s", time.monotonic() - t0)
            row[mode] = evaluate_run(domain, p["problem"], summary, out_dir, validator)
            if row.get("goals") is None:
                row["goals"] = _goal_count(summary)
            if log:
                c = row[mode]
                log("%s %-11s solved=%s valid=%s makespan=%s time=%s %s" % (
                    p["name"], mode, c["solved"], c["valid"], _fmt(c["makespan"]), _fmt(c["time_s"], "%.2f"),
                    c["message"]))
        rows.append(row)
    result = summarise(rows, planner, timeout_s, central_planner)
    result["work_dir"] = work_dir
    return result


def main(argv: Optional[Sequence[str]] = None, runner: Runner = run_plan_tool,
         validator: Validator = _default_validator, stdout=None, stderr=None) -> int:
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    ap = cli.make_parser(
        "plan_bench", __doc__.split("\n\n")[0],
        cli.exit_codes((cli.EXIT_OK, "every problem was run in both modes (whatever each run achieved: see the "
                                     "table)"),
                       (cli.EXIT_BAD_INPUT, "bad usage or bad input (no domain.pddl or problems in DIR, "
                                            "--timeout <= 0, unwritable --out)"),
                       (cli.EXIT_INTERRUPTED, "interrupted (SIGINT/SIGTERM); the running dhrta_plan is stopped")),
        "outputs (OUT):\n"
        "  results.json            the summary (per problem and mode, the ratios), as the JSON line\n"
        "  runs/<problem>/<mode>/  the dhrta_plan output of every run (+ .log/ its stdout, stderr)",
        json_help="stdout is only the JSON summary (the table goes to stderr); without it the table, the "
                  "totals, then the JSON summary as the last line")
    ap.add_argument("dir", help="suite directory: domain.pddl with pNN.pddl (+ pNN_waypoints.csv), or the "
                                "IPC layout domain.pddl + instances/instance-N.pddl")
    ap.add_argument("--planner", default="portfolio", help="dhrta's planner (name or template)")
    ap.add_argument("--central-planner", default="kairos-first",
                    help="the centralised baseline's planner, also dhrta's central fallback (default "
                         "kairos-first: `kairos solve --no-anytime`, one thread; Kairos on more cores: "
                         "a template with --threads N)")
    cli.add_timeout(ap, 60.0, "each run, both modes")
    cli.add_out(ap, required=False, contents="results.json and runs/ (see below)",
                default_text="a new temporary folder")
    ap.add_argument("--problems", nargs="*", help="only these problems (e.g. p01 p02)")
    args = cli.parse(ap, argv)
    human = stderr if args.json else stdout   # --json: only the JSON line on stdout
    if not os.path.isfile(os.path.join(args.dir, "domain.pddl")):
        stderr.write("plan_bench: %s has no domain.pddl\n" % args.dir)
        return cli.EXIT_BAD_INPUT
    if not find_problems(args.dir):
        stderr.write("plan_bench: %s has no pNN.pddl problems (nor instances/instance-N.pddl)\n" % args.dir)
        return cli.EXIT_BAD_INPUT
    if not (args.timeout > 0):
        stderr.write("plan_bench: --timeout must be positive\n")
        return cli.EXIT_BAD_INPUT
    if validator is _default_validator:
        _warn_if_val_missing(stderr, "plan_bench")
    results_path, work_dir = None, None
    if args.out and args.out.endswith(".json") and not os.path.isdir(args.out):
        # the old --out FILE.json (docs of earlier measurements): that file, the runs in a temporary folder
        cli.warn_deprecated("plan_bench", "--out FILE.json", "--out is a folder (OUT/results.json, OUT/runs/)",
                            stderr)
        results_path = os.path.abspath(args.out)
        if not os.path.isdir(os.path.dirname(results_path)) or not os.access(os.path.dirname(results_path),
                                                                              os.W_OK):
            stderr.write("plan_bench: cannot write %s\n" % args.out)
            return cli.EXIT_BAD_INPUT
    else:
        out = os.path.abspath(args.out) if args.out else tempfile.mkdtemp(prefix="plan_bench-")
        try:
            os.makedirs(os.path.join(out, "runs"), exist_ok=True)
        except OSError as exc:
            stderr.write("plan_bench: cannot write %s: %s\n" % (out, exc.strerror or exc))
            return cli.EXIT_BAD_INPUT
        if not os.access(out, os.W_OK):
            stderr.write("plan_bench: cannot write %s\n" % out)
            return cli.EXIT_BAD_INPUT
        results_path, work_dir = os.path.join(out, "results.json"), os.path.join(out, "runs")

    def log(line):
        stderr.write(line + "\n")
        stderr.flush()

    if threading.current_thread() is threading.main_thread():
        # SIGTERM becomes SystemExit, so the running dhrta_plan child (its own
        # session) is killed by run_child instead of being orphaned.
        cli.interrupt_exits()

    result = run_bench(args.dir, args.planner, args.timeout, work_dir=work_dir, runner=runner,
                       validator=validator, problems=args.problems, log=log, central_planner=args.central_planner)
    human.write(format_table(result["per_problem"]) + "\n")
    m = result["modes"]
    human.write("dhrta: %d/%d solved, %d valid; centralised: %d/%d solved, %d valid; "
                "geomean makespan ratio %s, time ratio %s (over %d problems both solved validly)\n" % (
                     m["dhrta"]["solved"], result["problems"], m["dhrta"]["valid"], m["centralised"]["solved"],
                     result["problems"], m["centralised"]["valid"], _fmt(result["geomean_makespan_ratio"], "%.3f"),
                     _fmt(result["geomean_time_ratio"], "%.3f"), result["both_valid"]))
    nd = result["not_decomposable"]
    human.write("total wall time: dhrta %.1f s, centralised %.1f s, ratio %s; not decomposable: %d goals in %d "
                "problems; central fallback used on %d\n" % (
                     result["total_wall_s"]["dhrta"], result["total_wall_s"]["centralised"],
                     _fmt(result["total_wall_ratio"], "%.3f"), nd["goals"], nd["problems"],
                     nd["central_fallback_used"]))
    text = json.dumps(result, sort_keys=True)
    atomic_write(results_path, json.dumps(result, indent=2, sort_keys=True) + "\n")
    human.write("results: %s\n" % results_path)
    human.flush()
    stdout.write(text + "\n")
    stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
