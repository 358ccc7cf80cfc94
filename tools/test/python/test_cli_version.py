"""Every dhrta Python tool answers ``--version`` with its name and dhrta's version
(package.xml), exit status 0."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SCRIPTS = os.path.join(REPO, "dhrta", "scripts")
VERSION = ET.parse(os.path.join(REPO, "dhrta", "package.xml")).findtext("version")
TOOLS = ["dhrta_plan", "run_mission", "make_problems", "plan_bench", "reproduce", "experiment_failures"]


@pytest.mark.parametrize("tool", TOOLS)
def test_version(tool):
    src = os.path.join(REPO, "dhrta", "src")
    env = dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))
    res = subprocess.run([sys.executable, os.path.join(SCRIPTS, tool), "--version"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
    assert res.returncode == 0, res.stdout
    assert res.stdout.strip() == "%s %s" % (tool, VERSION)
