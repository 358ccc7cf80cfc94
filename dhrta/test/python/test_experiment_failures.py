"""Experiment 3 harness (dhrta.experiments.experiment_failures) on synthetic runs: no ROS, no roscore.

The runner is injected: a fake that writes the report.json a mission would.
"""
import csv
import io
import json
import os

import pytest
import yaml

from dhrta.experiments import experiment_failures as ef
from dhrta.mission.model import load_mission


def rec(s, mode, run, achieved, goals=10, status=None):
    complete = achieved == goals
    return {"set": s, "mode": mode, "run": run, "goals": goals, "achieved": achieved, "complete": complete,
            "status": status or ("complete" if complete else "incomplete"), "wall_s": 10.0, "reason": ""}


# -- goal sets -------------------------------------------------------------------------------

def test_goal_sets_are_deterministic_valid_and_sized(tmp_path):
    a = ef.write_goal_sets(ef.DEFAULT_BASE, str(tmp_path / "a"), 12, 3, 10, 21)
    b = ef.write_goal_sets(ef.DEFAULT_BASE, str(tmp_path / "b"), 12, 3, 10, 21)
    c = ef.write_goal_sets(ef.DEFAULT_BASE, str(tmp_path / "c"), 12, 4, 10, 21)
    assert [os.path.basename(p) for p in a] == ["set%02d.yaml" % k for k in range(1, 13)]
    texts_a = [open(p).read() for p in a]
    assert texts_a == [open(p).read() for p in b]
    assert texts_a != [open(p).read() for p in c]
    base = load_mission(ef.DEFAULT_BASE)
    for k, p in enumerate(a):
        m = load_mission(p)          # the validator of every mission file
        assert len(m.goals) == ef.set_size(k, 12, 10, 21)[0]
        assert m.name == "exp3_set%02d" % (k + 1)
        assert [v.name for v in m.vehicles] == [v.name for v in base.vehicles]
        assert set(m.waypoints) == set(base.waypoints)
        assert m.coordination == "decentralised" and not m.failures.any
    assert len(load_mission(a[0]).goals) == 10 and len(load_mission(a[-1]).goals) == 21


def test_set_size_grows_and_uses_few_regions():
    sizes = [ef.set_size(i, 12, 10, 25) for i in range(12)]
    assert sizes[0] == (10, 2) and sizes[-1][0] == 25
    assert all(2 <= k <= 4 for _, k in sizes)
    assert [n for n, _ in sizes] == sorted(n for n, _ in sizes)


def test_run_mission_adds_coordination_and_failures(tmp_path):
    p = ef.write_goal_sets(ef.DEFAULT_BASE, str(tmp_path), 2, 1, 10, 12)[1]
    for mode in ef.MODES:
        path = tmp_path / ("run-%s.yaml" % mode)
        path.write_text(ef.run_mission_text(p, mode, 77, 2, (0.3, 0.7), 0.2, 0.1))
        m = load_mission(str(path))
        assert m.coordination == mode
        assert m.failures.seed == 77
        assert m.failures.random_actions.count == 2 and m.failures.random_actions.window == (0.3, 0.7)
        assert m.failures.replan_success == pytest.approx(0.2)
        assert m.failures.central_failure_probability == pytest.approx(0.1)
        assert m.failures.replan_attempts == 1       # the default: one attempt per failure (the paper's reading)
        assert [g.atom for g in m.goals] == [g.atom for g in load_mission(p).goals]


def test_run_seed_same_for_both_modes_and_differs_per_run_and_set():
    seeds = {(i, r): ef.run_seed(1, i, r) for i in range(12) for r in range(5)}
    assert len(set(seeds.values())) == len(seeds)
    assert ef.run_seed(1, 0, 0) != ef.run_seed(2, 0, 0)


# -- records and aggregation -----------------------------------------------------------------

def test_record_from_report_crash_and_timeout():
    report = {"complete": False, "coordination": "centralised",
              "totals": {"achieved": 4, "goals": 10, "failed": 6, "unachievable": 0},
              "events": [{"kind": "action-failed"}, {"kind": "replan-failed"}, {"kind": "action-failed"}]}
    r = ef.make_record(0, "centralised", 0, 5, 10, 1, 12.3, "", report)
    assert (r["achieved"], r["goals"], r["status"], r["complete"]) == (4, 10, "incomplete", False)
    assert r["events"] == {"action-failed": 2, "replan-failed": 1}
    hit = ef.make_record(0, "centralised", 0, 5, 10, 1, 1.0, "", dict(report, events=[
        {"kind": "action-failure"}, {"kind": "fleet-stop"}, {"kind": "action-failure-ignored"}]))
    assert (hit["failures_hit"], hit["failures_ignored"]) == (1, 1)
    assert ef.is_whole_plan_failure(r)
    crashed = ef.make_record(0, "decentralised", 0, 5, 10, 1, 3.0, "run_mission: no report", None)
    assert (crashed["achieved"], crashed["status"], crashed["reason"]) == (0, "crashed", "run_mission: no report")
    late = ef.make_record(0, "decentralised", 0, 5, 10, 124, 300.0, "", dict(report, complete=False))
    assert (late["status"], late["achieved"]) == ("timeout", 4)      # what its report says
    ok = ef.make_record(0, "centralised", 0, 5, 10, 0, 9.0, "",
                        {"complete": True, "totals": {"achieved": 10, "goals": 10}})
    assert ok["status"] == "complete" and not ef.is_whole_plan_failure(ok)


def test_aggregate_mean_std_and_failures():
    records = [rec(1, "centralised", 0, 2), rec(1, "centralised", 1, 10), rec(1, "centralised", 2, 3),
               rec(1, "decentralised", 0, 9), rec(1, "decentralised", 1, 10), rec(2, "decentralised", 0, 7)]
    rows = ef.aggregate(records)
    assert [(r["set"], r["mode"]) for r in rows] == [(1, "decentralised"), (1, "centralised"), (2, "decentralised")]
    d1, c1, d2 = rows
    assert d1["mean_achieved"] == pytest.approx(9.5) and d1["std_achieved"] == pytest.approx(0.7071, abs=1e-4)
    assert c1["mean_achieved"] == pytest.approx(5.0) and c1["std_achieved"] == pytest.approx(4.3589, abs=1e-4)
    assert c1["whole_plan_failures"] == 2 and d1["whole_plan_failures"] == 0
    assert c1["complete_runs"] == 1 and d1["complete_runs"] == 1
    assert d2["std_achieved"] is None            # one run: no standard deviation
    table = list(csv.DictReader(io.StringIO(ef.to_csv(rows))))
    assert table[2]["std_achieved"] == "" and table[1]["mean_achieved"] == "5.000"
    assert list(table[0]) == list(ef.CSV_FIELDS)


def test_summary_failure_rate():
    records = [rec(1, "centralised", 0, 2), rec(2, "centralised", 0, 10), rec(3, "centralised", 0, 0, status="crashed"),
               rec(4, "centralised", 0, 5), rec(1, "decentralised", 0, 9), rec(2, "decentralised", 0, 10),
               rec(3, "decentralised", 0, 10), rec(4, "decentralised", 0, 8)]
    s = ef.summary(records, 4, 1)
    assert s["centralised_whole_plan_failure_rate"] == pytest.approx(0.75)
    assert s["mean_goals_achieved"] == {"decentralised": pytest.approx(9.25), "centralised": pytest.approx(4.25)}
    assert s["complete_rate"]["decentralised"] == pytest.approx(0.5)
    assert (s["sets"], s["runs"], s["missions"], s["crashed_or_timeout"]) == (4, 1, 8, 1)
    assert s["failure_hit_rate"] == {"decentralised": 0.0, "centralised": 0.0}   # no failure events


def test_pending_runs_is_run_major_and_skips_done():
    done = {ef.run_key(0, "decentralised", 0): {}}
    todo = ef.pending_runs(2, 2, ef.MODES, done)
    assert todo[0] == (0, "centralised", 0) and len(todo) == 7
    assert [r for _, _, r in todo] == [0, 0, 0, 1, 1, 1, 1]


# -- the whole harness with a fake runner ----------------------------------------------------

class FakeRunner:
    """Writes the report a mission would: decentralised loses one goal, centralised
    loses all but two; set 2 centralised crashes without a report."""

    def __init__(self):
        self.calls = []

    def __call__(self, mission, out, speed_factor, timeout_s):
        self.calls.append(os.path.basename(mission))
        m = load_mission(mission)
        assert m.failures.random_actions.count == 1 and m.failures.replan_success == pytest.approx(0.2)
        if m.name == "exp3_set02" and m.coordination == "centralised":
            return 1, 2.0, "run_mission: no report was written"
        n = len(m.goals)
        achieved = n - 1 if m.coordination == "decentralised" else 2
        os.makedirs(os.path.join(out, "report"), exist_ok=True)
        with open(os.path.join(out, "report", "report.json"), "w") as fh:
            json.dump({"complete": achieved == n, "coordination": m.coordination,
                       "totals": {"achieved": achieved, "goals": n, "failed": n - achieved},
                       "events": [{"kind": "action-failure"}]}, fh)
        return 1, 5.0, ""


def run_main(argv):
    out, err = io.StringIO(), io.StringIO()
    runner = FakeRunner()
    code = ef.main(argv, runner=runner, stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue(), runner


def test_main_writes_csv_png_runs_and_json_last(tmp_path):
    d = str(tmp_path / "exp")
    code, out, err, runner = run_main(["--out", d, "--sets", "3", "--runs", "2", "--jobs", "2"])
    assert code == 0, err
    assert len(runner.calls) == 3 * 2 * 2
    summ = json.loads(out.strip().splitlines()[-1])
    assert (summ["sets"], summ["runs"], summ["missions"], summ["crashed_or_timeout"]) == (3, 2, 12, 2)
    assert summ["centralised_whole_plan_failure_rate"] == 1.0
    assert summ["complete_experiment"] is True
    assert summ["failure_hit_rate"] == {"decentralised": 1.0, "centralised": 0.667}
    rows = list(csv.DictReader(open(os.path.join(d, "results.csv"))))
    assert len(rows) == 6
    c2 = [r for r in rows if r["set"] == "2" and r["mode"] == "centralised"][0]
    assert (c2["mean_achieved"], c2["crashed_or_timeout"], c2["whole_plan_failures"]) == ("0.000", "2", "2")
    d1 = [r for r in rows if r["set"] == "1" and r["mode"] == "decentralised"][0]
    assert d1["mean_achieved"] == "9.000" and d1["std_achieved"] == "0.000" and d1["goals"] == "10"
    assert os.path.getsize(os.path.join(d, "figure7.png")) > 1000
    runs = json.load(open(os.path.join(d, "runs.json")))
    crashed = runs["runs"]["set02/centralised/r0"]
    assert crashed["status"] == "crashed" and "no report" in crashed["reason"]
    assert sorted(os.listdir(os.path.join(d, "missions")))[:2] == ["set01-centralised-r0.yaml",
                                                                  "set01-centralised-r1.yaml"]
    # an existing experiment is not overwritten without --resume
    code2, _, err2, _ = run_main(["--out", d, "--sets", "3", "--runs", "2"])
    assert code2 == 2 and "--resume" in err2


def test_resume_runs_only_what_is_missing_and_refuses_other_settings(tmp_path):
    d = str(tmp_path / "exp")
    code, _, _, first = run_main(["--out", d, "--sets", "2", "--runs", "1"])
    assert code == 0 and len(first.calls) == 4
    runs_path = os.path.join(d, "runs.json")
    data = json.load(open(runs_path))
    del data["runs"]["set02/decentralised/r0"]       # as if interrupted before it
    with open(runs_path, "w") as fh:
        json.dump(data, fh)
    code, out, _, again = run_main(["--out", d, "--sets", "2", "--runs", "1", "--resume"])
    assert code == 0 and again.calls == ["set02-decentralised-r0.yaml"]
    assert json.loads(out.strip().splitlines()[-1])["missions"] == 4
    code, _, _, more = run_main(["--out", d, "--sets", "2", "--runs", "2", "--resume"])
    assert code == 0 and len(more.calls) == 4   # --runs is not a setting that must match: run 1 is added
    code, _, err, none = run_main(["--out", d, "--sets", "2", "--runs", "1", "--resume", "--replan-success", "1"])
    assert code == 2 and "other settings" in err and none.calls == []


def test_missions_get_one_replan_attempt_by_default_and_the_flag_sets_it(tmp_path):
    for argv, want in (([], 1), (["--replan-attempts", "3"], 3)):
        d = str(tmp_path / ("exp%d" % want))
        code, out, err, _ = run_main(["--out", d, "--sets", "1", "--runs", "1"] + argv)
        assert code == 0, err
        for mode in ef.MODES:
            m = load_mission(os.path.join(d, "missions", "set01-%s-r0.yaml" % mode))
            assert m.failures.replan_attempts == want
        assert json.loads(out.strip().splitlines()[-1])["replan_attempts"] == want
        assert json.load(open(os.path.join(d, "runs.json")))["config"]["replan_attempts"] == want
    # a different number of attempts is another experiment: --resume refuses it
    code, _, err, none = run_main(["--out", str(tmp_path / "exp1"), "--sets", "1", "--runs", "1", "--resume",
                                   "--replan-attempts", "2"])
    assert code == 2 and "other settings" in err and none.calls == []


def test_bad_arguments(tmp_path):
    for argv in (["--replan-attempts", "0"], ["--replan-success", "1.5"], ["--modes", "both"], ["--sets", "0"], ["--window", "0.8", "0.2"]):
        code, _, err, runner = run_main(["--out", str(tmp_path / "x")] + argv)
        assert code == 2 and runner.calls == [], argv


def test_interrupted_run_keeps_what_it_had_and_resume_finishes(tmp_path):
    d = str(tmp_path / "exp")

    class Interrupting(FakeRunner):
        def __call__(self, mission, out, speed_factor, timeout_s):
            if len(self.calls) == 2:
                raise KeyboardInterrupt("as SIGINT would")
            return super().__call__(mission, out, speed_factor, timeout_s)

    out, err = io.StringIO(), io.StringIO()
    code = ef.main(["--out", d, "--sets", "2", "--jobs", "1"], runner=Interrupting(), stdout=out, stderr=err)
    assert code == 130 and "interrupted" in err.getvalue()
    summ = json.loads(out.getvalue().strip().splitlines()[-1])
    assert summ["missions"] == 2 and summ["complete_experiment"] is False
    assert len(json.load(open(os.path.join(d, "runs.json")))["runs"]) == 2
    assert len(list(csv.DictReader(open(os.path.join(d, "results.csv"))))) == 2
    code, out2, _, rest = run_main(["--out", d, "--sets", "2", "--jobs", "1", "--resume"])
    assert code == 0 and rest.calls == ["set02-decentralised-r0.yaml", "set02-centralised-r0.yaml"]
    assert json.loads(out2.strip().splitlines()[-1])["complete_experiment"] is True


def test_confidence_interval_of_the_mean():
    assert ef.t95(1) == pytest.approx(12.706) and ef.t95(29) == pytest.approx(2.045)
    assert ef.t95(60) == pytest.approx(2.000, abs=0.002) and ef.t95(1000) == pytest.approx(1.962, abs=0.002)
    with pytest.raises(ValueError):
        ef.t95(0)
    # 10 and 12 achieved: mean 11, s = sqrt(2), half-width t(1) * s / sqrt(2) = 12.706
    recs = [{"set": 1, "mode": "decentralised", "run": k, "goals": 12, "achieved": a, "complete": False,
             "status": "incomplete", "wall_s": 1.0} for k, a in enumerate((10, 12))]
    row = ef.aggregate(recs)[0]
    assert row["ci95_achieved"] == pytest.approx(12.706)
    assert ef.aggregate(recs[:1])[0]["ci95_achieved"] is None
    assert "ci95_achieved" in ef.to_csv([row]).splitlines()[0]


class _FakeGraph:
    """MissionGraph's interface: fails to start ``fail_starts`` times (class-wide)."""
    fail_starts = 0
    made = []

    def __init__(self, world, out, speed_factor=0.0, planner=""):
        self.up, self.missions, self.codes = False, 0, []
        _FakeGraph.made.append(self)

    def start(self, timeout):
        from dhrta.system.mission_graph import GraphError
        if _FakeGraph.fail_starts > 0:
            _FakeGraph.fail_starts -= 1
            raise GraphError("the simulator did not come up")
        self.up = True

    def alive(self):
        return self.up

    def stop(self):
        self.up = False

    def run(self, mission, out, timeout, wait_timeout=300.0, plots=True):
        self.missions += 1
        self.plots = plots
        return (124 if "hang" in mission else 0), 1.0, ""


def test_graph_runner_retries_a_slow_start_keeps_the_graph_and_replaces_a_stuck_one(monkeypatch, tmp_path):
    import dhrta.system.mission_graph as mg
    monkeypatch.setattr(mg, "MissionGraph", _FakeGraph)
    _FakeGraph.made, _FakeGraph.fail_starts = [], 2
    r = ef.GraphRunner("world.yaml", str(tmp_path))
    assert r("m1.yaml", str(tmp_path / "a"), 0.0, 10.0)[0] == 0      # third start came up
    assert r("m2.yaml", str(tmp_path / "b"), 0.0, 10.0)[0] == 0      # on the same graph
    assert len(_FakeGraph.made) == 3 and _FakeGraph.made[-1].missions == 2
    assert _FakeGraph.made[-1].plots is False                        # the record only, no figures
    assert r("hang.yaml", str(tmp_path / "c"), 0.0, 10.0)[0] == 124
    assert not _FakeGraph.made[-1].up                                 # stopped: it may be stuck
    assert r("m3.yaml", str(tmp_path / "d"), 0.0, 10.0)[0] == 0 and len(_FakeGraph.made) == 4
    _FakeGraph.fail_starts = 5
    r.local.graph = None
    code, _, msg = r("m4.yaml", str(tmp_path / "e"), 0.0, 10.0)
    assert code == -1 and "3 starts" in msg                          # a crash, said as such
    r.close()
    assert r("m5.yaml", str(tmp_path / "f"), 0.0, 10.0)[0] == 130    # stopped: not a result
    assert not any(g.up for g in _FakeGraph.made)
