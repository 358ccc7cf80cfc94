"""The centralised baseline of Carreno et al. (ICAPS 2020; no ROS inside): the
coordinator is the central node.  It plans every open goal of the whole fleet
in one problem with the same planner, gives each robot its part of the plan
(its knowledge base gets that part's goals, its dispatcher the actions; plan
ids from 100000, apart from the parsing interfaces' own) and dispatches all of
them; any failure stops every robot and replans all remaining goals together
from the state in the knowledge bases.  ``central_node.failure_probability``
per (re)planning fails the whole mission.
"""
from __future__ import annotations

import dataclasses
import os
import threading
import time
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.coordinator.core import UNAVAILABLE, Coordinator
from dhrta.coordinator.recovery import extension_updates, goals_of_parts, split_fleet_plan
from dhrta.mission.model import Energy
from dhrta.mission.pddl import ACTION_OF_PREDICATE, fleet_state_problem, problem_text, robot_problem, \
    with_position_waypoints
from dhrta.pddl.writer import atomic_write
from dhrta.rosplan.kb import ADD_GOAL, ADD_KNOWLEDGE, REMOVE_GOAL, Update, updates_from_problem
from dhrta.rosplan.plan_parser import dispatches_from_actions

__all__ = ["CentralisedCoordinator", "FIRST_PLAN_ID"]

FIRST_PLAN_ID = 100000      # the central plans' ids start above it
#: ids kept free per second of clock before this coordinator started: the executors run
#: each (plan, action) once over their whole life, and one graph may run many missions
PLAN_IDS_PER_SECOND = 100


class CentralisedCoordinator(Coordinator):
    """See the module doc."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.fleet_stop = threading.Event()
        self.central_dead = False
        self.next_plan_id = FIRST_PLAN_ID
        self.central_round = 0

    def execute(self) -> None:
        """Plan every open goal together, give each robot its part, dispatch; any
        failure stops all and replans all remaining goals from the current state."""
        # above every id an earlier mission on these stacks used (the clock never runs back)
        self.next_plan_id = max(self.next_plan_id, FIRST_PLAN_ID + PLAN_IDS_PER_SECOND * int(self.client.now()))
        tr = self.tracker
        t = time.monotonic()
        parts = self.central_plan(first=True)
        tr.timing["planning_s"] = round(time.monotonic() - t, 3)
        self.schedule_failures()
        attempts = 0
        t = time.monotonic()
        started = False
        while parts is not None or not self.central_dead:
            if parts:
                if not started:
                    with self.flock:
                        self.start_pending = set(parts)
                    tr.start()
                    started = True
                self.fleet_stop.clear()
                threads = [threading.Thread(target=self.central_dispatch, args=(r,), daemon=True) for r in parts]
                for th in threads:
                    th.start()
                for th in threads:
                    th.join()
            with self.ls.hold():    # the fleet waits for its plan: no mission time passes
                for v in self.mission.vehicles:
                    self.settle_dispatch_answer(v.name)
                if self.central_dead or not tr.open_goals():
                    break
                if parts is not None and not self.fleet_stop.is_set():
                    break                                  # every plan ended without a failure
                if attempts >= self.replan_attempts:
                    break
                attempts += 1
                tr.event("fleet-replan", "", "attempt %d" % attempts)
                parts = self.central_plan(first=False)
        tr.timing["execution_wall_s"] = round(time.monotonic() - t, 3)
        why = ("central planning node failed" if self.central_dead else
               "centralised replanning gave up after %d attempts" % attempts)
        for v in self.mission.vehicles:
            facts = self.kb_facts(v.name)
            left = tr.open_goals(v.name)
            tr.robot_finished(v.name, not left, "" if not left else why, facts)
        for g in tr.open_goals():
            tr.goal_failed(g, tr.goals[g].robot, why)

    # -- failures stop the fleet -----------------------------------------------------------
    def stop_fleet(self, robot: str, why: str) -> None:
        """Any failure stops every robot (every dispatch is cancelled)."""
        if self.fleet_stop.is_set():
            return
        self.fleet_stop.set()
        self.tracker.event("fleet-stop", robot, why)
        for v in self.mission.vehicles:
            self.cancel_dispatch(v.name)

    def on_action_failure(self, robot: str) -> None:
        self.stop_fleet(robot, "action failure of %s" % robot)

    def on_vehicle_lost(self, robot: str, reason: str, running: bool) -> None:
        self.stop_fleet(robot, "vehicle %s lost" % robot)

    def central_dispatch(self, robot: str) -> None:
        ok, msg, _ = self.dispatch(robot)
        self.achieved_in_kb(robot)
        if not ok:
            self.is_lost(robot)
            self.stop_fleet(robot, "%s: %s" % (robot, msg))
        if not self.fleet_stop.is_set():
            # its part is done and the others go on: mission time may run for them. A
            # stopped fleet's answers are settled by execute, under the replanning hold
            self.settle_dispatch_answer(robot)

    # -- one (re)planning round ------------------------------------------------------------
    def central_plan(self, first: bool) -> Optional[List[str]]:
        """Plan the whole fleet's open goals; returns the robots given a part
        ([] = nothing to do) or None when this (re)planning failed."""
        tr = self.tracker
        self.central_round += 1
        if self.dice.central_node_fails():
            self.central_dead = True
            tr.event("central-node-failure", "", "the central planning node failed (round %d)" % self.central_round)
            return None
        if not first and not self.dice.replan_succeeds():
            tr.event("planner-failure", "", "central replanning failed (replan_success %g)"
                     % self.mission.failures.replan_success)
            return None
        alive = [v for v in self.mission.vehicles if not tr.robots[v.name].lost]
        goals = self.plannable_goals(alive)
        if not goals:
            return []
        vehicles, data, valves = (list(alive), {}, {}) if first else self.fleet_state(alive)
        extra = {v.start_waypoint: self.extra_wps[v.start_waypoint] for v in vehicles
                 if v.start_waypoint in self.extra_wps}
        mission, matrices = with_position_waypoints(self.mission, self.matrices, extra)
        d = os.path.join(self.cfg.data_dir, "central")
        os.makedirs(d, exist_ok=True)
        prob = fleet_state_problem(mission, vehicles, goals, matrices, data, valves,
                                   name="%s_fleet_%d" % (self.mission.name, self.central_round))
        path = os.path.join(d, "problem_%d.pddl" % self.central_round)
        atomic_write(path, problem_text(prob))
        t = time.monotonic()
        res = self.planners(self.planner_name).solve(self.cfg.domain_path, path, d, self.planner_timeout)
        dt = time.monotonic() - t
        self.emit("[mission] central planning (round %d, %d robots, %d goals): %s in %.2f s"
                  % (self.central_round, len(vehicles), len(goals), res.status, dt))
        if not res.solved:
            tr.event("planner-failure", "", "central planner: %s %s" % (res.status, res.message))
            return None
        check = self.check_plan(path, getattr(res, "plan_file", None))
        if not check.valid:
            tr.event("planner-failure", "", "central plan rejected by validation: %s" % check.message)
            return None
        parts = split_fleet_plan(res.actions, [v.name for v in vehicles])
        goals_of = goals_of_parts(self.mission, parts, goals, ACTION_OF_PREDICATE)
        tr.set_allocation(goals_of, {}, {"mode": "centralised"} if first else None)
        vs_by_name = {v.name: v for v in vehicles}
        out = []
        for r, acts in parts.items():
            if acts and self.give_part(r, acts, goals_of[r], first, mission, matrices, vs_by_name[r], dt):
                tr.set_validation(r, check.to_json())
                out.append(r)
        return out

    def plannable_goals(self, alive) -> List[str]:
        """The open goals; those no robot still running can achieve become unachievable."""
        tr = self.tracker
        goals = [g.name for g in self.mission.goals if tr.goals[g.name].status in ("pending", "allocated")]
        for g in goals:
            if not any(self.mission.goal(g).type in v.capabilities for v in alive):
                tr.goal_unachievable(g, "no robot still running has the capability '%s'" % self.mission.goal(g).type)
        return [g for g in goals if tr.goals[g].status in ("pending", "allocated")]

    def fleet_state(self, alive) -> Tuple[list, Dict[str, float], Dict[str, str]]:
        """The running robots as their knowledge bases see them now (copies of the
        mission's vehicles at their waypoint and energy), their data, and the valve
        states that differ from the mission's (a valve another robot turned)."""
        vehicles, data, valves = [], {}, {}
        for v in alive:
            self.prepare_replan(v.name)
            try:
                wp, energy, d, vs = self.robot_kb_state(v.name)
            except UNAVAILABLE as exc:
                self.emit("[mission] robot %s: knowledge base unavailable, left out: %s" % (v.name, exc))
                continue
            en = v.energy if energy is None else Energy(v.energy.capacity, min(v.energy.capacity, energy),
                                                        v.energy.per_metre, v.energy.per_action_second)
            vehicles.append(dataclasses.replace(v, start_waypoint=wp or v.start_waypoint, energy=en))
            if d is not None:
                data[v.name] = d
            for w, st in vs.items():
                mv = [x for x in self.mission.valves() if x.waypoint == w]
                init = ("valve_open" if mv and mv[0].state == "open" else "valve_closed")
                if st != init or w not in valves:
                    valves[w] = st
        return vehicles, data, valves

    def give_part(self, robot: str, actions: Sequence, goals: List[str], first: bool, mission, matrices,
                  vehicle, planning_s: float) -> bool:
        """Load ``robot``'s knowledge base with its part's goals (the whole problem the
        first time; the new goals and waypoints later, keeping its state) and hand
        its dispatcher the part's actions."""
        try:
            kb = self.client.knowledge_base(robot)
            if first:
                ups = updates_from_problem(self.domain, robot_problem(mission, robot, goals, matrices))
                kb.clear()
            else:
                known = [n for n, _ in kb.instances()]
                # its problem from where it is (so new waypoints get distances from there too)
                load = updates_from_problem(self.domain, fleet_state_problem(mission, [vehicle], goals, matrices))
                ups = [Update(REMOVE_GOAL, k) for k in kb.goals()]
                ups += extension_updates(load, known, [self.mission.goal(g).atom for g in goals], -1, ADD_KNOWLEDGE)
                ups += [u for u in load if u.update_type == ADD_GOAL]
            ok, msg = kb.update_array(ups)
            if not ok:
                raise RuntimeError(msg)
            self.next_plan_id += 1
            self.client.send_plan(robot, dispatches_from_actions(actions, self.domain, plan_id=self.next_plan_id))
        except RuntimeError as exc:
            self.emit("[mission] robot %s: knowledge base: %s" % (robot, exc))
            return False
        self.tracker.set_plan(robot, [{"start": round(a.start, 6), "name": a.name, "args": list(a.args),
                                       "duration": round(a.duration, 6)} for a in actions], round(planning_s, 3),
                              True, "central plan round %d" % self.central_round)
        return True
