"""Coordinator core (dhrta.coordinator.tracker): goal tracking from dispatches and
feedback, progress lines with an injected clock, the goal status file; and the
mission -> PDDL problems (kairos check, kairos-fast solves a small one)."""
import json
import os
import shutil
import subprocess
import sys

import pytest
from ci_deps import required

from dhrta.coordinator.tracker import ACHIEVED, ENABLED, FAILED, REPORT_KEYS, MissionTracker, atomic_write_json
from dhrta.mission.model import load_mission
from dhrta.mission.pddl import TravelMatrix, euclidean_matrix, fleet_problem, problem_text, robot_problem
from dhrta.pddl import parse_problem, read_domain

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")


class Clock:
    def __init__(self, t=100.0):
        self.t = t

    def __call__(self):
        return self.t


def _tracker(tmp_path):
    m = load_mission(SMALL)
    clock, lines = Clock(), []
    tr = MissionTracker(m, clock, lines.append, str(tmp_path / "goal_status.json"))
    return m, tr, clock, lines


def _status(tmp_path):
    with open(tmp_path / "goal_status.json") as f:
        return json.load(f)["goals"]


def test_goal_tracking_and_progress_lines(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    assert set(_status(tmp_path)) == {g.name for g in m.goals}
    assert all(s["status"] == "pending" for s in _status(tmp_path).values())
    tr.set_allocation({"auv1": ["g1", "g2", "g8", "g3", "g4"], "auv2": ["g6", "g5"], "auv3": ["g7"]}, {})
    assert _status(tmp_path)["g6"] == {"robot": "auv2", "status": "allocated", "time": None, "reason": "",
                                       "type": "take-rock-sample", "waypoint": "rock1"}
    tr.start()
    clock.t = 150.0
    tr.on_dispatch("auv1", 0, 1, "navigation", [("auv", "auv1"), ("from", "deploy1"), ("to", "pipe1")], 62.0, 0.0)
    tr.on_feedback("auv1", 0, 1, ENABLED)
    tr.on_dispatch("auv1", 1, 1, "take_image", [("auv", "auv1"), ("poi", "pipe1"), ("camera", "camera_auv1")],
                   10.0, 62.0)
    clock.t = 162.0
    tr.on_feedback("auv1", 0, 1, ACHIEVED)
    tr.on_feedback("auv1", 1, 1, ENABLED)
    clock.t = 172.5
    tr.on_feedback("auv1", 1, 1, ACHIEVED)
    assert tr.goals["g1"].status == "achieved" and tr.goals["g1"].time == pytest.approx(72.5)
    achieved = [l for l in lines if "goal g1 achieved" in l]
    assert len(achieved) == 1
    assert "1/8 achieved" in achieved[0] and "72.5 s" in achieved[0] and "auv1" in achieved[0]
    assert _status(tmp_path)["g1"]["status"] == "achieved"
    # a failed action of auv3: its goal fails when its dispatch ends, the others go on
    tr.on_dispatch("auv3", 0, 1, "navigation", [("auv", "auv3"), ("from", "deploy3"), ("to", "soil1")], 90.0, 0.0)
    clock.t = 200.0
    tr.on_feedback("auv3", 0, 1, FAILED, "reason=vehicle failed: test")
    assert any("auv3: action navigation(auv3 deploy3 soil1) FAILED: reason=vehicle failed: test" in l for l in lines)
    left = tr.robot_finished("auv3", False, "action 0 failed", facts=[("at", "auv3", "deploy3")])
    assert left == ["g7"]
    assert tr.goals["g7"].status == "failed" and "action 0 failed" in tr.goals["g7"].reason
    fail_line = [l for l in lines if "goal g7 FAILED" in l][0]
    assert "1/8 achieved, 1 failed" in fail_line and "100.0 s" in fail_line
    # auv2 ends well: its goals are read from its knowledge base
    clock.t = 300.0
    tr.robot_finished("auv2", True, "plan done", facts=[("rock_sampled", "rock1"), ("valve_inspected", "bop1_s")])
    assert tr.goals["g6"].status == tr.goals["g5"].status == "achieved"
    assert "3/8 achieved, 1 failed" in lines[-1]
    assert not tr.done()
    tr.finish()
    assert tr.done()
    assert tr.goals["g2"].status == "failed"
    assert "INCOMPLETE" in lines[-1]
    st = _status(tmp_path)
    assert st["g7"]["status"] == "failed" and st["g5"]["status"] == "achieved"


def test_goal_achieved_once_and_by_other_robot(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    tr.set_allocation({"auv1": ["g3", "g4"], "auv2": ["g5"], "auv3": []}, {"g1": "no robot"})
    assert tr.goals["g1"].status == "unallocated"
    assert any("g1 UNALLOCATED: no robot" in l for l in lines)
    tr.start()
    # auv3 inspects valve v1 (auv1's goal g3) on the way: the goal is achieved, by auv3
    for aid, robot in ((0, "auv3"), (1, "auv1")):
        tr.on_dispatch(robot, aid, 7, "valve_inspection", [("auv", robot), ("poi", "bop1_n"), ("cad_model", "c")],
                       25.0, 0.0)
        tr.on_feedback(robot, aid, 7, ACHIEVED)
    assert tr.goals["g3"].robot == "auv3"
    assert len([l for l in lines if "goal g3 achieved" in l]) == 1
    # feedback of an unknown action is ignored
    tr.on_feedback("auv1", 99, 7, ACHIEVED)
    assert tr.count("achieved") == 1


def test_planning_failure_fails_that_robots_goals_only(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    tr.set_allocation({"auv1": ["g1"], "auv2": ["g6"], "auv3": ["g7"]}, {})
    tr.set_plan("auv2", [], 1.5, False, "timeout")
    assert tr.goals["g6"].status == "failed" and "planning failed: timeout" in tr.goals["g6"].reason
    assert tr.goals["g1"].status == tr.goals["g7"].status == "allocated"
    assert tr.open_goals("auv2") == [] and tr.open_goals("auv1") == ["g1"]


def test_report_data_from_tracking(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    tr.set_allocation({"auv1": ["g1"], "auv2": [], "auv3": []}, {})
    tr.set_plan("auv1", [{"start": 0.0, "name": "navigation", "args": ["auv1", "deploy1", "pipe1"], "duration": 62.0},
                         {"start": 62.0, "name": "take_image", "args": ["auv1", "pipe1", "c"], "duration": 10.0}],
                0.2, True)
    tr.on_status("auv1", 0.0, 1000.0, 0.0)
    tr.start()
    tr.on_pose("auv1", 0.0, 0, 0, -10)
    tr.on_pose("auv1", 1.0, 0.2, 0, -10)    # below the pose step: dropped
    tr.on_pose("auv1", 30.0, 40, 10, -20)
    tr.on_status("auv1", 60.0, 990.0, 100.0)
    tr.on_dispatch("auv1", 1, 1, "take_image", [("auv", "auv1"), ("poi", "pipe1"), ("camera", "c")], 10.0, 62.0)
    clock.t += 62.0
    tr.on_feedback("auv1", 1, 1, ENABLED)
    clock.t += 10.0
    tr.on_feedback("auv1", 1, 1, ACHIEVED)
    tr.on_status("auv1", 72.0, 989.5, 100.0)
    tr.finish()
    d = tr.report_data()
    assert set(REPORT_KEYS) <= set(d)
    r = d["robots"]["auv1"]
    assert r["plan_makespan"] == pytest.approx(72.0) and r["makespan"] == pytest.approx(72.0)
    assert r["distance"] == pytest.approx(100.0) and r["energy_used"] == pytest.approx(10.5)
    assert r["executed"][0]["start"] == pytest.approx(62.0)
    assert len(d["traces"]["auv1"]["pose"]) == 2
    assert d["goals"]["g1"]["time_achieved"] == pytest.approx(72.0)
    assert d["totals"]["achieved"] == 1 and d["totals"]["failed"] == 7 and not d["complete"]
    json.dumps(d)   # plain JSON types


def test_atomic_write_leaves_no_temp_and_keeps_old_on_error(tmp_path):
    p = str(tmp_path / "s.json")
    atomic_write_json(p, {"a": 1})
    with pytest.raises(TypeError):
        atomic_write_json(p, {"a": object()})
    with open(p) as f:
        assert json.load(f) == {"a": 1}
    assert os.listdir(tmp_path) == ["s.json"]


# -- mission -> PDDL -----------------------------------------------------------

def _kairos():
    exe = os.path.join(os.path.dirname(sys.executable), "kairos")
    return exe if os.path.exists(exe) else shutil.which("kairos")


def test_robot_problem_uses_matrix_lengths_and_prunes():
    m = load_mission(SMALL)
    names = m.relevant_waypoints()
    mx = {v.name: euclidean_matrix(m) for v in m.vehicles}
    # auv2's matrix: one pair unreachable, one longer than the straight line
    e = euclidean_matrix(m)
    ix = e.index()
    e.lengths[ix["deploy2"]][ix["rock1"]] = None
    e.lengths[ix["rock1"]][ix["bop1_s"]] = 123.4
    mx["auv2"] = e
    p = robot_problem(m, "auv2", ["g6", "g5"], mx)
    dom = read_domain(DOMAIN)
    p2 = parse_problem(problem_text(p), "<p>", dom)   # the domain accepts it
    fl = p2.fluents()
    assert ("distance", "deploy2", "rock1") not in fl
    assert fl[("distance", "rock1", "bop1_s")] == pytest.approx(123.4)
    assert fl[("dock_distance", "dock_wp")] == 0
    assert set(p2.objects) >= {"auv2", "rock1", "bop1_s", "dock_wp", "surf_wp", "deploy2"}
    assert "auv1" not in p2.objects and "pipe1" not in p2.objects
    assert ("valve_in_state", "bop1_s", "valve_open") in p2.facts()
    assert p2.goal_literals() == [("rock_sampled", "rock1"), ("valve_inspected", "bop1_s")]
    with pytest.raises(ValueError):
        robot_problem(m, "auv2", ["g1"], mx)       # auv2 cannot take images


def test_travel_matrix_row_major():
    t = TravelMatrix.from_row_major(["a", "b"], [0, 5.0, -1, 0])
    assert t.length("a", "b") == 5.0 and t.length("b", "a") is None
    assert t.unreachable() == [("b", "a")]


@required(_kairos() is not None, "kairos (pip kairos-planner)")
def test_kairos_checks_fleet_problem_and_solves_robot_problem(tmp_path):
    m = load_mission(SMALL)
    mx = {v.name: euclidean_matrix(m) for v in m.vehicles}
    fleet = tmp_path / "fleet.pddl"
    fleet.write_text(problem_text(fleet_problem(m, mx)))
    r = subprocess.run([_kairos(), "check", DOMAIN, str(fleet)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    one = tmp_path / "auv1.pddl"
    one.write_text(problem_text(robot_problem(m, "auv1", ["g1", "g2", "g3", "g4"], mx)))
    r = subprocess.run([_kairos(), "solve", DOMAIN, str(one), "--search", "goals", "--no-anytime",
                        "--timeout", "20"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "(turn_valve auv1 bop1_n arm_auv1 valve_closed valve_open)" in r.stdout
    plan = tmp_path / "plan.txt"
    plan.write_text(r.stdout)
    v = subprocess.run([_kairos(), "validate", DOMAIN, str(one), str(plan)], capture_output=True, text=True,
                       timeout=60)
    assert v.returncode == 0 and "plan valid" in v.stdout + v.stderr, v.stdout + v.stderr


def test_feedback_before_its_dispatch_is_kept(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    tr.set_allocation({"auv1": ["g1"], "auv2": [], "auv3": []}, {})
    tr.start()
    clock.t += 5.0
    tr.on_feedback("auv1", 3, 2, ENABLED)           # the dispatch callback has not run yet
    clock.t += 10.0
    tr.on_dispatch("auv1", 3, 2, "take_image", [("auv", "auv1"), ("poi", "pipe1"), ("camera", "c")], 10.0, 0.0)
    tr.on_feedback("auv1", 3, 2, ACHIEVED)
    a = tr.robots["auv1"].actions[(2, 3)]
    assert (a.start, a.end, a.status) == (5.0, 15.0, "achieved")
    assert tr.goals["g1"].status == "achieved"


def test_samples_after_finish_are_dropped(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    tr.start()
    tr.on_status("auv1", 0.0, 100.0, 0.0)
    tr.finish()
    tr.on_status("auv1", 50.0, 90.0, 10.0)
    tr.on_pose("auv1", 50.0, 10.0, 0.0, -5.0)
    assert tr.robots["auv1"].energy == [[0.0, 100.0]] and tr.robots["auv1"].poses == []


def test_confirm_with_world(tmp_path):
    m, tr, clock, lines = _tracker(tmp_path)
    assert m.goal("g2").structure == "bop1"
    tr.set_allocation({"auv1": ["g1", "g2", "g3", "g4"], "auv2": ["g5", "g6", "g7"], "auv3": ["g8"]}, {})
    for g in ("g1", "g2", "g3", "g4"):
        tr.goal_achieved(g, "auv1")
    world = {"imaged": ["pipe1"], "identified": ["bop1"], "inspected": ["v1"], "manipulated": ["v1"],
             "valves": {"v1": "closed", "v2": "open"}}          # v1 turned, but not to "open"
    bad = tr.confirm_with_world(world)
    assert bad == ["g4"]
    assert [tr.goals[g].confirmed for g in ("g1", "g2", "g3", "g4", "g5")] == [True, True, True, False, False]
    assert any("WARNING: goal g4" in l for l in lines)
    d = tr.report_data()
    assert d["goals"]["g1"]["confirmed_by_sim"] is True and d["totals"]["confirmed_by_sim"] == 3


def test_coordinator_config_checked():
    from dhrta.coordinator.config import CoordinatorConfig, CoordinatorConfigError
    cfg = CoordinatorConfig.from_params({"mission": SMALL, "data_dir": "/tmp/x", "timeout": 0, "planner": ""}.get)
    assert cfg.mission == SMALL and cfg.report_dir == "/tmp/x/report" and cfg.robot_namespace == "/{robot}"
    assert cfg.exit_when_done and cfg.speed_factor == 1.0 and cfg.replan_attempts == 3 and cfg.resume
    assert os.path.basename(cfg.domain_path) == "dhrta_auv.pddl"
    assert CoordinatorConfig.from_params({"mission": SMALL, "domain": "/d.pddl"}.get).domain_path == "/d.pddl"
    for bad, word in (({}, "~mission"), ({"mission": SMALL, "timeout": -1}, "~timeout"),
                      ({"mission": SMALL, "robot_namespace": "/fleet"}, "~robot_namespace"),
                      ({"mission": SMALL, "exit_when_done": "yes"}, "~exit_when_done"),
                      ({"mission": SMALL, "speed_factor": 0}, "~speed_factor")):
        with pytest.raises(CoordinatorConfigError, match=word.replace("~", "~")):
            CoordinatorConfig.from_params(bad.get)


#: the allocation the DHRTA services gave the default mission (measured run)
DEFAULT_ALLOCATION = {
    "auv1": ["g19", "g20", "g14", "g16", "g17", "g18", "g15", "g13", "g12", "g9", "g7", "g10", "g11", "g8",
             "g1", "g34"],
    "auv2": ["g30", "g29", "g27", "g31", "g28", "g22", "g23", "g24"],
    "auv3": ["g40", "g35", "g36", "g37", "g38", "g2", "g4"],
    "auv4": ["g5", "g3", "g6", "g39"],
    "auv5": ["g26", "g21", "g25", "g32", "g33"],
}


@required(_kairos() is not None, "kairos (pip kairos-planner)")
def test_default_mission_robot_problems_solve(tmp_path):
    m = load_mission(os.path.join(ROOT, "pddl", "missions", "default.yaml"))
    assert sorted(g for gs in DEFAULT_ALLOCATION.values() for g in gs) == sorted(g.name for g in m.goals)
    mx = {v.name: euclidean_matrix(m) for v in m.vehicles}
    spans = {}
    for robot, goals in DEFAULT_ALLOCATION.items():
        path = tmp_path / ("%s.pddl" % robot)
        path.write_text(problem_text(robot_problem(m, robot, goals, mx)))
        r = subprocess.run([_kairos(), "solve", DOMAIN, str(path), "--search", "goals", "--no-anytime",
                            "--timeout", "20"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, robot + r.stdout + r.stderr
        plan = tmp_path / ("%s.plan" % robot)
        plan.write_text(r.stdout)
        v = subprocess.run([_kairos(), "validate", DOMAIN, str(path), str(plan)], capture_output=True,
                           text=True, timeout=60)
        assert "plan valid" in v.stdout + v.stderr, robot + v.stdout + v.stderr
        spans[robot] = float([l for l in r.stdout.splitlines() if l.startswith("; makespan")][0].split("=")[1])
    assert max(spans.values()) > 3600.0     # the default mission runs over an hour (simulated)


def test_watch_master_calls_on_lost_after_misses_in_a_row():
    import threading
    from dhrta.coordinator.client import watch_master
    answers = iter([True, False, False, True, False, False, False, True])
    lost, stop = [], threading.Event()
    assert watch_master(lambda: next(answers), lambda: lost.append(1), stop, every=0.001, misses=3)
    assert lost == [1]        # after the 3 noes in a row, not the 2 before
    stop.set()
    assert not watch_master(lambda: False, lambda: lost.append(2), stop, every=0.001)
    assert lost == [1]
