"""The allocation model read off foreign domains (IPC 2002 fixtures in data/ipc2002):
travel from the movers, achievement chains, resources, goals that are not decomposable."""
import os

import pytest

from dhrta.alloc.capabilities import infer_capabilities
from dhrta.alloc.model import infer_model
from dhrta.alloc.resources import unmodelled_resources
from dhrta.pddl import read_domain, read_problem
from dhrta.pddl.parser import parse_domain, parse_problem

DATA = os.path.join(os.path.dirname(__file__), "data", "ipc2002")


def load(name, instance):
    d = read_domain(os.path.join(DATA, name, "domain.pddl"))
    p = read_problem(os.path.join(DATA, name, instance), d)
    caps = infer_capabilities(d, p)
    return d, p, caps


def test_rovers_graph_travel_per_rover_and_unreachable_waypoints():
    d, p, caps = load("rovers", "instance-3.pddl")
    m = infer_model(d, p, caps)
    t = m.travel
    assert t.movers == ["navigate"]
    # rover0 may only traverse 1<->0 and 1<->3 (and needs visibility): waypoint2 is out of reach
    assert t.cost("rover0", "waypoint1", "waypoint0") == 5.0
    assert t.cost("rover0", "waypoint0", "waypoint3") == 10.0   # two legs of 5 s
    assert t.cost("rover0", "waypoint1", "waypoint2") is None
    assert t.cost("rover1", "waypoint1", "waypoint2") == 15.0   # 1-0-3-2
    soil = caps.goal("g00_communicated_soil_data_waypoint2")
    assert soil.robots == ["rover1"]  # reachability is a capability constraint


def test_rovers_chain_sample_then_communicate_with_store_and_energy():
    d, p, caps = load("rovers", "instance-3.pddl")
    m = infer_model(d, p, caps)
    rock = m.chains["g01_communicated_rock_data_waypoint0"]["rover0"]
    assert [s.action for s in rock.steps] == ["sample_rock", "communicate_rock_data"]
    assert rock.steps[0].place == "waypoint0"
    # communicated from a point visible from the lander at waypoint0 (not waypoint0 itself)
    assert rock.steps[1].place in ("waypoint1", "waypoint3")
    assert rock.restores == ["drop"]            # the store is emptied again
    assert rock.work == 8 + 10 + 1              # sample + communicate + drop
    assert rock.travel == 5.0
    assert caps.goal("g01_communicated_rock_data_waypoint0").durations["rover0"] == 24.0
    image = m.chains["g02_communicated_image_data_objective0_colour"]
    assert list(image) == ["rover1"]            # only camera1 supports colour
    assert [s.action for s in image["rover1"].steps] == ["calibrate", "take_image", "communicate_image_data"]
    e = m.energy
    assert e.function == "energy" and e.refill_action == "recharge"
    assert [pt["waypoint"] for pt in e.recharge_points] == ["waypoint0", "waypoint1"]  # in_sun
    assert e.robots["rover0"]["capacity"] == 80.0
    assert e.robots["rover0"]["per_metre"] == pytest.approx(8.0 / 5.0)  # per second of travel
    assert e.recharge_points[0]["rate"] == pytest.approx(80.0 / (80.0 / 15.0))  # rover0's rate
    assert {r: v["recharge_rate"] for r, v in e.robots.items()} == pytest.approx(
        {r: p.fluents()[("recharge-rate", r)] for r in e.robots})  # each rover's own
    assert m.stores == [{"restore_action": "drop", "goals": 3}]  # (goal, robot) pairs
    assert m.unmodelled == [] and m.cooperation == []


def test_satellite_final_pointing_goal_and_slew_travel():
    d, p, caps = load("satellite", "instance-3.pddl")
    m = infer_model(d, p, caps)
    g = caps.goal("g00_pointing_satellite0_phenomenon5")
    assert g.robots == ["satellite0"] and g.durations == {"satellite0": 0.0}
    assert m.final_goals() == ["g00_pointing_satellite0_phenomenon5"]
    fl = p.fluents()
    assert m.travel.cost("satellite1", "star0", "star1") <= fl[("slew_time", "star1", "star0")]
    img = m.chains["g01_have_image_star3_infrared0"]["satellite0"]
    assert [s.action for s in img.steps] == ["switch_on", "calibrate", "take_image"]
    assert img.steps[-1].place == "star3"


def test_zenotravel_fuel_with_refuel_everywhere():
    d, p, caps = load("zenotravel", "instance-2.pddl")
    m = infer_model(d, p, None or caps)
    e = m.energy
    assert e.function == "fuel" and e.refill_action == "refuel"
    assert sorted(pt["waypoint"] for pt in e.recharge_points) == ["city0", "city1", "city2"]
    r = e.robots["plane1"]
    assert r["capacity"] == 6830 and r["initial"] == 1773
    # refuel takes (capacity - fuel) / refuel-rate: the plane's own rate
    assert r["recharge_rate"] == pytest.approx(470)
    # the fastest mover (zoom) sets the travel times; its fuel per second is fast-burn * fast-speed
    assert sorted(m.travel.movers) == ["fly", "zoom"]
    assert r["per_metre"] == pytest.approx(11 * 287)
    person = m.chains["g01_at_person1_city1"]["plane1"]
    assert [s.action for s in person.steps] == ["board", "debark"]
    assert person.steps[-1].place == "city1"


def _driverlog(tmp_path, edit):
    """DriverLog instance-1 changed by ``edit`` (text -> text), read with its capabilities."""
    d = read_domain(os.path.join(DATA, "driverlog", "domain.pddl"))
    with open(os.path.join(DATA, "driverlog", "instance-1.pddl")) as fh:
        text = edit(fh.read())
    path = tmp_path / "instance.pddl"
    path.write_text(text)
    p = read_problem(str(path), d)
    return d, p, infer_capabilities(d, p)


# instance-1's goals, the packages to s1 instead of where they are
MOVED = "(at driver1 s1)\n\t(at truck1 s1)\n\t(at package1 s1)\n\t(at package2 s0)\n\t))"


def test_driverlog_a_truck_and_a_driver_are_a_team(tmp_path):
    """A truck moves only with a driver in it: each driver joins one truck's team, the
    goals that need a truck to move are that team's, a driver's goal goes to its team."""
    d, p, caps = _driverlog(tmp_path, lambda t: t.replace(
        "(at driver1 s1)\n\t(at truck1 s1)\n\t(at package1 s0)\n\t(at package2 s0)\n\t))", MOVED))
    # both drivers walk 231 s to the trucks; truck1 has a goal of its own, so it is served first
    assert caps.helpers == {"driver1": "truck1", "driver2": "truck2"}
    m = infer_model(d, p, caps)
    assert m.cooperation == []
    assert caps.goal("g00_at_driver1_s1").robots == ["truck1"]  # driver1's team
    assert caps.goal("g01_at_truck1_s1").robots == ["truck1"]
    pkg = caps.goal("g02_at_package1_s1")
    assert pkg.robots == ["truck1", "truck2"]
    chain = m.chains[pkg.name]["truck2"]
    assert [s.action for s in chain.steps] == ["load-truck", "unload-truck"]
    assert [s.place for s in chain.steps] == ["s0", "s1"]
    # the unload needs truck1 at s1 while it unloads, not as a goal reached first
    assert pkg.depends_on == []
    assert "g01_at_truck1_s1" in m.final_goals() and "g00_at_driver1_s1" in m.final_goals()


def test_driverlog_a_truck_starts_when_its_driver_reaches_it(tmp_path):
    """Both drivers walk 231 s to the trucks (s2 -> p1-2 -> s1 -> p1-0 -> s0): the
    allocation sees each truck start from a waypoint of its own, its start's
    distances later by that walk at the truck's speed."""
    from dhrta.alloc.allocator import build_mission
    from dhrta.alloc.positions import distance_function, distance_matrix, positions_from_distances
    d, p, caps = _driverlog(tmp_path, lambda t: t.replace(
        "(at driver1 s1)\n\t(at truck1 s1)\n\t(at package1 s0)\n\t(at package2 s0)\n\t))", MOVED))
    assert caps.ready == {"truck1": 231.0, "truck2": 231.0}
    names = p.objects_of_type(d, caps.location_type)
    fn = distance_function(d, caps.location_type, caps.mover_action)
    assert fn == "time-to-drive"
    dist = distance_matrix(p, names, fn)
    m = infer_model(d, p, caps)
    mission, _, skipped = build_mission(caps, positions_from_distances(p, names, fn), caps.robot_start(p),
                                        {"truck1": 1.0, "truck2": 2.0}, names, dist, chains=m.chains)
    assert not skipped
    t = mission["travel"]
    ix = {n: i for i, n in enumerate(names)}
    for r, speed in (("truck1", 1.0), ("truck2", 2.0)):
        entry = next(e for e in mission["robots"] if e["name"] == r)
        assert entry["start_waypoint"] == r + "__ready"
        k = t["waypoints"].index(r + "__ready")
        assert mission["waypoints"][r + "__ready"] == mission["waypoints"]["s0"]
        for n in names:
            base = dist[ix["s0"]][ix[n]]
            # unreachable stays unreachable (-1); staying at the start does not wait
            want = -1.0 if base is None else base + (231.0 * speed if n != "s0" else 0.0)
            assert t["distance"][k][t["waypoints"].index(n)] == pytest.approx(want)
        assert t["distance"][k][t["waypoints"].index("s1")] == pytest.approx(70.0 + 231.0 * speed)


def test_driverlog_a_truck_without_a_driver_cannot_move(tmp_path):
    """One driver for two trucks: the truck with a goal of its own gets the driver;
    the other can do nothing that needs it to move."""
    d, p, caps = _driverlog(tmp_path, lambda t: t.replace("\tdriver2 - driver\n", "").replace(
        "\t(at driver2 s2)\n", "").replace(
        "(at driver1 s1)\n\t(at truck1 s1)\n\t(at package1 s0)\n\t(at package2 s0)\n\t))", MOVED))
    assert caps.helpers == {"driver1": "truck1"}
    m = infer_model(d, p, caps)
    assert caps.goal("g02_at_package1_s1").robots == ["truck1"]
    assert m.cooperation == []


def test_driverlog_without_driver_is_not_decomposable(tmp_path):
    """No driver at all: every goal that needs a truck to move needs another agent."""
    d, p, caps = _driverlog(tmp_path, lambda t: t.replace("\tdriver1 - driver\n\tdriver2 - driver\n", "").replace(
        "\t(at driver1 s2)\n\t(at driver2 s2)\n", "").replace(
        "(at driver1 s1)\n\t(at truck1 s1)\n\t(at package1 s0)\n\t(at package2 s0)\n\t))",
        "(at truck1 s1)\n\t(at package1 s1)\n\t))"))
    assert caps.helpers == {}
    m = infer_model(d, p, caps)
    coop = {c.goal: c for c in m.cooperation}
    assert coop["g00_at_truck1_s1"].agent_types == ["truck", "driver"]
    assert caps.goal("g00_at_truck1_s1").robots == []
    assert caps.goal("g00_at_truck1_s1").reason.startswith("not decomposable")


UNMODELLED_DOMAIN = """
(define (domain tank)
 (:requirements :typing :durative-actions :fluents)
 (:types robot place)
 (:predicates (at ?r - robot ?p - place) (done ?p - place))
 (:functions (oil ?r - robot))
 (:durative-action go :parameters (?r - robot ?a - place ?b - place)
  :duration (= ?duration 3)
  :condition (at start (at ?r ?a))
  :effect (and (at start (not (at ?r ?a))) (at end (at ?r ?b))))
 (:durative-action work :parameters (?r - robot ?p - place)
  :duration (= ?duration 4)
  :condition (and (over all (at ?r ?p)) (at start (>= (oil ?r) 1)))
  :effect (and (at end (done ?p)) (at end (decrease (oil ?r) 1)))))
"""
UNMODELLED_PROBLEM = """
(define (problem t1) (:domain tank)
 (:objects r1 - robot p1 p2 - place)
 (:init (at r1 p1) (= (oil r1) 2))
 (:goal (and (done p2))))
"""


def test_a_limiting_fluent_nothing_models_is_reported():
    d = parse_domain(UNMODELLED_DOMAIN)
    p = parse_problem(UNMODELLED_PROBLEM, d)
    caps = infer_capabilities(d, p)
    m = infer_model(d, p, caps)
    assert m.energy is None
    assert m.unmodelled == ["oil"]
    assert m.summary()["unmodelled_resources"] == ["oil"]
    assert unmodelled_resources(d, caps, ["oil"]) == []
    assert m.travel.cost("r1", "p1", "p2") == 3.0


def test_rovers_goal_actions_use_energy_per_second_of_work():
    d, p, caps = load("rovers", "instance-3.pddl")
    m = infer_model(d, p, caps)
    # the image chain: calibrate 2 + take_image 1 + communicate 6 over 5 + 7 + 15 s;
    # soil/rock: sample 3 or 5 + communicate 4 over their work (with the drop)
    rates = [(2 + 1 + 6) / 27.0, (3 + 4) / 21.0, (5 + 4) / 19.0]
    assert m.energy.robots["rover1"]["per_action_second"] == pytest.approx(max(rates))


def test_rovers_lander_channel_is_a_shared_lock():
    d, p, caps = load("rovers", "instance-3.pddl")
    m = infer_model(d, p, caps)
    assert m.shared == [{"fact": "(channel_free general)",
                         "actions": ["communicate_image_data", "communicate_rock_data", "communicate_soil_data"]}]
    d, p, caps = load("zenotravel", "instance-2.pddl")
    assert infer_model(d, p, caps).shared == []


GRID_DOMAIN = """(define (domain grid)
 (:requirements :typing :durative-actions :numeric-fluents :negative-preconditions)
 (:types bot place)
 (:predicates (at ?b - bot ?p - place) (blocked ?x ?y - place) (occupied ?p - place) (done ?p - place))
 (:functions (dist ?x ?y - place) (speed ?b - bot) (range ?b - bot) (energy ?b - bot))
 (:durative-action go
  :parameters (?b - bot ?from ?to - place)
  :duration (= ?duration (/ (dist ?from ?to) (speed ?b)))
  :condition (and (at start (at ?b ?from)) (at start (not (= ?from ?to)))
                  (at start (not (blocked ?from ?to))) (at start (not (occupied ?to)))
                  (at start (<= (dist ?from ?to) (range ?b)))
                  (at start (>= (energy ?b) (dist ?from ?to))))
  :effect (and (at start (not (at ?b ?from))) (at end (at ?b ?to))
               (at start (decrease (energy ?b) (dist ?from ?to)))))
 (:durative-action work
  :parameters (?b - bot ?p - place)
  :duration (= ?duration 1)
  :condition (and (at start (at ?b ?p)))
  :effect (and (at end (done ?p)))))
"""

GRID_PROBLEM = """(define (problem g1) (:domain grid)
 (:objects a b c - bot p1 p2 p3 p4 - place)
 (:init (at a p1) (at b p1) (at c p1) (blocked p1 p3) (occupied p4)
  (= (speed a) 2) (= (speed b) 2) (= (speed c) 1)
  (= (range a) 10) (= (range b) 10) (= (range c) 3)
  (= (energy a) 1) (= (energy b) 100) (= (energy c) 100)
  (= (dist p1 p2) 4) (= (dist p2 p1) 4) (= (dist p1 p3) 2) (= (dist p3 p1) 2)
  (= (dist p2 p3) 3) (= (dist p3 p2) 3) (= (dist p1 p4) 1) (= (dist p4 p1) 1)
  (= (dist p2 p4) 1))
 (:goal (and (done p2) (done p3))))
"""


@pytest.mark.parametrize("small_graph", [48, 0])  # pair by pair, and over numpy arrays
def test_travel_edges_are_the_per_pair_relaxed_condition_and_duration(monkeypatch, small_graph):
    from dhrta.alloc import positions, travel
    monkeypatch.setattr(travel, "SMALL_GRAPH", small_graph)
    monkeypatch.setattr(positions, "SMALL_GRAPH", small_graph)
    from dhrta.alloc.capabilities import Analyzer
    from dhrta.alloc.travel import _without_position, find_movers, infer_travel
    d = parse_domain(GRID_DOMAIN)
    p = parse_problem(GRID_PROBLEM, d)
    caps = infer_capabilities(d, p)
    an = Analyzer(d, p, caps.robot_type)
    t = infer_travel(d, p, an, caps.robots, "place", "at")
    mv = find_movers(d, "bot")[0]
    act = d.action("go")
    cond = _without_position(act.condition, mv)
    places = ["p1", "p2", "p3", "p4"]
    for r in caps.robots:  # the reference: one possible()/duration() per ordered pair
        ref = {}
        for x in places:
            for y in places:
                b = {mv.robot_var: r, mv.from_var: x, mv.to_var: y}
                if x != y and an.possible(cond, b, r, 0) is not False:
                    dur = an.duration(act, b)
                    if dur is not None:
                        ref[(x, y)] = dur
        assert {k: v[0] for k, v in t.edges[r].items()} == ref
    # blocked p1->p3 and occupied p4 (as a destination) cut edges; energy (a fluent
    # the movers change) does not
    assert set(t.edges["a"]) == {("p1", "p2"), ("p2", "p1"), ("p3", "p1"), ("p2", "p3"), ("p3", "p2"),
                                 ("p4", "p1")}
    assert t.cost("a", "p1", "p2") == 2.0
    assert t.cost("a", "p1", "p3") == 3.5          # via p2: (4 + 3) / 2
    assert t.cost("b", "p1", "p3") == 3.5          # same facts and fluents as a
    assert t.cost("c", "p1", "p2") is None         # range 3: p1->p2 (4) is too far and p1->p3 blocked
    assert t.cost("c", "p3", "p2") == 3.0
    assert t.cost("a", "p1", "p4") is None


def test_transport_goals_are_trips_and_one_trip_serves_every_goal_that_shares_it():
    # ZenoTravel instance-2 with person3 sent to city1 too: person1 and person3 both
    # board at city2 and leave the plane at city1, so one flight carries both
    from dhrta.alloc.allocator import build_mission
    from dhrta.alloc.capabilities import robot_speeds
    from dhrta.alloc.positions import distance_matrix, positions_from_distances
    d = read_domain(os.path.join(DATA, "zenotravel", "domain.pddl"))
    with open(os.path.join(DATA, "zenotravel", "instance-2.pddl")) as fh:
        text = fh.read()
    p = parse_problem(text.replace("(at person3 city2)\n\t))", "(at person3 city1)\n\t))"), d)
    caps = infer_capabilities(d, p)
    names = p.objects_of_type(d, caps.location_type)
    dist = distance_matrix(p, names, "distance")
    dists = {(a, b): dist[i][j] for i, a in enumerate(names) for j, b in enumerate(names)}
    m = infer_model(d, p, caps, dists)
    speeds = robot_speeds(d, p, caps, dists)
    mission, groups, skipped = build_mission(caps, positions_from_distances(p, names, "distance"),
                                             caps.robot_start(p), speeds, names, dist, chains=m.chains,
                                             data_model=False)
    assert not skipped
    trips = [g for g in mission["goals"] if g["waypoint"] not in names]
    assert len(trips) == 1
    trip = trips[0]
    assert groups[trip["name"]] == ["g01_at_person1_city1", "g02_at_person3_city1"]
    assert trip["waypoint"].endswith("__trip__city2__city1")
    # two boardings and two debarkings, one flight city2 -> city1
    work = sum(m.chains[g]["plane1"].work for g in groups[trip["name"]])
    assert work == pytest.approx(2 * (0.3 + 0.6))
    ix = {n: i for i, n in enumerate(names)}
    assert trip["duration"] == pytest.approx(work + dist[ix["city2"]][ix["city1"]] / speeds["plane1"])
    # entering the trip is travelling to city2, leaving it starts from city1
    t = mission["travel"]
    k = t["waypoints"].index(trip["waypoint"])
    for n in names:
        assert t["distance"][ix[n]][k] == pytest.approx(dist[ix[n]][ix["city2"]])
        assert t["distance"][k][ix[n]] == pytest.approx(dist[ix["city1"]][ix[n]])
    assert mission["waypoints"][trip["waypoint"]] == mission["waypoints"]["city1"]


@pytest.mark.parametrize("small_graph", [48, 0])
def test_a_robot_whose_travel_is_another_times_a_factor_gets_the_same_shortest_paths(monkeypatch, small_graph):
    """Robot d has b's edges at twice the speed: its matrix is b's halved (no
    Floyd-Warshall of its own), equal to the one computed from its own edges."""
    from dhrta.alloc import positions, travel
    from dhrta.alloc.capabilities import Analyzer
    monkeypatch.setattr(travel, "SMALL_GRAPH", small_graph)
    monkeypatch.setattr(positions, "SMALL_GRAPH", small_graph)
    d = parse_domain(GRID_DOMAIN)
    text = (GRID_PROBLEM.replace("a b c - bot", "a b c d - bot").replace("(at c p1)", "(at c p1) (at d p1)")
            .replace("(= (speed c) 1)", "(= (speed c) 1) (= (speed d) 4) (= (range d) 10) (= (energy d) 50)"))
    p = parse_problem(text, d)
    caps = infer_capabilities(d, p)
    an = Analyzer(d, p, caps.robot_type)
    shared = travel.infer_travel(d, p, an, caps.robots, "place", "at")
    monkeypatch.setattr(travel, "_scaled", lambda er, earlier: None)
    own = travel.infer_travel(d, p, an, caps.robots, "place", "at")
    assert shared.time == own.time and shared.edges == own.edges
    assert shared.cost("d", "p1", "p3") == 1.75     # via p2: (4 + 3) / 4
    assert shared.cost("d", "p1", "p4") is None     # occupied, as for b
    assert shared.cost("c", "p3", "p2") == 3.0      # c's edges differ (range): its own paths
