"""One table of exit statuses (dhrta.util.cli.EXIT_STATUSES) for every tool and node:
bad input is 2 with a message naming the file and field, SIGTERM and Ctrl-C are 130,
and no tool lists a status outside the table (the --help checks are in
test_cli_vocabulary)."""
import os
import re
import shlex
import signal
import subprocess
import sys
import time

import pytest

from test_cli_version import REPO, run_tool

sys.path.insert(0, os.path.join(REPO, "dhrta", "src"))
from dhrta.util import cli  # noqa: E402

SMALL = os.path.join(REPO, "pddl", "missions", "small.yaml")
EXAMPLES = os.path.join(REPO, "pddl", "examples")
DOMAIN = os.path.join(REPO, "pddl", "dhrta_auv.pddl")
HANG = os.path.join(REPO, "dhrta", "test", "python", "data", "planning", "fake_hang.py")


def test_the_table():
    assert (cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_BAD_INPUT, cli.EXIT_PARTIAL, cli.EXIT_TIMEOUT,
            cli.EXIT_INTERRUPTED) == (0, 1, 2, 3, 124, 130)
    assert sorted(cli.EXIT_STATUSES) == [0, 1, 2, 3, 124, 130]
    assert cli.exit_codes(cli.EXIT_OK, (cli.EXIT_FAILED, "mine")) == ((0, "success"), (1, "mine"))
    with pytest.raises(AssertionError, match="not in dhrta.util.cli.EXIT_STATUSES"):
        cli.exit_codes((143, "a status of its own"))


def test_the_tools_use_the_table():
    from dhrta.system import run_mission
    from dhrta.coordinator import config
    assert {c for c, _ in run_mission.EXIT_CODES} == {0, 1, 2, 124, 130}
    # the coordinator's "some goal not achieved" is the same 1 as run_mission's
    assert (config.EXIT_OK, config.EXIT_INCOMPLETE, config.EXIT_BAD_MISSION) == (0, 1, 2)


@pytest.fixture(scope="module")
def bad_mission(tmp_path_factory):
    """small.yaml with vehicles[1].speed: fast (line 18)."""
    path = tmp_path_factory.mktemp("bad") / "bad_small.yaml"
    with open(SMALL) as f:
        text = f.read()
    assert "    speed: 1.2\n" in text
    path.write_text(text.replace("    speed: 1.2\n", "    speed: fast\n"))
    return str(path)


FIELD = r"bad_small\.yaml:\d+: vehicles\[1\]\.speed: must be a number, got 'fast'"


@pytest.mark.parametrize("tool,argv", [
    ("run_mission", ["--mission", "{bad}", "--out", "{tmp}/o"]),
    ("experiment_failures", ["--base-mission", "{bad}", "--out", "{tmp}/o"]),
    ("fleet_launch", ["--mission", "{bad}", "--auv-launch", os.path.join(REPO, "launch", "auv.launch"),
                      "--out", "{tmp}/o"]),
])
def test_a_bad_mission_field_is_2_and_named(tool, argv, bad_mission, tmp_path):
    res = run_tool("dhrta", tool, *[a.format(bad=bad_mission, tmp=tmp_path) for a in argv])
    assert res.returncode == cli.EXIT_BAD_INPUT, res.stdout + res.stderr
    assert re.search(FIELD, res.stderr), res.stderr
    assert "Traceback" not in res.stderr


def test_a_pddl_syntax_error_is_2_and_located(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:requirements :strips)\n  (:predicates (p)\n")
    res = run_tool("dhrta", "dhrta_plan", "--domain", str(bad), "--problem", os.path.join(EXAMPLES, "small.pddl"),
                   "--out", str(tmp_path / "o"))
    assert res.returncode == cli.EXIT_BAD_INPUT, res.stdout + res.stderr
    assert re.search(r"bad\.pddl:\d+:\d+: ", res.stderr) and "Traceback" not in res.stderr, res.stderr


@pytest.mark.parametrize("tool,argv,named", [
    ("plan_bench", ["{tmp}"], "{tmp} has no domain.pddl"),
    ("speed_bench", ["--baseline", "{tmp}/none", "--problems", "x.pddl"], "{tmp}/none has no dhrta/planning"),
    ("make_problems", ["--out", "{tmp}/o", "--robots", "3"], "--goals"),
])
def test_bad_arguments_are_2_and_named(tool, argv, named, tmp_path):
    res = run_tool("dhrta", tool, *[a.format(tmp=tmp_path) for a in argv])
    assert res.returncode == cli.EXIT_BAD_INPUT, res.stdout + res.stderr
    assert named.format(tmp=tmp_path) in res.stderr and "Traceback" not in res.stderr, res.stderr


def test_sigterm_stops_dhrta_plan_with_130_and_its_planner(tmp_path):
    """SIGTERM (a benchmark's deadline, a stopped job) is 'interrupted', and the planner goes too."""
    pidfile = tmp_path / "planner.pid"
    planner = "%s %s %s {domain} {problem}" % (shlex.quote(sys.executable), shlex.quote(HANG),
                                               shlex.quote(str(pidfile)))
    src = os.path.join(REPO, "dhrta", "src")
    env = dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))
    tool = subprocess.Popen([sys.executable, os.path.join(REPO, "dhrta", "scripts", "dhrta_plan"), "--domain", DOMAIN,
                             "--problem", os.path.join(EXAMPLES, "small.pddl"), "--mode", "centralised",
                             "--waypoints", os.path.join(EXAMPLES, "small_waypoints.csv"), "--planner", planner,
                             "--timeout", "600", "--out", str(tmp_path / "o")], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        end = time.monotonic() + 60
        while not (pidfile.exists() and pidfile.read_text().endswith("\n")) and time.monotonic() < end:
            time.sleep(0.05)
        assert pidfile.exists(), "the hanging planner never started"
        planner_pid = int(pidfile.read_text().split()[0])
        tool.send_signal(signal.SIGTERM)
        assert tool.wait(timeout=60) == cli.EXIT_INTERRUPTED, tool.stderr.read()
        end = time.monotonic() + 10
        while os.path.exists("/proc/%d" % planner_pid) and time.monotonic() < end:
            time.sleep(0.05)
        assert not os.path.exists("/proc/%d" % planner_pid), "planner %d outlived dhrta_plan" % planner_pid
    finally:
        if tool.poll() is None:
            os.killpg(tool.pid, signal.SIGKILL)     # the tool this test started
            tool.wait()


def test_ctrl_c_is_130_without_a_traceback():
    code = ("import sys; sys.path.insert(0, %r)\n"
            "from dhrta.util import cli\n"
            "def main():\n"
            "    raise KeyboardInterrupt\n"
            "cli.run_main(main)\n" % os.path.join(REPO, "dhrta", "src"))
    res = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=60)
    assert res.returncode == cli.EXIT_INTERRUPTED and res.stderr == "interrupted\n", res.stderr


def test_a_missing_mission_file_is_2_and_named(tmp_path):
    res = run_tool("dhrta", "fleet_launch", "--mission", str(tmp_path / "none.yaml"), "--auv-launch",
                   os.path.join(REPO, "launch", "auv.launch"), "--out", str(tmp_path))
    assert res.returncode == cli.EXIT_BAD_INPUT, res.stdout + res.stderr
    assert str(tmp_path / "none.yaml") in res.stderr and "Traceback" not in res.stderr, res.stderr


def test_roslaunch_of_a_bad_mission_stops_before_any_node_naming_the_field(bad_mission, tmp_path):
    """mission.launch runs fleet_launch while roslaunch reads it: a bad field ends the
    launch there (no node started), with the field named."""
    res = subprocess.run(["roslaunch", "--nodes", "dhrta_bringup", "mission.launch", "mission:=" + bad_mission,
                          "data_dir:=%s" % tmp_path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=120)
    assert res.returncode != 0 and re.search(FIELD, res.stdout), res.stdout
    assert "/auv1/knowledge_base" not in res.stdout
    assert not (tmp_path / "launch" / "fleet.launch").exists()
    ok = subprocess.run(["roslaunch", "--nodes", "dhrta_bringup", "mission.launch", "mission:=" + SMALL,
                         "data_dir:=%s" % tmp_path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        universal_newlines=True, timeout=120)
    assert ok.returncode == 0, ok.stdout
    nodes = ok.stdout.split()
    assert ["/%s/knowledge_base" % a for a in ("auv1", "auv2", "auv3")] == [n for n in nodes if "knowledge_base" in n]
    assert "/mission_coordinator" in nodes and "/fleet_launcher" not in nodes
