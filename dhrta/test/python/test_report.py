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
