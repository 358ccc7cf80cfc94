"""Per-robot problems: own goals only, pruned objects/facts, TILs kept, kairos check."""
import os
import subprocess
import sys

import pytest

from dhrta.alloc.capabilities import infer_capabilities
from dhrta.pddl import parse_problem, read_domain, read_problem, write_problem
from dhrta.pddl.model import symbols_in
from dhrta.planning.plan import TimedAction
from dhrta.planning.split import (location_pruning, owners, prune_locations, robot_problem, simulate,
                         with_init_state)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
KAIROS = os.path.join(os.path.dirname(sys.executable), "kairos")


def _load(name):
    d = read_domain(DOMAIN)
    return d, read_problem(os.path.join(ROOT, "pddl", "examples", name + ".pddl"), d)


def test_owned_objects():
    d, p = _load("small")
    own = owners(p, ["auv1", "auv2"])
    assert own["camera_auv1"] == "auv1" and own["s_rock_auv2"] == "auv2"
    assert "poi1" not in own and "start" not in own and "dock1" not in own


def test_robot_problem_keeps_world_prunes_others(tmp_path):
    d, p = _load("time_window")
    goals = [("image_taken", "poi5"), ("image_taken", "poi2")]
    rp = robot_problem(d, p, "auv1", ["auv1", "auv2"], goals)
    assert rp.name == "time_window_auv1"
    assert rp.goal == ("and",) + tuple(goals)            # only its goals, in the given order
    syms = set(s for e in rp.init for s in symbols_in(e))
    assert "auv2" not in rp.objects and "auv2" not in syms
    assert "s_rock_auv2" not in rp.objects                # another robot's sensor
    assert "camera_auv1" in rp.objects and "dock1" in rp.objects and "poi3" in rp.objects
    assert ("recharge_at", "dock1") in rp.facts() and ("at", "auv1", "start") in rp.facts()
    assert rp.fluents()[("distance", "poi1", "poi2")] == p.fluents()[("distance", "poi1", "poi2")]
    assert not any(k[1:] and k[1] == "auv2" for k in rp.fluents())
    assert rp.tils() == p.tils() and rp.tils()            # time windows pass through
    path = tmp_path / "problem.pddl"
    path.write_text(write_problem(rp))
    assert read_problem(str(path), d) == rp
    res = subprocess.run([KAIROS, "check", DOMAIN, str(path)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, timeout=60)
    assert res.returncode == 0, res.stdout


def test_goal_naming_an_absent_object_is_rejected():
    d, p = _load("small")
    with pytest.raises(ValueError):
        robot_problem(d, p, "auv1", ["auv1", "auv2"], [("rock_sampled", "poi3"), ("at", "auv2", "poi1")])


def test_location_pruning_keeps_goal_start_and_support_points():
    d, p = _load("small")
    caps = infer_capabilities(d, p)
    info = location_pruning(d, caps)
    assert info.support_predicates == {"recharge_at", "surface_at"}
    rp = robot_problem(d, p, "auv2", caps.robots, [("rock_sampled", "poi3")])
    pr = prune_locations(d, rp, "auv2", info)
    wps = set(pr.objects_of_type(d, "waypoint"))
    assert wps == {"start", "poi3", "dock1", "surface1"}
    assert not any("poi1" in symbols_in(e) for e in pr.init)


def test_simulate_and_chain_the_end_state():
    d, p = _load("time_window")
    rp = robot_problem(d, p, "auv1", ["auv1", "auv2"], [("image_taken", "poi2")])
    dist = p.fluents()[("distance", "start", "poi2")]
    plan = [TimedAction(0.0, "navigation", ("auv1", "start", "poi2"), dist / 1.5),
            TimedAction(dist / 1.5 + 0.01, "take_image", ("auv1", "poi2", "camera_auv1"), 10.0)]
    facts, fluents = simulate(d, rp, plan)
    assert ("at", "auv1", "poi2") in facts and ("at", "auv1", "start") not in facts
    assert ("image_taken", "poi2") in facts and ("available", "auv1") in facts
    assert fluents[("data", "auv1")] == 1
    assert fluents[("energy", "auv1")] == pytest.approx(p.fluents()[("energy", "auv1")] - dist * 0.01)
    end = plan[-1].start + plan[-1].duration
    nxt = with_init_state(rp, facts, fluents, end, [("image_taken", "poi5")])
    assert nxt.goal == ("and", ("image_taken", "poi5"))
    # time windows shifted back by the elapsed time
    assert sorted(t for t, _ in nxt.tils()) == pytest.approx(sorted(t - end for t, _ in p.tils() if t > end))
    assert parse_problem(write_problem(nxt), "n", d) == nxt


def test_pruning_keeps_the_nearest_support_point_of_each_kept_location():
    import dataclasses
    d, p = _load("small")
    caps = infer_capabilities(d, p)
    info = location_pruning(d, caps)
    # poi4 is a second surface point, farther than surface1 from both start and poi3
    fl = p.fluents()
    assert all(fl[("distance", a, "surface1")] < fl[("distance", a, "poi4")] for a in ("start", "poi3"))
    p2 = dataclasses.replace(p, init=p.init + (("surface_at", "poi4"),))
    rp = robot_problem(d, p2, "auv2", caps.robots, [("rock_sampled", "poi3")])
    pr = prune_locations(d, rp, "auv2", info)
    assert set(pr.objects_of_type(d, "waypoint")) == {"start", "poi3", "dock1", "surface1"}
    # the place of a goal stays, wherever it is
    rp4 = robot_problem(d, p2, "auv2", caps.robots, [("rock_sampled", "poi3"), ("image_taken", "poi4")])
    assert "poi4" in prune_locations(d, rp4, "auv2", info).objects_of_type(d, "waypoint")


def test_pruning_keeps_every_place_of_a_support_fact_about_something_else():
    # Satellite: (calibration_target instrument direction) is a support fact; the
    # directions are not alike (each instrument has its own), so none is dropped
    # for being farther than another by slew time
    from dhrta.pddl import read_domain, read_problem
    sat = os.path.join(HERE, "data", "ipc2002", "satellite")
    d = read_domain(os.path.join(sat, "domain.pddl"))
    p = read_problem(os.path.join(sat, "instance-3.pddl"), d)
    caps = infer_capabilities(d, p)
    info = location_pruning(d, caps)
    assert info is not None and "calibration_target" in info.support_predicates
    for sat_name in caps.robots:
        goals = [tuple(caps.goal(g).literal) for g in [x.name for x in caps.goals] if sat_name in caps.goal(g).robots]
        rp = robot_problem(d, p, sat_name, caps.robots, goals[:1])
        mine = {f[1] for f in rp.facts() if f[0] == "on_board" and f[2] == sat_name}
        targets = {f[2] for f in rp.facts() if f[0] == "calibration_target" and f[1] in mine}
        kept = set(prune_locations(d, rp, sat_name, info).objects_of_type(d, "direction"))
        assert targets and targets <= kept, sat_name


def test_pruned_robot_problem_is_robot_problem_then_pruned():
    from dhrta.planning.split import pruned_robot_problem
    for name in ("small", "time_window"):
        d, p = _load(name)
        caps = infer_capabilities(d, p)
        own = owners(p, caps.robots)
        for r in caps.robots:
            goals = [g.literal for g in caps.goals if r in g.robots][:3]
            want = prune_locations(d, robot_problem(d, p, r, caps.robots, goals, own=own), r,
                                   location_pruning(d, caps))
            got = pruned_robot_problem(d, p, r, caps.robots, goals, location_pruning(d, caps), own=own)
            assert got == want
            assert got.objects_of_type(d, "waypoint") != p.objects_of_type(d, "waypoint")


def test_plan_problem_keeps_the_values_the_plan_reads_and_the_same_verdict(tmp_path):
    """A plan is judged alike against the problem without the function values no
    step of it reads; a plan that reads a value left out of a smaller plan's problem
    is rejected there, so nothing is left out that a step needs."""
    from dhrta.planning import format_plan, make_planner, validate_plan
    from dhrta.planning.split import plan_problem
    d, p = _load("small")
    planner = make_planner("kairos-fast")
    res = planner.solve(DOMAIN, os.path.join(ROOT, "pddl", "examples", "small.pddl"), str(tmp_path / "plan"), 30)
    assert res.solved
    small = plan_problem(d, p, res.actions)
    dists = {k for k in p.fluents() if k[0] == "distance"}
    kept = {k for k in small.fluents() if k[0] == "distance"}
    legs = {("distance", a.args[1], a.args[2]) for a in res.actions if a.name == "navigation"}
    assert legs <= kept < dists                      # every leg travelled, not every distance
    assert small.facts() == p.facts() and small.tils() == p.tils()
    assert all(p.fluents()[k] == v for k, v in small.fluents().items())
    path = tmp_path / "small.pddl"
    path.write_text(write_problem(small))
    plan_file = tmp_path / "plan.txt"
    plan_file.write_text(format_plan(res.actions))
    assert validate_plan(DOMAIN, str(path), str(plan_file)).valid
    # the first leg only: its problem lacks the distances of the other legs
    first = [a for a in res.actions if a.name == "navigation"][:1]
    short = tmp_path / "short.pddl"
    short.write_text(write_problem(plan_problem(d, p, first)))
    assert not validate_plan(DOMAIN, str(short), str(plan_file)).kairos.valid
