"""Mission file loading and validation (dhrta.mission.model): the committed missions
load; each wrong or missing field is an error naming its path and line."""
import os
import re

import pytest

from dhrta.mission.model import MissionError, load_mission, parse_mission

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
MISSIONS = os.path.join(ROOT, "pddl", "missions")

GOOD = """\
mission: {name: t1, seabed_z: -60.0}
vehicles:
  - name: auv1
    capabilities: [take-image, inspect-valve, manipulate-valve]
    start: {x: 0, y: 0, z: -10}
    speed: 1.5
  - name: auv2
    capabilities: [take-rock-sample]
    start: {x: 5, y: 0, z: -10}
waypoints:
  - {name: wp0, x: 0, y: 0, z: -10}
  - {name: wp1, x: 40, y: 0, z: -20}
  - {name: wp2, x: 40, y: 20, z: -40}
structures:
  - {name: bop1, x: 40, y: 26, radius: 2, height: 10, valves: [{name: v1, state: closed, waypoint: wp2}]}
docks:
  - {name: d1, waypoint: wp0}
goals:
  - {name: g1, type: take-image, waypoint: wp1}
  - {type: inspect-valve, valve: v1}
  - {type: manipulate-valve, valve: v1, state: open}
  - {name: g4, type: take-rock-sample, waypoint: wp1}
planning: {planner: kairos-fast, timeout: 10, gamma: 0.5}
"""


def _lines(text):
    return text.splitlines()


def test_committed_missions_load():
    small = load_mission(os.path.join(MISSIONS, "small.yaml"))
    assert [v.name for v in small.vehicles] == ["auv1", "auv2", "auv3"]
    assert len(small.goals) == 8
    default = load_mission(os.path.join(MISSIONS, "default.yaml"))
    assert len(default.vehicles) == 5
    assert 35 <= len(default.goals) <= 45
    assert {g.type for g in default.goals} == {"take-image", "take-rock-sample", "take-soil-sample",
                                                "identify-structure", "inspect-valve", "manipulate-valve"}
    assert default.docks and default.surface_points
    assert len(default.structures) >= 6


def test_good_mission_fields():
    m = parse_mission(GOOD, "good.yaml")
    assert m.name == "t1"
    assert m.vehicle("auv1").start_waypoint == "wp0"          # a waypoint at the start pose
    assert m.vehicle("auv2").start_waypoint == "auv2_start"   # none there: synthetic
    assert m.waypoints["auv2_start"].synthetic
    g2 = m.goal("g2")                                          # default names: position in the list
    assert (g2.type, g2.waypoint, g2.valve, g2.structure) == ("inspect-valve", "wp2", "v1", "bop1")
    g3 = m.goal("g3")
    assert g3.atom == ("valve_turned", "wp2") and g3.state == "open"
    assert m.planning.planner == "kairos-fast" and m.planning.gamma == 0.5
    assert m.capable(m.goal("g4")) == ["auv2"]
    assert "auv2_start" in m.relevant_waypoints() and "wp1" in m.relevant_waypoints()


def _error(text):
    with pytest.raises(MissionError) as info:
        parse_mission(text, "m.yaml")
    return info.value


def _replace(old, new, text=GOOD):
    assert old in text
    return text.replace(old, new, 1)


def _line_of(text, needle):
    for i, line in enumerate(text.splitlines(), 1):
        if needle in line:
            return i
    raise AssertionError(needle)


@pytest.mark.parametrize("old,new,path,needle,words", [
    ("{name: g4, type: take-rock-sample, waypoint: wp1}", "{name: g4, type: take-rock-sample, waypoint: wp9}",
     "goals[3].waypoint", "wp9", "unknown waypoint"),
    ("{name: g1, type: take-image,", "{name: g1, type: take-photo,", "goals[0].type", "take-photo",
     "unknown goal type"),
    ("[take-rock-sample]", "[take-rock-sample, magnetometer]", "vehicles[1].capabilities[1]", "magnetometer",
     "unknown capability"),
    ("  - name: auv2\n", "  - name: 2auv\n", "vehicles[1].name", "2auv", "PDDL identifier"),
    ("{name: wp1, x: 40,", "{name: wp1, x: forty,", "waypoints[1].x", "forty", "number"),
    ("{name: wp2, x: 40, y: 20, z: -40}", "{name: wp2, x: 40, y: 20, z: -80}", "waypoints[2].z", "z: -80",
     "seabed"),
    ("{type: inspect-valve, valve: v1}", "{type: inspect-valve, valve: v7}", "goals[1].valve", "v7",
     "unknown valve"),
    ("valve: v1, state: open}", "valve: v1, state: closed}", "goals[2].state", "state: closed}", "already"),
    ("{name: d1, waypoint: wp0}", "{name: wp1, waypoint: wp0}", "docks[0].name", "{name: wp1, waypoint: wp0}",
     "duplicate name"),
    ("gamma: 0.5}", "gamma: 1.5}", "planning.gamma", "gamma: 1.5", "[0, 1]"),
    ("    speed: 1.5\n", "    speed: -1\n", "vehicles[0].speed", "speed: -1", "> 0"),
])
def test_bad_field_named_with_line(old, new, path, needle, words):
    text = _replace(old, new)
    e = _error(text)
    assert e.path == path, str(e)
    assert e.line == _line_of(text, needle), str(e)
    assert words in e.problem
    assert str(e).startswith("m.yaml:%d: %s: " % (e.line, path))


def test_missing_fields_named():
    text = _replace("    start: {x: 5, y: 0, z: -10}\n", "")
    e = _error(text)
    assert e.path == "vehicles[1].start" and e.problem == "missing"
    assert e.line == _line_of(text, "- name: auv2")
    e = _error(_replace("  - {name: g4, type: take-rock-sample, waypoint: wp1}\n",
                        "  - {name: g4, type: take-rock-sample}\n"))
    assert e.path == "goals[3].waypoint" and e.problem == "missing"
    e = _error(_replace("goals:\n", "targets:\n"))
    assert e.path == "goals"
    e = _error(_replace("{type: manipulate-valve, valve: v1, state: open}", "{type: manipulate-valve, valve: v1}"))
    assert e.path == "goals[2].state"


def test_no_capable_vehicle_and_duplicate_goal():
    e = _error(_replace("{name: g1, type: take-image, waypoint: wp1}", "{name: g1, type: take-soil-sample, waypoint: wp1}"))
    assert e.path == "goals[0].type" and "no vehicle" in e.problem
    e = _error(_replace("{name: g4, type: take-rock-sample, waypoint: wp1}", "{name: g4, type: take-image, waypoint: wp1}"))
    assert e.path == "goals[3]" and "same goal as g1" in e.problem


def test_yaml_syntax_error_has_line():
    e = _error(GOOD.replace("  - {name: wp1, x: 40, y: 0, z: -20}", "  - {name: wp1, x: 40, y: 0, z: -20"))
    assert "YAML syntax error" in e.problem and e.line > 0


def test_bad_mission_file():
    path = os.path.join(MISSIONS, "bad", "bad_goal_waypoint.yaml")
    with pytest.raises(MissionError) as info:
        load_mission(path)
    e = info.value
    assert e.path == "goals[2].waypoint"
    with open(path) as f:
        assert "wp99" in f.read().splitlines()[e.line - 1]
    assert re.match(r".*bad_goal_waypoint\.yaml:\d+: goals\[2\]\.waypoint: unknown waypoint 'wp99'", str(e))


def test_unreadable_file(tmp_path):
    with pytest.raises(MissionError) as info:
        load_mission(str(tmp_path / "nope.yaml"))
    assert "cannot read" in str(info.value)
