"""Mission coordinator core (no ROS): goal tracking, progress lines, goal status
file and the data of the mission report.

The ROS wrapper (:mod:`dhrta.coordinator.node_ros`) feeds it: the allocation, every
AUV's plan, the dispatches and feedback of every AUV's dispatcher, the
vehicles' poses and batteries, and the end of every AUV's dispatch.  Time comes
from an injected ``clock()`` (simulated seconds; the mission starts at
:meth:`MissionTracker.start`), output goes to an injected ``emit(line)``.

Goal statuses: ``pending`` (not allocated yet), ``allocated``, ``achieved``,
``failed``, ``unallocated`` (no robot was given it), ``unachievable`` (its
robot was lost and no robot left can achieve it).  Every change is written
at once, atomically (temporary file + rename, fsync), to the goal status file,
with what a restart needs (per robot: assigned goals, plan id, achieved goals,
lost; the failure events): :func:`dhrta.coordinator.recovery.resume_state` reads it back.
"""
from __future__ import annotations

import os
import threading
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from dhrta.util.fsutil import atomic_write_json  # noqa: F401  (re-exported for report and tests)
from dhrta.mission.model import Mission

#: domain action -> goal predicate it achieves (its ``?poi`` argument)
PREDICATE_OF_ACTION = {
    "take_image": "image_taken", "rock_inspection": "rock_sampled", "soil_inspection": "soil_sampled",
    "structure_id": "structure_identified", "valve_inspection": "valve_inspected",
    "turn_valve": "valve_turned",
}
# ActionFeedback status codes (ROSPlan's), under the names this module uses
from dhrta.rosplan.dispatcher import ACTION_ENABLED as ENABLED  # noqa: E402
from dhrta.rosplan.dispatcher import ACTION_FAILED as FAILED  # noqa: E402
from dhrta.rosplan.dispatcher import ACTION_PRECONDITION_FALSE as PRECONDITION_FALSE  # noqa: E402
from dhrta.rosplan.dispatcher import ACTION_SUCCEEDED_TO_GOAL_STATE as ACHIEVED  # noqa: E402

PENDING, ALLOCATED, ACHIEVED_S, FAILED_S, UNALLOCATED = "pending", "allocated", "achieved", "failed", "unallocated"
UNACHIEVABLE = "unachievable"
FINAL = (ACHIEVED_S, FAILED_S, UNALLOCATED, UNACHIEVABLE)

REPORT_KEYS = ("mission", "mission_file", "complete", "goals", "robots", "totals", "timing",
               "allocation", "unreachable", "world", "traces")


@dataclass
class GoalState:
    name: str
    type: str
    waypoint: str
    atom: Tuple[str, str]
    robot: str = ""
    status: str = PENDING
    time: Optional[float] = None       # mission time when achieved / failed
    reason: str = ""
    confirmed: Optional[bool] = None   # the simulator's world state records it (None: not checked)
    reallocated_from: List[str] = field(default_factory=list)   # robots it was taken from (lost)


@dataclass
class ExecutedAction:
    action_id: int
    plan_id: int
    name: str
    args: List[str]
    planned_start: float
    duration: float
    start: Optional[float] = None      # mission time, from feedback
    end: Optional[float] = None
    status: str = "dispatched"         # dispatched | running | achieved | failed
    info: str = ""
    params: Dict[str, str] = field(default_factory=dict)   # domain parameter name -> object


@dataclass
class RobotState:
    name: str
    capabilities: List[str]
    goals: List[str] = field(default_factory=list)
    plan: List[dict] = field(default_factory=list)       # [{start, name, args, duration}]
    plan_status: str = "none"      # none | planned | failed | no-goals
    plan_message: str = ""
    validation: Optional[dict] = None    # {"val": {...}, "kairos": {...}} of its last plan
    planning_time: Optional[float] = None                # wall s
    dispatch_result: str = ""      # "" while running; succeeded | failed
    dispatch_message: str = ""
    actions: Dict[Tuple[int, int], ExecutedAction] = field(default_factory=dict)
    poses: List[List[float]] = field(default_factory=list)      # [t, x, y, z]
    energy: List[List[float]] = field(default_factory=list)     # [t, battery]
    odometer: Optional[float] = None
    odometer_start: Optional[float] = None
    energy_start: Optional[float] = None
    problem_path: str = ""         # the PDDL problem its knowledge base was loaded from
    plan_id: int = -1              # the plan it executes (from its dispatches)
    plan_ids: List[int] = field(default_factory=list)
    lost: bool = False
    replans: int = 0


def _fmt_time(t: Optional[float]) -> str:
    return "%8.1f s" % (t or 0.0)


class MissionTracker:
    """Tracks every goal of ``mission`` to achieved or failed (thread-safe)."""

    def __init__(self, mission: Mission, clock: Callable[[], float], emit: Callable[[str], None],
                 status_path: Optional[str] = None, min_pose_step: float = 1.0,
                 stopping: Callable[[], bool] = lambda: False):
        from dhrta.coordinator.recovery import mission_fingerprint
        self.mission = mission
        self.fingerprint = mission_fingerprint(mission)
        #: True once the process is asked to stop: a goal that fails then was interrupted, not
        #: failed (it stays open, and a restart retries it)
        self.stopping = stopping
        self.ended = False               # the mission ran to its end (not interrupted)
        self.time_offset = 0.0           # mission time before the last restart
        self.earlier: Dict[str, dict] = {}   # robot -> what the runs before the restart recorded
        self.clock = clock
        self.emit = emit
        self.status_path = status_path
        self.min_pose_step = min_pose_step
        self.lock = threading.RLock()
        self.t0: Optional[float] = None
        self.goals: Dict[str, GoalState] = {
            g.name: GoalState(g.name, g.type, g.waypoint, g.atom) for g in mission.goals}
        self.robots: Dict[str, RobotState] = {
            v.name: RobotState(v.name, list(v.capabilities)) for v in mission.vehicles}
        self.timing: Dict[str, object] = {}
        self.allocation: Dict[str, object] = {}
        self.unreachable: Dict[str, List[List[str]]] = {}
        self.finished_at: Optional[float] = None
        self.events: List[dict] = []          # failures, replans, reallocations
        self.coordination = getattr(mission, "coordination", "decentralised")
        self.restarts = 0
        # feedback that arrived before its dispatch (two topics, two callbacks):
        # (robot, plan_id, action_id) -> [(status, info, time)], replayed on the dispatch
        self._early: Dict[Tuple[str, int, int], List[Tuple[int, str, float]]] = {}
        #: called (under the lock) after every change: goals, plans, dispatches, feedback
        self.on_change: Optional[Callable[[], None]] = None
        self._persist()

    # -- time ------------------------------------------------------------------
    def now(self) -> float:
        """Mission time: clock seconds since :meth:`start` (0 before)."""
        if self.t0 is None:
            return self.time_offset
        return self.time_offset + max(0.0, self.clock() - self.t0)

    def start(self) -> None:
        with self.lock:
            self.t0 = self.clock()
            self.emit("[mission] %s: execution started, %d goals, %d robots"
                      % (self.mission.name, len(self.goals), len(self.robots)))
            self._changed()

    # -- counts ----------------------------------------------------------------
    def count(self, status: str) -> int:
        return sum(1 for g in self.goals.values() if g.status == status)

    def done(self) -> bool:
        with self.lock:
            return all(g.status in FINAL for g in self.goals.values())

    def open_goals(self, robot: Optional[str] = None) -> List[str]:
        with self.lock:
            return [g.name for g in self.goals.values() if g.status in (PENDING, ALLOCATED)
                    and (robot is None or g.robot == robot)]

    def _tally(self) -> str:
        total = len(self.goals)
        s = "%d/%d achieved" % (self.count(ACHIEVED_S), total)
        bad = self.count(FAILED_S) + self.count(UNALLOCATED) + self.count(UNACHIEVABLE)
        return s + (", %d failed" % bad if bad else "")

    # -- allocation and planning --------------------------------------------------
    def set_allocation(self, allocation: Mapping[str, Sequence[str]], unallocated: Mapping[str, str],
                       info: Optional[Mapping[str, object]] = None) -> None:
        with self.lock:
            for robot, goals in allocation.items():
                self.robots[robot].goals = list(goals)
                if not goals:
                    self.robots[robot].plan_status = "no-goals"
                for g in goals:
                    gs = self.goals[g]
                    gs.robot, gs.status = robot, ALLOCATED
            for g, why in unallocated.items():
                gs = self.goals[g]
                gs.status, gs.reason, gs.robot = UNALLOCATED, why, ""
                self.emit("[mission] %s goal %s UNALLOCATED: %s  %s" % (_fmt_time(self.now()), g, why,
                                                                         self._tally()))
            if info:
                self.allocation.update(info)
            self._persist()

    def set_plan(self, robot: str, actions: Sequence[dict], planning_time: Optional[float],
                 ok: bool, message: str = "", fail_goals: bool = True) -> None:
        """``actions``: [{start, name, args, duration}] (empty when planning failed);
        a failed planning fails the robot's open goals unless not ``fail_goals``
        (the caller reallocates them)."""
        with self.lock:
            r = self.robots[robot]
            r.plan = [dict(a) for a in actions]
            r.plan_status = "planned" if ok else "failed"
            r.plan_message = message
            r.planning_time = planning_time
            self._changed()
            if not ok:
                self.emit("[mission] %s robot %s: planning failed: %s" % (_fmt_time(self.now()), robot, message))
                for g in (self.open_goals(robot) if fail_goals else []):
                    self._fail(g, robot, "planning failed: %s" % message)

    def set_validation(self, robot: str, verdicts: dict) -> None:
        """Both validators' verdicts on ``robot``'s latest plan (for the report)."""
        with self.lock:
            self.robots[robot].validation = dict(verdicts)

    # -- execution -------------------------------------------------------------
    def on_dispatch(self, robot: str, action_id: int, plan_id: int, name: str, params: Sequence[Tuple[str, str]],
                    duration: float, dispatch_time: float) -> None:
        if name == "cancel_action":
            return
        with self.lock:
            r = self.robots[robot]
            if r.plan_id != plan_id:
                r.plan_id = plan_id
                if plan_id not in r.plan_ids:
                    r.plan_ids.append(plan_id)
                self._persist()
            r.actions[(plan_id, action_id)] = ExecutedAction(
                action_id, plan_id, name, [v for _, v in params], dispatch_time, duration, params=dict(params))
            for status, info, t in self._early.pop((robot, plan_id, action_id), []):
                self._feedback(robot, action_id, plan_id, status, info, t)
            self._changed()

    def on_feedback(self, robot: str, action_id: int, plan_id: int, status: int, info: str = "",
                    at: Optional[float] = None) -> None:
        """``at``: when it happened, on the tracker's clock (the executor's stamp; the
        time it reaches this node may be later), else now."""
        with self.lock:
            t = self.now() if at is None or self.t0 is None else max(0.0, at - self.t0)
            if (plan_id, action_id) not in self.robots[robot].actions:
                self._early.setdefault((robot, plan_id, action_id), []).append((status, info, t))
                return
            self._feedback(robot, action_id, plan_id, status, info, t)
            self._changed()

    def _feedback(self, robot: str, action_id: int, plan_id: int, status: int, info: str, t: float) -> None:
        a = self.robots[robot].actions[(plan_id, action_id)]
        if status == ENABLED:
            if a.start is None:
                a.start, a.status = t, "running"
        elif status == ACHIEVED:
            if a.start is None:
                a.start = t
            a.end, a.status = t, "achieved"
            self._achieved_by(robot, a, t)
        elif status in (FAILED, PRECONDITION_FALSE):
            if a.start is None:
                a.start = t
            a.end, a.status, a.info = t, "failed", info
            self.emit("[mission] %s robot %s: action %s(%s) FAILED%s  %s"
                      % (_fmt_time(t), robot, a.name, " ".join(a.args), (": " + info) if info else "",
                         self._tally()))

    def _achieved_by(self, robot: str, a: ExecutedAction, t: float) -> None:
        pred = PREDICATE_OF_ACTION.get(a.name)
        if pred is None:
            return
        poi = a.params.get("poi") or (a.args[1] if len(a.args) > 1 else "")
        atom = (pred, poi)
        match = [g for g in self.goals.values() if g.atom == atom and g.status not in (ACHIEVED_S,)]
        match.sort(key=lambda g: g.robot != robot)   # the robot's own goal first
        if match:
            self.goal_achieved(match[0].name, robot, t)

    def goal_achieved(self, goal: str, robot: str, t: Optional[float] = None) -> None:
        with self.lock:
            g = self.goals[goal]
            if g.status == ACHIEVED_S:
                return
            g.status, g.time, g.reason = ACHIEVED_S, self.now() if t is None else t, ""
            g.robot = robot or g.robot
            self._persist()
            self.emit("[mission] %s goal %s achieved by %s (%s at %s)  %s"
                      % (_fmt_time(g.time), goal, g.robot, g.type, g.waypoint, self._tally()))

    def _fail(self, goal: str, robot: str, reason: str) -> None:
        g = self.goals[goal]
        if g.status in FINAL:
            return
        if self.stopping():      # interrupted: it stays open for the next run
            g.reason = "interrupted: %s" % reason
            return
        g.status, g.time, g.reason = FAILED_S, self.now(), reason
        self._persist()
        self.emit("[mission] %s goal %s FAILED (%s): %s  %s"
                  % (_fmt_time(g.time), goal, robot or "-", reason, self._tally()))

    def goal_failed(self, goal: str, robot: str, reason: str) -> None:
        with self.lock:
            self._fail(goal, robot, reason)

    def robot_finished(self, robot: str, success: bool, message: str,
                       facts: Optional[Sequence[Tuple[str, ...]]] = None) -> List[str]:
        """The robot's dispatch ended.  ``facts``: its knowledge base's true
        propositions (None if unknown): goals whose atom holds there are
        achieved.  Returns the robot's goals still open, which are failed here
        unless ``success`` (the hook for replanning is the caller's: it calls
        this only once it gives up on the robot)."""
        with self.lock:
            r = self.robots[robot]
            r.dispatch_result = "succeeded" if success else "failed"
            r.dispatch_message = message
            held = set(tuple(f) for f in facts) if facts is not None else set()
            for g in self.open_goals(robot):
                if self.goals[g].atom in held:
                    self.goal_achieved(g, robot)
            left = self.open_goals(robot)
            for g in left:
                self._fail(g, robot, message if not success else "plan ended without it: %s" % message)
            self.emit("[mission] %s robot %s finished: %s%s  %s"
                      % (_fmt_time(self.now()), robot, "ok" if success else "FAILED",
                         "" if success else " (%s)" % message, self._tally()))
            return left

    # -- failures, reallocation, restart -------------------------------------------
    def event(self, kind: str, robot: str, info: str = "") -> None:
        """Record a failure / replan / reallocation event (persisted, one line out)."""
        with self.lock:
            self.events.append({"time": round(self.now(), 3), "kind": kind, "robot": robot, "info": info})
            self._persist()
            self.emit("[mission] %s robot %s: %s%s" % (_fmt_time(self.now()), robot or "-", kind,
                                                        (": " + info) if info else ""))

    def robot_lost(self, robot: str, reason: str) -> None:
        with self.lock:
            r = self.robots[robot]
            if r.lost:
                return
            r.lost = True
            self.event("vehicle-lost", robot, reason)

    def reassign(self, goals: Sequence[str], robot: str) -> None:
        """Give open ``goals`` to ``robot`` (a reallocation)."""
        with self.lock:
            r = self.robots[robot]
            for g in goals:
                gs = self.goals[g]
                if gs.status == ACHIEVED_S:
                    continue
                old = gs.robot
                if old and old in self.robots and g in self.robots[old].goals:
                    self.robots[old].goals.remove(g)
                gs.robot, gs.status, gs.reason = robot, ALLOCATED, "reallocated from %s" % (old or "-")
                if old:
                    gs.reallocated_from.append(old)
                if g not in r.goals:
                    r.goals.append(g)
            self._persist()

    def goal_unachievable(self, goal: str, reason: str) -> None:
        with self.lock:
            g = self.goals[goal]
            if g.status in FINAL:
                return
            g.status, g.time, g.reason = UNACHIEVABLE, self.now(), reason
            self._persist()
            self.emit("[mission] %s goal %s UNACHIEVABLE: %s  %s" % (_fmt_time(g.time), goal, reason,
                                                                      self._tally()))

    def restore(self, achieved: Mapping[str, str], open_goals: Mapping[str, Sequence[str]],
                final: Mapping[str, Tuple[str, str]], lost: Sequence[str], plan_ids: Mapping[str, int],
                events: Sequence[dict], time_offset: float = 0.0, restarts: int = 0,
                previous_report: Optional[Mapping] = None) -> None:
        """Continue from a status file (a restarted coordinator): achieved goals
        stay achieved and are never given out again; mission time goes on from
        ``time_offset``; what ``previous_report`` (the report of the run before)
        records of every robot stays in this run's report."""
        with self.lock:
            self.restarts = restarts + 1
            self.time_offset = max(0.0, float(time_offset or 0.0))
            for name, r in ((previous_report or {}).get("robots") or {}).items():
                if name in self.robots and isinstance(r, dict):
                    tr = ((previous_report or {}).get("traces") or {}).get(name) or {}
                    self.earlier[name] = {"executed": list(r.get("executed") or []),
                                          "pose": list(tr.get("pose") or []), "energy": list(tr.get("energy") or []),
                                          "replans": int(r.get("replans") or 0),
                                          "distance": r.get("distance") or 0.0,
                                          "energy_used": r.get("energy_used") or 0.0}
            self.events = list(events)
            for g, robot in achieved.items():
                gs = self.goals[g]
                gs.status, gs.robot, gs.reason = ACHIEVED_S, robot, "achieved before the restart"
            for g, (status, reason) in final.items():
                gs = self.goals[g]
                gs.status, gs.reason = status, reason
            for robot, goals in open_goals.items():
                r = self.robots[robot]
                r.goals = list(goals) + [g for g, rb in achieved.items() if rb == robot]
                for g in goals:
                    gs = self.goals[g]
                    gs.robot, gs.status = robot, ALLOCATED
            for robot in lost:
                if robot in self.robots:
                    self.robots[robot].lost = True
            for robot, pid in plan_ids.items():
                if robot in self.robots:
                    self.robots[robot].plan_id = pid
            self.events.append({"time": round(self.time_offset, 3), "kind": "coordinator-restart", "robot": "",
                                "info": "%d achieved goals kept" % len(achieved)})
            self._persist()

    def finish(self, interrupted: bool = False) -> None:
        """The mission ended: the goals still open failed, and the status file records
        it as finished.  ``interrupted`` (the process was asked to stop): the open goals
        stay open and the file unfinished, so that a restart retries them."""
        with self.lock:
            interrupted = interrupted or self.stopping()
            self.finished_at = self.now()
            if not interrupted:
                for g in self.open_goals():
                    self._fail(g, self.goals[g].robot, "mission ended before it was achieved")
                self.ended = True
            self._persist()
            self.emit("[mission] %s mission %s: %s%s"
                      % (_fmt_time(self.finished_at), self.mission.name, self._tally(),
                         "  INTERRUPTED (%d goals open, retried on a restart)" % len(self.open_goals())
                         if interrupted else
                         "  COMPLETE" if self.count(ACHIEVED_S) == len(self.goals) else "  INCOMPLETE"))
            self._changed()

    def confirm_with_world(self, world: Mapping[str, object]) -> List[str]:
        """Check every goal against the simulator's world state (``imaged``,
        ``rock_sampled``, ``soil_sampled``, ``identified``, ``inspected``,
        ``manipulated``: the targets as the executors sent them, i.e. waypoints,
        structures or valves; ``valves``: valve -> state).
        Sets each goal's ``confirmed``; returns the achieved goals the world does
        not confirm (a warning line each)."""
        rec = {k: set(world.get(k) or ()) for k in ("imaged", "rock_sampled", "soil_sampled", "identified",
                                                     "inspected", "manipulated")}
        states = dict(world.get("valves") or {})
        bad = []
        with self.lock:
            for g in self.goals.values():
                mg = self.mission.goal(g.name)
                if g.type == "take-image":
                    ok = mg.waypoint in rec["imaged"]
                elif g.type == "take-rock-sample":
                    ok = mg.waypoint in rec["rock_sampled"]
                elif g.type == "take-soil-sample":
                    ok = mg.waypoint in rec["soil_sampled"]
                elif g.type == "identify-structure":   # records hold the target as sent
                    ok = bool({mg.structure, mg.waypoint} & rec["identified"])
                elif g.type == "inspect-valve":
                    ok = bool({mg.valve, mg.waypoint} & rec["inspected"])
                else:
                    ok = (bool({mg.valve, mg.waypoint} & rec["manipulated"])
                          and states.get(mg.valve, mg.state) == mg.state)
                g.confirmed = ok
                if g.status == ACHIEVED_S and ok is False:
                    bad.append(g.name)
                    self.emit("[mission] WARNING: goal %s (%s at %s) achieved by the plan, but the simulator's "
                              "world state does not record it" % (g.name, g.type, g.waypoint))
        return bad

    # -- samples -----------------------------------------------------------------
    def on_pose(self, robot: str, t: float, x: float, y: float, z: float) -> None:
        t += self.time_offset
        with self.lock:
            if self.finished_at is not None:
                return
            p = self.robots[robot].poses
            if p and ((p[-1][1] - x) ** 2 + (p[-1][2] - y) ** 2 + (p[-1][3] - z) ** 2) < self.min_pose_step ** 2:
                return
            p.append([round(t, 3), round(x, 2), round(y, 2), round(z, 2)])

    def on_status(self, robot: str, t: float, battery: float, odometer: float) -> None:
        t += self.time_offset
        with self.lock:
            if self.finished_at is not None:
                return
            r = self.robots[robot]
            if r.energy_start is None:
                r.energy_start, r.odometer_start = battery, odometer
            r.odometer = odometer
            if not r.energy or abs(r.energy[-1][1] - battery) > 1e-3 or t - r.energy[-1][0] > 30.0:
                r.energy.append([round(t, 3), round(battery, 3)])

    # -- persistence and report -------------------------------------------------
    def status_data(self) -> dict:
        return {"mission": self.mission.name, "time": self.now(), "coordination": self.coordination,
                "finished": self.ended, "fingerprint": self.fingerprint, "restarts": self.restarts,
                "goals": {g.name: dict({"robot": g.robot, "status": g.status, "time": g.time, "reason": g.reason,
                                        "type": g.type, "waypoint": g.waypoint},
                                       **({"reallocated_from": list(g.reallocated_from)} if g.reallocated_from
                                          else {}))
                          for g in self.goals.values()},
                "robots": {r.name: {"goals": list(r.goals), "plan_id": r.plan_id, "plan_ids": list(r.plan_ids),
                                    "lost": r.lost, "replans": r.replans,
                                    "achieved": [g.name for g in self.goals.values()
                                                 if g.robot == r.name and g.status == ACHIEVED_S]}
                           for r in self.robots.values()},
                "events": list(self.events)}

    def _persist(self) -> None:
        if self.status_path:
            atomic_write_json(self.status_path, self.status_data())
        self._changed()

    def _changed(self) -> None:
        if self.on_change is not None:
            self.on_change()

    def report_data(self) -> dict:
        """Everything :func:`dhrta.coordinator.report.write_report` needs (plain JSON types)."""
        with self.lock:
            m = self.mission
            robots = {}
            for r in self.robots.values():
                acts = sorted(r.actions.values(), key=lambda a: (a.start if a.start is not None else 1e18,
                                                                 a.plan_id, a.action_id))
                before = self.earlier.get(r.name) or {}
                executed = list(before.get("executed") or []) + [
                    {"name": a.name, "args": a.args, "start": a.start, "end": a.end,
                     "planned_start": a.planned_start, "duration": a.duration,
                     "status": a.status, "info": a.info, "plan_id": a.plan_id,
                     "action_id": a.action_id} for a in acts]
                ends = [a["end"] for a in executed if a.get("end") is not None]
                v = m.vehicle(r.name)
                e_used = None
                if r.energy_start is not None and r.energy:
                    # battery drawn: drops summed (recharges do not cancel use)
                    e_used = 0.0
                    prev = r.energy_start
                    for _, b in r.energy:
                        if b < prev:
                            e_used += prev - b
                        prev = b
                robots[r.name] = {
                    "capabilities": r.capabilities,
                    "goals": r.goals,
                    "goals_achieved": [g.name for g in self.goals.values()
                                       if g.robot == r.name and g.status == ACHIEVED_S],
                    "plan": r.plan,
                    "problem": r.problem_path,
                    "plan_status": r.plan_status,
                    "plan_message": r.plan_message,
                    "validation": r.validation,
                    "plan_makespan": max([a["start"] + a["duration"] for a in r.plan], default=0.0),
                    "planning_time": r.planning_time,
                    "dispatch_result": r.dispatch_result,
                    "dispatch_message": r.dispatch_message,
                    "makespan": max(ends, default=0.0),
                    "distance": (before.get("distance") if r.odometer is None else
                                 round(r.odometer - (r.odometer_start or 0.0) + (before.get("distance") or 0.0), 2)),
                    "energy_used": (before.get("energy_used") if e_used is None else
                                    round(e_used + (before.get("energy_used") or 0.0), 3)),
                    "energy_capacity": v.energy.capacity,
                    "lost": r.lost, "replans": r.replans + int(before.get("replans") or 0),
                    "plan_ids": list(r.plan_ids), "executed": executed,
                }
            goals = {g.name: {"type": g.type, "waypoint": g.waypoint, "robot": g.robot, "status": g.status,
                              "time_achieved": g.time if g.status == ACHIEVED_S else None,
                              "time": g.time, "reason": g.reason, "confirmed_by_sim": g.confirmed,
                              "reallocated_from": list(g.reallocated_from)}
                     for g in self.goals.values()}
            n_ach = self.count(ACHIEVED_S)
            dist = [x["distance"] for x in robots.values() if x["distance"] is not None]
            energy = [x["energy_used"] for x in robots.values() if x["energy_used"] is not None]
            totals = {"goals": len(goals), "achieved": n_ach, "failed": self.count(FAILED_S),
                      "unallocated": self.count(UNALLOCATED), "unachievable": self.count(UNACHIEVABLE),
                      "confirmed_by_sim": sum(1 for g in self.goals.values() if g.confirmed),
                      "open": len(goals) - n_ach - self.count(FAILED_S) - self.count(UNALLOCATED)
                      - self.count(UNACHIEVABLE),
                      "makespan": max([x["makespan"] for x in robots.values()], default=0.0),
                      "plan_makespan": max([x["plan_makespan"] for x in robots.values()], default=0.0),
                      "distance": round(sum(dist), 2), "energy_used": round(sum(energy), 3)}
            world = {
                "waypoints": {w.name: [w.x, w.y, w.z] for w in m.waypoints.values()},
                "structures": [{"name": s.name, "x": s.x, "y": s.y, "radius": s.radius,
                                "valves": [v.name for v in s.valves]} for s in m.structures],
                "docks": [{"name": d.name, "waypoint": d.waypoint} for d in m.docks],
                "surface_points": [{"name": s.name, "waypoint": s.waypoint} for s in m.surface_points],
                "starts": {v.name: [v.x, v.y, v.z] for v in m.vehicles},
            }
            return {
                "mission": m.name, "mission_file": os.path.abspath(m.source) if m.source else "",
                "complete": n_ach == len(goals),
                "goals": goals, "robots": robots, "totals": totals, "timing": dict(self.timing),
                "allocation": dict(self.allocation), "unreachable": dict(self.unreachable), "world": world,
                "coordination": self.coordination, "events": list(self.events), "restarts": self.restarts,
                "traces": {r.name: {"pose": list((self.earlier.get(r.name) or {}).get("pose") or []) + r.poses,
                                    "energy": list((self.earlier.get(r.name) or {}).get("energy") or []) + r.energy}
                           for r in self.robots.values()},
            }
