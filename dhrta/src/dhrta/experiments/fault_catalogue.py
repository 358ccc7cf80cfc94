"""``fault_catalogue``: run a catalogue of bad inputs and faults against the whole
system and say, per case, whether it gave a clear error, hung, lost goals a capable
robot could have achieved, or left processes behind.

Usage: ``rosrun dhrta fault_catalogue --out DIR [--cases NAME,...] [--json]``

Each case runs the real tools (``run_mission`` with its own loopback master, or
``dhrta_plan``) in a session of its own under ``DIR/<case>/``, with a wall-clock
bound; afterwards every process of that session, or naming that folder, still
alive is a leak.  Three kinds of case:

* bad input (YAML values, a waypoint at 1.0e12, zero energy, max_pitch beyond the
  simulator's limit, duplicates, bad names, an unknown PDDL requirement): must be
  refused at once, exit 2, with a message naming the item;
* a broken part (an unreachable waypoint, a planner that lies, hangs, or fails on
  one goal): the mission runs; only the goals no capable robot can achieve may be
  lost, each with its reason;
* a fault mid-mission (a node killed by its PID, SIGINT, a finished mission run
  again): the run ends within its bound, and the same command again completes it
  without losing or repeating a goal.

The table's columns: case, clear error (yes/no and the message's first line),
hang (the run passed its bound), goals lost that a capable robot could achieve,
leaked processes.  ``--json`` prints the summary as one JSON object.

``--fake-planner KIND ...`` is the planner the cases hand to ``run_mission
--planner`` (a command template): ``lie ROBOT DOMAIN PROBLEM`` (kairos' plan, without
its last goal action for ROBOT's problem: well-formed, not a solution), ``hang
DOMAIN PROBLEM``, ``poison ROBOT WAYPOINT DOMAIN PROBLEM`` (no plan for ROBOT's
problem while it has a goal at WAYPOINT, else kairos' plan).
"""
from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
import xmlrpc.client
from dataclasses import asdict, dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from dhrta.util import cli, paths

__all__ = ["main", "leftover_processes", "CASES"]

CALLER = "/fault_catalogue"
#: goal-free actions of our domain (a goal action is anything else)
MOVES = ("navigation", "recharge", "broadcast")


# ---------------------------------------------------------------------------
# processes


def leftover_processes(session: int, marker: str) -> List[Tuple[int, str]]:
    """(pid, command line) of the live processes, but this one, in process session
    ``session`` or whose command line names ``marker`` (a run's folder: its
    planners' problem files are there)."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit() or int(d) == os.getpid():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            with open("/proc/%s/cmdline" % d, "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace").strip()
        except (OSError, IndexError):
            continue
        if fields[0] == "Z":
            continue
        if int(fields[3]) == session or (marker and marker in cmd):
            out.append((int(d), cmd[:160]))
    return out


@dataclass
class Run:
    """One tool run: its exit status, output, wall time; ``hang``: it passed its bound."""
    rc: Optional[int]
    stdout: str
    stderr: str
    wall_s: float
    hang: bool
    leaks: List[Tuple[int, str]]


class Runner:
    """Starts a tool in a session of its own and watches it."""

    def __init__(self, argv: Sequence[str], case_dir: str, env: Optional[dict] = None):
        self.case_dir = case_dir
        self.t0 = time.monotonic()
        self.out_path = os.path.join(case_dir, "run%d.log" % len([n for n in os.listdir(case_dir)
                                                                  if n.startswith("run")]))
        self.out = open(self.out_path, "w+")
        self.err = open(self.out_path + ".err", "w+")
        self.proc = subprocess.Popen(list(argv), stdout=self.out, stderr=self.err, text=True,
                                     start_new_session=True, env=env)

    def first_line(self, seconds: float) -> str:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            with open(self.out_path) as f:
                line = f.readline()
            if line.endswith("\n") or self.proc.poll() is not None:
                return line
            time.sleep(0.1)
        return ""

    def signal(self, sig: int) -> None:
        try:
            os.killpg(self.proc.pid, sig)       # the run we started, nothing else
        except ProcessLookupError:
            pass

    def finish(self, bound: float) -> Run:
        hang = False
        try:
            self.proc.wait(timeout=max(0.0, self.t0 + bound - time.monotonic()))
        except subprocess.TimeoutExpired:
            hang = True
            self.signal(signal.SIGKILL)
            self.proc.wait()
        wall = time.monotonic() - self.t0
        end = time.monotonic() + 5.0            # a child may take a moment to see its parent gone
        leaks = leftover_processes(self.proc.pid, self.case_dir)
        while leaks and time.monotonic() < end:
            time.sleep(0.2)
            leaks = leftover_processes(self.proc.pid, self.case_dir)
        for pid, _ in leaks:                    # ours: stop them so the next case starts clean
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.out.seek(0)
        self.err.seek(0)
        res = Run(None if hang else self.proc.returncode, self.out.read(), self.err.read(), round(wall, 1),
                  hang, leaks)
        self.out.close()
        self.err.close()
        return res


# ---------------------------------------------------------------------------
# cases


@dataclass
class CaseResult:
    case: str
    what: str
    clear_error: bool
    message: str
    hang: bool
    lost: List[str] = field(default_factory=list)     # goals lost that a capable robot could achieve
    leaks: List[str] = field(default_factory=list)
    rc: List[Optional[int]] = field(default_factory=list)
    wall_s: float = 0.0
    ok: bool = False
    notes: str = ""


class Context:
    """What the cases share: the output folder, the files, the bounds."""

    def __init__(self, out: str, run_timeout: float):
        self.out = os.path.abspath(out)
        self.run_timeout = run_timeout
        self.small = os.path.join(paths.package_path("dhrta_pddl"), "missions", "small.yaml")
        self.domain = os.path.join(paths.package_path("dhrta_pddl"), "dhrta_auv.pddl")
        self.example = os.path.join(paths.package_path("dhrta_pddl"), "examples", "small.pddl")

    def case_dir(self, name: str) -> str:
        d = os.path.join(self.out, name)
        if os.path.isdir(d):
            import shutil
            shutil.rmtree(d)
        os.makedirs(d)
        return d

    def small_text(self, old: Optional[str] = None, new: str = "") -> str:
        with open(self.small, encoding="utf-8") as f:
            text = f.read()
        if old is not None:
            if old not in text:
                raise RuntimeError("small.yaml has no %r to change" % old)
            text = text.replace(old, new, 1)
        return text

    def write(self, d: str, name: str, text: str) -> str:
        path = os.path.join(d, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def run_mission(self, mission: str, d: str, *extra: str) -> List[str]:
        return ["rosrun", "dhrta", "run_mission", "--mission", mission, "--out", d,
                "--run-timeout", str(self.run_timeout)] + list(extra)

    def fake_planner(self, *words: str) -> str:
        return " ".join([sys.executable, "-m", "dhrta.experiments.fault_catalogue", "--fake-planner"] + list(words)
                        + ["{domain}", "{problem}"])


def _first_error(text: str, pattern: str, folder: str = "") -> str:
    """The first line of ``text`` matching ``pattern`` (the error naming the item), else '';
    ``folder`` (the case's, named in most messages) is written ``CASE`` and not matched."""
    for line in text.splitlines():
        line = line.replace(folder, "CASE") if folder else line
        if re.search(pattern, line):
            return line.strip()
    return ""


def _report(d: str) -> Optional[dict]:
    try:
        with open(os.path.join(d, "report", "report.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _lost(rep: Optional[dict], may_lose: Sequence[str], mission_goals: Sequence[str]) -> List[str]:
    """Goals not achieved in the report but those of ``may_lose`` (no capable robot can)."""
    if rep is None:
        return [g for g in mission_goals if g not in may_lose]
    return sorted(g for g, s in rep["goals"].items() if s["status"] != "achieved" and g not in may_lose)


def _twice(rep: Optional[dict]) -> List[str]:
    """Goal actions the report shows achieved more than once."""
    if rep is None:
        return []
    seen, twice = set(), []
    for d in rep["robots"].values():
        for a in d["executed"]:
            if a["name"] in MOVES or a.get("status") != "achieved":
                continue
            key = (a["name"], tuple(a["args"][1:2]))
            if key in seen:
                twice.append("%s %s" % key)
            seen.add(key)
    return twice


SMALL_GOALS = ["g%d" % i for i in range(1, 9)]


def _refused(name: str, what: str, r, pattern: str, d: str) -> CaseResult:
    """The verdict on a run that should have been refused: exit 2 with a message that
    names the item (``pattern``), no traceback, no hang, nothing left running."""
    msg = _first_error(r.stderr + r.stdout, pattern, d)
    clear = r.rc == 2 and bool(msg) and "Traceback" not in r.stderr
    return CaseResult(name, what, clear, msg or (r.stderr.strip().splitlines() or [""])[0], r.hang,
                      [], ["%d %s" % p for p in r.leaks], [r.rc], r.wall_s,
                      clear and not r.hang and not r.leaks)


def refusal(name: str, what: str, edit: Tuple[str, str], pattern: str) -> Callable[[Context], CaseResult]:
    """A bad mission file: refused at load, exit 2, the message names the item (``pattern``)."""
    def case(ctx: Context) -> CaseResult:
        d = ctx.case_dir(name)
        mission = ctx.write(d, "mission.yaml", ctx.small_text(*edit))
        r = Runner(ctx.run_mission(mission, d, "--fast"), d).finish(120.0)
        return _refused(name, what, r, pattern, d)
    return case


def pddl_refusal(name: str, what: str, edit: Tuple[str, str], pattern: str) -> Callable[[Context], CaseResult]:
    """A bad PDDL problem for ``dhrta_plan``: refused, exit 2, the message names the item."""
    def case(ctx: Context) -> CaseResult:
        d = ctx.case_dir(name)
        with open(ctx.example, encoding="utf-8") as f:
            text = f.read()
        if edit[0] not in text:
            raise RuntimeError("%s has no %r to change" % (ctx.example, edit[0]))
        problem = ctx.write(d, "problem.pddl", text.replace(edit[0], edit[1], 1))
        r = Runner(["rosrun", "dhrta", "dhrta_plan", "--domain", ctx.domain, "--problem", problem,
                    "--out", os.path.join(d, "plan"), "--timeout", "30"], d).finish(120.0)
        return _refused(name, what, r, pattern, d)
    return case


def broken_part(name: str, what: str, may_lose: Sequence[str], pattern: str, edit: Optional[Tuple[str, str]] = None,
                planner: Optional[Sequence[str]] = None, want_rc: Sequence[int] = (0, 1), run_timeout: float = 0.0,
                ) -> Callable[[Context], CaseResult]:
    """The mission runs with one part broken: only ``may_lose`` may be lost, with a
    message naming the fault (``pattern``, in the output or a goal's reason)."""
    def case(ctx: Context) -> CaseResult:
        d = ctx.case_dir(name)
        mission = ctx.write(d, "mission.yaml", ctx.small_text(*edit) if edit else ctx.small_text())
        extra = ["--fast"]
        if planner:
            extra += ["--planner", ctx.fake_planner(*planner)]
        argv = ctx.run_mission(mission, d, *extra)
        bound = ctx.run_timeout + 90.0
        if run_timeout:
            argv[argv.index("--run-timeout") + 1] = str(run_timeout)
            bound = run_timeout + 90.0
        r = Runner(argv, d).finish(bound)
        rep = _report(d)
        reasons = "\n".join("%s: %s" % (g, s["reason"]) for g, s in (rep or {}).get("goals", {}).items()
                            if s["status"] != "achieved")
        msg = _first_error(r.stdout + "\n" + r.stderr + "\n" + reasons, pattern, d)
        lost = _lost(rep, may_lose, SMALL_GOALS)
        twice = _twice(rep)
        clear = bool(msg) and "Traceback" not in r.stderr
        notes = "goal actions done twice: %s" % ", ".join(twice) if twice else ""
        if rep is None:
            notes = (notes + "; " if notes else "") + "no report"
        return CaseResult(name, what, clear, msg, r.hang, lost, ["%d %s" % p for p in r.leaks], [r.rc], r.wall_s,
                          clear and not r.hang and not lost and not r.leaks and not twice and r.rc in want_rc
                          and rep is not None, notes)
    return case


def _master_port(first_line: str) -> Optional[int]:
    m = re.search(r"master on localhost:(\d+)", first_line)
    return int(m.group(1)) if m else None


def _node_pid(port: int, node: str) -> Optional[int]:
    try:
        master = xmlrpc.client.ServerProxy("http://localhost:%d" % port)
        if node == "/rosmaster":
            code, _, pid = master.getPid(CALLER)
        else:
            code, _, uri = master.lookupNode(CALLER, node)
            if code != 1:
                return None
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(CALLER)
        return int(pid) if code == 1 else None
    except (OSError, xmlrpc.client.Error, ValueError):
        return None


def _achieved(d: str) -> List[str]:
    try:
        with open(os.path.join(d, "data", "goal_status.json")) as f:
            goals = json.load(f).get("goals") or {}
    except (OSError, ValueError):
        return []
    return [g for g, s in goals.items() if isinstance(s, dict) and s.get("status") == "achieved"]


def mid_mission(name: str, what: str, victim: str, pattern: str = "") -> Callable[[Context], CaseResult]:
    """A fault once a goal is achieved: ``victim`` is a node name to kill (SIGKILL, by
    its PID) or ``SIGINT`` (the whole run, as Ctrl-C).  When the run does not
    complete, the same command runs again (a resume) and must complete."""
    def case(ctx: Context) -> CaseResult:
        d = ctx.case_dir(name)
        mission = ctx.write(d, "mission.yaml", ctx.small_text())
        argv = ctx.run_mission(mission, d)
        first = Runner(argv + ["--speed-factor", "5"], d)
        port = _master_port(first.first_line(60.0))
        notes = []
        end = time.monotonic() + ctx.run_timeout
        while first.proc.poll() is None and time.monotonic() < end and not _achieved(d):
            time.sleep(0.2)
        hit = False
        if first.proc.poll() is None and port:
            if victim == "SIGINT":
                first.signal(signal.SIGINT)
                hit = True
            else:
                pid = _node_pid(port, victim)
                if pid:
                    os.kill(pid, signal.SIGKILL)
                    hit = True
                else:
                    notes.append("no PID for %s" % victim)
        else:
            notes.append("the run ended before the fault")
        runs = [first.finish(ctx.run_timeout + 90.0)]
        rep = _report(d)
        if rep is None or not rep.get("complete"):
            runs.append(Runner(argv + ["--fast"], d).finish(ctx.run_timeout + 90.0))
            rep = _report(d)
        text = "\n".join(r.stdout + "\n" + r.stderr for r in runs)
        msg = _first_error(text, pattern, d) if pattern else ""
        if not pattern:
            msg = "recovered without a restart" if len(runs) == 1 else "resumed by the second run"
        lost = _lost(rep, (), SMALL_GOALS)
        twice = _twice(rep)
        if twice:
            notes.append("goal actions done twice: %s" % ", ".join(twice))
        if not hit:
            notes.append("the fault was not injected")
        leaks = ["%d %s" % p for r in runs for p in r.leaks]
        hang = any(r.hang for r in runs)
        clear = bool(msg) and "Traceback" not in text
        return CaseResult(name, what, clear, msg, hang, lost, leaks, [r.rc for r in runs],
                          round(sum(r.wall_s for r in runs), 1),
                          hit and clear and not hang and not lost and not leaks and not twice
                          and runs[-1].rc == 0, "; ".join(notes))
    return case


def rerun_finished(ctx: Context) -> CaseResult:
    """A finished mission run again into its folder: refused (exit 2, by name), its
    report untouched; with ``--fresh`` it runs again and the old report is kept."""
    name = "rerun_finished"
    d = ctx.case_dir(name)
    mission = ctx.write(d, "mission.yaml", ctx.small_text())
    argv = ctx.run_mission(mission, d, "--fast")
    runs = [Runner(argv, d).finish(ctx.run_timeout + 90.0)]
    before = _report(d)
    runs.append(Runner(argv, d).finish(120.0))
    msg = _first_error(runs[-1].stdout + runs[-1].stderr, r"finished already", d)
    after = _report(d)
    runs.append(Runner(argv + ["--fresh"], d).finish(ctx.run_timeout + 90.0))
    try:
        with open(os.path.join(d, "data", "previous", "1", "report", "report.json")) as f:
            kept = json.load(f)
    except (OSError, ValueError):
        kept = None
    notes = []
    if before is None or not before.get("complete"):
        notes.append("the first run did not complete")
    if after != before:
        notes.append("the refused rerun changed the report")
    if kept != before:
        notes.append("--fresh did not keep the old report")
    rep = _report(d)
    lost = _lost(rep, (), SMALL_GOALS)
    clear = runs[1].rc == 2 and bool(msg)
    leaks = ["%d %s" % p for r in runs for p in r.leaks]
    hang = any(r.hang for r in runs)
    return CaseResult(name, "a finished mission run again (then --fresh)", clear, msg, hang, lost, leaks,
                      [r.rc for r in runs], round(sum(r.wall_s for r in runs), 1),
                      clear and not hang and not lost and not leaks and not notes and runs[2].rc == 0,
                      "; ".join(notes))


CASES: Dict[str, Callable[[Context], CaseResult]] = {
    "yaml_not_a_number": refusal("yaml_not_a_number", "a waypoint's x is a word",
                                 ("{name: pipe1, x: 60,", "{name: pipe1, x: sixty,"), r"pipe1|waypoints\[\d+\]\.x"),
    "yaml_negative_speed": refusal("yaml_negative_speed", "a vehicle's speed is negative",
                                   ("speed: 1.2", "speed: -1.2"), r"speed"),
    "yaml_1e12": refusal("yaml_1e12", "a waypoint at x: 1.0e12",
                         ("{name: pipe1, x: 60,", "{name: pipe1, x: 1.0e12,"), r"pipe1.*out of reach"),
    "zero_energy": refusal("zero_energy", "energy.initial: 0",
                           ("capacity: 800, initial: 800", "capacity: 800, initial: 0"), r"energy\.initial"),
    "max_pitch": refusal("max_pitch", "max_pitch: 2.0 (the simulator's limit is pi/2)",
                         ("    turning_radius: 6.0\n", "    turning_radius: 6.0\n    max_pitch: 2.0\n"),
                         r"max_pitch"),
    "duplicate_waypoint": refusal("duplicate_waypoint", "two waypoints named rock1",
                                  ("{name: soil1, x: 140", "{name: rock1, x: 140"), r"rock1"),
    "duplicate_goal": refusal("duplicate_goal", "the same goal twice",
                              ("{name: g8, type: take-image, waypoint: bop1_e}",
                               "{name: g8, type: take-image, waypoint: pipe1}"), r"g8|g1"),
    "bad_robot_name": refusal("bad_robot_name", "a vehicle named 'bad name;rm'",
                              ("- name: auv3", "- name: \"bad name;rm\""), r"bad name;rm"),
    "unknown_capability": refusal("unknown_capability", "a capability no action provides",
                                  ("[take-rock-sample, take-soil-sample, inspect-valve]",
                                   "[take-rock-sample, take-soil-sample, inspect-valve, fly]"), r"fly"),
    "unknown_requirement": pddl_refusal("unknown_requirement", "a problem requiring :foo-bar",
                                        ("(:domain dhrta_auv)", "(:domain dhrta_auv)\n  (:requirements :foo-bar)"),
                                        r":foo-bar"),
    "duplicate_object": pddl_refusal("duplicate_object", "a problem declaring auv1 twice",
                                     ("    auv1 auv2 - auv", "    auv1 auv2 auv1 - auv"), r"auv1"),
    "unreachable_waypoint": broken_part(
        "unreachable_waypoint", "soil1 inside the structure (no path reaches it)", ["g7"],
        r"goal g7.*unreachable|g7: .*unreachable",
        edit=("{name: soil1, x: 140, y: 5, z: -55}", "{name: soil1, x: 101, y: 41, z: -50}")),
    "lying_planner": broken_part("lying_planner", "auv1's planner prints a plan that does not solve its problem",
                                 ["g2"], r"rejected by validation", planner=["lie", "auv1"]),
    "one_goal_sinks_plan": broken_part("one_goal_sinks_plan",
                                       "auv1's planner fails while its goals include bop1_n (valve v1)",
                                       [], r"isolated: .*made its plan fail", planner=["poison", "auv1", "bop1_n"],
                                       want_rc=(0,)),
    "hanging_planner": broken_part("hanging_planner", "every planner hangs (run-timeout 40 s)", SMALL_GOALS,
                                   r"wall-clock timeout", planner=["hang"], want_rc=(124,),
                                   run_timeout=40.0),
    "kill_knowledge_base": mid_mission("kill_knowledge_base", "SIGKILL /auv1/knowledge_base mid-mission",
                                       "/auv1/knowledge_base"),
    "kill_executor": mid_mission("kill_executor", "SIGKILL /auv1/action_executor mid-mission",
                                 "/auv1/action_executor"),
    "kill_coordinator": mid_mission("kill_coordinator", "SIGKILL /mission_coordinator, then the same command",
                                    "/mission_coordinator"),
    "kill_master": mid_mission("kill_master", "SIGKILL the ROS master, then the same command", "/rosmaster",
                               r"the ROS master"),
    "sigint_resume": mid_mission("sigint_resume", "SIGINT mid-mission, then the same command", "SIGINT",
                                 r"run_mission: interrupted"),
    "rerun_finished": rerun_finished,
}


# ---------------------------------------------------------------------------
# the fake planners the cases use


def _kairos_plan(domain: str, problem: str) -> List[str]:
    """kairos' plan lines (goal-directed search, one plan), [] when it finds none."""
    import tempfile
    from dhrta.planning.validate import kairos_binary
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "plan")
        subprocess.run([kairos_binary(), "solve", domain, problem, "--search", "goals", "--no-anytime",
                        "--timeout", "20", "--threads", "1", "--seed", "0", "--output", out],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
        lines = open(out).read().splitlines() if os.path.isfile(out) else []
    return [ln for ln in lines if re.match(r"\s*[0-9.]+\s*:\s*\(", ln)]


def fake_planner(argv: Sequence[str]) -> int:
    kind, rest = argv[0], list(argv[1:])
    if kind == "hang":
        time.sleep(3600)
        return 1
    domain, problem = rest[-2:]
    with open(problem) as f:
        text = f.read()
    robot_in = rest and re.search(r"\b%s\b" % re.escape(rest[0]), text) is not None
    if kind == "poison" and robot_in:
        goal = text[text.find("(:goal"):]
        if re.search(r"\b%s\b" % re.escape(rest[1]), goal):
            sys.stdout.write("no plan\n")
            return 0
    steps = _kairos_plan(domain, problem)
    if kind == "lie" and robot_in:
        goal_steps = [i for i, ln in enumerate(steps) if not re.search(r"\((%s)\b" % "|".join(MOVES), ln)]
        if goal_steps:
            del steps[goal_steps[-1]]
    sys.stdout.write("\n".join(steps) + "\n" if steps else "no plan\n")
    return 0


# ---------------------------------------------------------------------------
# the command


def table(results: Sequence[CaseResult]) -> str:
    rows = [("case", "clear error", "hang", "goals lost", "leaks", "ok")]
    for r in results:
        rows.append((r.case, ("yes: " if r.clear_error else "no: ") + (r.message[:70] or "-"),
                     "yes" if r.hang else "no", ",".join(r.lost) or "0", str(len(r.leaks)), "ok" if r.ok else "FAIL"))
    w = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.ljust(w[i]) for i, c in enumerate(row)).rstrip() for row in rows)


def build_parser():
    p = cli.make_parser("fault_catalogue", (
        "Run a catalogue of bad inputs and faults (bad YAML values, unreachable waypoint, zero energy, unknown "
        "requirement, duplicates, bad names, max_pitch, 1.0e12, node kills, lying/hanging planner, a finished "
        "mission rerun, SIGINT + resume) and print, per case: clear error, hang, goals lost a capable robot "
        "could achieve, leaked processes."),
        [(0, "every case behaved (clear error, no hang, no goal lost, no leak)"),
         (1, "a case did not"), (2, cli.USAGE_TEXT)],
        json_help=cli.JSON_MEANING)
    cli.add_out(p, contents="one folder per case (its mission, logs, report), results.json")
    p.add_argument("--cases", default="", help="comma-separated case names (default: all): " + ", ".join(CASES))
    cli.add_run_timeout(p, 180.0, "per mission run; a case's bound is this plus 90 s")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["--fake-planner"]:
        return fake_planner(argv[1:])
    args = cli.parse(build_parser(), argv)
    names = [n.strip() for n in args.cases.split(",") if n.strip()] or list(CASES)
    bad = [n for n in names if n not in CASES]
    if bad:
        sys.stderr.write("fault_catalogue: --cases: unknown case(s) %s; cases: %s\n"
                         % (", ".join(bad), ", ".join(CASES)))
        return 2
    os.environ.setdefault("ROS_IP", "127.0.0.1")
    os.environ.setdefault("ROS_HOSTNAME", "localhost")
    ctx = Context(args.out, args.run_timeout)
    os.makedirs(ctx.out, exist_ok=True)
    say = sys.stderr if args.json else sys.stdout
    results = []
    for n in names:
        t = time.monotonic()
        say.write("fault_catalogue: %s ...\n" % n)
        say.flush()
        try:
            res = CASES[n](ctx)
        except RuntimeError as exc:
            res = CaseResult(n, "", False, "the case could not be set up: %s" % exc, False)
        say.write("fault_catalogue: %s: %s (%.0f s)\n" % (n, "ok" if res.ok else "FAIL", time.monotonic() - t))
        results.append(res)
        with open(os.path.join(ctx.out, "results.json"), "w") as f:
            json.dump([asdict(r) for r in results], f, indent=1)
    say.write(table(results) + "\n")
    summary = {"cases": len(results), "ok": sum(r.ok for r in results),
               "clear_errors": sum(r.clear_error for r in results), "hangs": sum(r.hang for r in results),
               "goals_lost": sum(len(r.lost) for r in results), "leaks": sum(len(r.leaks) for r in results),
               "failed": [r.case for r in results if not r.ok], "results": os.path.join(ctx.out, "results.json")}
    sys.stdout.write(json.dumps(summary) + "\n")
    return 0 if summary["ok"] == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
