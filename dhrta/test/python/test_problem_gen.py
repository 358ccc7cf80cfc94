"""The seeded problem generator (dhrta.mission.problem_gen, script make_problems)."""
import csv
import json
import math
import os
import re

import pytest

from dhrta.mission import problem_gen as pg
SEED = 7


@pytest.fixture(scope="module")
def suite_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("suite")
    assert pg.main(["--out", str(d), "--seed", str(SEED)]) == 0
    return str(d)


def _files(d):
    return sorted(f for f in os.listdir(d) if not f.endswith(".tmp"))


def _parse(path):
    """Objects by type, init facts, numeric facts and goals of a generated problem."""
    text = open(path).read()
    text = "\n".join(l.split(";")[0] for l in text.splitlines())
    objs = {}
    o = text[text.index("(:objects") + 9:text.index("(:init")]
    for names, typ in re.findall(r"([\w\s-]+?)\s+-\s+(\w+)", o.replace(")", " ")):
        objs.setdefault(typ, []).extend(names.split())
    init = text[text.index("(:init"):text.index("(:goal")]
    nums = {}
    for fn, args, val in re.findall(r"\(= \((\w+) ([\w ]+)\) ([-\d.]+)\)", init):
        nums[(fn,) + tuple(args.split())] = float(val)
    facts = set()
    for m in re.findall(r"\(([a-z_]+(?: [\w-]+)+)\)", re.sub(r"\(= \([^)]*\) [-\d.]+\)", "", init)):
        facts.add(tuple(m.split()))
    goal = text[text.index("(:goal"):]
    goals = [tuple(g.split()) for g in re.findall(r"\((\w+ \w+)\)", goal)]
    return objs, facts, nums, goals


def test_suite_files_and_summary(suite_dir):
    names = ["p%02d" % i for i in range(1, 13)]
    expected = sorted(["domain.pddl", "suite.json"] + [n + ".pddl" for n in names]
                      + [n + "_waypoints.csv" for n in names])
    assert _files(suite_dir) == expected
    assert open(os.path.join(suite_dir, "domain.pddl")).read() == open(pg.domain_path()).read()
    suite = json.load(open(os.path.join(suite_dir, "suite.json")))
    assert suite["seed"] == SEED and [e["name"] for e in suite["problems"]] == names
    for e in suite["problems"]:
        _, _, _, goals = _parse(os.path.join(suite_dir, e["problem"]))
        assert e["goals"] == len(goals)
        assert e["robots"] == 5


def test_determinism(tmp_path, suite_dir):
    again = tmp_path / "again"
    pg.main(["--out", str(again), "--seed", str(SEED)])
    assert _files(str(again)) == _files(suite_dir)
    for f in _files(suite_dir):
        with open(os.path.join(suite_dir, f), "rb") as a, open(os.path.join(str(again), f), "rb") as b:
            assert a.read() == b.read(), f
    other = tmp_path / "other"
    pg.main(["--out", str(other), "--seed", str(SEED + 1)])
    assert open(str(other / "p05.pddl")).read() != open(os.path.join(suite_dir, "p05.pddl")).read()


def test_counts_and_ranges(suite_dir):
    suite = json.load(open(os.path.join(suite_dir, "suite.json")))["problems"]
    goals = [e["goals"] for e in suite]
    regions = [e["regions"] for e in suite]
    assert goals == sorted(goals) and 13 <= goals[0] <= 17 and 85 <= goals[-1] <= 95
    assert regions == sorted(regions) and regions[0] == 2 and regions[-1] == 10
    assert any(e["low_energy"] for e in suite) and not all(e["low_energy"] for e in suite)
    for e in suite:
        pb = pg.make_suite_problem(SEED, int(e["name"][1:]) - 1)
        assert len(set(pb.regions.values())) == e["regions"]
        assert [r.klass for r in pb.robots] == ["R1", "R2", "R3", "R4", "R5"]
        assert pb.docks and pb.surface
        assert len(set(pb.goals)) == len(pb.goals)


def test_every_goal_has_a_capable_robot(suite_dir):
    cap_pred = {v[0]: (v[1], v[2]) for v in pg.TASKS.values()}
    for i in range(1, 13):
        objs, facts, _, goals = _parse(os.path.join(suite_dir, "p%02d.pddl" % i))
        for pred, poi in goals:
            cap, dev_type = cap_pred[pred]
            holders = [f for f in facts if f[0] == cap and f[1] in objs["auv"]
                       and f[2] in objs[dev_type]]
            assert holders, (i, pred, poi)
            assert ("poi_available", poi) in facts
            if pred in ("valve_inspected", "valve_turned"):
                assert ("valve_at", poi) in facts
                if pred == "valve_turned":
                    assert ("valve_inspected", poi) in goals   # inspect before turn


def test_capabilities_follow_table1(suite_dir):
    objs, facts, _, _ = _parse(os.path.join(suite_dir, "p01.pddl"))
    cap_to_task = {v[1]: k for k, v in pg.TASKS.items()}
    for n, klass in enumerate(["R1", "R2", "R3", "R4", "R5"], 1):
        held = {cap_to_task[f[0]] for f in facts if f[0].startswith("equipped_for") and f[1] == "auv%d" % n}
        assert held == set(pg.ROBOT_CLASSES[klass])


def test_waypoints_csv_matches_problem_and_distances(suite_dir):
    for i in (1, 6, 12):
        stem = os.path.join(suite_dir, "p%02d" % i)
        objs, facts, nums, _ = _parse(stem + ".pddl")
        rows = list(csv.DictReader(open(stem + "_waypoints.csv")))
        assert list(rows[0].keys()) == ["name", "x", "y", "z"]
        pos = {r["name"]: tuple(float(r[k]) for k in "xyz") for r in rows}
        assert sorted(pos) == sorted(objs["waypoint"])
        dist = {k[1:]: v for k, v in nums.items() if k[0] == "distance"}
        n = len(pos)
        assert len(dist) == n * (n - 1)
        for (a, b), d in dist.items():
            assert dist[(b, a)] == d
            assert abs(d - math.dist(pos[a], pos[b])) <= 0.051
        docks = [f[1] for f in facts if f[0] == "recharge_at"]
        for w in pos:
            dd = nums[("dock_distance", w)]
            assert abs(dd - min(math.dist(pos[w], pos[k]) for k in docks)) <= 0.051


def test_energy_solvable_and_low_energy_needs_refuel():
    for i in range(12):
        pb = pg.make_suite_problem(SEED, i)
        _, _, low, _ = pg.suite_params(i)
        wp = pb.waypoints
        for r in pb.robots:
            rng_m = r.energy_capacity / r.energy_per_metre
            # from its nearest dock, every target can be reached and left again
            for t in pb.pois + pb.surface:
                assert 2 * pg.dock_distance(pb, t) <= rng_m
            assert r.energy >= pg.dock_distance(pb, r.start) * r.energy_per_metre
            assert r.energy <= r.energy_capacity
        if low:
            far = max(pb.pois, key=lambda p: pg.distance(wp["deploy"], wp[p]))
            for r in pb.robots:
                assert r.energy < pg.distance(wp[r.start], wp[far]) * r.energy_per_metre


def test_bad_names_are_refused():
    pb = pg.make_small()
    pb.waypoints["bad name"] = (0.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        pg.write_problem(pb)


def test_script_is_a_thin_wrapper():
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "scripts", "make_problems")
    lines = [l for l in open(script).read().splitlines() if l.strip()]
    assert lines[0] == "#!/usr/bin/env python3"
    assert "from dhrta.mission.problem_gen import main" in open(script).read()


def test_determinism_across_processes(tmp_path, suite_dir):
    """Another interpreter with another hash seed writes the same bytes."""
    import subprocess
    import sys
    src = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
    env = dict(os.environ, PYTHONHASHSEED="123", PYTHONPATH=src)
    out = tmp_path / "proc"
    subprocess.run([sys.executable, "-c", "from dhrta.mission.problem_gen import main; main()",
                    "--out", str(out), "--seed", str(SEED)], check=True, env=env,
                   capture_output=True, timeout=120)
    for f in _files(suite_dir):
        assert (out / f).read_bytes() == open(os.path.join(suite_dir, f), "rb").read(), f


def test_problem_model_is_what_its_text_reads_back_to():
    # the mission's problems are built as a model, never written and parsed back:
    # the model and the text must say the same
    from dhrta.pddl import parse_problem
    pb = pg.make_experiment1()
    assert pg.problem_model(pb) == parse_problem(pg.write_problem(pb))


@pytest.mark.parametrize("robots,goals", [(1, 1), (3, 20), (20, 400)])
def test_sized_problem_counts_and_binding_limits(robots, goals):
    pb = pg.make_sized_problem(SEED, robots, goals)
    assert len(pb.robots) == robots and len(pb.goals) == goals
    # every goal has a capable robot
    for pred, _ in pb.goals:
        assert pg.capable_robots(pb, pred)
    wp = pb.waypoints
    far = max(pb.pois, key=lambda p: pg.distance(wp["deploy"], wp[p]))
    for r in pb.robots:
        assert r.energy <= r.energy_capacity
        assert 2 * max(pg.dock_distance(pb, t) for t in pb.pois) <= r.energy_capacity / r.energy_per_metre
        if goals >= 20:
            # no robot reaches the farthest target on its initial charge: a recharge binds
            assert r.energy < pg.distance(wp[r.start], wp[far]) * r.energy_per_metre
            # a buffer holds less than a fair share of the data: broadcasts bind
            assert r.data_capacity < goals / robots


def test_sized_problem_from_the_command_line(tmp_path):
    out = tmp_path / "one"
    assert pg.main(["--robots", "4", "--goals", "30", "--seed", "3", "--out", str(out)]) == 0
    assert sorted(os.listdir(out)) == ["domain.pddl", "r4_g30_s3.pddl", "r4_g30_s3_waypoints.csv"]
    objs, facts, nums, goals = _parse(str(out / "r4_g30_s3.pddl"))
    assert len(goals) == 30 and len(objs["auv"]) == 4
    again = tmp_path / "two"
    assert pg.main(["--robots", "4", "--goals", "30", "--seed", "3", "--out", str(again)]) == 0
    assert (again / "r4_g30_s3.pddl").read_bytes() == (out / "r4_g30_s3.pddl").read_bytes()
    with pytest.raises(SystemExit):
        pg.main(["--robots", "4", "--out", str(tmp_path / "bad")])
