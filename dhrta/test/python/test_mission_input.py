"""The allocation input of a mission file: one dictionary for dhrta_allocate and
the GoalAllocation request (per-vehicle travel, energy, data, gamma)."""
import os

from dhrta.alloc.allocator import run_allocator
from dhrta.alloc.mission_input import mission_allocation_input
from dhrta.alloc.resources import domain_data_model
from dhrta.mission.model import load_mission
from dhrta.mission.pddl import TravelMatrix, euclidean_matrix
from dhrta.pddl import read_domain

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def small():
    m = load_mission(os.path.join(ROOT, "pddl", "missions", "small.yaml"))
    d = domain_data_model(read_domain(os.path.join(ROOT, "pddl", "dhrta_auv.pddl")))
    return m, d


def test_domain_data_model_of_our_domain():
    _, d = small()
    assert d.function == "data" and d.empty_action == "broadcast_data" and d.empty_duration == 10.0
    assert d.units["image_taken"] == 1.0


def test_per_vehicle_travel_and_resources_reach_the_input():
    mission, data = small()
    base = euclidean_matrix(mission)
    far = TravelMatrix(base.names, [row[:] for row in base.lengths])
    i, j = base.names.index("deploy1"), base.names.index("soil1")
    far.lengths[i][j] = far.lengths[j][i] = None   # auv1 cannot reach soil1 from its start
    matrices = {"auv1": far, "auv2": base, "auv3": base}
    d = mission_allocation_input(mission, matrices, data)
    names = d["travel"]["waypoints"]
    t = d["travel"]["durations"]
    a, b = names.index("deploy2"), names.index("rock1")
    assert t["auv2"][a][b] == base.lengths[a][b] / 1.2          # its own length over its speed
    assert t["auv1"][i][j] == -1.0
    assert d["settings"]["gamma"] == mission.planning.gamma
    r3 = next(r for r in d["robots"] if r["name"] == "auv3")
    assert r3["energy"]["initial"] == 900 and r3["data"] == {"capacity": 10.0, "initial": 0.0}
    assert d["surface_points"] == [{"name": mission.surface_points[0].name,
                                    "waypoint": mission.surface_points[0].waypoint, "duration": 10.0}]
    img = next(g for g in d["goals"] if g["type"] == "take-image")
    assert img["data"] == 1.0
    alloc = run_allocator(d)
    assert sorted(g for r in alloc.robots.values() for g in r.goals) == sorted(g.name for g in mission.goals)


def test_request_fields_carry_the_same_model():
    from dhrta.alloc.request_ros import goal_allocation_fields
    mission, data = small()
    base = euclidean_matrix(mission)
    d = mission_allocation_input(mission, {v.name: base for v in mission.vehicles}, data)
    f = goal_allocation_fields(d)
    assert [r.name for r in f["robots"]] == [v.name for v in mission.vehicles]
    auv3 = f["robots"][2]
    assert (auv3.energy_capacity, auv3.energy_used, auv3.data_capacity) == (1000.0, 100.0, 10.0)
    n = len(d["travel"]["waypoints"])
    assert [len(t.seconds) for t in f["robot_travel"]] == [n * n] * 3
    assert f["use_gamma"] and f["gamma"] == mission.planning.gamma
    assert [s.duration for s in f["surface_points"]] == [10.0]
    # a reallocation among some robots and goals keeps only theirs
    some = goal_allocation_fields(d, robots=["auv2"], goals=[mission.goals[0].name])
    assert [r.name for r in some["robots"]] == ["auv2"]
    assert [t.robot for t in some["robot_travel"]] == ["auv2"]
    assert [g.name for g in some["goals"]] == [mission.goals[0].name]


def test_reallocation_request_with_the_robots_state():
    from dhrta.alloc.request_ros import goal_allocation_request
    from dhrta.coordinator.recovery import RobotSnapshot
    mission, data = small()
    base = euclidean_matrix(mission)
    snap = RobotSnapshot("auv3", (1.0, 2.0, -10.0), waypoint="", makespan=40.0, travel=30.0, goals=["g1"])
    req = goal_allocation_request(mission, {v.name: base for v in mission.vehicles}, ["auv1", "auv3"],
                                  ["g1", "g2"], [snap], data)
    assert [r.name for r in req["robots"]] == ["auv1", "auv3"]
    assert [g.name for g in req["goals"]] == ["g1", "g2"]
    (st,) = req["initial_state"]
    assert (st.robot, st.position.y, st.makespan, list(st.goals)) == ("auv3", 2.0, 40.0, ["g1"])
