"""plan_bench's table and JSON logic, on a fake dhrta_plan runner."""
import io
import json
import math
import os
import shutil
import sys

import pytest

from dhrta.experiments import plan_bench
from dhrta.util.process import ChildResult

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "planning")


@pytest.fixture
def suite(tmp_path):
    d = tmp_path / "suite"
    d.mkdir()
    shutil.copy(os.path.join(DATA, "domain.pddl"), d / "domain.pddl")
    for name in ("p01", "p02", "p03", "p10", "p04"):
        shutil.copy(os.path.join(DATA, "p_one.pddl"), d / (name + ".pddl"))
        (d / (name + "_waypoints.csv")).write_text("name,x,y,z\nw0,0,0,0\n")
    (d / "notes.pddl").write_text("; not a problem\n")
    (d / "suite.json").write_text(json.dumps({"problems": [{"problem": "p01.pddl", "goals": 15}]}))
    return d


PLAN = "0.000000: (navigate r1 w0 w1) [%f]\n"

# (problem, mode) -> (solved, valid, makespan written in the plan, total time) or an exception
SCRIPT = {
    ("p01", "dhrta"): (True, True, 60.0, 1.0), ("p01", "centralised"): (True, True, 100.0, 4.0),
    ("p02", "dhrta"): (True, True, 50.0, 2.0), ("p02", "centralised"): (False, False, None, 60.0),
    ("p03", "dhrta"): (True, True, 30.0, 1.0), ("p03", "centralised"): (True, True, 120.0, 1.0),
    ("p04", "dhrta"): RuntimeError("tool exploded"), ("p04", "centralised"): (True, True, 10.0, 1.0),
    ("p10", "dhrta"): (True, True, 5.0, 1.0), ("p10", "centralised"): (True, True, 10.0, 1.0),
}
# the independent validator rejects p10's dhrta plan although the tool called it valid
REJECT = {("p10", "dhrta")}


def fake_runner(calls):
    def run(domain, problem, waypoints, mode, planner, timeout_s, out_dir):
        name = os.path.basename(problem)[:-5]
        calls.append((name, mode, planner, timeout_s, waypoints, out_dir))
        spec = SCRIPT[(name, mode)]
        if isinstance(spec, Exception):
            raise spec
        solved, valid, makespan, total = spec
        os.makedirs(out_dir, exist_ok=True)
        if solved:
            with open(os.path.join(out_dir, "plan.txt"), "w") as f:
                f.write(PLAN % makespan)
        return {"mode": mode, "planner": planner, "solved": solved, "valid": valid, "makespan": makespan,
                "goals": 7, "unallocated": [], "robots": {}, "time_s": {"allocation": 0.1, "planning": total - 0.1,
                                                                        "total": total}}
    return run


def fake_validator(domain, problem, plan_file):
    parts = plan_file.split(os.sep)
    return ((parts[-3], parts[-2]) not in REJECT, "fake")


def run_main(suite, tmp_path, extra=()):
    calls = []
    out = io.StringIO()
    err = io.StringIO()
    results = tmp_path / "out" / "results.json"
    rc = plan_bench.main([str(suite), "--planner", "kairos-fast", "--timeout", "7", "--out", str(tmp_path / "out")]
                         + list(extra),
                         runner=fake_runner(calls), validator=fake_validator, stdout=out, stderr=err)
    return rc, out.getvalue(), err.getvalue(), calls, results


def test_table_and_last_line_json(suite, tmp_path):
    rc, out, err, calls, results = run_main(suite, tmp_path)
    assert rc == 0
    lines = out.rstrip("\n").splitlines()
    summary = json.loads(lines[-1])
    # every problem, numeric order, both modes each, one after the other, same planner and budget
    assert [c[:2] for c in calls] == [(p, m) for p in ("p01", "p02", "p03", "p04", "p10")
                                      for m in ("dhrta", "centralised")]
    # dhrta plans with --planner, the centralised baseline with --central-planner (kairos-first)
    assert {c[2] for c in calls if c[1] == "dhrta"} == {"kairos-fast"}
    assert {c[2] for c in calls if c[1] == "centralised"} == {"kairos-first"}
    assert {c[3] for c in calls} == {7.0}
    assert all(c[4].endswith("_waypoints.csv") for c in calls)
    assert len({c[5] for c in calls}) == len(calls)  # own out dir per run
    assert summary["problems"] == 5
    assert summary["modes"]["dhrta"] == {"solved": 4, "valid": 3}  # p04 raised; p10 rejected by the validator
    assert summary["modes"]["centralised"] == {"solved": 4, "valid": 4}
    assert summary["both_valid"] == 2  # p01, p03
    assert summary["geomean_makespan_ratio"] == pytest.approx(math.sqrt(0.6 * 0.25))
    assert summary["geomean_time_ratio"] == pytest.approx(math.sqrt(0.25 * 1.0))
    per = {r["problem"]: r for r in summary["per_problem"]}
    assert per["p01"]["goals"] == 15  # from suite.json
    assert per["p02"]["goals"] == 7  # from the tool's summary
    assert per["p02"]["centralised"]["makespan"] is None and not per["p02"]["centralised"]["solved"]
    assert per["p10"]["dhrta"]["solved"] and not per["p10"]["dhrta"]["valid"]
    assert per["p10"]["dhrta"]["makespan"] is None and per["p10"]["makespan_ratio"] is None
    assert "validation rejects the merged plan" in per["p10"]["dhrta"]["message"]
    assert "tool exploded" in per["p04"]["dhrta"]["message"]
    assert per["p01"]["dhrta"]["makespan"] == pytest.approx(60.0)
    # the table: a header, a rule, one row per problem
    table = [l for l in lines[:-1] if l.startswith("p")]
    assert [l.split()[0] for l in table] == ["problem", "p01", "p02", "p03", "p04", "p10"]
    assert "0.600" in table[1]
    # total wall times over every problem, whatever was solved
    assert summary["total_wall_s"]["dhrta"] > 0 and summary["total_wall_ratio"] is not None
    assert "total wall time" in out
    assert json.loads(results.read_text()) == summary


def test_out_is_a_folder_json_prints_only_the_summary(suite, tmp_path):
    rc, out, err, calls, results = run_main(suite, tmp_path, ["--json", "--problems", "p01"])
    assert rc == 0
    lines = out.splitlines()
    assert len(lines) == 1 and json.loads(lines[0]) == json.loads(results.read_text())
    assert "problem" in err and "results: %s" % results in err   # the table went to stderr
    # every run's tool output under OUT/runs/<problem>/<mode>
    assert sorted(c[5] for c in calls) == sorted(str(tmp_path / "out" / "runs" / "p01" / m)
                                                 for m in ("dhrta", "centralised"))


def test_old_out_file_still_works_with_a_deprecation(suite, tmp_path):
    calls, err = [], io.StringIO()
    rc = plan_bench.main([str(suite), "--out", str(tmp_path / "old.json"), "--problems", "p01"],
                         runner=fake_runner(calls), validator=fake_validator, stdout=io.StringIO(), stderr=err)
    assert rc == 0
    assert "--out FILE.json is deprecated" in err.getvalue()
    assert json.loads((tmp_path / "old.json").read_text())["problems"] == 1


def test_missing_plan_file_counts_as_unsolved(suite, tmp_path):
    def runner(domain, problem, waypoints, mode, planner, timeout_s, out_dir):
        return {"solved": True, "valid": True, "makespan": 12.0, "time_s": {"total": 1.0}}  # wrote no plan

    out = io.StringIO()
    rc = plan_bench.main([str(suite), "--out", str(tmp_path / "w"), "--problems", "p01"], runner=runner,
                         validator=fake_validator, stdout=out, stderr=io.StringIO())
    summary = json.loads(out.getvalue().splitlines()[-1])
    assert rc == 0
    assert summary["modes"]["dhrta"] == {"solved": 0, "valid": 0}
    assert summary["geomean_makespan_ratio"] is None and summary["both_valid"] == 0
    assert summary["per_problem"][0]["dhrta"]["makespan"] is None


def test_bad_input(tmp_path):
    err = io.StringIO()
    assert plan_bench.main([str(tmp_path)], runner=fake_runner([]), stdout=io.StringIO(), stderr=err) == 2
    assert "domain.pddl" in err.getvalue()
    shutil.copy(os.path.join(DATA, "domain.pddl"), tmp_path / "domain.pddl")
    err = io.StringIO()
    assert plan_bench.main([str(tmp_path)], runner=fake_runner([]), stdout=io.StringIO(), stderr=err) == 2
    assert "no pNN.pddl" in err.getvalue()


def test_ipc_layout_and_not_decomposable(tmp_path):
    d = tmp_path / "ipc"
    (d / "instances").mkdir(parents=True)
    shutil.copy(os.path.join(DATA, "domain.pddl"), d / "domain.pddl")
    for n in (10, 2, 1):
        shutil.copy(os.path.join(DATA, "p_one.pddl"), d / "instances" / ("instance-%d.pddl" % n))
    (d / "instances" / "notes.txt").write_text("not an instance\n")
    assert [p["name"] for p in plan_bench.find_problems(str(d))] == ["instance-1", "instance-2", "instance-10"]
    seen = []

    def runner(domain, problem, waypoints, mode, planner, timeout_s, out_dir):
        seen.append((mode, waypoints))
        os.makedirs(out_dir, exist_ok=True)
        with open(os.path.join(out_dir, "plan.txt"), "w") as f:
            f.write(PLAN % 10.0)
        s = {"solved": True, "valid": True, "makespan": 10.0, "time_s": {"total": 1.0}}
        if mode == "dhrta":
            s.update(not_decomposable={"goals": 3, "reasons": ["needs a truck and a driver"]},
                     fallback={"used": True, "valid": True})
        return s

    out = io.StringIO()
    assert plan_bench.main([str(d), "--out", str(tmp_path / "w")], runner=runner, validator=fake_validator,
                           stdout=out, stderr=io.StringIO()) == 0
    summary = json.loads(out.getvalue().splitlines()[-1])
    assert seen == [(m, None) for _ in range(3) for m in ("dhrta", "centralised")]
    assert summary["not_decomposable"] == {"problems": 3, "goals": 9, "central_fallback_used": 3}
    assert summary["modes"]["dhrta"]["valid"] == 3 and summary["geomean_makespan_ratio"] == pytest.approx(1.0)
    assert "nd 3" in out.getvalue()


def test_real_runner_argv_and_summary(monkeypatch, tmp_path):
    seen = {}

    def fake_run_child(argv, timeout_s, out_dir, label="child", env=None, **kw):
        seen.update(argv=argv, timeout=timeout_s, env=env)
        return ChildResult(3, False, "planning...\n" + json.dumps({"solved": False, "valid": False}) + "\n",
                           "", 0.5, pid=1)

    monkeypatch.setattr(plan_bench, "run_child", fake_run_child)
    out = str(tmp_path / "o")
    s = plan_bench.run_plan_tool("D.pddl", "P.pddl", "W.csv", "centralised", "lpg", 5.0, out)
    assert seen["argv"] == [sys.executable, "-m", "dhrta.planning.plan_tool", "--domain", "D.pddl", "--problem", "P.pddl",
                            "--out", out, "--waypoints", "W.csv", "--mode", "centralised", "--planner", "lpg",
                            "--timeout", "5.0", "--json"]
    assert seen["timeout"] > 5.0
    assert seen["env"]["PYTHONPATH"].split(os.pathsep)[0] == os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(plan_bench.__file__))))
    assert s["solved"] is False and s["_exit"] == 3 and "_error" not in s

    def no_json(argv, timeout_s, out_dir, label="child", env=None, **kw):
        return ChildResult(1, False, "Traceback\n", "ImportError: no module\n", 0.1, pid=1)

    monkeypatch.setattr(plan_bench, "run_child", no_json)
    s = plan_bench.run_plan_tool("D.pddl", "P.pddl", None, "dhrta", "kairos", 5.0, out)
    assert "no JSON summary" in s["_error"] and "ImportError" in s["_error"]
