"""Capability inference on our domain and on domains in other styles."""
import os

import pytest

from dhrta.alloc.capabilities import CapabilityError, infer_capabilities, robot_speeds
from dhrta.pddl import read_domain, read_problem

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DATA = os.path.join(HERE, "data", "pddl")


def _load(dom, prob):
    d = read_domain(dom)
    return d, read_problem(prob, d)


def _ours(name="small"):
    return _load(os.path.join(ROOT, "pddl", "dhrta_auv.pddl"),
                 os.path.join(ROOT, "pddl", "examples", name + ".pddl"))


def _by_literal(caps):
    return {" ".join(g.literal): g for g in caps.goals}


def test_our_domain_small_example():
    d, p = _ours()
    caps = infer_capabilities(d, p)
    assert caps.robot_type == "auv" and caps.location_type == "waypoint"
    assert caps.at_predicate == "at" and caps.mover_action == "navigation"
    g = _by_literal(caps)
    assert g["image_taken poi2"].robots == ["auv1"] and g["image_taken poi2"].duration == 10
    assert g["rock_sampled poi3"].robots == ["auv2"] and g["rock_sampled poi3"].duration == 30
    assert g["valve_turned poi1"].durations == {"auv1": 30.0}
    # auv2 can inspect valves, but the valve goals go together to one robot that can also turn it
    assert g["valve_inspected poi1"].robots == ["auv1"]
    assert g["valve_turned poi1"].depends_on == [g["valve_inspected poi1"].name]
    assert [g["valve_inspected poi1"].name, g["valve_turned poi1"].name] in caps.groups()
    assert all(x.waypoint for x in caps.goals)
    assert g["soil_sampled poi4"].waypoint == "poi4"
    assert "take_image" in caps.robot_capabilities["auv1"]
    assert "take_image" not in caps.robot_capabilities["auv2"]
    assert caps.robot_start(p) == {"auv1": "start", "auv2": "start"}


def test_experiment1_matches_table1():
    d, p = _ours("experiment1")
    caps = infer_capabilities(d, p)
    by_action = {}
    for g in caps.goals:
        by_action.setdefault(g.actions[0], set()).update(g.robots)
    # Table 1 classes R1..R4 for auv1..auv4
    assert by_action["take_image"] == {"auv1", "auv2", "auv3"}
    assert by_action["rock_inspection"] == {"auv1", "auv4"}
    assert by_action["structure_id"] == {"auv1", "auv2"}
    assert by_action["valve_inspection"] == {"auv1", "auv2", "auv3", "auv4"}
    dists = {(k[1], k[2]): v for k, v in p.fluents().items() if k[0] == "distance"}
    speeds = robot_speeds(d, p, caps, dists)
    assert speeds == {r: pytest.approx(p.fluents()[("speed", r)]) for r in caps.robots}


def test_sensor_objects_inequalities_disjunction_numeric_and_case():
    d, p = _load(os.path.join(DATA, "survey_domain.pddl"), os.path.join(DATA, "survey_problem.pddl"))
    caps = infer_capabilities(d, p)
    assert caps.robot_type == "rover" and caps.location_type == "place"
    assert caps.robots == ["r1", "r2", "r3"]
    g = _by_literal(caps)
    # duration from a function of the camera bound existentially; calibration reached via Calibrate
    assert g["photo p1"].durations == {"r1": 4.0, "r3": 6.0}
    # :duration-inequalities -> lower bound; r3's drill is too shallow (static numeric precondition)
    assert g["drilled p1"].durations == {"r2": 20.0}
    # disjunctive precondition: p3 soft ground; p2 becomes soft through a timed initial literal
    assert g["drilled p3"].robots == ["r2"] and g["drilled p2"].robots == ["r2"]
    assert g["drilled base"].robots == [] and "no robot can achieve (drilled base)" in g["drilled base"].reason
    assert g["drilled base"].waypoint == "base"
    assert caps.robot_capabilities == {"r1": ["take_photo"], "r2": ["drill"], "r3": ["take_photo"]}


def test_unary_capabilities_without_navigation():
    d, p = _load(os.path.join(DATA, "workshop_domain.pddl"), os.path.join(DATA, "workshop_problem.pddl"))
    caps = infer_capabilities(d, p)
    assert caps.robot_type == "robot" and caps.mover_action is None
    g = _by_literal(caps)
    assert g["welded j2"].robots == ["w1"]          # imply: heavy joint needs a strong robot
    assert g["welded j1"].robots == ["w2"]          # w3 is broken; grouped with painting j1
    assert g["painted j1"].robots == ["w2"]         # needs welded j1, which w3 cannot do itself
    assert g["painted j1"].depends_on == [g["welded j1"].name]
    assert g["welded j1"].capability != g["welded j2"].capability


def test_robot_type_override_and_yaml_overrides():
    d, p = _ours()
    with pytest.raises(CapabilityError):
        infer_capabilities(d, p, robot_type="no_such_type")
    caps = infer_capabilities(d, p, overrides={
        "goals": {"image_taken": {"robots": ["auv1", "auv2"], "duration": 12},
                  "rock_sampled": {"capability": "rocks"}},
        "robots": {"auv1": ["rocks"]}})
    g = _by_literal(caps)
    assert g["image_taken poi2"].robots == ["auv1", "auv2"]
    assert g["image_taken poi2"].durations == {"auv1": 12.0, "auv2": 12.0}
    assert g["rock_sampled poi3"].robots == ["auv1"] and g["rock_sampled poi3"].capability == "rocks"
    assert "rocks" in caps.robot_capabilities["auv1"]
    with pytest.raises(CapabilityError):
        infer_capabilities(d, p, overrides={"goals": {"image_taken": {"robots": ["nobody"]}}})


def test_battery_and_data_models_read_from_our_domain():
    from dhrta.alloc.resources import infer_data, infer_energy
    d, p = _ours()
    caps = infer_capabilities(d, p)
    dists = {(k[1], k[2]): v for k, v in p.fluents().items() if k[0] == "distance"}
    e = infer_energy(d, p, caps, dists)
    assert e.function == "energy" and e.refill_action == "refuel"
    assert e.robots["auv1"]["capacity"] == 20 and e.robots["auv1"]["per_metre"] == pytest.approx(0.01)
    assert [x["waypoint"] for x in e.recharge_points] == ["dock1"]
    data = infer_data(d, p, caps)
    assert data.function == "data" and data.empty_action == "broadcast_data"
    assert data.points == ["surface1"] and data.capacity == {"auv1": 10.0, "auv2": 10.0}
    g = _by_literal(caps)
    assert data.usage[g["image_taken poi2"].name] == 1.0
    assert data.usage[g["valve_turned poi1"].name] == 0.0   # turning a valve records nothing
    assert data.empty_duration == 10


def test_no_battery_or_data_model_in_other_styles():
    from dhrta.alloc.resources import infer_data, infer_energy
    d, p = _load(os.path.join(DATA, "survey_domain.pddl"), os.path.join(DATA, "survey_problem.pddl"))
    caps = infer_capabilities(d, p)
    dists = {(k[1], k[2]): v for k, v in p.fluents().items() if k[0] == "dist"}
    assert infer_energy(d, p, caps, dists) is None   # battery decreases but nothing refills it
    assert infer_data(d, p, caps) is None
