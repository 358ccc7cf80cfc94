"""The dhrta_auv domain and the examples in pddl/: kairos accepts them, solves
the small example, and its independent validator accepts the plan."""
import os
import shutil
import subprocess
import sys

import pytest
from ci_deps import required

from dhrta.mission import problem_gen
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
EXAMPLES = os.path.join(ROOT, "pddl", "examples")


def _kairos():
    cand = os.path.join(os.path.dirname(sys.executable), "kairos")
    if os.path.exists(cand):
        return cand
    return shutil.which("kairos")


KAIROS = _kairos()
needs_kairos = required(KAIROS is not None, "the kairos binary (pip kairos-planner)")


def run(*args, timeout=60):
    return subprocess.run([KAIROS] + list(args), capture_output=True, text=True, timeout=timeout)


def test_table1_durations_in_domain():
    text = open(DOMAIN).read()
    for action, dur in (("take_image", 10), ("rock_inspection", 30), ("soil_inspection", 30),
                        ("structure_id", 20), ("valve_inspection", 25), ("turn_valve", 30)):
        i = text.index("(:durative-action %s" % action)
        j = text.index(":duration", i)
        assert text[j:text.index("\n", j)].strip() == ":duration (= ?duration %d)" % dur


def test_examples_are_generated_by_problem_gen(tmp_path):
    problem_gen.make_examples(str(tmp_path))
    for name in ("small", "time_window", "experiment1"):
        for suffix in (".pddl", "_waypoints.csv"):
            got = open(os.path.join(str(tmp_path), name + suffix)).read()
            assert got == open(os.path.join(EXAMPLES, name + suffix)).read(), name + suffix


def test_experiment1_shape():
    pb = problem_gen.make_experiment1()
    assert len(pb.robots) == 4 and [r.klass for r in pb.robots] == ["R1", "R2", "R3", "R4"]
    assert len(pb.goals) == 17 and len(set(pb.regions.values())) == 5
    assert len({p for p, _ in pb.goals}) == 4
    assert all(r.start == "centre" for r in pb.robots)
    xs = [xyz[0] for n, xyz in pb.waypoints.items() if n.startswith("poi")]
    ys = [xyz[1] for n, xyz in pb.waypoints.items() if n.startswith("poi")]
    assert (max(xs) - min(xs)) * (max(ys) - min(ys)) <= 5.0e6


@needs_kairos
@pytest.mark.parametrize("problem", [None, "small", "time_window", "experiment1"])
def test_kairos_check(problem):
    args = ["check", DOMAIN] + ([os.path.join(EXAMPLES, problem + ".pddl")] if problem else [])
    res = run(*args)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "valid" in res.stdout + res.stderr


def _solve_and_validate(tmp_path, name):
    prob = os.path.join(EXAMPLES, name + ".pddl")
    res = run("solve", DOMAIN, prob, "--search", "goals", "--no-anytime", "--timeout", "20")
    assert res.returncode == 0, res.stderr
    plan = tmp_path / (name + ".plan")
    plan.write_text(res.stdout)
    val = run("validate", DOMAIN, prob, str(plan))
    assert val.returncode == 0, val.stdout + val.stderr
    assert "plan valid" in val.stdout + val.stderr
    return res.stdout


@needs_kairos
def test_kairos_solves_and_validates_small(tmp_path):
    plan = _solve_and_validate(tmp_path, "small")
    # the valve is turned by the only robot that can (auv1, class R2), after inspection
    lines = [l for l in plan.splitlines() if "valve" in l and l[:1].isdigit()]
    assert any("(turn_valve auv1 poi1" in l for l in lines)
    t_inspect = min(float(l.split(":")[0]) for l in lines if "(valve_inspection" in l)
    t_turn = float([l for l in lines if "(turn_valve" in l][0].split(":")[0])
    assert t_inspect < t_turn
    # rock and soil samples can only be taken by auv2 (class R4)
    assert "(rock_inspection auv2 poi3" in plan and "(soil_inspection auv2 poi4" in plan


@needs_kairos
def test_time_window_respected(tmp_path):
    plan = _solve_and_validate(tmp_path, "time_window")
    starts = [float(l.split(":")[0]) for l in plan.splitlines() if "(take_image" in l and " poi5 " in l]
    assert starts and 600.0 <= starts[0] <= 1400.0 - 10.0


@needs_kairos
def test_turn_valve_needs_inspection_first(tmp_path):
    pb = problem_gen.make_small()
    pb.goals = [("valve_turned", "poi1")]
    prob = tmp_path / "turn.pddl"
    prob.write_text(problem_gen.write_problem(pb))
    nav = "0.000: (navigation auv1 start poi1) [101.600000]\n"
    bad = tmp_path / "bad.plan"
    bad.write_text(nav + "101.601: (turn_valve auv1 poi1 arm_auv1 valve_closed valve_open) [30.000]\n")
    val = run("validate", DOMAIN, str(prob), str(bad))
    assert val.returncode != 0
    assert "(valve_inspected poi1) is false" in val.stdout + val.stderr
    good = tmp_path / "good.plan"
    good.write_text(nav + "101.601: (valve_inspection auv1 poi1 cad_model_auv1) [25.000]\n"
                    "126.602: (turn_valve auv1 poi1 arm_auv1 valve_closed valve_open) [30.000]\n")
    assert run("validate", DOMAIN, str(prob), str(good)).returncode == 0


@needs_kairos
def test_refuel_needed_and_planned(tmp_path):
    """A robot that starts with too little charge for its first goal refuels first."""
    pb = problem_gen.make_small()
    pb.name = "small_low_energy"
    for r in pb.robots:
        r.energy = 2.0                 # 200 m: the dock (116 m) but no POI with its reserve
    prob = tmp_path / "low.pddl"
    prob.write_text(problem_gen.write_problem(pb))
    res = run("solve", DOMAIN, str(prob), "--search", "goals", "--no-anytime", "--timeout", "20")
    assert res.returncode == 0, res.stderr
    assert "(refuel auv1 dock1)" in res.stdout and "(refuel auv2 dock1)" in res.stdout
    plan = tmp_path / "low.plan"
    plan.write_text(res.stdout)
    assert run("validate", DOMAIN, str(prob), str(plan)).returncode == 0
