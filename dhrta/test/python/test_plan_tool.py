"""dhrta_plan: bad input, a crashing planner, and both modes end to end."""
import io
import json
import os
import sys

import pytest
from ci_deps import required

from dhrta.planning import plan_tool
from dhrta.alloc.allocator import build_mission, find_allocator, run_allocator
from dhrta.planning import parse_plan, validate_plan

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
EX = os.path.join(ROOT, "pddl", "examples")
ALLOCATOR = find_allocator()
needs_allocator = required(ALLOCATOR is not None, "dhrta_allocate (make build; or set DHRTA_ALLOCATE)")


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    code = plan_tool.main(list(argv), stdout=out, stderr=err)
    lines = out.getvalue().strip().splitlines()
    summary = json.loads(lines[-1]) if lines and "--json" in argv else None
    return code, summary, err.getvalue()


def test_help_documents_exit_status(capsys):
    with pytest.raises(SystemExit):
        plan_tool.main(["--help"])
    text = capsys.readouterr().out
    assert "exit status" in text and "partial" in text and "bad input" in text


def test_syntax_error_is_bad_input_with_position(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (problem x)\n  (:domain dhrta_auv)\n  (:goal (and (image_taken poi1))\n")
    code, summary, err = run("--domain", DOMAIN, "--problem", str(bad), "--out", str(tmp_path / "o"), "--json")
    assert code == 2 and f"{bad}:3:3: unclosed" in err
    assert summary["solved"] is False


def test_undefined_object_in_goal_is_bad_input(tmp_path):
    text = open(os.path.join(EX, "small.pddl")).read().replace("(rock_sampled poi3)", "(rock_sampled poi9)")
    prob = tmp_path / "p.pddl"
    prob.write_text(text)
    code, _, err = run("--domain", DOMAIN, "--problem", str(prob), "--out", str(tmp_path / "o"))
    assert code == 2 and "undefined object 'poi9'" in err and f"{prob}:" in err


def test_invalid_identifier_is_bad_input(tmp_path):
    text = open(os.path.join(EX, "small.pddl")).read().replace("poi4", "poi4@x")
    prob = tmp_path / "p.pddl"
    prob.write_text(text)
    code, _, err = run("--domain", DOMAIN, "--problem", str(prob), "--out", str(tmp_path / "o"))
    assert code == 2 and "'poi4@x'" in err and "not valid PDDL identifiers" in err


def test_unwritable_output_dir_is_checked_first(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    code, _, err = run("--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"),
                       "--out", str(blocker / "out"))
    assert code == 2 and "not writable" in err


def test_unknown_planner_is_bad_input(tmp_path):
    code, _, err = run("--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"),
                       "--out", str(tmp_path / "o"), "--planner", "no-such-planner")
    assert code == 2 and "no-such-planner" in err


@needs_allocator
def test_allocation_of_experiment1_respects_capabilities():
    from dhrta.alloc.capabilities import infer_capabilities
    from dhrta.pddl import read_domain, read_problem
    from dhrta.alloc.positions import read_waypoints_csv
    d = read_domain(DOMAIN)
    p = read_problem(os.path.join(EX, "experiment1.pddl"), d)
    caps = infer_capabilities(d, p)
    pos = read_waypoints_csv(os.path.join(EX, "experiment1_waypoints.csv"))
    mission, groups, skipped = build_mission(caps, pos, caps.robot_start(p), {r: 1.5 for r in caps.robots})
    alloc = run_allocator(mission, ALLOCATOR)
    assert not skipped and not alloc.unallocated
    done = alloc.goal_robot()
    assert sorted(done) == sorted(g.name for g in caps.goals)
    for g, r in done.items():
        assert r in caps.goal(g).robots


@needs_allocator
def test_crashing_planner_is_reported_and_the_rest_is_written(tmp_path):
    crash = f"{sys.executable} -c \"import sys; sys.stderr.write('planner exploded'); sys.exit(3)\" {{domain}} {{problem}}"
    out = tmp_path / "o"
    code, summary, err = run("--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"),
                             "--out", str(out), "--planner", crash, "--strategy", "whole",
                             "--timeout", "20", "--json")
    assert code == 3
    assert summary["solved"] is False
    statuses = {r: v["status"] for r, v in summary["robots"].items()}
    assert set(statuses.values()) == {"error"}
    assert all("planner exploded" in v["message"] for v in summary["robots"].values())
    assert (out / "allocation.yaml").is_file() and (out / "auv1" / "problem.pddl").is_file()
    assert json.loads((out / "summary.json").read_text())["solved"] is False


@needs_allocator
def test_human_summary_without_json(tmp_path):
    out, err = io.StringIO(), io.StringIO()
    code = plan_tool.main(["--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"), "--out",
                           str(tmp_path / "o"), "--planner", "kairos-fast", "--timeout", "30"], stdout=out, stderr=err)
    assert code == 0, err.getvalue()
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("dhrta_plan: dhrta, planner kairos-fast: solved, valid; makespan "), lines
    assert "6 goals" in lines[0]
    assert [l.split()[0] for l in lines[1:-1]] == ["auv1", "auv2"]
    assert lines[-1] == "plan: %s" % (tmp_path / "o" / "plan.txt")


@needs_allocator
@pytest.mark.parametrize("strategy", ["sequenced", "whole"])
def test_end_to_end_both_modes_validate(tmp_path, strategy):
    problem = os.path.join(EX, "small.pddl")
    res = {}
    for mode in ("dhrta", "centralised"):
        out = tmp_path / mode
        args = ["--domain", DOMAIN, "--problem", problem, "--out", str(out), "--mode", mode,
                "--planner", "kairos-fast", "--timeout", "30", "--strategy", strategy, "--json"]
        if mode == "centralised":
            args += ["--waypoints", os.path.join(EX, "small_waypoints.csv")]
        code, summary, err = run(*args)
        assert code == 0, err
        assert summary["mode"] == mode and summary["solved"] and summary["valid"]
        assert summary["goals"] == 6 and summary["unallocated"] == [] and summary["goals_planned"] == 6
        assert {"allocation", "planning", "total"} <= set(summary["time_s"])
        merged = out / "plan.txt"
        assert validate_plan(DOMAIN, problem, str(merged)).valid
        assert summary["makespan"] == pytest.approx(max(a.end for a in parse_plan(merged.read_text())), abs=1e-3)
        assert json.loads((out / "summary.json").read_text())["valid"] is True
        res[mode] = summary
    robots = res["dhrta"]["robots"]
    assert {r for r, v in robots.items() if v["goals"]} == {"auv1", "auv2"}
    assert "(rock_sampled poi3)" in robots["auv2"]["goals"]
    assert all(v["status"] == "solved" and v["valid"] for v in robots.values())
    for r in ("auv1", "auv2"):
        rdir = tmp_path / "dhrta" / r
        assert validate_plan(DOMAIN, str(rdir / "problem.pddl"), str(rdir / "plan.txt")).valid
    assert (tmp_path / "dhrta" / "allocation.yaml").is_file()


@needs_allocator
def test_time_windows_pass_through_dhrta_mode(tmp_path):
    problem = os.path.join(EX, "time_window.pddl")
    code, summary, err = run("--domain", DOMAIN, "--problem", problem, "--out", str(tmp_path / "o"),
                             "--planner", "kairos-fast", "--timeout", "30", "--json")
    assert code == 0, err
    assert summary["valid"] and validate_plan(DOMAIN, problem, str(tmp_path / "o" / "plan.txt")).valid
    # the image at poi5 is taken inside its window [600, 1400]
    steps = [a for a in parse_plan((tmp_path / "o" / "plan.txt").read_text()) if a.name == "take_image"
             and a.args[1] == "poi5"]
    assert steps and 600 <= steps[0].start and steps[0].end <= 1400


class _Flaky:
    """The real kairos-fast planner, failing on the calls listed."""

    def __init__(self, fail_calls):
        from dhrta.planning import make_planner
        self.real = make_planner("kairos-fast")
        self.name = "flaky"
        self.fail_calls = set(fail_calls)
        self.calls = []

    def solve(self, domain, problem, out_dir, timeout_s):
        from dhrta.planning.planners import PlanResult
        self.calls.append(problem)
        if len(self.calls) in self.fail_calls:
            return PlanResult("unsolvable", planner=self.name, message="refused")
        return self.real.solve(domain, problem, out_dir, timeout_s)


@pytest.mark.parametrize("fail_calls,expect_calls", [((), 3), ((2,), 4), ((2, 3), 4)])
def test_sequenced_keeps_order_and_recovers_from_failed_batches(tmp_path, fail_calls, expect_calls):
    from dhrta.alloc.capabilities import infer_capabilities
    from dhrta.pddl import read_domain, read_problem, write_problem
    from dhrta.planning import PlanJob
    from dhrta.planning.split import robot_problem
    d = read_domain(DOMAIN)
    p = read_problem(os.path.join(EX, "small.pddl"), d)
    caps = infer_capabilities(d, p)
    goals = [("image_taken", "poi2"), ("valve_inspected", "poi1"), ("valve_turned", "poi1")]
    rp = robot_problem(d, p, "auv1", caps.robots, goals)
    path = tmp_path / "problem.pddl"
    path.write_text(write_problem(rp))
    planner = _Flaky(fail_calls)
    res = plan_tool.plan_sequenced(PlanJob("auv1", DOMAIN, str(path), str(tmp_path)), rp, d, planner, 60.0)
    assert res.solved, res.message
    assert validate_plan(DOMAIN, str(path), str(tmp_path / "plan.txt")).valid
    done = [a for a in res.actions if a.name in ("take_image", "valve_inspection", "turn_valve")]
    assert len(planner.calls) == expect_calls
    if not fail_calls:
        # one goal per call, in the listed order
        assert [a.name for a in done] == ["take_image", "valve_inspection", "turn_valve"]
    elif fail_calls == (2,):
        # batch 2 failed: retried together with batch 1 from the start, then batch 3
        assert planner.calls[-1] != str(path) and [a.name for a in done][-1] == "turn_valve"
    else:
        # the retry failed too: all goals planned at once from the initial state
        assert planner.calls[-1] == str(path)


def test_goals_at_one_location_share_a_batch():
    from dhrta.pddl import read_domain, read_problem
    d = read_domain(DOMAIN)
    p = read_problem(os.path.join(EX, "small.pddl"), d)
    goals = [("image_taken", "poi2"), ("structure_identified", "poi2"), ("rock_sampled", "poi3"),
             ("valve_inspected", "poi1"), ("valve_turned", "poi1"), ("image_taken", "poi2")]
    assert plan_tool._chunks(goals, 1, p, "waypoint") == [goals[0:2], goals[2:3], goals[3:5], goals[5:6]]
    assert plan_tool._chunks(goals, 1, p, None) == [[g] for g in goals]
    assert plan_tool._chunks(goals, 2, p, None) == [goals[0:2], goals[2:4], goals[4:6]]


@needs_allocator
def test_another_style_domain_end_to_end_with_an_impossible_goal(tmp_path):
    data = os.path.join(HERE, "data", "pddl")
    dom, prob = os.path.join(data, "survey_domain.pddl"), os.path.join(data, "survey_problem.pddl")
    out = tmp_path / "o"
    code, summary, err = run("--domain", dom, "--problem", prob, "--out", str(out),
                             "--planner", "kairos-fast", "--timeout", "30", "--json")
    assert code == 3                      # partial: (drilled base) has no capable robot
    assert [u["literal"] for u in summary["unallocated"]] == ["(drilled base)"]
    # not solved: one goal is in no plan; the others are, each plan valid
    assert summary["solved"] is False and summary["valid"] is False
    assert summary["goals_planned"] == summary["goals"] - 1
    assert summary["positions"] == "mds"  # a bare problem: positions from (dist a b)
    robots = summary["robots"]
    assert sorted(robots["r2"]["goals"]) == ["(drilled p1)", "(drilled p2)", "(drilled p3)"]
    assert robots["r3"]["status"] == "idle" or not set(robots["r3"]["goals"]) & set(robots["r2"]["goals"])
    for r, v in robots.items():
        if v["goals"]:
            assert v["status"] == "solved" and v["valid"]
            assert validate_plan(dom, str(out / r / "problem.pddl"), str(out / r / "plan.txt")).valid


def test_find_allocator_search_order(tmp_path):
    exe = tmp_path / "devel" / "lib" / "dhrta" / "dhrta_allocate"
    exe.parent.mkdir(parents=True)
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    assert find_allocator({"CMAKE_PREFIX_PATH": str(tmp_path / "devel") + ":/opt/none"}) == str(exe)
    other = tmp_path / "mine"
    other.write_text("#!/bin/sh\n")
    other.chmod(0o755)
    assert find_allocator({"DHRTA_ALLOCATE": str(other), "CMAKE_PREFIX_PATH": str(tmp_path / "devel")}) == str(other)


def test_missing_allocator_is_a_clear_error(tmp_path, monkeypatch):
    from dhrta.alloc import allocator as allocation
    monkeypatch.setattr(allocation.paths, "source_devel", lambda: str(tmp_path / "devel"))
    err = io.StringIO()
    code = plan_tool.main(["--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"),
                           "--out", str(tmp_path / "o"), "--planner", "kairos-fast"],
                          stdout=io.StringIO(), stderr=err, env={})
    assert code == 1 and "dhrta_allocate is not built" in err.getvalue()


SAT_DOMAIN = os.path.join(HERE, "data", "planning", "satellite_domain.pddl")
SAT_POINTING = os.path.join(HERE, "data", "planning", "satellite_pointing.pddl")


def test_sequenced_keeps_earlier_state_goals(tmp_path):
    # batch 1 turns the satellite to Phenomenon4, batch 2 images Star5 (turning away):
    # batch 2 keeps the pointing goal, so it still holds at the end
    from dhrta.pddl import read_domain, read_problem
    from dhrta.planning import PlanJob, make_planner
    d = read_domain(SAT_DOMAIN)
    p = read_problem(SAT_POINTING, d)
    res = plan_tool.plan_sequenced(PlanJob("satellite0", SAT_DOMAIN, SAT_POINTING, str(tmp_path)), p, d,
                                   make_planner("kairos-fast"), 60.0)
    assert res.solved, res.message
    assert validate_plan(SAT_DOMAIN, SAT_POINTING, res.plan_file).valid
    turns = [a for a in res.actions if a.name == "turn_to"]
    assert turns[-1].args[1] == "phenomenon4"
    assert any(a.name == "take_image" for a in res.actions)


class _ShortInvalidWhole:
    """kairos-fast, except that the one-call plan is a short plan that achieves nothing."""

    def __init__(self):
        from dhrta.planning import make_planner
        self.real = make_planner("kairos-fast")
        self.name = "short-invalid"

    def solve(self, domain, problem, out_dir, timeout_s):
        from dhrta.planning.planners import _solved
        from dhrta.planning.plan import TimedAction
        if os.path.basename(out_dir) == "whole":
            return _solved([TimedAction(0.0, "turn_to", ("satellite0", "star5", "phenomenon6"), 29.32)],
                           out_dir, 0.0, self.name)
        return self.real.solve(domain, problem, out_dir, timeout_s)


def test_best_never_keeps_an_invalid_plan_over_a_valid_one(tmp_path):
    from dhrta.pddl import read_domain, read_problem
    from dhrta.planning import PlanJob
    d = read_domain(SAT_DOMAIN)
    p = read_problem(SAT_POINTING, d)
    res = plan_tool._best_of_both(PlanJob("satellite0", SAT_DOMAIN, SAT_POINTING, str(tmp_path)), p, d,
                                  _ShortInvalidWhole(), 60.0, 1, None, None)
    assert res.solved and "best: sequenced" in res.message
    assert len(res.actions) > 1
    assert validate_plan(SAT_DOMAIN, SAT_POINTING, str(tmp_path / "plan.txt")).valid


class _RefusesRobot:
    """kairos-fast for every problem but those of one robot's own directory."""

    def __init__(self, robot):
        from dhrta.planning import make_planner
        self.real = make_planner("kairos-fast")
        self.name = "refuses-" + robot
        self.robot = robot

    def solve(self, domain, problem, out_dir, timeout_s):
        from dhrta.planning.planners import PlanResult
        if (os.sep + self.robot + os.sep) in problem:
            return PlanResult("unsolvable", planner=self.name, message="refused")
        return self.real.solve(domain, problem, out_dir, timeout_s)


@needs_allocator
def test_unsolved_robot_goals_are_reallocated_or_planned_centrally(tmp_path, monkeypatch):
    import dhrta.planning as planning
    refuser = _RefusesRobot("auv2")
    monkeypatch.setattr(planning, "make_planner", lambda spec: refuser)
    problem = os.path.join(EX, "small.pddl")
    out = tmp_path / "o"
    code, summary, err = run("--domain", DOMAIN, "--problem", problem, "--out", str(out), "--timeout", "60",
                             "--json")
    assert code == 0, err
    assert summary["solved"] and summary["valid"]
    assert summary["robots"]["auv2"]["status"] == "unsolvable"
    moved = summary["reallocated"]
    assert moved and {m["from"] for m in moved} == {"auv2"}
    # goals auv1 can do went to auv1; the rest (if any) were planned centrally
    caps_of_auv1 = [m for m in moved if m["to"] == "auv1"]
    if len(caps_of_auv1) < len(moved):
        assert summary["fallback"]["used"] and summary["fallback"]["valid"]
    assert validate_plan(DOMAIN, problem, str(out / "plan.txt")).valid


class _RefusesEveryRobot:
    """kairos-fast for the whole problem only: every robot's own problem is refused
    records the budget of each whole-problem call."""

    def __init__(self):
        from dhrta.planning import make_planner
        self.real = make_planner("kairos-fast")
        self.name = "refuses-robots"
        self.central_budgets = []

    def solve(self, domain, problem, out_dir, timeout_s):
        from dhrta.planning.planners import PlanResult
        if os.path.basename(out_dir) == "centralised":
            self.central_budgets.append(timeout_s)
            return self.real.solve(domain, problem, out_dir, timeout_s)
        return PlanResult("unsolvable", planner=self.name, message="refused")


@needs_allocator
def test_central_fallback_gets_the_budget_the_centralised_mode_gets(tmp_path, monkeypatch):
    # the robots' failed attempts must not eat into the central plan's budget: with it, a
    # problem the centralised mode solves within --timeout is solved by the fallback too
    import dhrta.planning as planning
    refuser = _RefusesEveryRobot()
    monkeypatch.setattr(planning, "make_planner", lambda spec: refuser)
    problem = os.path.join(EX, "small.pddl")
    code, summary, err = run("--domain", DOMAIN, "--problem", problem, "--out", str(tmp_path / "o"),
                             "--timeout", "30", "--json")
    assert code == 0, err
    assert summary["valid"] and summary["fallback"]["used"] and summary["fallback"]["valid"]
    assert refuser.central_budgets and min(refuser.central_budgets) >= 30.0


def test_not_decomposable_problem_is_planned_centrally(tmp_path):
    dom, prob = tmp_path / "d.pddl", tmp_path / "p.pddl"
    dom.write_text("(define (domain flag) (:requirements :strips :durative-actions) (:predicates (done))\n"
                   " (:durative-action finish :parameters () :duration (= ?duration 1)\n"
                   "  :condition (and) :effect (at end (done))))\n")
    prob.write_text("(define (problem flag1) (:domain flag) (:init) (:goal (done)))\n")
    code, summary, err = run("--domain", str(dom), "--problem", str(prob), "--out", str(tmp_path / "o"),
                             "--planner", "kairos-fast", "--json")
    assert code == 0, err
    assert summary["mode"] == "dhrta" and summary["valid"] and summary["fallback"]["used"]
    assert summary["not_decomposable"]["goals"] == 1
    assert "robot type" in summary["not_decomposable"]["reasons"][0]


@needs_allocator
def test_trucks_and_their_drivers_plan_as_teams(tmp_path):
    # DriverLog (IPC 2002) instance-1 with goals that move things: a truck moves only
    # with a driver in it, so each truck plans with the driver of its team (and with
    # no other truck or driver); the merged plan is what VAL and kairos accept
    data = os.path.join(HERE, "data", "ipc2002", "driverlog")
    with open(os.path.join(data, "instance-1.pddl")) as fh:
        text = fh.read()
    problem = str(tmp_path / "instance-1-moves.pddl")
    with open(problem, "w") as fh:
        fh.write(text.replace("(at package1 s0)\n\t(at package2 s0)\n\t))",
                              "(at package1 s1)\n\t(at package2 s2)\n\t(at driver2 s0)\n\t))"))
    out = tmp_path / "o"
    code, summary, err = run("--domain", os.path.join(data, "domain.pddl"), "--problem", problem,
                             "--out", str(out), "--timeout", "60", "--json")
    assert code == 0, err
    assert summary["valid"] and summary["solved"] and not summary["fallback"], summary["fallback"]
    assert summary["not_decomposable"]["goals"] == 0
    assert summary["validation"]["val"]["valid"] and summary["validation"]["kairos"]["valid"]
    robots = summary["robots"]
    assert {"(at driver1 s1)", "(at truck1 s1)"} <= set(robots["truck1"]["goals"])
    assert "(at driver2 s0)" in robots["truck2"]["goals"]
    assert sum(len(r["goals"]) for r in robots.values()) == 5
    own = (out / "truck1" / "problem.pddl").read_text()
    assert "driver1" in own and "driver2" not in own and "truck2" not in own
    assert validate_plan(os.path.join(data, "domain.pddl"), problem, str(out / "plan.txt")).valid


def test_profile_accounts_the_planner_calls(tmp_path):
    problem = os.path.join(EX, "small.pddl")
    code, summary, err = run("--domain", DOMAIN, "--problem", problem, "--out", str(tmp_path / "o"),
                             "--planner", "kairos-fast", "--profile", "--json")
    assert code == 0, err
    prof = summary["profile"]
    busy = [r for r, v in summary["robots"].items() if v["goals"]]
    assert busy and all(sum(prof[r]["calls"].values()) >= 1 for r in busy)
    assert all("kairos-fast" in prof[r]["calls"] for r in busy)  # in-process calls
    assert "planner calls" in err and {"startup", "allocation", "planning", "validation"} <= set(summary["time_s"])


def test_importing_the_tool_loads_no_planner():
    import subprocess
    code = ("import sys, dhrta.planning.plan_tool; "
            "print(','.join(m for m in ('kairos', 'numpy', 'yaml') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert out.stdout.strip() == ""


IPC = os.path.join(HERE, "data", "ipc2002")


def test_failing_step_is_read_from_either_validator():
    k = ("plan.txt:7: error: step 7 (communicate_rock_data rover0 general waypoint0 waypoint1 waypoint0) "
         "at 18.001: at start condition false: (channel_free general) is false")
    val = ("(communicate_rock_data rover0 general waypoint0 waypoint1 waypoint0) - start has an unsatisfied "
           "precondition at time 18.001")
    expect = ("communicate_rock_data", ("rover0", "general", "waypoint0", "waypoint1", "waypoint0"), 18.001)
    assert plan_tool._failing_step(k) == expect and plan_tool._failing_step(val) == expect
    assert plan_tool._failing_step("plan valid") is None


@needs_allocator
def test_rovers_sharing_the_lander_channel_wait_for_it(tmp_path):
    # two rovers' own plans are valid, but both talk to the one lander at once in the
    # merged plan: the merge is repaired by a wait, not thrown away
    dom, prob = os.path.join(IPC, "rovers", "domain.pddl"), os.path.join(IPC, "rovers", "instance-3.pddl")
    out = tmp_path / "o"
    code, summary, err = run("--domain", dom, "--problem", prob, "--out", str(out), "--planner", "kairos-fast",
                             "--timeout", "60", "--json")
    assert code == 0, err
    assert summary["valid"] and summary["fallback"] is None
    busy = [r for r, v in summary["robots"].items() if v["goals"]]
    assert len(busy) == 2
    assert "merged plan repaired" in err
    assert any("waits for shared resources" in v.get("message", "") for v in summary["robots"].values())
    assert validate_plan(dom, prob, str(out / "plan.txt")).valid


class _Recording:
    """kairos-fast, recording (kind of call, budget) for every call."""

    def __init__(self):
        from dhrta.planning import make_planner
        self.real = make_planner("kairos-fast")
        self.name = "recording"
        self.calls = []

    def solve(self, domain, problem, out_dir, timeout_s):
        kind = "batch" if os.sep + "sequenced" + os.sep in out_dir else os.path.basename(out_dir)
        self.calls.append((kind, timeout_s))
        return self.real.solve(domain, problem, out_dir, timeout_s)


def test_best_plans_the_batches_first_then_one_call_no_longer_than_they_took(tmp_path):
    from dhrta.alloc.capabilities import infer_capabilities
    from dhrta.pddl import read_domain, read_problem, write_problem
    from dhrta.planning import PlanJob
    from dhrta.planning.split import robot_problem
    d = read_domain(DOMAIN)
    p = read_problem(os.path.join(EX, "small.pddl"), d)
    caps = infer_capabilities(d, p)
    goals = [("image_taken", "poi2"), ("valve_inspected", "poi1"), ("valve_turned", "poi1")]
    rp = robot_problem(d, p, "auv1", caps.robots, goals)
    path = tmp_path / "problem.pddl"
    path.write_text(write_problem(rp))
    planner = _Recording()
    res = plan_tool._best_of_both(PlanJob("auv1", DOMAIN, str(path), str(tmp_path)), rp, d, planner, 60.0, 1,
                                  None, None)
    kinds = [k for k, _ in planner.calls]
    # one batch per goal (no location pruning given), then the one call
    assert kinds == ["batch", "batch", "batch", "whole"]
    seq_budget = planner.calls[0][1]
    assert seq_budget <= plan_tool.SEQ_SHARE * 60.0 + 1e-9
    assert planner.calls[-1][1] < seq_budget  # capped by the batches' time, not the budget
    assert res.solved and res.message.startswith("best: ")
    assert validate_plan(DOMAIN, str(path), str(tmp_path / "plan.txt")).valid


def test_batches_repeat_only_the_goals_something_can_undo():
    from dhrta.pddl import read_domain, read_problem
    from dhrta.planning.split import undoable_goals
    d = read_domain(DOMAIN)
    p = read_problem(os.path.join(EX, "small.pddl"), d)
    goals = [("image_taken", "poi2"), ("valve_turned", "poi1"), ("at", "auv1", "wp1")]
    assert undoable_goals(d, p, goals) == [("at", "auv1", "wp1")]   # nothing undoes an image
    sd = read_domain(SAT_DOMAIN)
    sp = read_problem(SAT_POINTING, sd)
    sgoals = [tuple(g) for g in sp.goal_literals()]
    kept = undoable_goals(sd, sp, sgoals)
    assert [g[0] for g in kept] == ["pointing"] and all(g[0] in ("pointing", "have_image") for g in sgoals)


@needs_allocator
@pytest.mark.parametrize("domain,instance", [("zenotravel", "instance-2"), ("satellite", "instance-3"),
                                              ("rovers", "instance-3")])
def test_ipc_fixtures_are_allocated_and_planned_per_robot(tmp_path, domain, instance):
    # the allocator takes only identifiers as capability names: a capability that is a
    # chain of several actions (ZenoTravel's board, fly, debark) must still be allocated
    dom, prob = os.path.join(IPC, domain, "domain.pddl"), os.path.join(IPC, domain, instance + ".pddl")
    out = tmp_path / "o"
    code, summary, err = run("--domain", dom, "--problem", prob, "--out", str(out), "--planner", "kairos-fast",
                             "--timeout", "60", "--json")
    assert code == 0, err
    assert summary["solved"] and summary["valid"], err
    assert summary["fallback"] is None, summary["fallback"]
    assert summary["validation"]["val"]["valid"] and summary["validation"]["kairos"]["valid"]
    assert any(v["goals"] and v["valid"] for v in summary["robots"].values())
    assert validate_plan(dom, prob, str(out / "plan.txt")).valid


def test_capability_labels_are_identifiers():
    from dhrta.alloc.capabilities import infer_capabilities
    from dhrta.pddl import read_domain, read_problem
    from dhrta.pddl.model import is_valid_name
    dom = read_domain(os.path.join(IPC, "zenotravel", "domain.pddl"))
    caps = infer_capabilities(dom, read_problem(os.path.join(IPC, "zenotravel", "instance-2.pddl"), dom))
    labels = {c for cs in caps.robot_capabilities.values() for c in cs}
    assert any(len(g.actions) > 1 for g in caps.goals)  # a chain: the case that needs joining
    assert labels and all(is_valid_name(c) for c in labels), labels


@needs_allocator
def test_a_failed_allocation_is_planned_centrally_and_said(tmp_path, monkeypatch):
    from dhrta.alloc import allocator
    def refuse(*a, **kw):
        raise allocator.AllocationError("dhrta_allocate failed (exit 2): mission.json: robots[0]: refused")
    monkeypatch.setattr(allocator, "run_allocator", refuse)
    problem = os.path.join(EX, "small.pddl")
    out = tmp_path / "o"
    code, summary, err = run("--domain", DOMAIN, "--problem", problem, "--out", str(out), "--planner", "kairos-fast",
                             "--timeout", "60", "--json")
    assert code == 0, err
    assert "allocation failed, planned centrally" in err and "robots[0]: refused" in err
    assert summary["valid"] and summary["fallback"]["used"] and summary["fallback"]["valid"]
    assert summary["not_decomposable"]["goals"] == 0
    assert validate_plan(DOMAIN, problem, str(out / "plan.txt")).valid


@needs_allocator
def test_the_program_keeps_its_exit_status_and_output_when_it_ends_without_teardown(tmp_path):
    """``python -m dhrta.planning.plan_tool`` ends with os._exit after its exit
    handlers: the status, the flushed JSON line and the summary file stay."""
    import subprocess
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    tool = [sys.executable, "-m", "dhrta.planning.plan_tool"]
    bad = subprocess.run(tool + ["--domain", DOMAIN], capture_output=True, text=True, env=env, timeout=60)
    assert bad.returncode == 2 and "--problem" in bad.stderr
    out = tmp_path / "o"
    ok = subprocess.run(tool + ["--domain", DOMAIN, "--problem", os.path.join(EX, "small.pddl"),
                                "--waypoints", os.path.join(EX, "small_waypoints.csv"), "--out", str(out),
                                "--planner", "kairos-fast", "--json"],
                        capture_output=True, text=True, env=env, timeout=120)
    assert ok.returncode == 0, ok.stderr
    summary = json.loads(ok.stdout.strip().splitlines()[-1])
    assert summary["valid"] and summary["exit_status"] == 0
    assert json.loads((out / "summary.json").read_text())["makespan"] == summary["makespan"]
