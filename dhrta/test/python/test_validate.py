"""validate_plan wraps `kairos validate`."""
import os

from dhrta.planning.planners import make_planner
from dhrta.planning.validate import validate_plan

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "planning")
DOMAIN = os.path.join(DATA, "domain.pddl")
ONE = os.path.join(DATA, "p_one.pddl")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
AUV = os.path.join(REPO, "pddl", "dhrta_auv.pddl")
SMALL = os.path.join(REPO, "pddl", "examples", "small.pddl")


def _solve(tmp_path, domain, problem):
    res = make_planner("kairos-fast").solve(domain, problem, str(tmp_path / "plan"), 20.0)
    assert res.status == "solved", res.message
    return res


def test_accepts_planned_and_rejects_corrupted(tmp_path):
    res = _solve(tmp_path, DOMAIN, ONE)
    ok = validate_plan(DOMAIN, ONE, res.plan_file)
    assert ok.valid, ok.message
    lines = open(res.plan_file).read().splitlines()
    bad = tmp_path / "short_duration.txt"
    bad.write_text("\n".join([lines[0].replace("[10.000000]", "[5.000000]")] + lines[1:]) + "\n")
    v = validate_plan(DOMAIN, ONE, str(bad))
    assert not v.valid and "duration" in v.message
    partial = tmp_path / "partial.txt"
    partial.write_text("\n".join(lines[:3]) + "\n")
    v = validate_plan(DOMAIN, ONE, str(partial))
    assert not v.valid and "goal" in v.message


def test_small_example_of_our_domain(tmp_path):
    res = _solve(tmp_path, AUV, SMALL)
    assert validate_plan(AUV, SMALL, res.plan_file).valid
    # drop the first step of one robot: later steps lose their preconditions
    lines = open(res.plan_file).read().splitlines()
    broken = tmp_path / "broken.txt"
    broken.write_text("\n".join(lines[1:]) + "\n")
    v = validate_plan(AUV, SMALL, str(broken))
    assert not v.valid and v.message


def test_missing_files_and_bad_input(tmp_path):
    v = validate_plan(DOMAIN, ONE, str(tmp_path / "nope.txt"))
    assert not v.valid and "does not exist" in v.message
    garbage = tmp_path / "garbage.txt"
    garbage.write_text("0.0: (fly r1 w0 w1) [1.0]\n")
    v = validate_plan(DOMAIN, ONE, str(garbage))
    assert not v.valid and v.message
