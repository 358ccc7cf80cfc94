"""speed_bench: ``dhrta_plan`` against a baseline version of itself, in one run.

``rosrun dhrta speed_bench --baseline SRC [--problems P.pddl ...] [--repeat N] [--timeout S]
[--central] [--out RESULTS.json]``

``SRC`` is the ``dhrta/src`` folder of another version of this package (e.g.
``git archive BASE dhrta/src | tar -x -C /tmp/base``, then ``/tmp/base/dhrta/src``).
Every problem (``NAME.pddl`` next to ``domain.pddl`` or in ``instances/`` below
it, with ``NAME_waypoints.csv`` when it exists) is planned ``N`` times by the baseline and by this version,
alternating (baseline, current, baseline, ...), so that both see the same
machine load; with ``--central`` the centralised baseline (``--mode
centralised``, this version) runs in the same rotation.  Per run: the wall time
of the child, its CPU time (user + system, with the planner workers it reaps),
the tool's ``time_s`` breakdown, makespan and validity.  Reported per problem:
the medians and the ratios current / baseline (wall, CPU, each ``time_s`` part)
and current / centralised; the load average before and after.  The last stdout
line is the whole result as JSON.  Timings are not checks: nothing here fails on
a slow run (exit 0 whenever the benchmark ran, 2 for bad input).

No ROS here: the script in ``scripts/`` only calls :func:`main`.
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from typing import Dict, List, Optional, Sequence

from dhrta.util import cli
from dhrta.util.paths import package_parent

PARTS = ("startup", "allocation", "planning", "validation", "total")


def run_once(src: str, domain: str, problem: str, waypoints: Optional[str], out: str, timeout_s: float,
             mode: str = "dhrta", extra: Sequence[str] = ()) -> Dict:
    """One ``dhrta_plan`` child with the package at ``src`` first on the path:
    ``{"wall_s", "cpu_s", "exit", "time_s", "makespan", "valid"}``."""
    argv = [sys.executable, "-m", "dhrta.planning.plan_tool", "--domain", domain, "--problem", problem,
            "--out", out, "--mode", mode, "--timeout", repr(float(timeout_s)), "--json"] + list(extra)
    if waypoints:
        argv += ["--waypoints", waypoints]
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([src] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    t0 = time.monotonic()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
    stdout, _ = proc.communicate()
    wall = time.monotonic() - t0
    # the child was reaped by communicate(); its rusage (and its reaped workers') is in ours
    summary: Dict = {}
    lines = [l for l in stdout.decode(errors="replace").splitlines() if l.strip()]
    if lines:
        try:
            summary = json.loads(lines[-1])
        except ValueError:
            summary = {}
    return {"wall_s": wall, "exit": proc.returncode, "time_s": summary.get("time_s") or {},
            "makespan": summary.get("makespan"), "valid": bool(summary.get("valid"))}


def _cpu_children() -> float:
    import resource
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _median(xs: List[float]) -> Optional[float]:
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def _ratio(a: Optional[float], b: Optional[float]) -> Optional[float]:
    return None if a is None or not b else a / b


def summarise(runs: List[Dict]) -> Dict:
    """Medians of a list of :func:`run_once` results."""
    out = {"wall_s": _median([r["wall_s"] for r in runs]), "cpu_s": _median([r["cpu_s"] for r in runs]),
           "valid": sum(1 for r in runs if r["valid"]), "runs": len(runs),
           "makespan": sorted({round(r["makespan"], 3) for r in runs if r["valid"] and r["makespan"] is not None})}
    out["time_s"] = {p: _median([r["time_s"].get(p) for r in runs]) for p in PARTS}
    return out


def find(problems: Sequence[str]) -> List[Dict]:
    out = []
    for p in problems:
        p = os.path.abspath(p)
        here = os.path.dirname(p)
        # domain.pddl next to the problem (make_problems), or above instances/ (IPC)
        domain = next((d for d in (os.path.join(here, "domain.pddl"),
                                   os.path.join(os.path.dirname(here), "domain.pddl")) if os.path.isfile(d)), None)
        wp = p[:-len(".pddl")] + "_waypoints.csv"
        if not p.endswith(".pddl") or not os.path.isfile(p) or domain is None:
            raise ValueError(f"{p}: not a problem file with a domain.pddl next to it or one folder up")
        out.append({"name": os.path.basename(os.path.dirname(domain)) + "/" + os.path.basename(p)[:-5], "problem": p, "domain": domain,
                    "waypoints": wp if os.path.isfile(wp) else None})
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = cli.make_parser("speed_bench", __doc__.split("\n\n")[0],
                         cli.exit_codes((cli.EXIT_OK, "the benchmark ran (timings are not checks)"),
                                        (cli.EXIT_BAD_INPUT, "bad usage or bad input (the baseline folder, a "
                                                             "problem file)")))
    ap.add_argument("--baseline", required=True, help="the dhrta/src folder of the baseline version")
    ap.add_argument("--problems", nargs="+", required=True, help="problem files (domain.pddl next to them)")
    ap.add_argument("--repeat", type=int, default=5, help="runs per version and problem (default 5)")
    ap.add_argument("--timeout", type=float, default=60.0, help="dhrta_plan --timeout (default 60)")
    ap.add_argument("--central", action="store_true", help="also run --mode centralised in the rotation")
    ap.add_argument("--central-planner", default="kairos-first", help="the centralised planner (default kairos-first)")
    ap.add_argument("--work", default=None, help="output folder of the runs (default: a temporary one)")
    ap.add_argument("--out", help="write the JSON result here too")
    a = ap.parse_args(None if argv is None else list(argv))
    base = os.path.abspath(a.baseline)
    if not os.path.isfile(os.path.join(base, "dhrta", "planning", "plan_tool.py")):
        print(f"speed_bench: error: {base} has no dhrta/planning/plan_tool.py", file=sys.stderr)
        return cli.EXIT_BAD_INPUT
    try:
        probs = find(a.problems)
    except ValueError as exc:
        print(f"speed_bench: error: {exc}", file=sys.stderr)
        return cli.EXIT_BAD_INPUT
    import tempfile
    work = a.work or tempfile.mkdtemp(prefix="speed_bench.")
    cur = package_parent()
    versions = [("baseline", base, "dhrta", ()), ("current", cur, "dhrta", ())]
    if a.central:
        versions.append(("centralised", cur, "centralised", ("--planner", a.central_planner)))
    result = {"baseline": base, "current": cur, "repeat": a.repeat, "timeout_s": a.timeout,
              "load_before": list(os.getloadavg()), "problems": []}
    for p in probs:
        runs: Dict[str, List[Dict]] = {v[0]: [] for v in versions}
        for i in range(a.repeat):
            for name, src, mode, extra in versions:
                out = os.path.join(work, p["name"].replace("/", "_"), f"{name}{i}")
                c0 = _cpu_children()
                r = run_once(src, p["domain"], p["problem"], p["waypoints"], out, a.timeout, mode, extra)
                r["cpu_s"] = _cpu_children() - c0
                runs[name].append(r)
        row = {"name": p["name"], **{k: summarise(v) for k, v in runs.items()}}
        b, c = row["baseline"], row["current"]
        row["current/baseline"] = {"wall": _ratio(c["wall_s"], b["wall_s"]), "cpu": _ratio(c["cpu_s"], b["cpu_s"]),
                                   **{p_: _ratio(c["time_s"][p_], b["time_s"][p_]) for p_ in PARTS}}
        if a.central:
            z = row["centralised"]
            row["current/centralised"] = {"wall": _ratio(c["wall_s"], z["wall_s"]),
                                          "cpu": _ratio(c["cpu_s"], z["cpu_s"])}
        result["problems"].append(row)
        _print_row(row, a.central)
    result["load_after"] = list(os.getloadavg())
    print("load average before %s, after %s" % (
        " ".join("%.1f" % x for x in result["load_before"]), " ".join("%.1f" % x for x in result["load_after"])))
    text = json.dumps(result, separators=(",", ":"))
    if a.out:
        with open(a.out, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
    print(text)
    return 0


def _f(x, fmt="%.3f") -> str:
    return "-" if x is None else fmt % x


def _print_row(row: Dict, central: bool) -> None:
    c = row["current"]
    r = row["current/baseline"]
    print("%s: median of %d runs" % (row["name"], c["runs"]))
    print("  %-12s %7s %7s %s  valid  makespan" % ("", "wall", "cpu", " ".join("%10s" % p for p in PARTS)))
    for name in ("baseline", "current") + (("centralised",) if central else ()):
        s = row[name]
        print("  %-12s %7s %7s %s  %d/%d  %s" % (name, _f(s["wall_s"]), _f(s["cpu_s"]),
                                              " ".join("%10s" % _f(s["time_s"][p]) for p in PARTS),
                                              s["valid"], s["runs"], s["makespan"]))
    print("  %-12s %7s %7s %s" % ("cur/base", _f(r["wall"]), _f(r["cpu"]),
                                   " ".join("%10s" % _f(r[p]) for p in PARTS)))
    if central:
        z = row["current/centralised"]
        print("  %-12s %7s %7s" % ("cur/central", _f(z["wall"]), _f(z["cpu"])))
    sys.stdout.flush()


if __name__ == "__main__":
    sys.exit(main())
