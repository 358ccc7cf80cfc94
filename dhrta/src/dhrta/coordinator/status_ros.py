"""What a running mission looks like to ROS tools, from the coordinator's tracker:
the latched ``/mission_status`` (dhrta_msgs/MissionStatus: every goal's state, every
robot's plan progress, planned and executed times) republished on every change, and
``/diagnostics`` (diagnostic_msgs/DiagnosticArray, one status per AUV: battery,
plan and dispatch state), on every change and at ~1 Hz."""
from __future__ import annotations

import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from dhrta_msgs.msg import MissionGoalState, MissionStatus, RobotProgress

from dhrta.coordinator.tracker import ACHIEVED_S, FAILED_S, FINAL, MissionTracker

#: battery fraction under which an AUV's diagnostic status is a warning
LOW_BATTERY = 0.2


def _t(x) -> float:
    return -1.0 if x is None else float(x)


def mission_status_msg(tr: MissionTracker, stamp=None) -> MissionStatus:
    """``stamp``: the header's ROS time (None: zero)."""
    with tr.lock:
        goals = [MissionGoalState(name=g.name, type=g.type, waypoint=g.waypoint, robot=g.robot, status=g.status,
                                  time=_t(g.time), reason=g.reason) for g in tr.goals.values()]
        robots = []
        for r in tr.robots.values():
            acts = [a for (pid, _), a in sorted(r.actions.items()) if pid == r.plan_id]
            running = [a for a in acts if a.status == "running"]
            ends = [a.end for a in acts if a.status == "achieved" and a.end is not None]
            planned = [float(a.get("start", 0.0)) + float(a.get("duration", 0.0)) for a in r.plan]
            robots.append(RobotProgress(
                name=r.name, goals=list(r.goals),
                goals_achieved=sum(1 for g in r.goals if tr.goals[g].status == ACHIEVED_S),
                plan_status=r.plan_status, plan_id=r.plan_id, replans=r.replans, lost=r.lost,
                actions_planned=len(r.plan), actions_dispatched=len(acts),
                actions_achieved=sum(1 for a in acts if a.status == "achieved"),
                actions_failed=sum(1 for a in acts if a.status == "failed"),
                current_action=" ".join([running[-1].name] + list(running[-1].args)) if running else "",
                planned_makespan=max(planned) if planned else -1.0, executed_end=max(ends) if ends else -1.0,
                dispatch_result=r.dispatch_result))
        finished = tr.finished_at is not None
        achieved = tr.count(ACHIEVED_S)
        msg = MissionStatus(mission=tr.mission.name, coordination=tr.coordination, mission_time=tr.now(),
                            started=tr.t0 is not None, finished=finished,
                            complete=finished and achieved == len(tr.goals), goals_achieved=achieved,
                            goals_failed=sum(1 for g in tr.goals.values() if g.status in FINAL and
                                             g.status != ACHIEVED_S),
                            goals=goals, robots=robots)
    if stamp is not None:
        msg.header.stamp = stamp
    return msg


def diagnostics_msg(tr: MissionTracker, stamp=None) -> DiagnosticArray:
    out = DiagnosticArray()
    if stamp is not None:
        out.header.stamp = stamp
    with tr.lock:
        for r in tr.robots.values():
            v = tr.mission.vehicle(r.name)
            capacity = float(v.energy.capacity) if v is not None else 0.0
            battery = r.energy[-1][1] if r.energy else None
            level, message = DiagnosticStatus.OK, "ok"
            if r.lost:
                level, message = DiagnosticStatus.ERROR, "lost"
            elif r.plan_status == "failed" or r.dispatch_result == FAILED_S:
                level, message = DiagnosticStatus.ERROR, "plan failed"
            elif battery is not None and capacity > 0 and battery < LOW_BATTERY * capacity:
                level, message = DiagnosticStatus.WARN, "battery low"
            elif not r.goals:
                message = "no goals"
            values = [("battery", "%.2f" % battery if battery is not None else "unknown"),
                      ("battery_capacity", "%.2f" % capacity),
                      ("planner", r.plan_status), ("plan_message", r.plan_message),
                      ("planning_time_s", "%.3f" % r.planning_time if r.planning_time is not None else ""),
                      ("plan_id", str(r.plan_id)), ("dispatch", r.dispatch_result or "running"),
                      ("goals", " ".join(r.goals)), ("replans", str(r.replans))]
            out.status.append(DiagnosticStatus(level=level, name="dhrta/%s" % r.name, hardware_id=r.name,
                                               message=message,
                                               values=[KeyValue(key=k, value=x) for k, x in values]))
    return out


class StatusPublisher:
    """Publishes the tracker's state on every change (``tracker.on_change``) and
    the diagnostics also at ``rate`` Hz."""

    def __init__(self, tr: MissionTracker, topic: str = "/mission_status", rate: float = 1.0):
        self.tr = tr
        self.status = rospy.Publisher(topic, MissionStatus, queue_size=10, latch=True)
        self.diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.period = 1.0 / rate
        tr.on_change = self.publish
        self.publish()
        # wall time: on the simulator's clock a 1 s timer fires hundreds of times a second
        threading.Thread(target=self._tick, daemon=True).start()

    def _tick(self) -> None:
        while not rospy.is_shutdown():
            time.sleep(self.period)
            if rospy.is_shutdown() or not _send(self.diag, diagnostics_msg(self.tr, rospy.Time.now())):
                return

    def publish(self) -> None:
        if rospy.is_shutdown():
            return
        with self.tr.lock:   # the tracker's (re-entrant) lock: one order of locks everywhere
            now = rospy.Time.now()
            if _send(self.status, mission_status_msg(self.tr, now)):
                _send(self.diag, diagnostics_msg(self.tr, now))


def _send(pub, msg) -> bool:
    """Publish; False once the node is shutting down and the topic has been closed
    (between the shutdown check and the publish: nothing to tell anyone then)."""
    try:
        pub.publish(msg)
        return True
    except rospy.ROSException:
        if rospy.is_shutdown() or getattr(pub.impl, "closed", True):
            return False
        raise
