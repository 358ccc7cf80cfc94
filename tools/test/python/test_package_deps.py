"""Every catkin package declares what its code uses.

Read off the sources of each package of the workspace:
* Python ``import``s (modules, scripts and tests, with or without ``.py``);
* C++ ``#include <pkg/...>`` (public headers in include/, sources, tests);
* the ROS tools its code runs (``roslaunch``, ``roscore``, ``rosrun``);
* the nodes and packages of its launch and rostest files (``pkg="..."``, ``$(find ...)``);
* the message packages its .msg/.srv/.action fields use;
and checked against its package.xml: runtime code needs an exec dependency,
public headers a build_export dependency, sources a build dependency, tests a
test (or runtime) dependency.  A module or header this file does not know fails
the test too, so a new dependency is mapped (and declared) when it is added.
"""
import ast
import os
import re
import subprocess
import sys

import pytest
from catkin_pkg.package import parse_package

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SKIP_DIRS = {"build", "devel", "install", ".venv", ".git", "__pycache__", "docs"}

#: Python top-level module -> its package.xml key (a catkin package or a rosdep key)
PY_MODULES = {
    "rospy": "rospy", "rostest": "rostest", "rosunit": "rosunit", "roslib": "roslib",
    "rosgraph": "rosgraph", "rosnode": "rosnode", "roslaunch": "roslaunch", "rospkg": "python3-rospkg",
    "actionlib": "actionlib", "actionlib_msgs": "actionlib_msgs", "std_msgs": "std_msgs",
    "std_srvs": "std_srvs", "geometry_msgs": "geometry_msgs", "nav_msgs": "nav_msgs",
    "diagnostic_msgs": "diagnostic_msgs", "sensor_msgs": "sensor_msgs", "rosgraph_msgs": "rosgraph_msgs",
    "visualization_msgs": "visualization_msgs", "tf2_ros": "tf2_ros", "dhrta_msgs": "dhrta_msgs",
    "dhrta": "dhrta", "yaml": "python3-yaml", "numpy": "python3-numpy",
    "matplotlib": "python3-matplotlib", "pytest": "python3-pytest", "catkin_pkg": "python3-catkin-pkg",
}
#: C++ include prefix (``#include <prefix/...>``) -> its package.xml key
CPP_PREFIXES = {
    "ros": "roscpp", "actionlib": "actionlib", "actionlib_msgs": "actionlib_msgs", "std_msgs": "std_msgs",
    "std_srvs": "std_srvs", "geometry_msgs": "geometry_msgs", "nav_msgs": "nav_msgs",
    "visualization_msgs": "visualization_msgs", "rosgraph_msgs": "rosgraph_msgs", "sensor_msgs": "sensor_msgs",
    "diagnostic_msgs": "diagnostic_msgs", "tf2_ros": "tf2_ros", "dhrta_msgs": "dhrta_msgs",
    "Eigen": "eigen", "yaml-cpp": "yaml-cpp", "ompl": "ompl", "gtest": "gtest", "dhrta_yaml": "dhrta_yaml",
    "sys": None, "bits": None,   # the C library
}
#: ROS command-line tools the code runs -> the package that provides them
TOOLS = {"roslaunch": "roslaunch", "roscore": "roslaunch", "rosrun": "rosbash"}
#: optional at run time, said so next to the use (mission.launch starts rviz only when asked)
OPTIONAL = {"rviz"}
CPP_EXT = (".cpp", ".cc", ".h", ".hpp")
_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
_TOOL_CALL = re.compile(r'[\[(]\s*"(%s)"' % "|".join(TOOLS))
_LAUNCH_PKG = re.compile(r'\bpkg="([A-Za-z0-9_]+)"|\$\(find ([A-Za-z0-9_]+)\)')
_MSG_FIELD = re.compile(r"^\s*([A-Za-z0-9_]+)/[A-Za-z0-9_]+(\[\d*\])?\s+\w+", re.M)


def packages():
    found = []
    for d, dirs, files in os.walk(REPO):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS)
        if "CATKIN_IGNORE" in files:
            dirs[:] = []
            continue
        if "package.xml" in files:
            found.append(d)
            dirs[:] = []
    return found


def is_python(path):
    if path.endswith(".py"):
        return True
    if os.path.splitext(path)[1]:
        return False
    try:
        with open(path, "rb") as f:
            return re.match(rb"#!.*python", f.readline()) is not None
    except OSError:
        return False


def role(rel, compiled):
    """What a use in file ``rel`` needs: 'test' (tests), 'public' (installed
    headers), 'build' (compiled sources) or 'run' (Python, launch files)."""
    parts = rel.split(os.sep)
    if "test" in parts:
        return "test"
    if compiled:
        return "public" if parts[0] == "include" else "build"
    return "run"


def python_imports(path):
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split(".")[0], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0], node.lineno


def uses(pkg_dir, name):
    """[(key, role, 'file:line what')] of package ``name`` at ``pkg_dir``."""
    out = []
    own_python = set(os.listdir(os.path.join(pkg_dir, "src"))) if os.path.isdir(os.path.join(pkg_dir, "src")) else set()
    for d, dirs, files in os.walk(pkg_dir):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS]
        for fn in files:
            path = os.path.join(d, fn)
            rel = os.path.relpath(path, pkg_dir)
            where = "%s/%s" % (name, rel)
            r = role(rel, fn.endswith(CPP_EXT))
            if fn == "setup.py":
                continue    # catkin_python_setup's, run at build time by catkin
            if is_python(path):
                for mod, line in python_imports(path):
                    if mod in sys.stdlib_module_names or mod in own_python or mod == "__future__":
                        continue
                    if os.path.isfile(os.path.join(d, mod + ".py")):
                        continue    # a module beside it (the tests' shared helpers)
                    assert mod in PY_MODULES, "%s:%d imports %s: map it in PY_MODULES (and declare it)" % (
                        where, line, mod)
                    out.append((PY_MODULES[mod], r, "%s:%d import %s" % (where, line, mod)))
                with open(path, encoding="utf-8") as f:
                    for m in _TOOL_CALL.finditer(f.read()):
                        out.append((TOOLS[m.group(1)], r, "%s runs %s" % (where, m.group(1))))
            elif fn.endswith(CPP_EXT):
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                for m in _INCLUDE.finditer(text):
                    inc = m.group(1)
                    if "/" not in inc:
                        continue    # the C++ standard library
                    prefix = inc.split("/")[0]
                    if prefix == name:
                        continue
                    assert prefix in CPP_PREFIXES, "%s includes <%s>: map it in CPP_PREFIXES (and declare it)" % (
                        where, inc)
                    if CPP_PREFIXES[prefix]:
                        out.append((CPP_PREFIXES[prefix], r, "%s #include <%s>" % (where, inc)))
            elif fn.endswith((".launch", ".test")):
                with open(path, encoding="utf-8") as f:
                    for m in _LAUNCH_PKG.finditer(f.read()):
                        dep = m.group(1) or m.group(2)
                        if dep != name:
                            out.append((dep, r,
                                        "%s uses package %s" % (where, dep)))
            elif fn.endswith((".msg", ".srv", ".action")):
                with open(path, encoding="utf-8") as f:
                    for m in _MSG_FIELD.finditer(f.read()):
                        if m.group(1) != name:
                            out.append((m.group(1), "msg", "%s field of %s" % (where, m.group(1))))
    return out


def runs_on(pkg, name, seen=None):
    """True when workspace package ``pkg`` needs ``name`` at run time (exec
    dependencies, recursively)."""
    seen = set() if seen is None else seen
    ws = {parse_package(os.path.join(d, "package.xml")).name: d for d in packages()}
    if pkg in seen or pkg not in ws:
        return False
    seen.add(pkg)
    deps = {d.name for d in parse_package(os.path.join(ws[pkg], "package.xml")).exec_depends}
    return name in deps or any(runs_on(d, name, seen) for d in deps)


def missing(pkg_dir):
    p = parse_package(os.path.join(pkg_dir, "package.xml"))
    names = lambda deps: {d.name for d in deps}   # noqa: E731
    build, export, exe, test = (names(p.build_depends), names(p.build_export_depends),
                                names(p.exec_depends), names(p.test_depends))
    need = {"run": (exe, "exec_depend"), "build": (build, "build_depend"),
            "public": (build & export, "build_export_depend"),
            "test": (test | exe | build, "test_depend"), "msg": (build & exe, "depend")}
    bad = []
    for key, r, what in uses(pkg_dir, p.name):
        have, kind = need[r]
        if key in have or key in OPTIONAL:
            continue
        if r == "test" and runs_on(key, p.name):
            continue    # a test of this package uses one that runs it (dhrta's rostests start
            # dhrta_bringup's launch files): a test_depend would be a cycle in catkin's build order
        bad.append("%s: %s needs <%s>%s</...>" % (what, p.name, kind, key))
    return sorted(set(bad))


@pytest.mark.parametrize("pkg_dir", packages(), ids=os.path.basename)
def test_package_xml_declares_what_the_code_uses(pkg_dir):
    assert missing(pkg_dir) == []


def test_the_check_finds_a_missing_dependency(tmp_path):
    pkg = tmp_path / "demo_pkg"
    (pkg / "scripts").mkdir(parents=True)
    (pkg / "include" / "demo_pkg").mkdir(parents=True)
    (pkg / "package.xml").write_text(
        '<?xml version="1.0"?><package format="3"><name>demo_pkg</name><version>0.0.0</version>'
        '<description>d</description><maintainer email="dev@example.org">a</maintainer><license>BSD</license>'
        '<buildtool_depend>catkin</buildtool_depend><build_depend>eigen</build_depend>'
        '<exec_depend>rospy</exec_depend></package>')
    (pkg / "scripts" / "node").write_text("#!/usr/bin/env python3\nimport rospy\nfrom std_srvs.srv import Empty\n")
    (pkg / "include" / "demo_pkg" / "a.h").write_text("#include <Eigen/Dense>\n#include <vector>\n")
    assert missing(str(pkg)) == [
        "demo_pkg/include/demo_pkg/a.h #include <Eigen/Dense>: demo_pkg needs <build_export_depend>eigen</...>",
        "demo_pkg/scripts/node:3 import std_srvs: demo_pkg needs <exec_depend>std_srvs</...>"]


def test_catkin_lint_is_clean():
    """catkin_lint (Debian's catkin-lint, tools/apt-packages.txt): no error and no warning."""
    res = subprocess.run(["catkin_lint", "--strict", "--offline", REPO], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert res.returncode == 0 and "found 0 problems" in res.stdout, res.stdout
