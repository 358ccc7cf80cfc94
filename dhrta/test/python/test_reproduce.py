"""reproduce: tables, figures and report from synthetic results; the run loop with fake
runners (a crash, an invalid plan, a valid one); one quick real run on experiment1."""
import csv
import io
import json
import os
import shutil

import pytest
from ci_deps import required

from dhrta.experiments import reproduce as rp
from dhrta.mission.problem_gen import domain_path, make_experiment1, save_problem

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))

APPROACHES = rp.make_approaches(["kairos", "kairos-fast"], [], "portfolio")


def _synthetic():
    """Experiment 1 with a valid run, an invalid one (with a makespan the tool claimed) and a crash;
    Experiment 2 with two problems."""
    pos = {"c": [0, 0, 0], "a": [100, 0, 0], "b": [0, 100, 0]}
    good = {"valid": True, "solved": True, "makespan": 250.0, "time_s": 1.5, "wall_s": 1.7, "message": "",
            "analysis": {"distance_m": 341.4, "routes": {"r1": ["c", "a"], "r2": ["c", "b"]},
                         "goal_robot": {"image_taken a": "r1", "image_taken b": "r2"},
                         "goals_per_robot": {"r1": 1, "r2": 1}, "auvs_used": 2}}
    invalid = {"valid": False, "solved": True, "makespan": 123.0, "time_s": 0.5, "wall_s": 0.6,
               "message": "kairos validate rejects the merged plan: (at r1 a) is false",
               "analysis": {"distance_m": 5.0, "routes": {}, "goal_robot": {}, "goals_per_robot": {"r1": 2},
                            "auvs_used": 1}}
    crash = {"valid": False, "solved": False, "makespan": None, "time_s": None, "wall_s": 0.1,
             "message": "not solved; tool exit 1: Traceback"}
    return {
        "command": "reproduce --out X --quick", "started": "2026-01-01 00:00:00 UTC",
        "machine": rp.machine_info(), "config": {"quick": True, "timeout_s": 8.0, "seed": 1},
        "approaches": APPROACHES,
        "experiment1": {"robots": ["r1", "r2"], "starts": {"r1": "c", "r2": "c"}, "docks": ["c"],
                        "positions": pos, "goals": [["image_taken a", "a"], ["image_taken b", "b"]],
                        "timeout_s": 8.0,
                        "runs": {"kairos": invalid, "kairos-fast": good, rp.DHRTA_LABEL: crash}},
        "experiment2": {"timeout_s": 8.0, "seed": 1,
                        "problems": [{"name": "p01", "goals": 15}, {"name": "p02", "goals": 22}],
                        "runs": {"p01": {"kairos": invalid, "kairos-fast": good, rp.DHRTA_LABEL: good},
                                 "p02": {"kairos": crash, "kairos-fast": good, rp.DHRTA_LABEL: good}}},
    }


def test_invalid_plan_is_never_a_number():
    res = _synthetic()
    rows = {r["approach"]: r for r in rp.exp1_rows(res)}
    assert rows["kairos"]["valid"] is False
    assert rows["kairos"]["makespan_s"] is None and rows["kairos"]["distance_m"] is None
    assert rows["kairos"]["goals_r1"] is None and rows["kairos"]["planning_time_s"] is None
    assert rows["kairos-fast"]["makespan_s"] == 250.0 and rows["kairos-fast"]["distance_m"] == 341.4
    assert rows["kairos-fast"]["goals_r1"] == 1 and rows["kairos-fast"]["auvs_used"] == 2
    e2 = [r for r in rp.exp2_rows(res) if r["approach"] == "kairos"]
    assert [r["makespan_s"] for r in e2] == [None, None]
    assert rp.solved_counts(res) == {"kairos": {"run": 2, "solved_valid": 0},
                                     "kairos-fast": {"run": 2, "solved_valid": 2},
                                     rp.DHRTA_LABEL: {"run": 2, "solved_valid": 2}}
    md = rp.exp2_markdown(res)
    assert "123" not in md  # the invalid plan's claimed makespan
    p01 = next(l for l in md.splitlines() if l.startswith("| p01 "))
    assert p01.split("|")[3].strip() == "unsolved"
    assert "rejects the merged plan" in md


def test_write_outputs_files_and_report(tmp_path):
    res = _synthetic()
    written = rp.write_outputs(res, str(tmp_path))
    for name in ("results.json", "experiment1.csv", "experiment1.md", "experiment1.png",
                 "experiment2.csv", "experiment2.md", "experiment2.png", "report.md"):
        assert name in written
        assert (tmp_path / name).stat().st_size > 0
    assert (tmp_path / "experiment1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "experiment2.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]
    rows = list(csv.DictReader(io.StringIO((tmp_path / "experiment1.csv").read_text())))
    by = {r["approach"]: r for r in rows}
    assert by["kairos"]["valid"] == "False" and by["kairos"]["makespan_s"] == ""
    assert float(by["kairos-fast"]["makespan_s"]) == 250.0
    rows2 = list(csv.DictReader(io.StringIO((tmp_path / "experiment2.csv").read_text())))
    assert len(rows2) == 6
    assert all(r["makespan_s"] == "" for r in rows2 if r["approach"] == "kairos")
    report = (tmp_path / "report.md").read_text()
    assert "reproduce --out X --quick" in report
    assert "--quick run" in report
    assert "![Experiment 1](experiment1.png)" in report and "![Experiment 2](experiment2.png)" in report
    assert "nproc" in report and "30 CPU-minutes" in report
    assert json.loads((tmp_path / "results.json").read_text())["approaches"] == APPROACHES


def test_make_approaches_labels_unique_and_dhrta_last():
    aps = rp.make_approaches(["kairos", "lpg"], ["optic-clp -N {domain} {problem}", "/opt/x/optic-clp {domain} {problem}"])
    assert [a["label"] for a in aps] == ["kairos", "lpg", "optic-clp", "optic-clp#2", rp.DHRTA_LABEL]
    assert aps[2]["planner"] == "optic-clp -N {domain} {problem}" and aps[2]["mode"] == "centralised"
    assert aps[-1]["mode"] == "dhrta"


def test_missing_template_program_recorded_unsolved(tmp_path):
    ap = {"label": "nope", "mode": "centralised", "planner": "no-such-planner-xyz {domain} {problem}"}
    called = []
    row = rp.run_approach(ap, "d", "p", None, 1.0, str(tmp_path / "o"),
                          runner=lambda *a: called.append(a) or {}, validator=None)
    assert not called
    assert row["valid"] is False and row["makespan"] is None and "not found" in row["message"]


@pytest.fixture(scope="module")
def experiment1(tmp_path_factory):
    d = tmp_path_factory.mktemp("e1")
    dom = str(d / "domain.pddl")
    shutil.copyfile(domain_path(), dom)
    prob, wps = save_problem(make_experiment1(), str(d))
    return dom, prob, wps


def test_analyse_plan_distance_and_goals(experiment1):
    dom, prob, wps = experiment1
    world = rp.World(dom, prob, wps)
    assert world.robots == ["auv1", "auv2", "auv3", "auv4"] and len(world.goals) == 17
    d1 = world.distance("centre", "poi1")
    d2 = world.distance("poi1", "poi15")
    plan = [[0.0, "navigation", ["auv1", "centre", "poi1"], d1 / 1.5],
            [d1 / 1.5 + 0.01, "take_image", ["auv1", "poi1", "camera_auv1"], 10.0],
            [d1 / 1.5 + 10.02, "navigation", ["auv1", "poi1", "poi15"], d2 / 1.5],
            [d1 / 1.5 + d2 / 1.5 + 10.03, "take_image", ["auv1", "poi15", "camera_auv1"], 10.0]]
    an = rp.analyse_plan(world, plan)
    assert an["distance_m"] == pytest.approx(d1 + d2, abs=0.1)
    assert an["routes"]["auv1"] == ["centre", "poi1", "poi15"]
    assert an["goal_robot"] == {"image_taken poi1": "auv1", "image_taken poi15": "auv1"}
    assert an["goals_per_robot"] == {"auv1": 2, "auv2": 0, "auv3": 0, "auv4": 0}
    assert an["auvs_used"] == 1


def test_main_with_fake_runner_records_crash_and_invalid(tmp_path, experiment1):
    """A runner that raises, one whose plan kairos rejects, and one with a plan: the run goes on."""
    def runner(domain, problem, waypoints, mode, planner, timeout_s, out_dir):
        if planner == "kairos":
            raise RuntimeError("planner exploded")
        os.makedirs(out_dir, exist_ok=True)
        with open(os.path.join(out_dir, "plan.txt"), "w") as fh:
            fh.write("0.000000: (navigation auv1 centre poi1) [10.000000]\n")
        return {"solved": True, "valid": True, "makespan": 10.0, "time_s": {"total": 0.2}, "_exit": 0,
                "_wall_s": 0.3}

    def validator(domain, problem, plan_file):
        return "DHRTA_TP" not in plan_file, "fake: goal not reached"

    out = tmp_path / "out"
    rc = rp.main(["--out", str(out), "--experiments", "1", "--planners", "kairos,kairos-fast", "--timeout", "1"],
                 runner=runner, validator=validator, stdout=io.StringIO(), stderr=io.StringIO())
    assert rc == 0
    res = json.loads((out / "results.json").read_text())
    runs = res["experiment1"]["runs"]
    assert runs["kairos"]["valid"] is False and "planner exploded" in runs["kairos"]["message"]
    assert runs["kairos-fast"]["valid"] is True and runs["kairos-fast"]["makespan"] == 10.0
    assert runs["kairos-fast"]["analysis"]["goal_robot"] == {}
    assert runs["kairos-fast"]["analysis"]["routes"]["auv1"] == ["centre", "poi1"]
    assert runs[rp.DHRTA_LABEL]["valid"] is False and runs[rp.DHRTA_LABEL]["makespan"] is None
    assert "fake: goal not reached" in runs[rp.DHRTA_LABEL]["message"]
    assert res["status"] == "complete"
    assert (out / "experiment1.png").is_file() and (out / "report.md").is_file()


def _allocator():
    for p in (os.environ.get("DHRTA_ALLOCATE"), os.path.join(REPO, "devel", "lib", "dhrta", "dhrta_allocate")):
        if p and os.access(p, os.X_OK):
            return p
    return None


@required(_allocator() is not None, "dhrta_allocate (make build)")
def test_quick_real_run_experiment1(tmp_path, monkeypatch):
    """kairos-fast centralised and DHRTA+TP on experiment1, 30 s budget (ample on a loaded machine): both plans validated by kairos."""
    monkeypatch.setenv("DHRTA_ALLOCATE", _allocator())
    out = tmp_path / "real"
    rc = rp.main(["--out", str(out), "--experiments", "1", "--planners", "kairos-fast", "--timeout", "30"],
                 stdout=io.StringIO(), stderr=io.StringIO())
    assert rc == 0
    res = json.loads((out / "results.json").read_text())
    runs = res["experiment1"]["runs"]
    for label in ("kairos-fast", rp.DHRTA_LABEL):
        run = runs[label]
        assert run["valid"] is True, run["message"]
        an = run["analysis"]
        assert sum(an["goals_per_robot"].values()) == 17
        assert an["distance_m"] > 0 and run["makespan"] > 0
    assert (out / "experiment1.png").read_bytes()[:4] == b"\x89PNG"
    rows = list(csv.DictReader(io.StringIO((out / "experiment1.csv").read_text())))
    assert [r["approach"] for r in rows] == ["kairos-fast", rp.DHRTA_LABEL]


def test_comparison_only_over_problems_both_solved_validly():
    res = _synthetic()
    rows = {r["centralised"]: r for r in rp.comparison(res)}
    assert rows["kairos"]["both_solved"] == 0 and rows["kairos"]["geomean_makespan_ratio"] is None
    assert rows["kairos-fast"]["both_solved"] == 2
    assert rows["kairos-fast"]["geomean_makespan_ratio"] == pytest.approx(1.0)


def test_publish_writes_docs(tmp_path):
    res = _synthetic()
    out, docs = tmp_path / "out", tmp_path / "docs"
    out.mkdir()
    rp.write_outputs(res, str(out))
    rp.publish(res, str(out), str(docs))
    text = (docs / "results.md").read_text()
    assert "![Experiment 1](results/experiment1.png)" in text and "![Experiment 2](results/experiment2.png)" in text
    for name in ("experiment1.png", "experiment2.png", "experiment1.csv", "experiment2.csv"):
        assert (docs / "results" / name).read_bytes() == (out / name).read_bytes()


def test_resume_keeps_finished_runs(tmp_path):
    """--resume plans only what results.json does not have yet (same budget and seed)."""
    calls = []

    def runner(domain, problem, waypoints, mode, planner, timeout_s, out_dir):
        calls.append((os.path.basename(problem), planner))
        return {"solved": False, "valid": False, "status": "timeout", "_exit": 3, "_wall_s": 0.0}

    args = ["--out", str(tmp_path), "--experiments", "2", "--planners", "kairos-fast", "--timeout", "1",
            "--problems", "p01,p02"]
    assert rp.main(args, runner=runner, validator=None, stdout=io.StringIO(), stderr=io.StringIO()) == 0
    assert len(calls) == 4
    res = json.loads((tmp_path / "results.json").read_text())
    del res["experiment2"]["runs"]["p02"]
    rp.atomic_write(str(tmp_path / "results.json"), json.dumps(res))
    calls.clear()
    assert rp.main(args + ["--resume"], runner=runner, validator=None, stdout=io.StringIO(),
                   stderr=io.StringIO()) == 0
    assert sorted(calls) == [("p02.pddl", "kairos-fast"), ("p02.pddl", "portfolio")]
    res = json.loads((tmp_path / "results.json").read_text())
    assert set(res["experiment2"]["runs"]) == {"p01", "p02"}
    assert len(res["history"]) == 1
    calls.clear()
    assert rp.main(args + ["--resume", "--rerun", "kairos-fast"], runner=runner, validator=None,
                   stdout=io.StringIO(), stderr=io.StringIO()) == 0
    assert sorted(calls) == [("p01.pddl", "kairos-fast"), ("p02.pddl", "kairos-fast")]
    res = json.loads((tmp_path / "results.json").read_text())
    assert all(r["valid"] is False and r["makespan"] is None
               for runs in res["experiment2"]["runs"].values() for r in runs.values())
