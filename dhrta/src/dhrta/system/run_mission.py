"""``run_mission``: run one mission headless from start to report (no rospy).

    rosrun dhrta run_mission --mission FILE [--fast | --speed-factor F] [--out DIR]
                             [--run-timeout WALL_S] [--planner NAME] [--json]

By default (``--fast``) the simulator runs in lock-step as fast as the nodes keep
up; ``--speed-factor F`` paces it at F simulated seconds per wall second instead.
Both give the same mission (auv_sim's lock-step handshake): the makespans do not
depend on the speed.

1. validates the mission file (a bad field: exit 2 before anything starts);
2. starts its own ROS master (``rosmaster --core``: roscore's master without
   the roslaunch around it, which costs seconds of start-up here) on a free
   loopback port (ROS_IP=127.0.0.1, ROS_HOSTNAME=localhost), so it never touches
   another master;
3. runs ``roslaunch $(find dhrta_bringup)/mission.launch mission:=FILE headless:=true ...``
   (simulator, navigation, allocation, one stack per AUV, the mission coordinator,
   which ends the launch when the mission is over), echoing the coordinator's
   ``[mission]`` progress lines; everything else goes to ``OUT/launch.log``;
4. as soon as ``OUT/report/report.json`` is written (the coordinator writes it
   last), prints the summary, the wall time from start to report and the
   report's path; then stops everything.

Exit status: 0 only when every goal was achieved; 1 when the mission ran but
some goal was not achieved (or no report came, or the ROS master died: said on
stderr within a fraction of a second); 2 for a bad mission file or
arguments; 124 on the wall-clock timeout.  Every child (rosmaster, roslaunch) runs
in its own process group and is stopped (SIGINT, then SIGTERM, then SIGKILL) on
every exit path, including SIGINT/SIGTERM of the runner.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import xmlrpc.client
from typing import List, Optional, Sequence, TextIO

from dhrta.util import paths
from dhrta.util import cli
from dhrta.util.process import STOP_STEPS, stop_groups

# dhrta.util.cli's table, under this module's names
EXIT_OK, EXIT_INCOMPLETE, EXIT_BAD_INPUT, EXIT_TIMEOUT, EXIT_INTERRUPTED = (
    cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_BAD_INPUT, cli.EXIT_TIMEOUT, cli.EXIT_INTERRUPTED)
EXIT_CODES = cli.exit_codes(
    (EXIT_OK, "every goal was achieved"),
    (EXIT_INCOMPLETE, "the mission ran but some goal was not achieved, or no report came"),
    (EXIT_BAD_INPUT, "bad usage, a bad mission file (FILE:LINE: field), or an unusable --out"),
    (EXIT_TIMEOUT, "the --run-timeout wall-clock limit passed before the report"),
    (EXIT_INTERRUPTED, "interrupted (SIGINT/SIGTERM); every child was stopped"))


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port free on loopback right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def ros_env(port: int, base: Optional[dict] = None) -> dict:
    """The children's environment: loopback master on ``port``, the repo's venv first on PATH."""
    env = dict(os.environ if base is None else base)
    env.update({"ROS_MASTER_URI": "http://localhost:%d" % port, "ROS_IP": "127.0.0.1",
                "ROS_HOSTNAME": "localhost", "PYTHONUNBUFFERED": "1"})
    venv_bin = paths.venv_bin()
    if venv_bin:
        env["PATH"] = venv_bin + os.pathsep + env.get("PATH", "")
    return env


def launch_argv(launch_file: str, mission: str, out: str, speed_factor: float, fast: bool,
                planner: str = "", fresh: bool = False) -> List[str]:
    # --skip-log-check: roslaunch would measure the whole ~/.ros/log (du) first
    argv = ["roslaunch", "--skip-log-check", launch_file, "mission:=%s" % mission, "headless:=true",
            "speed_factor:=%g" % speed_factor, "fast:=%s" % ("true" if fast else "false"),
            "data_dir:=%s" % os.path.join(out, "data"), "report_dir:=%s" % os.path.join(out, "report")]
    if planner:
        argv.append("planner:=%s" % planner)
    if fresh:
        argv.append("fresh:=true")
    return argv


class Children:
    """Child processes, each in its own process group; :meth:`stop_all` ends them."""

    def __init__(self):
        self.procs: List[subprocess.Popen] = []

    def start(self, argv: Sequence[str], env: dict, stdout, stderr=subprocess.STDOUT) -> subprocess.Popen:
        p = subprocess.Popen(list(argv), env=env, stdout=stdout, stderr=stderr, stdin=subprocess.DEVNULL,
                             start_new_session=True)
        self.procs.append(p)
        return p

    def stop_all(self) -> None:
        """Newest first (roslaunch before its master): SIGINT, SIGTERM, SIGKILL to each group."""
        for p in reversed(self.procs):
            stop_groups([p], STOP_STEPS)
        self.procs.clear()


def master_argv(port: int) -> List[str]:
    """The ROS master alone (what ``roscore`` starts, without its roslaunch, the
    /rosout aggregator and the version parameters, none of which the mission uses)."""
    return ["rosmaster", "--core", "-p", str(port)]


def wait_for_master(uri: str, deadline: float, proc: subprocess.Popen) -> bool:
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            return False
        try:
            code, _, _ = xmlrpc.client.ServerProxy(uri).getPid("/run_mission")
            if code == 1:
                return True
        except (OSError, xmlrpc.client.Error):
            pass
        time.sleep(0.05)
    return False


REPORT, TIMEOUT, LAUNCH_ENDED, MASTER_DIED = "report", "timeout", "launch-ended", "master-died"


def port_open(port: int, host: str = "127.0.0.1", timeout: float = 1.0) -> bool:
    """Something accepts TCP connections on ``host:port`` (the master's XML-RPC server)."""
    try:
        with socket.create_connection((host, port), timeout=timeout):
            return True
    except OSError:
        return False


def watch(launch: subprocess.Popen, core: subprocess.Popen, deadline: float, report_is_new,
          master_alive=lambda: True, poll: float = 0.1, master_every: float = 1.0) -> str:
    """Wait until the run is over: this run's report is written (REPORT), the launch
    ended without one (LAUNCH_ENDED), the master died (MASTER_DIED: its process
    ended, or ``master_alive()`` said no twice in a row, ``master_every`` s apart;
    no node can go on without it) or the wall-clock ``deadline`` passed (TIMEOUT)."""
    next_check, misses = time.monotonic() + master_every, 0
    while True:
        if report_is_new():
            return REPORT
        if launch.poll() is not None:
            return REPORT if report_is_new() else LAUNCH_ENDED
        if core.poll() is not None:
            return MASTER_DIED
        now = time.monotonic()
        if now >= next_check:
            next_check = now + master_every
            misses = 0 if master_alive() else misses + 1
            if misses >= 2:
                return MASTER_DIED
        if now >= deadline:
            return TIMEOUT
        time.sleep(poll)


def _pump(stream, log: TextIO, echo: TextIO, last: Optional[threading.Event] = None) -> None:
    """Copy the launch's output to ``log``, echo the coordinator's lines; ``last`` is
    set once its last line ("[mission] report: ...") went by."""
    for raw in iter(stream.readline, b""):
        line = raw.decode("utf-8", "replace")
        log.write(line)
        log.flush()
        if line.startswith("[mission]") or "mission_coordinator:" in line:
            echo.write(line)
            echo.flush()
            if last is not None and line.startswith("[mission] report:"):
                last.set()
    if last is not None:
        last.set()


def _json_line(stdout: TextIO, mission: str, complete: bool, code: int, out: str, report: Optional[str],
               wall_s: float, totals: Optional[dict]) -> None:
    """--json: the run's summary as the last line of stdout."""
    stdout.write(json.dumps({"mission": mission, "complete": complete, "exit_status": code, "out": out,
                             "report": report, "wall_s": round(wall_s, 2), "totals": totals},
                            sort_keys=True) + "\n")
    stdout.flush()


def build_parser() -> argparse.ArgumentParser:
    p = cli.make_parser("run_mission", (
        "Run a mission headless (own ROS master on a free loopback port, dhrta_bringup mission.launch), "
        "print the summary and the report's path; exit 0 only when every goal was achieved."), EXIT_CODES,
        "outputs (DIR): report/report.json (+ report.md and the figures), data/goal_status.json,\n"
        "launch.log, master.log",
        json_help="print {mission, complete, exit_status, out, report, wall_s, totals} as one JSON object, "
                  "the last line of stdout")
    p.add_argument("--mission", required=True, help="mission YAML file")
    pace = p.add_mutually_exclusive_group()
    pace.add_argument("--fast", action="store_true",
                      help="(the default) lock-step: mission time advances as fast as every node keeps up "
                           "and never faster (the default mission's ~3100 s in a few wall seconds)")
    pace.add_argument("--speed-factor", type=float, default=None,
                      help="pace the simulator at this many simulated seconds per wall second instead "
                           "(still lock-step: the same makespans)")
    cli.add_out(p, required=False, contents="the report, the goal status and the logs",
                default_text="/tmp/dhrta_run/<mission>-<time>-<pid>")
    cli.add_run_timeout(p, 300.0)
    cli.deprecated(p, "--timeout", "--run-timeout (--timeout is the planning budget in every dhrta tool)",
                   dest="run_timeout", type=float)
    p.add_argument("--planner", default="", help="planner for every AUV (default: the mission's)")
    p.add_argument("--fresh", action="store_true",
                   help="--out holds a run: start again (its status and report are moved to OUT/data/previous/); "
                        "without it an unfinished run is continued and a finished one refused")
    return p


def main(argv: Optional[Sequence[str]] = None, stdout: TextIO = sys.stdout, stderr: TextIO = sys.stderr) -> int:
    args = cli.parse(build_parser(), argv)
    t_start = time.monotonic()
    mission_path = os.path.abspath(args.mission)
    fast = args.speed_factor is None
    speed = 400.0 if fast else args.speed_factor
    if speed <= 0 or args.run_timeout <= 0:
        stderr.write("run_mission: --speed-factor and --run-timeout must be > 0\n")
        return EXIT_BAD_INPUT
    from dhrta.mission.model import MissionError, load_mission
    try:
        mission = load_mission(mission_path)
    except MissionError as exc:
        stderr.write("run_mission: %s\n" % exc)
        return EXIT_BAD_INPUT
    # default: a fresh directory per run, so two runs never share a file
    out = os.path.abspath(args.out or os.path.join(
        "/tmp", "dhrta_run", "%s-%s-%d" % (mission.name, time.strftime("%Y%m%d-%H%M%S"), os.getpid())))
    report = os.path.join(out, "report", "report.json")
    try:
        os.makedirs(os.path.join(out, "report"), exist_ok=True)
        # the report of an earlier run into --out is the coordinator's to keep or move;
        # a report this run wrote is one newer than this
        old_report = os.stat(report).st_mtime_ns if os.path.exists(report) else None
    except OSError as exc:
        stderr.write("run_mission: cannot use %s: %s\n" % (out, exc.strerror))
        return EXIT_BAD_INPUT
    if not args.fresh:     # what the coordinator would refuse, refused before anything starts
        from dhrta.coordinator.recovery import ResumeRefused, load_status, resume_check
        status_path = os.path.join(out, "data", "goal_status.json")
        previous = load_status(status_path)
        try:
            if previous is not None:
                resume_check(mission, previous, status_path)
        except ResumeRefused as exc:
            stderr.write("run_mission: %s\n" % exc)
            return EXIT_BAD_INPUT
    try:
        launch_file = paths.launch_file("mission.launch")
    except paths.PackageNotFound as exc:
        stderr.write("run_mission: %s\n" % exc)
        return EXIT_BAD_INPUT
    if not os.path.isfile(launch_file):
        stderr.write("run_mission: %s not found\n" % launch_file)
        return EXIT_BAD_INPUT

    children = Children()

    def on_signal(signum, _frame):
        raise KeyboardInterrupt("signal %d" % signum)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGINT)}
    code = EXIT_INCOMPLETE
    try:
        port = free_port()
        env = ros_env(port)
        stdout.write("run_mission: %s (%d vehicles, %d goals), master on localhost:%d, %s, out %s\n"
                     % (mission.name, len(mission.vehicles), len(mission.goals), port,
                        "fast (lock-step)" if fast else "speed factor %g" % speed, out))
        stdout.flush()
        deadline = time.monotonic() + args.run_timeout
        core_log = open(os.path.join(out, "master.log"), "wb")
        core = children.start(master_argv(port), env, core_log)
        # bounded by the run's own deadline only: on a loaded machine roscore's imports
        # alone can take tens of seconds, and a roscore that died is seen at once
        if not wait_for_master(env["ROS_MASTER_URI"], deadline, core):
            stderr.write("run_mission: the ROS master did not come up (see %s)\n" % core_log.name)
            return EXIT_INCOMPLETE
        log = open(os.path.join(out, "launch.log"), "w", encoding="utf-8")
        launch = children.start(launch_argv(launch_file, mission_path, out, speed, fast,
                                            args.planner, args.fresh), env, subprocess.PIPE)
        last_line = threading.Event()
        pump = threading.Thread(target=_pump, args=(launch.stdout, log, stdout, last_line), daemon=True)
        pump.start()
        def report_is_new() -> bool:
            return os.path.isfile(report) and (old_report is None or os.stat(report).st_mtime_ns != old_report)

        # the report is written atomically and last: once this run's is there the mission is over
        outcome = watch(launch, core, deadline, report_is_new, lambda: port_open(port))
        if outcome == TIMEOUT:
            stderr.write("run_mission: wall-clock timeout (%g s); see %s\n" % (args.run_timeout, log.name))
            code = EXIT_TIMEOUT
            if args.json:
                _json_line(stdout, mission.name, False, code, out, None, time.monotonic() - t_start, None)
            children.stop_all()
            return code
        if outcome == MASTER_DIED:
            # the nodes cannot go on without it: stop them (the coordinator records
            # what it has on the way out) and say so
            stderr.write("run_mission: the ROS master (rosmaster -p %d, pid %d) %s after %.1f s; "
                         "stopping the mission (see %s and %s); the goals' state is kept in %s: "
                         "run again with the same --out to continue\n"
                         % (port, core.pid, "exited with status %s" % core.returncode
                            if core.poll() is not None else "no longer answers",
                            time.monotonic() - t_start, core_log.name, log.name,
                            os.path.join(out, "data", "goal_status.json")))
            children.stop_all()
            pump.join(timeout=5.0)
            return EXIT_INCOMPLETE
        if not report_is_new():
            children.stop_all()
            pump.join(timeout=5.0)
            stderr.write("run_mission: no report was written (see %s)\n" % log.name)
            if args.json:
                _json_line(stdout, mission.name, False, EXIT_INCOMPLETE, out, None, time.monotonic() - t_start, None)
            return EXIT_INCOMPLETE
        with open(report, encoding="utf-8") as f:
            data = json.load(f)
        from dhrta.coordinator.report import summary_lines
        last_line.wait(timeout=1.0)   # the coordinator's last lines
        stdout.write("\n".join(summary_lines(data)) + "\n")
        stdout.write("wall time of the run, start to report: %.1f s\n" % (time.monotonic() - t_start))
        stdout.write("report: %s\n" % report)
        stdout.flush()
        code = EXIT_OK if data.get("complete") else EXIT_INCOMPLETE
        if args.json:
            _json_line(stdout, mission.name, bool(data.get("complete")), code, out, report,
                       time.monotonic() - t_start, data.get("totals"))
        return code
    except KeyboardInterrupt as exc:
        stderr.write("run_mission: interrupted (%s), stopping\n" % (exc or "SIGINT"))
        return EXIT_INTERRUPTED
    finally:
        children.stop_all()
        for s, h in old.items():
            signal.signal(s, h)
