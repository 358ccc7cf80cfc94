"""Resume of a mission from its goal status file, over the fake fleet of
test_coordinator_core (no ROS): a finished run is recorded as finished and never
re-run silently, a changed goal is noticed, goals interrupted by a stop stay open
and are retried, and the report keeps what the runs before the restart did."""
import dataclasses
import json
import os
import shutil
import time

import pytest

from dhrta.coordinator.config import EXIT_INCOMPLETE, EXIT_OK, CoordinatorConfig
from dhrta.coordinator.recovery import ResumeRefused, load_status
from dhrta.mission.model import load_mission
from dhrta.pddl import read_domain

from test_coordinator_core import ALLOCATION, DOMAIN, SMALL, FakeFleet, coordinator_for


@pytest.fixture(autouse=True)
def no_plots(monkeypatch):
    """The report's PNGs (matplotlib) are test_report's business: seconds each here."""
    from dhrta.coordinator import report
    for name in ("plot_allocation_map", "plot_gantt", "plot_energy"):
        monkeypatch.setattr(report, name, lambda data, path: None)


def _mission_copy(tmp_path, edit=None):
    path = str(tmp_path / "small.yaml")
    text = open(SMALL, encoding="utf-8").read()
    with open(path, "w", encoding="utf-8") as f:
        f.write(edit(text) if edit else text)
    m = load_mission(path)
    return path, dataclasses.replace(m, failures=dataclasses.replace(m.failures, actions=[]))


def _world(tmp_path):
    """The small mission (a copy), the domain and an empty data folder of a test."""
    path, m = _mission_copy(tmp_path)
    return path, m, read_domain(DOMAIN), tmp_path / "data"


def _cfg(path, data, **kw):
    params = {"mission": path, "data_dir": str(data), "domain_path": DOMAIN}
    params.update(kw)
    return CoordinatorConfig.from_params(params.get)


def _status(data):
    return load_status(os.path.join(str(data), "goal_status.json"))


class StoppedFleet(FakeFleet):
    """The process is asked to stop while auv2 executes its plan: its dispatch is cut
    short and every later call finds the graph going down."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.stopped = False

    def shutting_down(self):
        return self.stopped

    def dispatch(self, robot):
        if robot == "auv2":
            for _ in range(500):          # the others' plans ran first (their threads)
                if self.count("dispatch", "auv1") and self.count("dispatch", "auv3"):
                    break
                time.sleep(0.01)
            self._log("dispatch", robot, "interrupted")
            self.stopped = True
            return False, "dispatch_plan: service call interrupted (shutdown)"
        return super().dispatch(robot)


def test_a_finished_mission_is_recorded_finished_and_not_rerun_silently(tmp_path):
    path, m, d, data = _world(tmp_path)
    core = coordinator_for(_cfg(path, data), m, d, FakeFleet(m, d), emit=lambda line: None)
    assert core.run() == EXIT_OK
    st = _status(data)
    assert st["finished"] is True
    assert st["fingerprint"]["file_sha256"] and set(st["fingerprint"]["goals"]) == set(ALLOCATION_GOALS)
    assert st["fingerprint"]["goals"]["g1"]["waypoint"] == "pipe1"
    report = json.load(open(os.path.join(str(data), "report", "report.json")))
    assert report["complete"]

    # a second run into the same folder is refused, by name, and touches nothing
    fleet = FakeFleet(m, d)
    with pytest.raises(ResumeRefused, match="finished already .8/8 goals achieved.*--fresh"):
        coordinator_for(_cfg(path, data), m, d, fleet, emit=lambda line: None)
    assert not fleet.calls and _status(data)["finished"] is True
    assert json.load(open(os.path.join(str(data), "report", "report.json"))) == report

    # --fresh runs it again and keeps the old status and report
    fresh = coordinator_for(_cfg(path, data, fresh=True), m, d, FakeFleet(m, d), emit=lambda line: None)
    assert fresh.run() == EXIT_OK
    kept = os.path.join(str(data), "previous", "1")
    assert json.load(open(os.path.join(kept, "report", "report.json"))) == report
    assert load_status(os.path.join(kept, "goal_status.json"))["finished"] is True
    assert _status(data)["finished"] is True and _status(data)["restarts"] == 0


ALLOCATION_GOALS = [g for gs in ALLOCATION.values() for g in gs]


def test_a_goal_changed_in_the_mission_file_is_not_counted_from_the_old_run(tmp_path):
    path, m, d, data = _world(tmp_path)
    fleet = StoppedFleet(m, d)
    coordinator_for(_cfg(path, data), m, d, fleet, emit=lambda line: None).run()
    assert _status(data)["finished"] is False
    # pipe1 (goal g1's waypoint) moved: the old record of g1 says nothing about the new goal
    path2, m2 = _mission_copy(tmp_path, lambda t: t.replace("{name: pipe1, x: 60, y: 70", "{name: pipe1, x: 61, y: 70"))
    with pytest.raises(ResumeRefused, match=r"goal g1 changed .*position \[60\.0, 70\.0, -25\.0\] -> \[61\.0"):
        coordinator_for(_cfg(path2, data), m2, d, FakeFleet(m2, d), emit=lambda line: None)


def test_goals_interrupted_by_a_stop_stay_open_and_are_retried(tmp_path):
    path, m, d, data = _world(tmp_path)
    fleet = StoppedFleet(m, d)
    lines = []
    first = coordinator_for(_cfg(path, data), m, d, fleet, emit=lines.append)
    assert first.run() == EXIT_INCOMPLETE
    st = _status(data)
    assert st["finished"] is False
    # auv2's goals were cut short: still allocated to it, not failed
    assert {g: st["goals"][g]["status"] for g in ALLOCATION["auv2"]} == {g: "allocated" for g in ALLOCATION["auv2"]}
    assert not [g for g, s in st["goals"].items() if s["status"] == "failed"]
    assert any("INTERRUPTED" in line for line in lines)

    # the restarted coordinator retries exactly them, and the mission completes
    fleet2 = FakeFleet(m, d)
    fleet2.kbs = fleet.kbs                       # the stacks lived on
    core = coordinator_for(_cfg(path, data), m, d, fleet2, emit=lambda line: None)
    assert core.resume_from is not None
    assert core.run() == EXIT_OK
    assert [det for w, r, det in fleet2.calls if w == "plan"] == [["bop1_s", "rock1", "soil1"]]
    assert _status(data)["finished"] is True and _status(data)["restarts"] == 1


def test_the_report_accumulates_across_restarts(tmp_path):
    path, m, d, data = _world(tmp_path)
    fleet = StoppedFleet(m, d)
    first = coordinator_for(_cfg(path, data), m, d, fleet, emit=lambda line: None)
    # auv1 executed an action the coordinator saw before the stop; the mission clock ran to 50 s
    first.tracker.start()
    first.tracker.on_dispatch("auv1", 0, 7, "take_image", [("v", "auv1"), ("poi", "pipe1")], 10.0, 0.0)
    first.tracker.on_status("auv1", 5.0, 990.0, 12.0)
    first.tracker.time_offset = 50.0
    first.run()
    fleet2 = FakeFleet(m, d)
    fleet2.kbs = fleet.kbs
    core = coordinator_for(_cfg(path, data), m, d, fleet2, emit=lambda line: None)
    core.run()
    rep = json.load(open(os.path.join(str(data), "report", "report.json")))
    assert rep["restarts"] == 1
    assert [(a["name"], a["plan_id"]) for a in rep["robots"]["auv1"]["executed"]] == [("take_image", 7)]
    assert rep["traces"]["auv1"]["energy"][0][1] == 990.0
    # mission time goes on from where the first run stopped
    assert [e for e in rep["events"] if e["kind"] == "coordinator-restart"][0]["time"] >= 50.0
    shutil.rmtree(str(data))


def test_a_fresh_stack_is_given_the_state_before_the_open_goals(tmp_path):
    path, m, d, data = _world(tmp_path)
    fleet = StoppedFleet(m, d)
    assert coordinator_for(_cfg(path, data), m, d, fleet, emit=lambda line: None).run() == EXIT_INCOMPLETE
    # everything restarted: the new stacks' knowledge bases are empty
    fleet2 = FakeFleet(m, d)
    core = coordinator_for(_cfg(path, data), m, d, fleet2, emit=lambda line: None)
    assert core.run() == EXIT_OK, {g: (s.status, s.reason) for g, s in core.tracker.goals.items()}
    assert [det for w, r, det in fleet2.calls if w == "plan"] == [["bop1_s", "rock1", "soil1"]]
    kb = fleet2.kbs["auv2"]
    assert "auv2" in [n for n, _ in kb.instances()]
    rep = json.load(open(os.path.join(str(data), "report", "report.json")))
    assert [e["robot"] for e in rep["events"] if e["kind"] == "knowledge-base-restored"] == ["auv2"]
    assert _status(data)["finished"] is True


class GoingDownFleet(FakeFleet):
    """The graph goes down while the knowledge bases are loaded: every call fails."""

    def shutting_down(self):
        return self.count("knowledge_base") > 0

    def knowledge_base(self, robot):
        self._log("knowledge_base", robot)
        from dhrta.coordinator.client import StackUnavailable
        raise StackUnavailable("/%s/knowledge_base/clear: rospy shutdown" % robot)


def test_a_stop_while_loading_leaves_the_goals_open_not_unachievable(tmp_path):
    path, m, d, data = _world(tmp_path)
    core = coordinator_for(_cfg(path, data), m, d, GoingDownFleet(m, d), emit=lambda line: None)
    assert core.run() == EXIT_INCOMPLETE
    st = _status(data)
    assert st["finished"] is False
    assert {s["status"] for s in st["goals"].values()} == {"allocated"}, st["goals"]
