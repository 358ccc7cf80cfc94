"""The decentralised mission flow (DHRTA; no ROS inside).

1. Goal Allocation over the fleet; every robot with goals gets its problem in
   its own knowledge base (:func:`dhrta.mission.pddl.robot_problem`);
2. every robot plans on its own stack, all in parallel (a thread each), then
   every robot executes its own plan at once;
3. an action failure makes only that robot replan from its knowledge base (which
   holds what it achieved), up to ``replan_attempts`` times, each succeeding
   with the mission's ``replan_success``; the others go on;
4. a lost vehicle's open goals are reallocated by Goal Allocation from the
   others' current state (:func:`dhrta.coordinator.recovery.reallocation_request`),
   and only the robots that gain goals replan; so are the goals of a robot that
   cannot plan them (no plan, a plan the validators reject, its stack does not
   answer), which then gets no goals again;
5. a robot whose plan fails (no plan, a plan the validators reject) while it has
   several goals first isolates the goals that make it fail, by bisecting its goal
   set (:func:`dhrta.coordinator.recovery.isolate_goals`): it keeps and runs the
   goals it can plan, and only the culprits are reallocated (never back to a
   robot that could not plan them) or named unachievable;
6. resume: a restarted coordinator keeps the goals achieved before, each running
   robot's dispatch is cancelled, its knowledge base keeps only its open goals,
   and it replans from its current state.
"""
from __future__ import annotations

import dataclasses
import math
import os
import threading
import time
from typing import Dict, List, Optional, Tuple

from dhrta.coordinator.core import AT_WAYPOINT_M, UNAVAILABLE, Coordinator
from dhrta.coordinator.recovery import (RobotSnapshot, extension_updates, isolate_goals, new_goals_from_response,
                                        reallocation_request)
from dhrta.mission.pddl import problem_text, robot_problem
from dhrta.pddl.writer import atomic_write
from dhrta.rosplan.kb import (ADD_GOAL, ADD_KNOWLEDGE, REMOVE_GOAL, REMOVE_KNOWLEDGE, Knowledge, Update,
                              updates_from_problem)

__all__ = ["DecentralisedCoordinator"]

#: wall time the search for the goals that sink a robot's plan may take, in planning budgets
ISOLATION_BUDGETS = 3.0


class DecentralisedCoordinator(Coordinator):
    """See the module doc."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.allocation: Dict[str, List[str]] = {}
        self.active: Dict[str, bool] = {}           # robot -> its dispatch thread is running
        self.handled_lost: set = set()
        self.unplannable: set = set()               # robots that gave their goals away: they could not plan
        self.cannot_plan: List[Tuple[str, str]] = []   # (robot, why) found before the dispatch starts
        #: robot -> [(goal, why)] its last planning isolated as what made its plan fail
        self.isolated: Dict[str, List[Tuple[str, str]]] = {}
        self.refused: Dict[str, set] = {}           # goal -> robots that could not plan it
        self.cannot_plan_goals: List[str] = []      # robots whose first plan left isolated goals out
        self.threads: List[threading.Thread] = []

    def execute(self) -> None:
        tr = self.tracker
        if self.resume_from is not None:
            planned = self.resume()
        else:
            t = time.monotonic()
            self.allocate()
            tr.timing["allocation_s"] = round(time.monotonic() - t, 3)
            t = time.monotonic()
            loaded = self.load_knowledge_bases()
            tr.timing["kb_load_s"] = round(time.monotonic() - t, 3)   # includes waiting for the stacks
            t = time.monotonic()
            planned = self.plan_all(loaded)
            tr.timing["planning_s"] = round(time.monotonic() - t, 3)
        self.schedule_failures()
        t = time.monotonic()
        self.dispatch_all(planned)
        tr.timing["execution_wall_s"] = round(time.monotonic() - t, 3)

    # -- allocation and loading ---------------------------------------------------------
    def allocate(self) -> None:
        m = self.mission
        res = self.client.allocate(m, self.matrices, [v.name for v in m.vehicles], [g.name for g in m.goals], [])
        if not res.success:
            raise RuntimeError("goal allocation failed: %s" % res.message)
        self.allocation = {r: list(gs) for r, gs in res.allocations.items()}
        for v in m.vehicles:
            self.allocation.setdefault(v.name, [])
        for note in res.notes:
            self.emit("[mission] note: %s" % note)
        info = dict(res.info)
        info["unallocated"] = dict(res.unallocated)
        self.tracker.set_allocation(self.allocation, res.unallocated, info)
        for r, gs in self.allocation.items():
            self.emit("[mission] allocation: %s <- %s" % (r, " ".join(gs) or "(nothing)"))

    def load_knowledge_bases(self) -> List[str]:
        """Load every robot with goals; returns those loaded.  A robot whose knowledge
        base is missing or refuses the state fails its own goals only."""
        loaded = []
        for robot, goals in self.allocation.items():
            if not goals:
                continue
            prob = robot_problem(self.mission, robot, goals, self.matrices)
            d = os.path.join(self.cfg.data_dir, robot)
            os.makedirs(d, exist_ok=True)
            atomic_write(os.path.join(d, "initial_problem.pddl"), problem_text(prob))
            self.tracker.robots[robot].problem_path = os.path.join(d, "initial_problem.pddl")
            try:
                kb = self.client.knowledge_base(robot)
                kb.clear()
                ok, msg = kb.update_array(updates_from_problem(self.domain, prob))
                why = "" if ok else "refused the mission state: %s" % msg
            except UNAVAILABLE as exc:
                why = str(exc)
            if why:
                self.tracker.set_plan(robot, [], None, False, "knowledge base of %s: %s" % (robot, why),
                                      fail_goals=False)
                self.cannot_plan.append((robot, "its knowledge base: %s" % why))
            else:
                loaded.append(robot)
        return loaded

    # -- planning ---------------------------------------------------------------------
    def plan_once(self, robot: str) -> Tuple[bool, str, List[dict], bool]:
        """One problem generation -> planning -> parsing -> validation cycle on the
        robot's stack: (ok, message, plan, the stack did not answer)."""
        try:
            res = self.client.plan(robot, self.planner_name)
        except UNAVAILABLE as exc:
            return False, str(exc), [], True
        if res.ok:
            v = self.check_plan(res.problem_path, res.plan_path)
            self.tracker.set_validation(robot, v.to_json())
            if not v.valid:
                return False, "plan rejected by validation: %s" % v.message, [], False
        return res.ok, res.message, list(res.actions), False

    def plan_robot(self, robot: str) -> Tuple[bool, str, List[dict], float]:
        """Plan the robot's open goals; (ok, message, plan, wall s).  When the plan
        fails for a reason of the planner (not a stack that does not answer) and the
        robot has several goals, the goals that make it fail are isolated: the robot
        keeps a plan for the others, and ``self.isolated[robot]`` lists the culprits
        (the caller gives them away)."""
        t = time.monotonic()
        good, msg, plan, down = self.plan_once(robot)
        goals = self.tracker.open_goals(robot)
        with self.flock:
            self.isolated.pop(robot, None)
        if good or down or len(goals) < 2 or self.client.shutting_down():
            return good, msg, plan, time.monotonic() - t
        self.tracker.event("isolating", robot, "its plan for %d goals failed (%s): bisecting its goal set"
                           % (len(goals), msg))
        last = {}
        # a planner that times out on every part would make the search cost many budgets
        deadline = time.monotonic() + ISOLATION_BUDGETS * max(1.0, float(self.planner_timeout or 0.0))

        def attempt(subset: List[str], final: bool = False) -> Tuple[bool, str]:
            if self.client.shutting_down():
                return False, "shutting down"
            if time.monotonic() > deadline and not final:
                return False, "not isolated: the search had %g planning budgets" % ISOLATION_BUDGETS
            self.set_kb_goals(robot, subset)
            ok, why, actions, _ = self.plan_once(robot)
            last["plan"], last["goals"] = (actions if ok else None), list(subset)
            return ok, why

        try:
            kept, culprits, tries = isolate_goals(goals, attempt, first_failure=msg)
            if kept and last.get("goals") != kept:
                # the stack's current plan must be the one for the kept goals
                ok, why = attempt(kept, final=True)
                if not ok:
                    culprits += [(g, why) for g in kept]
                    kept = []
            if not kept:
                self.set_kb_goals(robot, goals)
        except UNAVAILABLE + (RuntimeError,) as exc:
            return False, "%s (isolating the culprit goal failed: %s)" % (msg, exc), [], time.monotonic() - t
        if not kept:
            self.tracker.event("isolated", robot, "no goal of it can be planned (%d tries)" % tries)
            return False, msg, [], time.monotonic() - t
        with self.flock:
            self.isolated[robot] = culprits
        self.tracker.event("isolated", robot, "%s made its plan fail (%d tries); it keeps %s" % (
            "; ".join("%s: %s" % c for c in culprits), tries, " ".join(kept)))
        return True, "%d actions for %d of its %d goals (%s given away)" % (
            len(last["plan"]), len(kept), len(goals), " ".join(g for g, _ in culprits)), last["plan"], \
            time.monotonic() - t

    def set_kb_goals(self, robot: str, goals: List[str]) -> None:
        """Make ``goals`` the robot's knowledge-base goals (RuntimeError when refused)."""
        kb = self.client.knowledge_base(robot)
        want = [self.mission.goal(g).atom for g in goals]
        have = {(k.attribute_name,) + tuple(k.args()): k for k in kb.goals()}
        ups = [Update(REMOVE_GOAL, k) for a, k in have.items() if a not in want]
        ups += [Update(ADD_GOAL, Knowledge.fact(a[0], list(a[1:]))) for a in want if a not in have]
        if ups:
            ok, why = kb.update_array(ups)
            if not ok:
                raise RuntimeError("knowledge base of %s refused its goals: %s" % (robot, why))

    def give_away(self, robot: str) -> None:
        """Reallocate the goals :meth:`plan_robot` isolated as making ``robot``'s
        plan fail, never to a robot that could not plan them already."""
        with self.flock:
            culprits = self.isolated.pop(robot, [])
            groups: Dict[frozenset, List[str]] = {}
            for g, _ in culprits:
                self.refused.setdefault(g, set()).add(robot)
                groups.setdefault(frozenset(self.refused[g]), []).append(g)
        for refused, goals in groups.items():
            why = "; ".join("%s: %s" % c for c in culprits if c[0] in goals)
            self.reallocate(robot, "could not plan it (%s)" % why, goals=goals, exclude=refused)

    def plan_all(self, robots: List[str]) -> List[str]:
        """Plan ``robots`` in parallel (a thread each); returns those with a plan."""
        results: Dict[str, Tuple] = {}
        threads = [threading.Thread(target=lambda r=r: results.__setitem__(r, self.plan_robot(r)),
                                    name="plan-" + r, daemon=True) for r in robots]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        ok = []
        for r in robots:
            good, msg, plan, dt = results[r]
            self.tracker.set_plan(r, plan, round(dt, 3), good, msg, fail_goals=False)
            if not good:
                self.cannot_plan.append((r, msg))
            elif self.isolated.get(r):
                self.cannot_plan_goals.append(r)
            self.emit("[mission] planning %s: %s in %.2f s" % (r, msg if good else "FAILED: " + msg, dt))
            if good:
                ok.append(r)
        self.tracker.timing["planning_per_robot"] = {r: round(results[r][3], 3) for r in robots}
        return ok

    def replan_robot(self, robot: str) -> Tuple[bool, str, bool]:
        """Replan one robot from its knowledge base (its current state and the goals
        still in it): the same generate -> plan -> parse cycle; the plan is recorded.
        (ok, message, the robot cannot plan: not a failure the mission injects)."""
        self.prepare_replan(robot)
        if not self.achieved_in_kb(robot):
            return True, "every goal already holds", False
        with self.flock:
            injected = self.planner_failures.get(robot, 0) > 0
            if injected:
                self.planner_failures[robot] -= 1
        if injected or not self.dice.replan_succeeds():
            why = "planner run failed (%s)" % ("injected" if injected else "replan_success %g"
                                               % self.mission.failures.replan_success)
            self.tracker.event("planner-failure", robot, why)
            return False, why, False
        good, msg, plan, dt = self.plan_robot(robot)
        if good:
            self.tracker.set_plan(robot, plan, round(dt, 3), True, "replanned: " + msg)
            self.give_away(robot)
        else:
            self.tracker.event("planner-failure", robot, msg)
        return good, msg, not good

    # -- execution ----------------------------------------------------------------------
    def dispatch_all(self, robots: List[str]) -> None:
        with self.flock:
            self.start_pending = set(robots)
        if not robots:
            self.release_start_hold(None)
        self.tracker.start()
        with self.flock:    # before any reallocation looks at who runs
            for r in robots:
                self.active[r] = True
        # goals isolated out of a robot's first plan move before anyone dispatches, so
        # that robot's end never finds them still its own; a robot gaining some replans first
        for r in self.cannot_plan_goals:
            self.give_away(r)
        self.cannot_plan_goals = []
        with self.flock:
            first = {r: self.replan_wanted.pop(r, None) is not None for r in robots}
        threads = [threading.Thread(target=self.dispatch_robot, args=(r, first[r]), name="dispatch-" + r,
                                    daemon=True) for r in robots]
        for th in threads:
            self.start_thread(th)
        for r, why in self.cannot_plan:
            self.start_thread(threading.Thread(target=self.give_up_planning, args=(r, why),
                                               name="reallocate-" + r, daemon=True))
        self.cannot_plan = []
        self.wait_for_threads()

    def start_thread(self, th: threading.Thread) -> None:
        with self.flock:
            self.threads.append(th)
        th.start()

    def wait_for_threads(self) -> None:
        """Until every dispatch and reallocation thread has ended (they start more as they run)."""
        while True:
            with self.flock:
                alive = [th for th in self.threads if th.is_alive()]
            if not alive:
                return
            for th in alive:
                th.join()

    def dispatch_robot(self, robot: str, replan_first: bool = False) -> None:
        """One robot's thread: dispatch, and replan after its own failures (up to
        ``replan_attempts``) or when a reallocation gives it goals."""
        tr = self.tracker
        attempts = 0
        ok, msg = False, ""
        with self.flock:
            self.active[robot] = True
        while not self.client.shutting_down():
            if replan_first:
                replan_first = False
                good, pmsg, unable = self.replan_robot(robot)
                if good and not tr.open_goals(robot):     # nothing left to do
                    if self.finish_robot(robot, True, pmsg):
                        return
                    replan_first = True
                    continue
                if not good:
                    ok, msg = False, "replanning failed: %s" % pmsg
                    if attempts >= self.replan_attempts and unable:
                        self.give_up_planning(robot, pmsg)       # its goals go to the others
                    if attempts >= self.replan_attempts:
                        if self.finish_robot(robot, ok, msg):
                            return
                        replan_first = True
                        continue
                    attempts += 1
                    replan_first = True
                    continue
            ok, msg, wanted = self.dispatch(robot)
            if tr.robots[robot].lost or (not ok and self.is_lost(robot)):
                self.handle_lost(robot, msg)
                self.finish_robot(robot, False, msg, lost=True)
                return
            if wanted is not None:                 # new goals (a reallocation): not its own failure
                self.emit("[mission] robot %s: replanning: %s" % (robot, wanted))
                replan_first = True
                continue
            if ok or attempts >= self.replan_attempts:
                if self.finish_robot(robot, ok, msg):
                    return
                replan_first = True                # it gained goals meanwhile
                continue
            attempts += 1
            tr.robots[robot].replans += 1
            tr.event("replan", robot, "attempt %d after: %s" % (attempts, msg))
            replan_first = True
        self.finish_robot(robot, ok, msg, lost=True)

    def finish_robot(self, robot: str, ok: bool, msg: str, lost: bool = False) -> bool:
        """End the robot's thread unless a reallocation gave it goals meanwhile
        (then False: replan).  Atomic with :meth:`handle_lost`'s check."""
        facts = self.kb_facts(robot)
        with self.flock:
            if not lost and self.replan_wanted.pop(robot, None) is not None and not self.tracker.robots[robot].lost:
                return False
            self.active[robot] = False
            self.tracker.robot_finished(robot, ok, msg, facts)
            self.settle_dispatch_answer(robot)
            self.release_start_hold(robot)
            return True

    # -- a lost vehicle ---------------------------------------------------------------
    def on_vehicle_lost(self, robot: str, reason: str, running: bool) -> None:
        if running:
            self.cancel_dispatch(robot)     # its thread reallocates when the dispatch returns
        else:
            self.start_thread(threading.Thread(target=self.handle_lost, args=(robot, reason),
                                               name="reallocate-" + robot, daemon=True))

    def snapshot(self, robot: str) -> RobotSnapshot:
        tr = self.tracker
        open_goals = tr.open_goals(robot)
        if open_goals:       # GA continues from where the robot will be after its own goals
            wp = self.mission.goal(open_goals[-1]).waypoint
        else:
            pos = self.last_pose(robot)
            wp = min(self.mission.relevant_waypoints(), key=lambda w: math.dist(self.mission.waypoints[w].position, pos))
        rest = sum(self.mission.goal(g).duration for g in open_goals)
        return RobotSnapshot(robot, self.mission.waypoints[wp].position, wp, tr.now() + rest, 0.0,
                             open_goals, tr.robots[robot].lost)

    def handle_lost(self, robot: str, why: str) -> None:
        """Reallocate the lost robot's open goals (Goal Allocation from the others'
        current state); the robots that gain goals replan."""
        with self.flock:
            if robot in self.handled_lost:
                return
            self.handled_lost.add(robot)
        self.tracker.robot_lost(robot, why)
        self.reallocate(robot, "was lost")

    def give_up_planning(self, robot: str, why: str) -> None:
        """``robot`` cannot plan its goals: they are reallocated as a lost robot's
        are, and it is given none again (its vehicle is fine, it just idles)."""
        with self.flock:
            if robot in self.unplannable or self.tracker.robots[robot].lost:
                return
            self.unplannable.add(robot)
        self.tracker.event("cannot-plan", robot, why)
        self.reallocate(robot, "could not plan it (%s)" % why)

    def reallocate(self, robot: str, cause: str, goals: Optional[List[str]] = None, exclude=()) -> None:
        """Give ``robot``'s open goals (only ``goals`` when given) to the capable robots
        still running but those of ``exclude`` (Goal Allocation from their current
        state); the robots that gain goals replan."""
        tr = self.tracker
        if self.client.shutting_down():
            # the stack going down is no robot's failure: its goals stay open (a restart retries them)
            tr.event("reallocation", robot, "not done: shutting down (its goals stay open)")
            return
        with tr.lock:
            snaps = {v.name: self.snapshot(v.name) for v in self.mission.vehicles}
            with self.flock:
                for r in self.unplannable | set(exclude):   # no goals to a robot that could not plan them
                    if r != robot:
                        snaps[r] = dataclasses.replace(snaps[r], lost=True)
            if goals is not None:
                snaps[robot] = dataclasses.replace(snaps[robot], goals=list(goals))
            statuses = {g: s.status for g, s in tr.goals.items()}
        req = reallocation_request(self.mission, statuses, snaps, robot, cause)
        allocations: Dict[str, List[str]] = {}
        unalloc: Dict[str, str] = {}
        if req.to_reallocate:
            try:
                res = self.client.allocate(self.mission, self.matrices, req.robots, req.goals, req.initial_state)
                if res.success:
                    allocations, unalloc = res.allocations, res.unallocated
                else:
                    unalloc = {g: "reallocation failed: %s" % res.message for g in req.to_reallocate}
            except UNAVAILABLE as exc:
                unalloc = {g: "reallocation failed: %s" % exc for g in req.to_reallocate}
        gains, unach = new_goals_from_response(req, allocations, unalloc)
        tr.event("reallocation", robot, "; ".join("%s <- %s" % (r, " ".join(g)) for r, g in gains.items())
                 or "nothing to reallocate")
        for g, reason in unach.items():
            tr.goal_unachievable(g, reason)
        for r, goals in gains.items():
            tr.reassign(goals, r)
            if not self.add_goals(r, goals):
                continue
            with self.flock:
                running = self.dispatching.get(r, False)
                active = self.active.get(r, False)
                if active:
                    self.replan_wanted[r] = "gained %s from %s" % (" ".join(goals), robot)
            if running:
                self.cancel_dispatch(r)
            elif not active:
                self.start_thread(threading.Thread(target=self.dispatch_robot, args=(r, True),
                                                   name="dispatch-" + r, daemon=True))

    def add_goals(self, robot: str, goals: List[str]) -> bool:
        """Add ``goals`` (and the waypoints they need) to the robot's live knowledge base."""
        tr = self.tracker
        try:
            kb = self.client.knowledge_base(robot)
            known = [n for n, _ in kb.instances()]
            prob = robot_problem(self.mission, robot, list(tr.robots[robot].goals), self.matrices)
            ups = extension_updates(updates_from_problem(self.domain, prob), known,
                                    [self.mission.goal(g).atom for g in goals], ADD_GOAL, ADD_KNOWLEDGE)
            ok, msg = kb.update_array(ups)
            if not ok:
                raise RuntimeError(msg)
            return True
        except (RuntimeError, ValueError, KeyError) as exc:
            for g in goals:
                tr.goal_failed(g, robot, "could not give it to %s: %s" % (robot, exc))
            return False

    # -- restart -----------------------------------------------------------------------
    def restore_knowledge_base(self, robot: str, goals: List[str]) -> None:
        """Load an empty knowledge base with the robot's problem for ``goals`` (objects,
        mission facts, energy, valves: what a fresh simulator holds too), moved to
        where the robot is when its pose says it is elsewhere; RuntimeError when refused."""
        prob = robot_problem(self.mission, robot, goals, self.matrices)
        kb = self.client.knowledge_base(robot)
        kb.clear()
        ok, msg = kb.update_array(updates_from_problem(self.domain, prob))
        if not ok:
            raise RuntimeError("refused the mission state: %s" % msg)
        self.tracker.event("knowledge-base-restored", robot, "empty after the restart: loaded with its %d open "
                           "goal(s) and the mission state" % len(goals))
        start = self.mission.vehicle(robot).position
        if self.tracker.robots[robot].poses and math.dist(self.last_pose(robot), start) > AT_WAYPOINT_M:
            props = [(k.attribute_name,) + tuple(k.args()) for k in kb.propositions()]
            ups = [Update(REMOVE_KNOWLEDGE, Knowledge.fact("at", list(p[1:]))) for p in props
                   if p[0] == "at" and len(p) == 3 and p[1] == robot]
            wps = [n for n, _ in kb.instances("waypoint") if n in self.positions()]
            rest = [p for p in props if not (p[0] == "at" and len(p) == 3 and p[1] == robot)]
            ok, msg = kb.update_array(ups + self.position_updates(robot, wps, rest))
            if not ok:
                raise RuntimeError("refused the robot's position: %s" % msg)

    def resume(self) -> List[str]:
        """Continue an unfinished run from its goal status file; returns the robots with a new plan."""
        rs = self.resume_from
        tr = self.tracker
        tr.restore(rs.achieved, rs.open_goals, rs.final, rs.lost, rs.plan_ids, rs.events, rs.time, rs.restarts,
                   self.previous_report)
        self.emit("[mission] resuming from %s: %d goals achieved before the restart"
                  % (tr.status_path, len(rs.achieved)))
        self.handled_lost.update(rs.lost)
        todo = []
        for v in self.mission.vehicles:
            r = v.name
            if tr.robots[r].lost or not tr.open_goals(r):
                continue
            self.cancel_dispatch(r)
            goals = self.achieved_in_kb(r)
            if not goals:
                continue
            try:
                kb = self.client.knowledge_base(r)
                if r not in [n for n, _ in kb.instances()]:
                    # a fresh stack (its knowledge base came up empty): give it the
                    # state first, then only its open goals
                    self.restore_knowledge_base(r, goals)
                ups = [Update(REMOVE_GOAL, k) for k in kb.goals()]
                atoms = [self.mission.goal(g).atom for g in goals]
                ups += [Update(ADD_GOAL, Knowledge.fact(a[0], list(a[1:]))) for a in atoms]
                ok, msg = kb.update_array(ups)
                if not ok:
                    raise RuntimeError(msg)
            except UNAVAILABLE + (RuntimeError, ValueError, KeyError) as exc:
                for g in goals:
                    tr.goal_failed(g, r, "resume: knowledge base: %s" % exc)
                continue
            todo.append(r)
        for r in todo:
            self.prepare_replan(r)
        return self.plan_all(todo)
