"""The coordinator's view for ROS tools (dhrta.coordinator.status_ros): the tracker's
state as a MissionStatus (per goal, per robot plan progress) and as diagnostics per
AUV, republished on every change of the tracker."""
import os

import pytest

from diagnostic_msgs.msg import DiagnosticStatus

from dhrta.coordinator.status_ros import diagnostics_msg, mission_status_msg
from dhrta.coordinator.tracker import ACHIEVED, ENABLED, FAILED, MissionTracker
from dhrta.mission.model import load_mission

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")


class Clock:
    t = 100.0

    def __call__(self):
        return self.t


def test_status_follows_the_tracker():
    clock, changes = Clock(), []
    tr = MissionTracker(load_mission(SMALL), clock, lambda line: None)
    tr.on_change = lambda: changes.append(mission_status_msg(tr))
    tr.set_allocation({"auv1": ["g1", "g2", "g8", "g3", "g4"], "auv2": ["g6", "g5"], "auv3": ["g7"]}, {})
    tr.set_plan("auv1", [{"start": 0.0, "name": "navigation", "args": ["auv1", "deploy1", "pipe1"],
                          "duration": 62.0},
                         {"start": 62.0, "name": "take_image", "args": ["auv1", "pipe1", "camera_auv1"],
                          "duration": 10.0}], 0.5, True)
    tr.start()
    n = len(changes)
    tr.on_dispatch("auv1", 0, 1, "navigation", [("auv", "auv1"), ("from", "deploy1"), ("to", "pipe1")], 62.0, 0.0)
    tr.on_feedback("auv1", 0, 1, ENABLED)
    assert len(changes) > n   # every dispatch and feedback republishes
    s = mission_status_msg(tr)
    assert s.started and not s.finished and s.mission == "small" and len(s.goals) == 8
    auv1 = {r.name: r for r in s.robots}["auv1"]
    assert (auv1.plan_status, auv1.plan_id, auv1.actions_planned, auv1.actions_dispatched) == ("planned", 1, 2, 1)
    assert auv1.current_action == "navigation auv1 deploy1 pipe1" and auv1.planned_makespan == 72.0
    assert auv1.goals == ["g1", "g2", "g8", "g3", "g4"] and auv1.executed_end == -1.0
    clock.t = 162.0
    tr.on_feedback("auv1", 0, 1, ACHIEVED)
    tr.on_dispatch("auv1", 1, 1, "take_image", [("auv", "auv1"), ("poi", "pipe1"), ("camera", "camera_auv1")],
                   10.0, 62.0)
    tr.on_feedback("auv1", 1, 1, ENABLED)
    clock.t = 172.5
    tr.on_feedback("auv1", 1, 1, ACHIEVED)
    s = changes[-1]
    g1 = {g.name: g for g in s.goals}["g1"]
    assert (g1.status, g1.robot, g1.time) == ("achieved", "auv1", 72.5)
    auv1 = {r.name: r for r in s.robots}["auv1"]
    assert (auv1.actions_achieved, auv1.current_action, auv1.executed_end, auv1.goals_achieved) == (2, "", 72.5, 1)
    assert s.goals_achieved == 1 and s.goals_failed == 0
    tr.on_dispatch("auv3", 0, 1, "navigation", [("auv", "auv3"), ("from", "deploy3"), ("to", "soil1")], 90.0, 0.0)
    tr.on_feedback("auv3", 0, 1, FAILED, "reason=test")
    tr.robot_finished("auv3", False, "action 0 failed", facts=[("at", "auv3", "deploy3")])
    tr.finish()
    s = changes[-1]
    assert s.finished and not s.complete and s.goals_failed == 7 and s.goals_achieved == 1
    d = {x.name: x for x in diagnostics_msg(tr).status}
    assert set(d) == {"dhrta/auv1", "dhrta/auv2", "dhrta/auv3"}
    assert d["dhrta/auv3"].level == DiagnosticStatus.ERROR and d["dhrta/auv1"].level == DiagnosticStatus.OK
    values = {kv.key: kv.value for kv in d["dhrta/auv1"].values}
    assert values["planner"] == "planned" and values["plan_id"] == "1" and values["battery"] == "unknown"


def test_a_closed_topic_ends_the_publishing_quietly(monkeypatch):
    # the node is going down: the publisher was closed between the shutdown check and
    # the publish; that is the end of the status, not a traceback in the log
    import rospy
    from dhrta.coordinator import status_ros

    class Impl:
        closed = True

    class Pub:
        impl = Impl()

        def publish(self, msg):
            raise rospy.ROSException("publish() to a closed topic")

    assert status_ros._send(Pub(), object()) is False
    Impl.closed = False  # a live topic that fails is still an error
    monkeypatch.setattr(rospy, "is_shutdown", lambda: False)
    with pytest.raises(rospy.ROSException):
        status_ros._send(Pub(), object())
