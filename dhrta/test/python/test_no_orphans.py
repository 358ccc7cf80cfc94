"""No planner outlives the process that started it, however that process ends:
the runner of external programs (dhrta.util.process.run_child) and the planning
tool (dhrta_plan) are killed with SIGKILL while a planner hangs; the planner goes
with them.  (A normal end, a timeout and SIGINT are test_planners' and
test_mission_runner's.)"""
import os
import shlex
import signal
import subprocess
import sys
import time

from support import pid_alive

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
HANG = os.path.join(HERE, "data", "planning", "fake_hang.py")
SRC = os.path.join(ROOT, "dhrta", "src")


def wait_for(pred, seconds):
    end = time.monotonic() + seconds
    while not pred() and time.monotonic() < end:
        time.sleep(0.05)
    return pred()


def started_planner(pidfile):
    assert wait_for(lambda: pidfile.exists() and pidfile.read_text().endswith("\n"), 30.0), \
        "the hanging planner never started"
    return int(pidfile.read_text().split()[0])


def kill_parent_and_check(parent, pidfile):
    planner = started_planner(pidfile)
    try:
        assert pid_alive(planner)
        os.kill(parent.pid, signal.SIGKILL)          # the process we started, nothing else
        parent.wait()
        assert wait_for(lambda: not pid_alive(planner), 5.0), "planner %d outlived its parent" % planner
    finally:
        if pid_alive(planner):                       # the fake planner this test started
            os.kill(planner, signal.SIGKILL)


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = SRC + os.pathsep + e.get("PYTHONPATH", "")
    return e


def test_a_child_dies_with_the_process_running_it(tmp_path):
    pidfile = tmp_path / "planner.pid"
    code = ("import sys; from dhrta.util.process import run_child; "
            "run_child([sys.executable, %r, %r], 600.0, %r)" % (HANG, str(pidfile), str(tmp_path / "out")))
    parent = subprocess.Popen([sys.executable, "-c", code], env=env(), start_new_session=True)
    kill_parent_and_check(parent, pidfile)


def test_no_planner_outlives_a_killed_planning_tool(tmp_path):
    pidfile = tmp_path / "planner.pid"
    planner = "%s %s %s {domain} {problem}" % (shlex.quote(sys.executable), shlex.quote(HANG),
                                               shlex.quote(str(pidfile)))
    examples = os.path.join(ROOT, "pddl", "examples")
    argv = [sys.executable, "-m", "dhrta.planning.plan_tool", "--domain", os.path.join(ROOT, "pddl", "dhrta_auv.pddl"),
            "--problem", os.path.join(examples, "small.pddl"), "--mode", "centralised",
            "--waypoints", os.path.join(examples, "small_waypoints.csv"), "--planner", planner,
            "--timeout", "600", "--out", str(tmp_path / "o")]
    tool = subprocess.Popen(argv, env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    kill_parent_and_check(tool, pidfile)
