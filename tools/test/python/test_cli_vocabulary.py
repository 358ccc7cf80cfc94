"""One command-line vocabulary across the console tools: ``-h``/``--help`` exit 0
and end with the exit statuses, ``--json`` everywhere, ``--out`` always a folder,
``--timeout`` always the planning budget (a mission's wall clock is
``--run-timeout``), and the old spellings kept say they are deprecated."""
import os
import re
import sys

import pytest

from test_cli_version import ALL_TOOLS, REPO, run_tool

sys.path.insert(0, os.path.join(REPO, "dhrta", "src"))
from dhrta.util import cli  # noqa: E402


def listed_codes(text):
    """The exit statuses a --help lists (its closing ``exit status:`` section)."""
    tail = text[text.index("exit status:"):]
    return [int(m.group(1)) for m in re.finditer(r"^\s+(\d+)\s", tail, re.M)]


def flat(text):
    """Help text as one line (argparse wraps it, also at hyphens)."""
    return " ".join(text.split()).replace("- ", "-")


@pytest.fixture(scope="module")
def helps():
    out = {}
    for package, tool in ALL_TOOLS:
        res = run_tool(package, tool, "--help")
        out[tool] = (res.returncode, res.stdout, res.stderr)
    return out


@pytest.mark.parametrize("package,tool", ALL_TOOLS)
def test_help_has_the_shared_vocabulary(helps, package, tool):
    code, text, err = helps[tool]
    assert code == 0, err
    # the exit statuses close the help, 0 and 2 (bad usage: argparse's own) among them
    codes = listed_codes(text)
    assert codes[0] == 0 and 2 in codes, text
    # only statuses of the one table (dhrta.util.cli.EXIT_STATUSES)
    assert set(codes) <= set(cli.EXIT_STATUSES), (tool, codes)
    assert "--version" in text and "--json" in text
    if "--out" in text:
        assert re.search(r"^\s+--out DIR\s+output folder", text, re.M), text
    if re.search(r"--timeout\b", text):
        assert cli.TIMEOUT_MEANING in flat(text), text


@pytest.mark.parametrize("package,tool", [("auv_sim", "navigation_bench"), ("dhrta", "dhrta_allocate")])
def test_short_help_and_bad_usage(package, tool, helps):
    res = run_tool(package, tool, "-h")
    assert res.returncode == 0 and res.stdout == helps[tool][1]
    res = run_tool(package, tool, "--no-such-flag")
    assert res.returncode == 2 and "--no-such-flag" in res.stderr and res.stdout == ""


def test_mission_wall_clock_is_run_timeout(helps):
    for tool in ("run_mission", "experiment_failures"):
        text = flat(helps[tool][1])
        assert "--run-timeout S " + cli.RUN_TIMEOUT_MEANING in text
        assert not re.search(r"--timeout\b", helps[tool][1])


def test_run_mission_old_timeout_still_works_and_says_so(capsys):
    from dhrta.system.run_mission import build_parser
    args = cli.parse(build_parser(), ["--mission", "m.yaml", "--timeout", "42", "__name:=x"])
    assert args.run_timeout == 42.0
    assert "run_mission: --timeout is deprecated, use --run-timeout" in capsys.readouterr().err
    assert cli.parse(build_parser(), ["--mission", "m.yaml"]).run_timeout == 300.0


def test_exit_status_section_format():
    text = cli.exit_status([(0, "fine"), (3, "partial:\ntwo lines")])
    assert text == "exit status:\n  0   fine\n  3   partial:\n      two lines\n"



NODES = ["action_executor", "knowledge_base", "parsing_interface", "plan_dispatcher", "planner_interface",
         "problem_interface", "mission_coordinator"]

# Runs each node script in one interpreter (the imports are shared: one start-up for all)
# with --help, then --version; prints {node: [[code, stdout], [code, stdout]]}.
NODE_PROBE = """
import contextlib, io, json, os, runpy, sys
res = {}
for node in sys.argv[2:]:
    res[node] = []
    for flag in ("--help", "--version"):
        out = io.StringIO()
        sys.argv = [node, flag]
        with contextlib.redirect_stdout(out):
            try:
                runpy.run_path(os.path.join(SCRIPTS, node), run_name="__main__")
                code = None
            except SystemExit as exc:
                code = exc.code
        res[node].append([code, out.getvalue()])
print(json.dumps(res))
"""


def test_nodes_answer_help_and_version_without_a_master():
    # no master runs here: a node that reached rospy.init_node would wait (the timeout fails it)
    import json
    import subprocess
    from test_cli_version import SCRIPTS
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:1",
               PYTHONPATH=os.path.join(REPO, "dhrta", "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    res = subprocess.run([sys.executable, "-c", "SCRIPTS = %r\n" % SCRIPTS + NODE_PROBE, "-"] + NODES, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    assert res.returncode == 0, res.stderr
    got = json.loads(res.stdout.splitlines()[-1])
    for node in NODES:
        (hcode, help_text), (vcode, version_text) = got[node]
        assert hcode == 0 and vcode == 0, (node, got[node])
        assert help_text.startswith("usage: rosrun dhrta %s [-h] [--version]" % node), help_text
        assert "exit status:\n  0 " in help_text and "\n  2   bad parameters" in help_text
        assert set(listed_codes(help_text)) <= set(cli.EXIT_STATUSES), help_text
        assert version_text.split()[0] == node
