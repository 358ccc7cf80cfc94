"""Every dhrta console tool (the Python scripts and the C++ tools of the built
workspace) answers ``--version`` with its name and its package's version
(package.xml), exit status 0."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SCRIPTS = os.path.join(REPO, "dhrta", "scripts")
PY_TOOLS = ["dhrta_plan", "run_mission", "make_problems", "plan_bench", "reproduce", "experiment_failures",
            "fleet_launch"]
CPP_TOOLS = [("dhrta", "dhrta_allocate"), ("dhrta", "allocation_bench"), ("auv_sim", "navigation_bench")]


def version(package):
    return ET.parse(os.path.join(REPO, package, "package.xml")).findtext("version")


def tool_argv(package, tool):
    """The command of a tool: the script with this interpreter, or the built binary
    (found like rosrun does, through catkin_find: the sourced devel or install space)."""
    if (package, tool) not in CPP_TOOLS:
        return [sys.executable, os.path.join(SCRIPTS, tool)]
    res = subprocess.run(["catkin_find", "--first-only", package, tool], stdout=subprocess.PIPE,
                         universal_newlines=True)
    path = res.stdout.strip()
    assert res.returncode == 0 and os.access(path, os.X_OK), "%s not built (source devel/setup.bash)" % tool
    return [path]


def run_tool(package, tool, *args):
    src = os.path.join(REPO, "dhrta", "src")
    env = dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(tool_argv(package, tool) + list(args), env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=60)


ALL_TOOLS = [("dhrta", t) for t in PY_TOOLS] + CPP_TOOLS


@pytest.mark.parametrize("package,tool", ALL_TOOLS)
def test_version(package, tool):
    res = run_tool(package, tool, "--version")
    assert res.returncode == 0, res.stdout + res.stderr
    assert res.stdout.strip() == "%s %s" % (tool, version(package))
