"""Mission report (dhrta.coordinator.report) on synthetic data: files written, JSON keys complete."""
import json
import os

import pytest

from dhrta.coordinator.tracker import REPORT_KEYS
from dhrta.coordinator.report import PLOTS, summary_lines, write_report


def synthetic(n_robots=3, n_goals=7):
    robots = ["auv%d" % (i + 1) for i in range(n_robots)]
    wps = {"wp%d" % i: [10.0 * i, 5.0 * (i % 3), -20.0] for i in range(n_goals)}
    wps["dock_wp"] = [0.0, -10.0, -30.0]
    wps["surf_wp"] = [5.0, 5.0, 0.0]
    goals, rdata, traces = {}, {}, {}
    for i in range(n_goals):
        r = robots[i % n_robots]
        st = "failed" if i == n_goals - 1 else "achieved"
        goals["g%d" % i] = {"type": "take-image", "waypoint": "wp%d" % i, "robot": r, "status": st,
                            "time_achieved": 10.0 * i if st == "achieved" else None, "time": 10.0 * i,
                            "reason": "" if st == "achieved" else "action failed"}
    for k, r in enumerate(robots):
        mine = [g for g, d in goals.items() if d["robot"] == r]
        ex = []
        t = 0.0
        for g in mine:
            ex.append({"name": "navigation", "args": [r, "a", goals[g]["waypoint"]], "start": t, "end": t + 20,
                       "planned_start": t, "duration": 20, "status": "achieved", "info": "", "plan_id": 1,
                       "action_id": len(ex)})
            ex.append({"name": "take_image", "args": [r, goals[g]["waypoint"], "c"], "start": t + 20,
                       "end": t + 30, "planned_start": t + 20, "duration": 10,
                       "status": "failed" if goals[g]["status"] == "failed" else "achieved", "info": "",
                       "plan_id": 1, "action_id": len(ex)})
            t += 30
        rdata[r] = {"capabilities": ["take-image"], "goals": mine,
                    "goals_achieved": [g for g in mine if goals[g]["status"] == "achieved"],
                    "plan": [{"start": a["planned_start"], "name": a["name"], "args": a["args"],
                              "duration": a["duration"]} for a in ex],
                    "plan_status": "planned", "plan_message": "", "plan_makespan": t, "planning_time": 0.1,
                    "dispatch_result": "succeeded", "dispatch_message": "", "makespan": t,
                    "distance": 100.0 * (k + 1), "energy_used": 5.0 * (k + 1), "energy_capacity": 100.0,
                    "executed": ex}
        traces[r] = {"pose": [[0.0, 0.0, 0.0, -10.0], [10.0, 10.0 * k, 5.0, -20.0], [t, 30.0, 10.0 * k, -20.0]],
                     "energy": [[0.0, 100.0], [t / 2, 97.0], [t, 95.0 - k]]}
    return {
        "mission": "synthetic", "mission_file": "/x/m.yaml", "complete": False, "goals": goals,
        "robots": rdata,
        "totals": {"goals": n_goals, "achieved": n_goals - 1, "failed": 1, "unallocated": 0, "open": 0,
                   "makespan": max(d["makespan"] for d in rdata.values()), "distance": 600.0, "energy_used": 30.0},
        "timing": {"distance_matrix_s": 0.5, "allocation_s": 0.01, "planning_s": 0.3, "execution_wall_s": 2.0,
                   "total_wall_s": 3.0},
        "allocation": {"estimated_makespan": 80.0}, "unreachable": {"auv1": [["wp1", "wp2"]]},
        "world": {"waypoints": wps, "structures": [{"name": "bop1", "x": 20.0, "y": 8.0, "radius": 3.0,
                                                    "valves": ["v1"]}],
                  "docks": [{"name": "dock1", "waypoint": "dock_wp"}],
                  "surface_points": [{"name": "sp1", "waypoint": "surf_wp"}],
                  "starts": {r: [0.0, 0.0, -10.0] for r in robots}},
        "traces": traces,
    }


def test_report_files_and_keys(tmp_path):
    data = synthetic()
    out = tmp_path / "report"
    paths = write_report(data, str(out))
    for p in PLOTS:
        f = out / p
        assert f.is_file() and f.stat().st_size > 5000
        with open(f, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    with open(paths["report"]) as f:
        rep = json.load(f)
    assert set(REPORT_KEYS) <= set(rep)
    assert set(rep["plots"]) == set(PLOTS)
    for g in rep["goals"].values():
        assert {"robot", "status", "time_achieved"} <= set(g)
    for r in rep["robots"].values():
        assert {"goals", "plan", "makespan", "distance", "energy_used"} <= set(r)
    assert {"goals", "achieved", "failed", "makespan", "distance", "energy_used"} <= set(rep["totals"])
    assert {"allocation_s", "planning_s"} <= set(rep["timing"])
    assert sorted(os.listdir(out)) == sorted(list(PLOTS) + ["report.json"])   # no temp files left


def test_report_with_empty_traces_and_idle_robot(tmp_path):
    data = synthetic(n_robots=2, n_goals=2)
    data["robots"]["auv3"] = dict(data["robots"]["auv1"], goals=[], goals_achieved=[], executed=[], plan=[],
                                  distance=None, energy_used=None)
    data["traces"] = {r: {"pose": [], "energy": []} for r in data["robots"]}
    write_report(data, str(tmp_path))
    assert all((tmp_path / p).is_file() for p in PLOTS)


def test_report_refuses_incomplete_data(tmp_path):
    data = synthetic()
    del data["timing"]
    with pytest.raises(KeyError, match="timing"):
        write_report(data, str(tmp_path))
    assert not (tmp_path / "report.json").exists()


def test_summary_lines():
    lines = summary_lines(synthetic())
    assert lines[0].startswith("mission synthetic: 6/7 goals achieved (1 failed")
    assert any("allocation 0.01 s" in l and "planning 0.30 s" in l for l in lines)
    assert any(l.strip().startswith("goal g6") and "failed" in l for l in lines)


def test_execution_timing_planned_vs_executed():
    from dhrta.coordinator.report import execution_timing, timing_lines
    data = synthetic(n_robots=1, n_goals=2)
    r = data["robots"]["auv1"]
    # the second action starts 3 s late and runs 2 s long; the robot ends 5 s late
    r["executed"][1]["start"] += 3.0
    r["executed"][1]["end"] += 5.0
    r["makespan"] = r["plan_makespan"] + 5.0
    t = execution_timing(data)["auv1"]
    assert t["planned"] == r["plan_makespan"] and t["executed"] == r["plan_makespan"] + 5.0
    assert t["error_pct"] == round(100.0 * 5.0 / r["plan_makespan"], 3)
    a = t["actions"][1]
    assert (a["start_lag"], a["duration_error"], a["planned_duration"]) == (3.0, 2.0, 10)
    assert t["actions"][0]["start_lag"] == 0.0 and t["max_start_lag"] == 3.0
    # a replan: its plan time starts with its first action
    r["executed"].append({"name": "navigation", "args": ["auv1", "a", "b"], "start": 100.0, "end": 121.0,
                          "planned_start": 0.0, "duration": 20, "status": "achieved", "info": "",
                          "plan_id": 2, "action_id": 0})
    t = execution_timing(data)["auv1"]
    assert t["actions"][-1]["start_lag"] == 0.0 and t["actions"][-1]["duration_error"] == 1.0
    lines = timing_lines(data, per_action=True)
    assert "planned" in lines[0] and "auv1" in lines[0] and len(lines) == 1 + len(t["actions"])


def _legend(fig):
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_gantt_planned_vs_executed_with_failure_and_replan_marks():
    from matplotlib.patches import Rectangle
    from dhrta.coordinator.report import gantt_figure
    data = synthetic(n_robots=2, n_goals=4)
    data["events"] = [{"time": 55.0, "kind": "action-failure", "robot": "auv1", "info": "injected"},
                      {"time": 56.0, "kind": "replan", "robot": "auv1", "info": "attempt 1"},
                      {"time": 57.0, "kind": "position", "robot": "auv2", "info": "not drawn"}]
    fig = gantt_figure(data)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["auv1 planned", "auv1 executed",
                                                            "auv2 planned", "auv2 executed"]
    bars = [p for p in ax.patches if isinstance(p, Rectangle)]
    executed = sum(len(d["executed"]) for d in data["robots"].values())
    assert len(bars) == 2 * executed   # every executed action once per row (each was planned)
    colour = {}
    for b in bars:
        colour.setdefault(round(b.get_y() + b.get_height() / 2), set()).add(b.get_facecolor()[:3])
    assert len(colour[1]) == 2   # navigation and take_image: two distinct colours on auv1's executed row
    assert _legend(fig) == ["navigation", "take_image", "planned (upper row)", "failure", "replan dispatched"]
    crosses = [l for l in ax.lines if l.get_marker() == "X"]
    # the injected failure on auv1 and the failed take_image of g3 (auv2's second goal)
    assert sorted((round(l.get_xdata()[0]), round(l.get_ydata()[0])) for l in crosses) == [(55, 1), (60, 3)]
    assert [(l.get_xdata()[0], l.get_ydata()[0]) for l in ax.lines if l.get_marker() == "v"] == [(56.0, -0.45)]


def test_energy_from_zero_with_capacity_and_refuel():
    from dhrta.coordinator.report import energy_figure
    data = synthetic(n_robots=2, n_goals=2)
    r = data["robots"]["auv1"]
    r["executed"].append({"name": "refuel", "args": ["auv1", "dock_wp"], "start": 40.0, "end": 50.0,
                          "planned_start": 40.0, "duration": 10.0, "status": "achieved", "info": "",
                          "plan_id": 1, "action_id": 9})
    data["traces"]["auv1"]["energy"] = [[0.0, 100.0], [40.0, 60.0], [50.0, 100.0]]
    fig = energy_figure(data)
    ax = fig.axes[0]
    assert ax.get_ylim()[0] == 0.0
    assert [list(l.get_ydata()) for l in ax.lines if l.get_linestyle() == "--"] == [[100.0, 100.0]]
    refuels = [l for l in ax.lines if l.get_marker() == "^"]
    assert [(l.get_xdata()[0], l.get_ydata()[0]) for l in refuels] == [(50.0, 100.0)]
    assert _legend(fig) == ["auv1", "auv2", "capacity", "refuel"]
    data["robots"]["auv2"]["energy_capacity"] = 80.0   # different capacities: one line each
    assert len([l for l in energy_figure(data).axes[0].lines if l.get_linestyle() == "--"]) == 2


def test_map_legend_has_starts_task_types_and_failures():
    from dhrta.coordinator.report import allocation_map_figure
    data = synthetic()
    data["goals"]["g0"]["type"] = "inspect-valve"
    labels = _legend(allocation_map_figure(data))
    assert labels == ["auv1 (3 goals)", "auv2 (2 goals)", "auv3 (2 goals)", "start (robot's colour)",
                      "inspect-valve", "take-image", "failed goal", "dock", "surface point"]


def test_json_last_normally_first_when_stopped(tmp_path, monkeypatch):
    # a stop that does not wait for the plots (killed while plotting) keeps the record
    import dhrta.coordinator.report as rpt

    def killed(data, path):
        raise KeyboardInterrupt("killed while plotting")
    monkeypatch.setattr(rpt, "plot_gantt", killed)
    for plots_first, kept in ((True, False), (False, True)):
        out = tmp_path / ("first" if plots_first else "stopped")
        with pytest.raises(KeyboardInterrupt):
            write_report(synthetic(), str(out), plots_first=plots_first)
        assert (out / "report.json").is_file() == kept
        if kept:
            assert set(REPORT_KEYS) <= set(json.load(open(out / "report.json")))


def test_report_without_plots_is_the_json_alone(tmp_path):
    # an experiment's missions (thousands) need the record, not the figures
    out = tmp_path / "report"
    paths = write_report(synthetic(), str(out), plots=False)
    assert sorted(os.listdir(out)) == ["report.json"]
    assert paths == {"report": str(out / "report.json")}
    rep = json.load(open(paths["report"]))
    assert set(REPORT_KEYS) <= set(rep) and rep["plots"] == {}
    assert set(rep["execution_timing"]) == set(rep["robots"])
