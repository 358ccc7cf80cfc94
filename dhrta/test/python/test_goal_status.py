"""Goal status persistence: what a restart needs is in the file, a torn write
never corrupts it, and a restarted tracker keeps achieved goals achieved."""
import json
import os

import pytest

from dhrta.coordinator import tracker as coordinator
from dhrta.coordinator.tracker import MissionTracker, atomic_write_json
from dhrta.coordinator.recovery import load_status, resume_state
from dhrta.mission.model import load_mission

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")


def _tracker(path):
    m = load_mission(SMALL)
    t = [10.0]
    tr = MissionTracker(m, lambda: t[0], lambda line: None, str(path))
    return m, tr, t


def test_crash_between_write_and_rename_leaves_the_old_file(tmp_path, monkeypatch):
    p = tmp_path / "goal_status.json"
    atomic_write_json(str(p), {"mission": "x", "goals": {"g1": {"status": "achieved"}}})

    def crash(src, dst):
        raise KeyboardInterrupt("power cut before the rename")
    monkeypatch.setattr(coordinator.os, "replace", crash)
    with pytest.raises(KeyboardInterrupt):
        atomic_write_json(str(p), {"mission": "x", "goals": {"g1": {"status": "pending"}}})
    monkeypatch.undo()
    assert load_status(str(p))["goals"]["g1"]["status"] == "achieved"
    assert [f for f in os.listdir(tmp_path) if f.endswith(".tmp")] == []


def test_truncated_temp_file_is_ignored_and_torn_main_file_is_not_trusted(tmp_path):
    p = tmp_path / "goal_status.json"
    atomic_write_json(str(p), {"mission": "x", "goals": {"g1": {"status": "achieved"}}})
    full = json.dumps({"mission": "x", "goals": {"g1": {"status": "pending"}}})
    (tmp_path / ".goal_status.json.abc.tmp").write_text(full[: len(full) // 2])
    assert load_status(str(p))["goals"]["g1"]["status"] == "achieved"
    (tmp_path / "other.json").write_text(full[:10])
    assert load_status(str(tmp_path / "other.json")) is None
    assert load_status(str(tmp_path / "missing.json")) is None


def test_status_file_has_what_a_restart_needs_and_restore_keeps_achieved_goals(tmp_path):
    p = tmp_path / "goal_status.json"
    m, tr, t = _tracker(p)
    alloc = {"auv1": ["g1", "g2", "g3"], "auv2": ["g6", "g5"], "auv3": ["g4", "g7", "g8"]}
    tr.set_allocation(alloc, {})
    tr.start()
    tr.on_dispatch("auv1", 0, 4, "take_image", [("auv", "auv1"), ("poi", "pipe1")], 10.0, 0.0)
    tr.on_feedback("auv1", 0, 4, coordinator.ACHIEVED)
    tr.robot_lost("auv2", "rostest")
    tr.reassign(["g5"], "auv3")
    tr.goal_unachievable("g6", "nobody can")
    st = load_status(str(p))
    assert st["goals"]["g1"]["status"] == "achieved"
    assert st["robots"]["auv1"]["plan_id"] == 4 and st["robots"]["auv1"]["achieved"] == ["g1"]
    assert st["robots"]["auv2"]["lost"] is True
    assert st["robots"]["auv3"]["goals"] == ["g4", "g7", "g8", "g5"]
    assert [e["kind"] for e in st["events"]] == ["vehicle-lost"]

    rs = resume_state(m, st)
    assert rs.achieved == {"g1": "auv1"}
    assert rs.open_goals == {"auv1": ["g2", "g3"], "auv2": [], "auv3": ["g4", "g7", "g8", "g5"]}
    assert rs.final == {"g6": ("unachievable", "nobody can")}
    assert rs.lost == ["auv2"] and rs.plan_ids["auv1"] == 4

    _, tr2, _ = _tracker(tmp_path / "second.json")
    tr2.restore(rs.achieved, rs.open_goals, rs.final, rs.lost, rs.plan_ids, rs.events)
    assert tr2.goals["g1"].status == "achieved"
    assert sorted(tr2.open_goals()) == ["g2", "g3", "g4", "g5", "g7", "g8"]
    assert tr2.robots["auv2"].lost
    st2 = load_status(str(tmp_path / "second.json"))
    assert st2["events"][-1]["kind"] == "coordinator-restart"


def test_resume_state_refuses_another_mission_or_no_allocation(tmp_path):
    m, tr, _ = _tracker(tmp_path / "s.json")
    st = load_status(str(tmp_path / "s.json"))
    assert resume_state(m, st) is None                     # nothing allocated yet: start afresh
    st["mission"] = "another"
    assert resume_state(m, st) is None
