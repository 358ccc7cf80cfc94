"""run_mission (dhrta.system.run_mission) without ROS: a bad mission file stops it before
anything starts; children run on loopback in their own process groups and are
stopped with everything they started."""
import io
import os
import signal
import subprocess
import sys
import time

from dhrta.system import run_mission as rm
from dhrta.util.process import run_logged, stop_groups
from support import pid_alive
ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
BAD = os.path.join(ROOT, "pddl", "missions", "bad", "bad_goal_waypoint.yaml")


def test_bad_mission_exits_2_naming_the_field(tmp_path):
    out, err = io.StringIO(), io.StringIO()
    code = rm.main(["--mission", BAD, "--out", str(tmp_path / "o")], stdout=out, stderr=err)
    assert code == rm.EXIT_BAD_INPUT
    assert "goals[2].waypoint: unknown waypoint 'wp99'" in err.getvalue()
    assert not (tmp_path / "o").exists()      # nothing started, nothing written


def test_bad_arguments(tmp_path):
    err = io.StringIO()
    assert rm.main(["--mission", BAD, "--speed-factor", "0"], stdout=io.StringIO(), stderr=err) == 2


def test_loopback_environment_and_launch_args():
    env = rm.ros_env(12345, base={"PATH": "/usr/bin", "ROS_MASTER_URI": "http://elsewhere:11311"})
    assert env["ROS_MASTER_URI"] == "http://localhost:12345"
    assert env["ROS_IP"] == "127.0.0.1" and env["ROS_HOSTNAME"] == "localhost"
    argv = rm.launch_argv("/r/launch/mission.launch", "/m.yaml", "/out", 400.0, True, "kairos-fast")
    assert argv[:4] == ["roslaunch", "--skip-log-check", "/r/launch/mission.launch", "mission:=/m.yaml"]
    assert {"headless:=true", "speed_factor:=400", "fast:=true", "data_dir:=/out/data",
            "report_dir:=/out/report", "planner:=kairos-fast"} <= set(argv)
    p = rm.free_port()
    assert 0 < p < 65536
    assert rm.master_argv(p) == ["rosmaster", "--core", "-p", str(p)]


def test_children_stopped_with_their_process_group(tmp_path):
    # a parent that ignores SIGINT and starts a grandchild in the same group
    script = ("import signal, subprocess, sys, time\n"
              "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"
              "c = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(600)'])\n"
              "print(c.pid, flush=True)\n"
              "time.sleep(600)\n")
    kids = rm.Children()
    p = kids.start([sys.executable, "-c", script], dict(os.environ), subprocess.PIPE)
    grandchild = int(p.stdout.readline())
    assert os.getpgid(p.pid) == p.pid != os.getpgid(0)     # its own group
    heard = []
    stop_groups([p], ((signal.SIGINT, 0.5), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)),
                lambda live, sig: heard.append(sig))
    assert p.poll() is not None and heard == [signal.SIGINT]   # SIGINT ignored, SIGTERM ends it
    for _ in range(50):
        if not pid_alive(grandchild):
            break
        time.sleep(0.1)
    assert not pid_alive(grandchild)
    kids.stop_all()
    assert kids.procs == []


def test_watch_notices_a_dead_master_the_report_and_the_deadline(tmp_path):
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    kids = rm.Children()
    try:
        launch = kids.start(sleeper, dict(os.environ), subprocess.DEVNULL)
        core = kids.start([sys.executable, "-c", "import sys; sys.exit(3)"], dict(os.environ), subprocess.DEVNULL)
        never = lambda: False
        assert rm.watch(launch, core, time.monotonic() + 60.0, never, poll=0.01) == rm.MASTER_DIED
        assert core.returncode == 3
        core2 = kids.start(sleeper, dict(os.environ), subprocess.DEVNULL)
        assert rm.watch(launch, core2, time.monotonic() + 0.2, never, poll=0.01) == rm.TIMEOUT
        assert rm.watch(launch, core2, time.monotonic() + 60.0, lambda: True, poll=0.01) == rm.REPORT
        # the master's port closed while its roscore still runs: two misses in a row
        answers = iter([True, False, False])
        assert rm.watch(launch, core2, time.monotonic() + 60.0, never, lambda: next(answers), poll=0.01,
                        master_every=0.02) == rm.MASTER_DIED
        port = rm.free_port()
        assert not rm.port_open(port)
        ended = kids.start([sys.executable, "-c", "pass"], dict(os.environ), subprocess.DEVNULL)
        ended.wait()
        assert rm.watch(ended, core2, time.monotonic() + 60.0, never, poll=0.01) == rm.LAUNCH_ENDED
    finally:
        kids.stop_all()


def test_run_logged_to_its_end(tmp_path):
    seen = []
    code, wall, last = run_logged([sys.executable, "-c", "import sys; print('out'); "
                                   "sys.stderr.write('first\\nlast words\\n\\n'); sys.exit(3)"],
                                  str(tmp_path / "log"), str(tmp_path / "err"), 60.0,
                                  started=lambda p: seen.append(("started", p.pid)),
                                  ended=lambda p: seen.append(("ended", p.pid)))
    assert (code, last) == (3, "last words")
    assert wall >= 0 and [s for s, _ in seen] == ["started", "ended"] and seen[0][1] == seen[1][1]
    assert (tmp_path / "log").read_text() == "out\n"
    code, _, last = run_logged([sys.executable, "-c", "pass"], str(tmp_path / "log2"), str(tmp_path / "err2"), 60.0)
    assert (code, last) == (0, "") and not (tmp_path / "err2").exists()   # an empty stderr is not kept


def test_run_logged_stops_the_group_at_its_limit(tmp_path):
    # the child starts a grandchild in its group and hangs: both go at the limit
    pidfile = tmp_path / "pid"
    code = ("import subprocess, sys, time; c = subprocess.Popen([sys.executable, '-c', 'import time; "
            "time.sleep(600)']); open(%r, 'w').write('%%d\\n' %% c.pid); time.sleep(600)" % str(pidfile))
    ended = []
    res = run_logged([sys.executable, "-c", code], str(tmp_path / "log"), str(tmp_path / "err"), 8.0,
                     ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)), ended=ended.append)
    assert res[0] is None and len(ended) == 1
    grandchild = int(pidfile.read_text())
    end = time.monotonic() + 10
    while pid_alive(grandchild) and time.monotonic() < end:
        time.sleep(0.05)
    assert not pid_alive(grandchild)
