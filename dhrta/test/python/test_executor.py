"""Plain core of the action executors: PDDL action -> auv_sim request (no ROS)."""
import math
import os

import pytest
import yaml

from dhrta.execution.executor import (DEFAULT_RULES, SIM_ACTION_TYPES, ActionRule, ActionTable, DispatchLedger, ExecutorConfig,
                            RunningRecord,
                            MappingError, NavigateRequest, PerformRequest, feedback_info, goal_yaw,
                            load_mission, mission_places,
                            wall_bound, yaw_of_quaternion)
from dhrta.pddl.parser import read_domain

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
SIM_MISSION = os.path.join(ROOT, "auv_sim", "config", "test_mission.yaml")

WAYPOINTS = {"wp1": (60.0, 0.0, -20.0), "wp3": (95.0, 40.0, -50.0), "dock_wp": (0.0, -20.0, -10.0),
             "surface1": (30.0, 30.0, 0.0)}

# a plausible object for every parameter of the domain's actions
VALUES = {"auv": "auv1", "from": "wp3", "to": "wp1", "poi": "wp3", "wp": "dock_wp", "camera": "camera_auv1",
          "s_rock": "s_rock_auv1", "s_soil": "s_soil_auv1", "sonar": "sonar_auv1", "cad_model": "cad_auv1",
          "arm": "arm_auv1", "s1": "valve_closed", "s2": "valve_open"}


def table(overrides=None):
    return ActionTable.from_config(overrides, WAYPOINTS)


def domain_actions():
    dom = read_domain(DOMAIN)
    return [(a.name, [p.lstrip("?") for p in a.param_names]) for a in dom.actions]


def test_every_domain_action_has_a_rule():
    names = {n for n, _ in domain_actions()}
    assert names == set(DEFAULT_RULES), "domain actions and default rules differ"


@pytest.mark.parametrize("name,params", domain_actions())
def test_every_domain_action_maps_to_a_valid_sim_request(name, params):
    disp = [(p, VALUES[p]) for p in params]
    req = table().request(name, disp, 12.5)
    assert req.robot == "auv1"
    if isinstance(req, NavigateRequest):
        assert name == "navigation"
        assert req.destination == "wp1" and req.position == WAYPOINTS["wp1"]
        assert req.planned_duration == 12.5
    else:
        assert isinstance(req, PerformRequest)
        assert req.action_type in SIM_ACTION_TYPES
        assert req.target in WAYPOINTS  # every target of our domain is a waypoint the sim resolves
        if req.action_type == "recharge":
            assert req.duration == 0.0  # until full: energy := energy_capacity
        else:
            assert req.duration == 12.5
        if req.action_type == "manipulate-valve":
            assert req.argument == "open"
        else:
            assert req.argument == ""


def test_domain_to_sim_table():
    t = table()
    p = {"auv": "auv2", "poi": "wp3"}
    assert t.request("take_image", {**p, "camera": "c"}, 10).action_type == "take-image"
    assert t.request("rock_inspection", p, 30).action_type == "take-rock-sample"
    assert t.request("soil_inspection", p, 30).action_type == "take-soil-sample"
    assert t.request("structure_id", p, 20).action_type == "identify-structure"
    assert t.request("valve_inspection", p, 25).action_type == "inspect-valve"
    r = t.request("turn_valve", {**p, "s1": "valve_open", "s2": "valve_closed"}, 30)
    assert (r.action_type, r.target, r.argument, r.duration) == ("manipulate-valve", "wp3", "closed", 30.0)
    r = t.request("broadcast_data", {"auv": "auv2", "wp": "surface1"}, 10)
    assert (r.action_type, r.target, r.duration) == ("broadcast", "surface1", 10.0)
    r = t.request("refuel", {"auv": "auv2", "wp": "dock_wp"}, 60)
    assert (r.action_type, r.target) == ("recharge", "dock_wp")


def test_parameter_keys_are_normalised():
    r = table().request("NAVIGATION", [("?AUV", "auv1"), ("from", "wp3"), ("To", " wp1 ")], 5.0)
    assert isinstance(r, NavigateRequest) and r.destination == "wp1"


def test_unknown_action_fails_clearly():
    with pytest.raises(MappingError, match=r"unknown action 'dance'.*known: .*navigation"):
        table().request("dance", {"auv": "auv1"}, 1.0)
    assert table().robot_of("dance", {"auv": "auv1"}) is None


def test_missing_parameter_names_it():
    with pytest.raises(MappingError, match=r"take_image: parameter 'poi'"):
        table().request("take_image", {"auv": "auv1"}, 10.0)
    with pytest.raises(MappingError, match=r"parameter 'auv'"):
        table().request("navigation", {"to": "wp1"}, 10.0)


def test_unknown_waypoint_fails():
    with pytest.raises(MappingError, match=r"unknown waypoint 'nowhere'"):
        table().request("navigation", {"auv": "auv1", "from": "wp1", "to": "nowhere"}, 10.0)


def test_unknown_valve_state_fails():
    with pytest.raises(MappingError, match=r"'s2' = 'half_open' has no simulator argument"):
        table().request("turn_valve", {"auv": "auv1", "poi": "wp3", "s1": "valve_open", "s2": "half_open"}, 30)


def test_bad_planned_duration_fails():
    with pytest.raises(MappingError, match="duration must be > 0"):
        table().request("take_image", {"auv": "auv1", "poi": "wp3"}, 0.0)
    with pytest.raises(MappingError, match="duration must be > 0"):
        table().request("take_image", {"auv": "auv1", "poi": "wp3"}, float("nan"))


def test_robot_of():
    t = table()
    assert t.robot_of("navigation", {"auv": "auv3", "to": "wp1"}) == "auv3"
    assert t.robot_of("take_image", {"poi": "wp1"}) is None


def test_user_mapping_from_yaml_merges_over_defaults():
    amap = yaml.safe_load("""
goto: {kind: navigate, robot: r, to: dest}
snapshot: {kind: perform, action_type: take-image, robot: r, target: where}
open_it: {kind: perform, action_type: manipulate-valve, robot: r, target: v, argument: "=open", duration: 7}
charge: {kind: perform, action_type: recharge, robot: r, duration: until_full}
set_valve: {kind: perform, action_type: manipulate-valve, robot: r, target: v, argument: st,
            argument_map: {shut: closed}}
refuel: null
""")
    t = table(amap)
    assert t.request("goto", {"r": "a1", "dest": "wp3"}, 3).position == WAYPOINTS["wp3"]
    assert t.request("snapshot", {"r": "a1", "where": "wp1"}, 4).action_type == "take-image"
    r = t.request("open_it", {"r": "a1", "v": "wp3"}, 99)
    assert (r.argument, r.duration) == ("open", 7.0)
    r = t.request("charge", {"r": "a1"}, 60)
    assert (r.target, r.duration) == ("", 0.0)
    assert t.request("set_valve", {"r": "a1", "v": "wp3", "st": "shut"}, 5).argument == "closed"
    assert t.request("navigation", {"auv": "a1", "to": "wp1"}, 5).destination == "wp1"  # default kept
    with pytest.raises(MappingError, match="unknown action 'refuel'"):
        t.request("refuel", {"auv": "a1", "wp": "dock_wp"}, 60)


@pytest.mark.parametrize("entry,match", [
    ({"kind": "fly"}, "kind must be one of"),
    ({"action_type": "take-image"}, "kind is required"),
    ({"kind": "perform", "action_type": "take-photo"}, "action_type must be one of"),
    ({"kind": "perform", "action_type": "take-image", "duration": -1}, "duration must be"),
    ({"kind": "perform", "action_type": "take-image", "duration": "soon"}, "duration must be"),
    ({"kind": "perform", "action_type": "take-image", "speed": 3}, "unknown field"),
    ({"kind": "perform", "action_type": "take-image", "target": 3}, "target must be a string"),
    ({"kind": "navigate", "to": ""}, "destination is required"),
    ("navigate", "must be a mapping"),
])
def test_bad_mapping_entries_name_the_entry(entry, match):
    with pytest.raises(MappingError, match=r"action_map\.mine: .*" + match):
        table({"mine": entry})


def test_rule_object_checks():
    with pytest.raises(MappingError):
        ActionRule("perform", action_type="recharge", duration=True)


def test_waypoints_from_sim_mission_file():
    wps, valves = load_mission(SIM_MISSION)
    assert wps["wp3"] == (95.0, 40.0, -50.0)
    assert len([w for w in wps if w.startswith("wp")]) == 7 and valves == {}


def test_a_bad_mission_file_is_refused_with_its_line(tmp_path):
    bad = tmp_path / "m.yaml"
    bad.write_text(open(SMALL_MISSION).read().replace("{name: rock1, x: 80,", "{name: rock1, x: eighty,"))
    with pytest.raises(MappingError, match=r"m\.yaml:\d+: waypoints\[\d+\]\.x: must be a number"):
        load_mission(str(bad))


def test_missing_mission_file():
    with pytest.raises(MappingError, match="cannot read"):
        load_mission("/nonexistent/mission.yaml")


def test_geometry_helpers():
    assert goal_yaw((0, 0, 0), (10, 10, -5), 1.0) == pytest.approx(math.pi / 4)
    assert goal_yaw((0, 0, 0), (0, 0, -5), 1.0) == 1.0  # straight down: keep heading
    assert yaw_of_quaternion(0, 0, math.sin(0.3), math.cos(0.3)) == pytest.approx(0.6)
    assert yaw_of_quaternion(0, 0, 0, 0) == 0.0
    # 100 sim s at 200x, 3x margin + 10 s slack
    assert wall_bound(100, 200, 3, 10) == pytest.approx(11.5)


def test_ledger_runs_an_action_once_per_plan():
    led = DispatchLedger()
    assert led.accept(0, 3)
    assert not led.accept(0, 3)
    assert led.accept(1, 3)  # a replan numbers its actions again
    assert len(led) == 2


def test_feedback_info():
    r = PerformRequest("auv1", "take-image", "wp1", "", 10)
    assert feedback_info("not at wp1", r) == [("reason", "not at wp1"), ("sim_action", "take-image wp1")]
    n = NavigateRequest("auv1", "wp1", (0, 0, 0), 3)
    assert feedback_info("", n, [("result", "arrived")]) == [("destination", "wp1"), ("result", "arrived")]


def test_config_from_params(tmp_path):
    m = tmp_path / "m.yaml"
    m.write_text("waypoints: [{name: a, x: 0, y: 0, z: 0}]\n")
    cfg = ExecutorConfig.from_params({"mission": str(m)}.get, "/auv2/")
    assert cfg.robot == "auv2"
    assert cfg.pose_topic == "/auv2/pose_gt" and cfg.follow_path_action == "/auv2/follow_path"
    assert cfg.perform_action_action == "/auv2/perform_action"
    assert cfg.dispatch_topic == "plan_dispatcher/action_dispatch"
    cfg = ExecutorConfig.from_params({"robot": "r7"}.get, "/", {"/mission_file": str(m)}.get)
    assert cfg.robot == "r7" and cfg.mission == str(m)


@pytest.mark.parametrize("params,ns,match", [
    ({}, "/auv1/", r"~mission \(or /mission_file\) is required"),
    ({"mission": "/nonexistent.yaml"}, "/auv1/", "no such file"),
    ({"mission": "M"}, "/", "~robot"),
    ({"mission": "M", "speed_factor": 0}, "/auv1/", "~speed_factor must be a number > 0"),
    ({"mission": "M", "timeout_slack": "x"}, "/auv1/", "~timeout_slack"),
    ({"mission": "M", "action_map": [1]}, "/auv1/", "~action_map must be a mapping"),
])
def test_config_errors_name_the_parameter(tmp_path, params, ns, match):
    m = tmp_path / "m.yaml"
    m.write_text("waypoints: [{name: a, x: 0, y: 0, z: 0}]\n")
    params = {k: (str(m) if v == "M" else v) for k, v in params.items()}
    with pytest.raises(MappingError, match=match):
        ExecutorConfig.from_params(params.get, ns)


SMALL_MISSION = os.path.join(ROOT, "pddl", "missions", "small.yaml")


def test_valve_actions_target_the_valve_beside_the_waypoint():
    wps, valves = load_mission(SMALL_MISSION)
    assert valves == {"bop1_n": "v1", "bop1_s": "v2"}
    t = ActionTable.from_config(None, wps, valves)
    r = t.request("turn_valve", {"auv": "auv1", "poi": "bop1_n", "s1": "valve_closed", "s2": "valve_open"}, 30)
    assert (r.target, r.argument) == ("v1", "open")
    assert t.request("valve_inspection", {"auv": "auv1", "poi": "bop1_s"}, 25).target == "v2"
    # other actions at that waypoint keep the waypoint; a waypoint without a valve is sent as is
    assert t.request("take_image", {"auv": "auv1", "poi": "bop1_n"}, 10).target == "bop1_n"
    assert t.request("valve_inspection", {"auv": "auv1", "poi": "bop1_e"}, 25).target == "bop1_e"


def test_valves_by_the_waypoint_beside_them():
    from dhrta.mission.model import parse_mission
    assert mission_places(parse_mission(open(SMALL_MISSION).read()))[1] == {"bop1_n": "v1", "bop1_s": "v2"}


def test_valve_requests_carry_the_waypoint_to_close_in_on():
    wps, valves = load_mission(SMALL_MISSION)
    t = ActionTable.from_config(None, wps, valves)
    r = t.request("valve_inspection", {"auv": "auv1", "poi": "bop1_n"}, 25)
    assert r.approach == ("bop1_n", wps["bop1_n"])
    assert t.request("take_image", {"auv": "auv1", "poi": "bop1_n"}, 10).approach is None


def test_out_of_reach_messages():
    from dhrta.execution.executor import out_of_reach
    assert out_of_reach("perform_action: not at bop1: 5.0 m above its top")
    assert out_of_reach("not at wp3: 7.2 m away (action radius 5.0 m)")
    assert not out_of_reach("perform_action: auv1 lacks the capability take-rock-sample")
    assert not out_of_reach("perform_action: battery empty")


def test_running_record_survives_a_crash_and_is_cleared_after_feedback(tmp_path):
    path = str(tmp_path / "auv1" / "executor_running.json")
    rec = RunningRecord(path, "run-a")
    assert rec.interrupted() is None                  # nothing left: a first start
    rec.start(3, 7, "navigation", [("v", "auv1"), ("from", "wp1"), ("to", "wp2")])
    # the process dies here: the next one (respawned under the same master) reads what was running
    left = RunningRecord(path, "run-a").interrupted()
    assert left == {"plan_id": 3, "action_id": 7, "name": "navigation",
                    "parameters": [["v", "auv1"], ["from", "wp1"], ["to", "wp2"]], "run": "run-a"}
    rec.clear()                                       # its feedback went out
    assert RunningRecord(path, "run-a").interrupted() is None
    # left by a stack under another master: its dispatcher is gone, nothing to report
    rec.start(0, 0, "take_image", [])
    assert RunningRecord(path, "run-b").interrupted() is None
    assert not os.path.exists(path)
    rec.clear()                                       # twice is harmless
    with open(path, "w") as fh:
        fh.write("{torn")
    assert RunningRecord(path).interrupted() is None  # not a record: ignored and removed
    assert not os.path.exists(path)
    off = RunningRecord("")                           # not kept
    off.start(1, 1, "x", [])
    assert off.interrupted() is None


def test_running_file_parameter(tmp_path):
    mission = tmp_path / "m.yaml"
    mission.write_text("vehicles: []\n")
    params = {"mission": str(mission), "robot": "auv1"}
    assert ExecutorConfig.from_params(params.get, "/auv1/").running_file == ""
    params["running_file"] = str(tmp_path / "r.json")
    assert ExecutorConfig.from_params(params.get, "/auv1/").running_file == str(tmp_path / "r.json")
