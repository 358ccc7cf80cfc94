"""Reallocation of a lost robot's goals (dhrta.coordinator.recovery), the failure schedule
and the mission file's failures section (plain functions, no ROS)."""
import os

import pytest

from dhrta.coordinator.recovery import (Dice, RobotSnapshot, extension_updates, failure_schedule, new_goals_from_response,
                            reallocation_request)
from dhrta.mission.model import MissionError, load_mission, parse_mission

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")


def _small_text():
    with open(SMALL) as f:
        return f.read()


def _snapshots(mission, goals_of, lost=()):
    return {v.name: RobotSnapshot(v.name, v.position, v.start_waypoint, 100.0, 50.0, list(goals_of.get(v.name, [])),
                                  v.name in lost) for v in mission.vehicles}


def test_request_keeps_others_goals_and_moves_only_open_goals_of_the_lost_robot():
    m = load_mission(SMALL)
    # auv1: R2 (image, identify, inspect, manipulate); auv3: R3 (image, soil, inspect, manipulate)
    goals_of = {"auv1": ["g1", "g2"], "auv3": ["g3", "g4"], "auv2": ["g5", "g6"]}
    statuses = {"g1": "achieved", "g2": "allocated", "g3": "allocated", "g4": "allocated",
                "g5": "achieved", "g6": "allocated"}
    snaps = _snapshots(m, {"auv1": ["g1", "g2"], "auv3": ["g3", "g4"], "auv2": ["g5", "g6"]})
    req = reallocation_request(m, statuses, snaps, "auv3")
    assert req.robots == ["auv1", "auv2"]
    assert req.to_reallocate == ["g3", "g4"]          # both open; auv1 and auv2 inspect, auv1 manipulates
    assert req.unachievable == {}
    init = {s.name: s for s in req.initial_state}
    assert init["auv1"].goals == ["g2"]               # achieved g1 is not in the request
    assert init["auv2"].goals == ["g6"]
    assert init["auv1"].makespan == 100.0
    assert set(req.goals) == {"g2", "g6", "g3", "g4"}
    gains, unach = new_goals_from_response(req, {"auv1": ["g2", "g4"], "auv2": ["g6", "g3"]}, {})
    assert gains == {"auv1": ["g4"], "auv2": ["g3"]}
    assert unach == {}


def test_goal_nobody_left_can_do_is_unachievable():
    m = load_mission(SMALL)
    g6 = m.goal("g6")
    assert g6.type == "take-rock-sample" and m.capable(g6) == ["auv2"]
    statuses = {"g6": "allocated", "g5": "allocated"}
    snaps = _snapshots(m, {"auv2": ["g6", "g5"]})
    req = reallocation_request(m, statuses, snaps, "auv2")
    assert req.to_reallocate == ["g5"]
    assert "g6" in req.unachievable and "take-rock-sample" in req.unachievable["g6"]
    gains, unach = new_goals_from_response(req, {"auv1": [], "auv3": ["g5"]}, {})
    assert gains == {"auv3": ["g5"]}
    assert set(unach) == {"g6"}


def test_goal_the_allocator_leaves_out_is_unachievable_with_its_reason():
    m = load_mission(SMALL)
    snaps = _snapshots(m, {"auv3": ["g3"]})
    req = reallocation_request(m, {"g3": "allocated"}, snaps, "auv3")
    gains, unach = new_goals_from_response(req, {"auv1": [], "auv2": []}, {"g3": "unreachable"})
    assert gains == {} and unach == {"g3": "unreachable"}


def test_already_lost_robots_get_nothing():
    m = load_mission(SMALL)
    snaps = _snapshots(m, {"auv3": ["g3"], "auv2": ["g6"]}, lost=("auv2",))
    req = reallocation_request(m, {"g3": "allocated", "g6": "allocated"}, snaps, "auv3")
    assert req.robots == ["auv1"]
    assert req.to_reallocate == ["g3"]


def test_failure_schedule_is_seeded_and_sorted():
    text = _small_text() + """
failures:
  seed: 7
  actions: {count: 3, window: [0.2, 0.8], robots: [auv1, auv3]}
  vehicles_lost: [{robot: auv2, at: 50.0}, {fraction: 0.5}]
"""
    f = parse_mission(text).failures
    a = failure_schedule(f, ["auv1", "auv2", "auv3"], 1000.0)
    b = failure_schedule(f, ["auv1", "auv2", "auv3"], 1000.0)
    assert a == b
    assert [x.at for x in a] == sorted(x.at for x in a)
    acts = [x for x in a if x.kind == "action"]
    assert len(acts) == 3 and all(200.0 <= x.at <= 800.0 and x.robot in ("auv1", "auv3") for x in acts)
    lost = [x for x in a if x.kind == "vehicle"]
    assert {x.at for x in lost} == {50.0, 500.0}
    f.seed = 8
    assert failure_schedule(f, ["auv1", "auv2", "auv3"], 1000.0) != a


def test_random_action_failure_hits_only_a_robot_whose_plan_runs_then():
    text = _small_text() + """
failures:
  seed: 3
  actions: {count: 40, window: [0.2, 0.8]}
"""
    f = parse_mission(text).failures
    robots = ["auv1", "auv2", "auv3"]
    # auv1 has no plan, auv2's plan ends at 500 s, auv3's at 1000 s (the makespan)
    ends = {"auv1": 0.0, "auv2": 500.0, "auv3": 1000.0}
    a = failure_schedule(f, robots, 1000.0, ends)
    assert a == failure_schedule(f, robots, 1000.0, dict(ends))       # seeded
    assert len(a) == 40 and all(x.kind == "action" for x in a)
    for x in a:
        assert x.robot != "auv1"                                        # idle: never hit
        assert x.robot == "auv3" or x.at < 500.0                        # auv2 only while its plan runs
    assert {x.robot for x in a} == {"auv2", "auv3"}
    # without the plans (the old draw), idle robots are hit too
    assert "auv1" in {x.robot for x in failure_schedule(f, robots, 1000.0)}
    # nobody's plan runs at that time: a robot with a plan; no plans at all: anyone of the pool
    late = {"auv1": 0.0, "auv2": 100.0, "auv3": 0.0}
    assert {x.robot for x in failure_schedule(f, robots, 1000.0, late)} == {"auv2"}
    assert {x.robot for x in failure_schedule(f, robots, 1000.0, {})} == set(robots)
    # an explicit robots: list is still the pool
    f.random_actions.robots = ["auv1", "auv2"]
    assert {x.robot for x in failure_schedule(f, robots, 1000.0, ends)} == {"auv2"}


def test_dice_is_seeded():
    d1, d2 = Dice(3, 0.5, 0.3), Dice(3, 0.5, 0.3)
    s1 = [d1.replan_succeeds() for _ in range(50)]
    assert s1 == [d2.replan_succeeds() for _ in range(50)]
    assert 0 < sum(s1) < 50
    assert all(Dice(1, 1.0).replan_succeeds() for _ in range(20))
    assert not any(Dice(1, 1.0, 0.0).central_node_fails() for _ in range(20))


def test_mission_failures_section_defaults_and_errors():
    m = parse_mission(_small_text())
    assert m.coordination == "decentralised" and not m.failures.any
    m = parse_mission(_small_text() + "coordination: centralised\nfailures: {planner: {replan_success: 0.2}}\n")
    assert m.coordination == "centralised" and m.failures.replan_success == 0.2
    for bad, field in [("coordination: both\n", "coordination"),
                       ("failures: {planner: {replan_success: 1.5}}\n", "failures.planner.replan_success"),
                       ("failures: {actions: [{robot: auv1}]}\n", "failures.actions[0]"),
                       ("failures: {actions: [{robot: auv1, at: 1, fraction: 0.5}]}\n", "failures.actions[0]"),
                       ("failures: {vehicles_lost: [{robot: nobody, at: 1}]}\n", "failures.vehicles_lost[0].robot"),
                       ("failures: {actions: {count: 1, window: [0.9, 0.1]}}\n", "failures.actions.window")]:
        with pytest.raises(MissionError) as e:
            parse_mission(_small_text() + bad)
        assert e.value.path == field, (bad, str(e.value))


class _K:
    def __init__(self, instance_name="", attribute_name="", args=()):
        self.instance_name, self.attribute_name, self._args = instance_name, attribute_name, tuple(args)

    def args(self):
        return self._args


class _U:
    def __init__(self, t, k):
        self.update_type, self.knowledge = t, k


def test_extension_updates_add_only_new_objects_their_facts_and_new_goals():
    ups = [_U(0, _K("auv1")), _U(0, _K("wp1")), _U(0, _K("wp9")),
           _U(0, _K(attribute_name="at", args=("auv1", "wp1"))),
           _U(0, _K(attribute_name="distance", args=("wp1", "wp9"))),
           _U(0, _K(attribute_name="energy", args=("auv1",))),
           _U(1, _K(attribute_name="image_taken", args=("wp1",))),
           _U(1, _K(attribute_name="image_taken", args=("wp9",)))]
    out = extension_updates(ups, ["auv1", "wp1"], [("image_taken", "wp9")])
    got = [(u.update_type, u.knowledge.instance_name or (u.knowledge.attribute_name,) + u.knowledge.args())
           for u in out]
    assert got == [(0, "wp9"), (0, ("distance", "wp1", "wp9")), (1, ("image_taken", "wp9"))]


def test_centralised_fleet_plan_split_per_robot_and_state_problem():
    from dhrta.mission.pddl import ACTION_OF_PREDICATE, euclidean_matrix, fleet_state_problem
    from dhrta.coordinator.recovery import goals_of_parts, split_fleet_plan
    from dhrta.planning import TimedAction
    import dataclasses
    m = load_mission(SMALL)
    acts = [TimedAction(0.0, "navigation", ("auv1", "deploy1", "pipe1"), 50.0),
            TimedAction(50.0, "take_image", ("auv1", "pipe1", "camera_auv1"), 10.0),
            TimedAction(0.0, "navigation", ("auv2", "deploy2", "rock1"), 80.0),
            TimedAction(80.0, "rock_inspection", ("auv2", "rock1", "rock_auv2"), 30.0)]
    parts = split_fleet_plan(acts, ["auv1", "auv2", "auv3"])
    assert [len(parts[r]) for r in ("auv1", "auv2", "auv3")] == [2, 2, 0]
    assert goals_of_parts(m, parts, ["g1", "g6", "g7"], ACTION_OF_PREDICATE) == {"auv1": ["g1"], "auv2": ["g6"],
                                                                                 "auv3": []}
    with pytest.raises(ValueError):
        split_fleet_plan([TimedAction(0.0, "navigation", ("auv9", "a", "b"), 1.0)], ["auv1"])
    e = euclidean_matrix(m)
    mx = {v.name: e for v in m.vehicles}
    v1 = dataclasses.replace(m.vehicle("auv1"), start_waypoint="pipe1")
    v3 = m.vehicle("auv3")
    prob = fleet_state_problem(m, [v1, v3], ["g4", "g7"], mx, data={"auv1": 3}, valve_states={"bop1_n": "valve_open"})
    init = set(e for e in prob.init if isinstance(e, tuple))
    assert ("at", "auv1", "pipe1") in init
    assert ("=", ("data", "auv1"), "3") in init
    assert ("valve_in_state", "bop1_n", "valve_open") in init
    assert "auv2" not in prob.objects


def test_replan_attempts_from_the_mission_file():
    assert parse_mission(_small_text()).failures.replan_attempts is None
    m = parse_mission(_small_text() + "failures: {planner: {replan_success: 0.2, attempts: 1}}\n")
    assert m.failures.replan_attempts == 1
    with pytest.raises(MissionError):
        parse_mission(_small_text() + "failures: {planner: {attempts: -1}}\n")
