"""What both coordination modes share (no ROS inside): the mission run from the
distance matrices to the report, the failure injection and its schedule, and
the reading and repair of a robot's state in its knowledge base.

A :class:`Coordinator` talks to the fleet only through a
:class:`dhrta.coordinator.client.StackClient`; its bookkeeping is a
:class:`dhrta.coordinator.tracker.MissionTracker`.  The modes are its
subclasses: :class:`dhrta.coordinator.decentralised.DecentralisedCoordinator`
(DHRTA: allocate, every robot plans and runs its own goals, failures are local)
and :class:`dhrta.coordinator.centralised.CentralisedCoordinator` (the paper's
baseline: one plan for the fleet).  Use :func:`coordinator_for` to get the one a
mission asks for.
"""
from __future__ import annotations

import math
import os
import sys
import threading
import time
from typing import Callable, Dict, List, Optional, Tuple

from dhrta.coordinator.client import StackClient, StackUnavailable
from dhrta.coordinator.config import EXIT_INCOMPLETE, EXIT_OK, CoordinatorConfig
from dhrta.coordinator.recovery import (ACTION, KINDS, PLANNER, Dice, failure_schedule,
                                        load_status, resume_check, resume_state)
from dhrta.coordinator.report import summary_lines, write_report
from dhrta.coordinator.tracker import MissionTracker
from dhrta.mission.model import Mission
from dhrta.mission.pddl import TravelMatrix
from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, KnowledgeBaseUnavailable, Update

__all__ = ["Coordinator", "emit_stdout", "UNAVAILABLE"]

#: what a call into the fleet raises when a service does not answer
UNAVAILABLE = (StackUnavailable, KnowledgeBaseUnavailable)
#: a navigation cut short within this distance (m) of a waypoint leaves the robot at it
AT_WAYPOINT_M = 5.0


def emit_stdout(line: str) -> None:
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


class Coordinator:
    """One mission over the fleet behind ``client``; see the module doc.

    ``planners``: planner name -> planner (:func:`dhrta.planning.make_planner`),
    for the plans the coordinator makes itself (the centralised baseline)."""

    def __init__(self, cfg: CoordinatorConfig, mission: Mission, domain, client: StackClient,
                 emit: Callable[[str], None] = emit_stdout, planners: Optional[Callable] = None,
                 validator: Optional[Callable] = None):
        self.cfg = cfg
        self.mission = mission
        self.domain = domain
        self.client = client
        self.emit = emit
        self._planners = planners
        self._validator = validator
        self.matrices: Dict[str, TravelMatrix] = {}
        #: robots whose first dispatch call is still to go out (mission time stands still until then)
        self.start_pending: Optional[set] = None
        self.wall0 = time.monotonic()
        f = mission.failures
        self.dice = Dice(f.seed, f.replan_success, f.central_failure_probability)
        self.replan_attempts = cfg.replan_attempts if f.replan_attempts is None else f.replan_attempts
        self.flock = threading.RLock()
        self.dispatching: Dict[str, bool] = {}      # robot -> its dispatch call is running
        self.replan_wanted: Dict[str, str] = {}     # robot -> why it must replan (not a failure of its own)
        self.planner_failures: Dict[str, int] = {}  # robot -> injected planner-run failures pending
        self.schedule: List = []
        self.extra_wps: Dict[str, Tuple[float, float, float]] = {}   # where navigations were cut short
        os.makedirs(cfg.data_dir, exist_ok=True)
        status_path = os.path.join(cfg.data_dir, "goal_status.json")
        previous = load_status(status_path)      # before the tracker rewrites it
        self.resume_from = None
        self.previous_report: Optional[dict] = None
        self.archived = ""
        if previous is not None and (cfg.fresh or not cfg.resume):
            self.archived = self.archive_previous(status_path)
            emit("[mission] starting afresh; the previous run's status and report are in %s" % self.archived)
        elif previous is not None:
            resume_check(mission, previous, status_path)      # ResumeRefused: refused, nothing touched
            self.resume_from = resume_state(mission, previous)
            if self.resume_from is not None:
                self.previous_report = load_status(os.path.join(cfg.report_dir, "report.json"))
        self.tracker = MissionTracker(mission, client.now, emit, status_path, stopping=client.shutting_down)
        self.tracker.timing["planner"] = self.planner_name
        self.tracker.timing["planner_timeout_s"] = self.planner_timeout

    def check_plan(self, problem: Optional[str], plan_file: Optional[str]):
        """VAL's and kairos' verdicts on a plan before it is dispatched (a
        :class:`dhrta.planning.validate.ValidationResult`); a plan without its files is
        not valid."""
        if not problem or not plan_file:
            from dhrta.planning.validate import ValidationResult
            return ValidationResult(False, "no problem or plan file to check")
        if self._validator is None:
            from dhrta.planning.validate import validate_plan
            self._validator = validate_plan
        return self._validator(self.cfg.domain_path, problem, plan_file)

    def archive_previous(self, status_path: str) -> str:
        """Move the previous run's goal status file and report into
        ``data_dir/previous/<n>/`` (a fresh start never overwrites them)."""
        import shutil
        base = os.path.join(self.cfg.data_dir, "previous")
        n = 1
        while os.path.exists(os.path.join(base, str(n))):
            n += 1
        dest = os.path.join(base, str(n))
        os.makedirs(dest)
        shutil.move(status_path, os.path.join(dest, "goal_status.json"))
        if os.path.isdir(self.cfg.report_dir):
            shutil.move(self.cfg.report_dir, os.path.join(dest, "report"))
        return dest

    @property
    def planners(self) -> Callable:
        """Planner name -> planner (imported on first use: only the centralised mode plans here)."""
        if self._planners is None:
            from dhrta.planning import make_planner
            self._planners = make_planner
        return self._planners

    @property
    def planner_name(self) -> str:
        return self.cfg.planner or self.mission.planning.planner

    @property
    def planner_timeout(self) -> float:
        return self.cfg.timeout or self.mission.planning.timeout

    @property
    def ls(self):
        """The lock-step counter (:mod:`dhrta.util.lockstep`) the client reports through."""
        return self.client.lockstep

    # -- the mission ---------------------------------------------------------------
    def run(self) -> int:
        """The whole mission; the node's exit status (every goal achieved or not)."""
        tr = self.tracker
        # no mission time passes before every robot's first dispatch call went out
        # (release_start_hold), so mission time 0 is every plan's time 0 at any speed
        self.ls.hold_on()
        self.start_pending = None
        if self.resume_from is not None:
            # stop what the previous coordinator left running before anything else: every
            # robot then waits, in the state its knowledge base records, for its new plan
            for v in self.mission.vehicles:
                if v.name not in self.resume_from.lost and self.resume_from.open_goals.get(v.name):
                    self.cancel_dispatch(v.name)
        try:
            t = time.monotonic()
            self.distance_matrices()
            tr.timing["distance_matrix_s"] = round(time.monotonic() - t, 3)
            self.execute()
        except (RuntimeError, ValueError, KeyError) as exc:
            # reported, the goals still open failed, and the report written all the same
            self.emit("[mission] ERROR: %s: %s" % (type(exc).__name__, exc))
            for g in tr.open_goals():
                tr.goal_failed(g, tr.goals[g].robot, "coordinator error: %s" % exc)
        with self.flock:
            if self.start_pending is not None or self.ls.ack().hold:
                self.start_pending = set()
        self.release_start_hold(None)
        interrupted = self.client.shutting_down()
        tr.finish(interrupted)
        self.confirm_with_world()
        tr.timing["total_wall_s"] = round(time.monotonic() - self.wall0, 3)
        tr.timing["execution_sim_s"] = tr.finished_at
        data = tr.report_data()
        paths = write_report(data, self.cfg.report_dir, plots_first=not interrupted, plots=self.cfg.plots)
        for line in summary_lines(data):
            self.emit("[mission] " + line)
        self.emit("[mission] report: %s" % paths["report"])
        return EXIT_OK if data["complete"] and not interrupted else EXIT_INCOMPLETE

    def execute(self) -> None:
        """Plan and execute the mission (the mode's own flow)."""
        raise NotImplementedError

    def distance_matrices(self) -> None:
        names = self.mission.relevant_waypoints()
        pts = [self.mission.waypoints[n].position for n in names]
        for v in self.mission.vehicles:
            m = self.client.distance_matrix(v.name, names, pts, self.cfg.distance_time_budget)
            self.matrices[v.name] = m
            bad = m.unreachable()
            self.tracker.unreachable[v.name] = [list(p) for p in bad]
            if bad:
                self.emit("[mission] %s: %d unreachable pairs, e.g. %s" % (
                    v.name, len(bad), ", ".join("%s->%s" % p for p in bad[:5])))

    def confirm_with_world(self) -> None:
        """Cross-check the goals with the simulator's world state (skipped when it does not answer)."""
        try:
            world = self.client.world_state()
        except UNAVAILABLE as exc:
            self.emit("[mission] world state not checked: %s" % exc)
            return
        self.tracker.confirm_with_world(world)

    # -- dispatch --------------------------------------------------------------------
    def release_start_hold(self, robot: Optional[str]) -> None:
        """``robot`` has sent its first dispatch call (or will not): when every robot
        of the first dispatch has, mission time may start."""
        with self.flock:
            if self.start_pending is None:
                return
            self.start_pending.discard(robot)
            if not self.start_pending:
                self.start_pending = None
                self.ls.hold_off()

    def settle_dispatch_answer(self, robot: str) -> None:
        """The answer of ``robot``'s last dispatch call has been reacted to (lock-step)."""
        resp = self.client.dispatch_channel(robot) + "/response"
        self.ls.settle({resp: self.ls.snapshot().get(resp, 0)})

    def dispatch(self, robot: str) -> Tuple[bool, str, Optional[str]]:
        """Run the robot's plan through its dispatcher (blocks until it ends):
        (ok, message, the replanning reason a reallocation asked for meanwhile or None)."""
        with self.flock:
            self.dispatching[robot] = True
            self.replan_wanted.pop(robot, None)
        # lock-step: the call is a work message to the dispatcher, its answer one to us,
        # handled when this robot's thread calls again or ends (finish_robot); until
        # then the simulator's clock stands (a replan takes no mission time)
        srv = self.client.dispatch_channel(robot)
        self.ls.declare([srv + "/response"])
        self.ls.settle({srv + "/response": self.ls.snapshot().get(srv + "/response", 0)}, sending=srv + "/request")
        self.release_start_hold(robot)
        try:
            ok, msg = self.client.dispatch(robot)
        except UNAVAILABLE as exc:
            ok, msg = False, str(exc)
        self.ls.receive(srv + "/response")
        with self.flock:
            self.dispatching[robot] = False
            wanted = self.replan_wanted.pop(robot, None)
        return ok, msg, wanted

    def cancel_dispatch(self, robot: str) -> None:
        try:
            self.client.cancel_dispatch(robot)
        except UNAVAILABLE as exc:
            self.emit("[mission] robot %s: cancel_dispatch failed: %s" % (robot, exc))

    def is_lost(self, robot: str) -> bool:
        """The robot is out of the mission: lost already, or its vehicle stopped for good
        (the simulator says so; asked after a dispatch that failed)."""
        if self.tracker.robots[robot].lost:
            return True
        try:
            ev = self.client.vehicle_lost(robot)
        except UNAVAILABLE:
            ev = None
        if ev is None:
            return False
        self.tracker.robot_lost(robot, ev.reason)
        return True

    # -- failures -------------------------------------------------------------------
    def inject(self, robot: str, kind: str, reason: str) -> Tuple[bool, str]:
        """Break something on purpose (the inject_failure service and the mission's schedule)."""
        tr = self.tracker
        if robot not in tr.robots:
            return False, "unknown robot %r" % robot
        if kind not in KINDS:
            return False, "kind must be one of %s, got %r" % (", ".join(KINDS), kind)
        if tr.robots[robot].lost:
            return False, "robot %s is lost already" % robot
        if kind == PLANNER:
            with self.flock:
                self.planner_failures[robot] = self.planner_failures.get(robot, 0) + 1
            tr.event("planner-failure-injected", robot, reason)
            return True, "the next planner run of %s fails" % robot
        if kind == ACTION:
            with self.flock:
                running = self.dispatching.get(robot, False)
            if not running:
                tr.event("action-failure-ignored", robot, "not executing a plan (%s)" % reason)
                return False, "robot %s is not executing a plan" % robot
            tr.event("action-failure", robot, reason)
            self.on_action_failure(robot)
            return True, "the running action of %s fails" % robot
        return self.lose_vehicle(robot, reason)

    def lose_vehicle(self, robot: str, reason: str) -> Tuple[bool, str]:
        try:
            self.client.fail_vehicle(robot, reason)
        except UNAVAILABLE as exc:
            return False, "/sim/fail_vehicle: %s" % exc
        self.tracker.robot_lost(robot, reason)
        with self.flock:
            running = self.dispatching.get(robot, False)
        self.on_vehicle_lost(robot, reason, running)
        return True, "vehicle %s lost" % robot

    def on_action_failure(self, robot: str) -> None:
        """An action failure was injected into ``robot``'s running plan."""
        self.cancel_dispatch(robot)

    def on_vehicle_lost(self, robot: str, reason: str, running: bool) -> None:
        """``robot``'s vehicle was failed on purpose; ``running``: its dispatch is running."""
        raise NotImplementedError

    def schedule_failures(self) -> None:
        """The mission's failure schedule, fired from a thread at its mission times."""
        tr = self.tracker
        ends = {n: max([a["start"] + a["duration"] for a in r.plan], default=0.0) for n, r in tr.robots.items()}
        span = max(ends.values(), default=0.0)
        # random action failures hit only robots whose plan runs at that time
        self.schedule = failure_schedule(self.mission.failures, [v.name for v in self.mission.vehicles], span, ends)
        if not self.schedule:
            return
        tr.allocation["failure_schedule"] = [{"at": round(f.at, 3), "kind": f.kind, "robot": f.robot}
                                             for f in self.schedule]
        self.emit("[mission] failure schedule: %s" % ", ".join("%s %s at %.1f s" % (f.kind, f.robot, f.at)
                                                               for f in self.schedule))

        def fire():
            started = threading.Event()
            while tr.t0 is None and not self.client.shutting_down():
                started.wait(0.05)      # execution has not started: no mission time yet
            for f in self.schedule:
                if not self.client.wait_until(tr.t0 + f.at) or tr.done():
                    return
                ok, msg = self.inject(f.robot, f.kind, "scheduled %s failure at %.1f s" % (f.kind, f.at))
                self.emit("[mission] scheduled %s failure of %s: %s" % (f.kind, f.robot, msg))
                self.client.clock_reacted()
        threading.Thread(target=fire, name="failures", daemon=True).start()

    # -- a robot's state in its knowledge base ---------------------------------------------
    def kb_facts(self, robot: str) -> Optional[List[Tuple[str, ...]]]:
        """The robot's true propositions, or None when its knowledge base does not answer."""
        try:
            return [(k.attribute_name,) + tuple(k.args()) for k in self.client.knowledge_base(robot).propositions()]
        except UNAVAILABLE:
            return None

    def achieved_in_kb(self, robot: str) -> List[str]:
        """Goals of the robot whose atom already holds in its knowledge base are
        achieved (e.g. while the coordinator was down); returns those still open."""
        tr = self.tracker
        facts = self.kb_facts(robot)
        if facts is not None:
            held = set(tuple(f) for f in facts)
            for g in tr.open_goals(robot):
                if tr.goals[g].atom in held:
                    tr.goal_achieved(g, robot)
        return tr.open_goals(robot)

    def robot_kb_state(self, robot: str):
        """(waypoint, energy, data, valve states) from the robot's knowledge base."""
        kb = self.client.knowledge_base(robot)
        props = [(k.attribute_name,) + tuple(k.args()) for k in kb.propositions()]
        at = [p[2] for p in props if p[0] == "at" and len(p) == 3 and p[1] == robot]
        fl = {(k.attribute_name,) + tuple(k.args()): k.function_value for k in kb.functions()}
        valves = {p[1]: p[2] for p in props if p[0] == "valve_in_state" and len(p) == 3}
        return (at[0] if at else ""), fl.get(("energy", robot)), fl.get(("data", robot)), valves

    def prepare_replan(self, robot: str) -> None:
        """Before replanning after a cancelled or failed action: wait until the
        failed action's effects are back in the knowledge base (the robot is
        ``available``); a navigation cut short leaves the robot at no waypoint,
        so it is put at the waypoint nearest to its real pose (its executor
        plans the next leg from the real pose)."""
        try:
            kb = self.client.knowledge_base(robot)
            if robot not in [n for n, _ in kb.instances()]:
                return          # its knowledge base holds nothing of it (no plan was ever given to it)
            end = time.monotonic() + 5.0
            while True:
                props = [(k.attribute_name,) + tuple(k.args()) for k in kb.propositions()]
                if ("available", robot) in props or time.monotonic() > end or self.client.shutting_down():
                    break
                time.sleep(0.1)
            ups = []
            if ("available", robot) not in props:
                ups.append(Update(ADD_KNOWLEDGE, Knowledge.fact("available", [robot])))
            if not any(p[0] == "at" and len(p) == 3 and p[1] == robot for p in props):
                wps = [n for n, t in kb.instances("waypoint") if n in self.positions()]
                if wps:
                    ups += self.position_updates(robot, wps, props)
            ups += self.valve_updates(robot, props)
            if ups:
                ok, msg = kb.update_array(ups)
                if not ok:
                    self.emit("[mission] robot %s: knowledge base refused its state: %s" % (robot, msg))
        except UNAVAILABLE as exc:
            self.emit("[mission] robot %s: knowledge base unavailable: %s" % (robot, exc))

    def valve_updates(self, robot: str, props) -> List[Update]:
        """A valve turn cut short leaves its valve in no state in the knowledge base
        (the turn deletes the old state at start, adds the new one at end): the
        state the simulator records for it."""
        valves = {p[1] for p in props if p[0] == "valve_at" and len(p) == 2}
        known = {p[1] for p in props if p[0] == "valve_in_state" and len(p) == 3}
        missing = [v for v in self.mission.valves() if v.waypoint in valves - known]
        if not missing:
            return []
        try:
            states = self.client.world_state().get("valves") or {}
        except UNAVAILABLE as exc:
            self.emit("[mission] robot %s: valve state unknown: %s" % (robot, exc))
            return []
        ups = []
        for v in missing:
            st = states.get(v.name)
            if st in ("open", "closed"):
                ups.append(Update(ADD_KNOWLEDGE, Knowledge.fact("valve_in_state", [v.waypoint, "valve_" + st])))
                self.tracker.event("valve-state", robot, "valve %s at %s is %s (the simulator's record)"
                                   % (v.name, v.waypoint, st))
        return ups

    def last_pose(self, robot: str) -> Tuple[float, float, float]:
        p = self.tracker.robots[robot].poses
        if p:
            return (p[-1][1], p[-1][2], p[-1][3])
        return self.mission.vehicle(robot).position

    def positions(self) -> Dict[str, Tuple[float, float, float]]:
        out = {n: w.position for n, w in self.mission.waypoints.items()}
        out.update(self.extra_wps)
        return out

    def position_updates(self, robot: str, wps: List[str], props) -> List[Update]:
        """Where a navigation cut short left the robot: the waypoint there when it
        is within reach of one (5 m), else a new waypoint at its real pose with
        straight-line distances to the others."""
        pos = self.last_pose(robot)
        where = self.positions()
        near = min(wps, key=lambda w: math.dist(where[w], pos))
        if math.dist(where[near], pos) <= AT_WAYPOINT_M:
            self.tracker.event("position", robot, "navigation cut short at %s" % near)
            return [Update(ADD_KNOWLEDGE, Knowledge.fact("at", [robot, near]))]
        with self.flock:
            name = "%s_here%d" % (robot, len(self.extra_wps) + 1)
            self.extra_wps[name] = tuple(round(x, 2) for x in pos)
        ups = [Update(ADD_KNOWLEDGE, Knowledge.instance(name, "waypoint")),
               Update(ADD_KNOWLEDGE, Knowledge.fact("at", [robot, name]))]
        docks = [p[1] for p in props if p[0] == "recharge_at" and len(p) == 2 and p[1] in where]
        for w in wps:
            d = max(0.1, round(math.dist(where[w], pos), 1))
            ups.append(Update(ADD_KNOWLEDGE, Knowledge.function("distance", [name, w], d)))
            ups.append(Update(ADD_KNOWLEDGE, Knowledge.function("distance", [w, name], d)))
        ups.append(Update(ADD_KNOWLEDGE, Knowledge.function(
            "dock_distance", [name], min([round(math.dist(where[w], pos), 1) for w in docks], default=0.0))))
        self.tracker.event("position", robot, "navigation cut short: new waypoint %s at (%.1f, %.1f, %.1f)"
                           % ((name,) + tuple(pos)))
        return ups


def coordinator_for(cfg: CoordinatorConfig, mission: Mission, domain, client: StackClient,
                    emit: Callable[[str], None] = emit_stdout, planners: Optional[Callable] = None,
                    validator: Optional[Callable] = None) -> Coordinator:
    """The coordinator of the mission's ``coordination`` mode."""
    if mission.coordination == "centralised":
        from dhrta.coordinator.centralised import CentralisedCoordinator as cls
    else:
        from dhrta.coordinator.decentralised import DecentralisedCoordinator as cls
    return cls(cfg, mission, domain, client, emit, planners, validator)
