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
