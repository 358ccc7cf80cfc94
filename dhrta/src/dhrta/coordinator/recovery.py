"""Failure handling cores (no ROS inside): the seeded failure schedule, the
replanning dice, the reallocation of a lost robot's goals, and reading the
goal status file back after a restart.

* :func:`failure_schedule` turns a mission's ``failures`` section
  (:class:`dhrta.mission.model.Failures`) and the planned makespan into a sorted list
  of :class:`ScheduledFailure` (kind, robot, mission time), drawn with the seed.
* :class:`Dice` draws "does this replanning attempt succeed" and "does the
  central node fail" from its own seeded generator.
* :func:`reallocation_request` builds the Goal Allocation request (plain data:
  the ROS side turns it into ``dhrta_msgs``) that gives a lost robot's open
  goals to the others, from their current positions, accumulated makespans and
  remaining goals; goals no remaining robot can achieve come back as
  unachievable with the reason.  :func:`new_goals_from_response` reads the
  response back into per-robot lists of new goals.
* :func:`load_status` reads ``goal_status.json`` (None when missing or not a
  whole JSON document: the atomic writer never leaves a torn file, and its
  temporary files are never read); :func:`resume_state` says, for a restart,
  which goals are achieved and which each robot still has open.
* :func:`extension_updates` picks, from the knowledge-base load of a robot's
  extended problem, what its live knowledge base lacks (new waypoints, their
  distances, the new goals), so new goals reach it without losing its state.
"""
from __future__ import annotations

import hashlib
import json
import random
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple

from dhrta.mission.model import Failures, Mission

__all__ = ["ScheduledFailure", "failure_schedule", "Dice", "RobotSnapshot", "ReallocationRequest",
           "reallocation_request", "new_goals_from_response", "load_status", "resume_state",
           "ResumeState", "ResumeRefused", "isolate_goals", "mission_fingerprint", "resume_check", "extension_updates", "ACTION", "VEHICLE", "PLANNER", "KINDS"]

ACTION, VEHICLE, PLANNER = "action", "vehicle", "planner"
KINDS = (ACTION, VEHICLE, PLANNER)


@dataclass(order=True)
class ScheduledFailure:
    at: float              # mission time (simulated s since execution started)
    kind: str = ACTION     # action | vehicle
    robot: str = ""


def failure_schedule(failures: Failures, robots: Sequence[str], planned_makespan: float,
                     plan_ends: Optional[Mapping[str, float]] = None) -> List[ScheduledFailure]:
    """The failures of ``failures`` at mission times, sorted; a robot left
    unnamed and the random action failures are drawn with ``failures.seed``
    (same seed, same schedule).

    ``plan_ends``: robot -> planned end (mission time) of its current plan; a
    robot missing or at 0 has no plan.  When given, a random action failure
    (``actions: {count, window, robots}``) at time t picks its robot, sorted by
    name, among the pool's robots whose plan is still running at t (planned
    end > t); when none is, among those with a plan; when none has one, the
    whole pool.  The pool is ``robots:`` of the section, else ``robots``.
    Without ``plan_ends`` the draw is over the whole pool (a failure may then
    hit an idle robot, which the coordinator ignores)."""
    rng = random.Random(failures.seed)
    robots = list(robots)
    out: List[ScheduledFailure] = []
    span = max(0.0, float(planned_makespan))

    def when(ev) -> float:
        return float(ev.at) if ev.at is not None else float(ev.fraction) * span

    for ev in list(failures.actions) + list(failures.vehicles_lost):
        robot = ev.robot or (rng.choice(robots) if robots else "")
        out.append(ScheduledFailure(when(ev), ev.kind, robot))
    ra = failures.random_actions
    pool = list(ra.robots) or robots
    for _ in range(ra.count):
        if not pool:
            break
        t = rng.uniform(ra.window[0], ra.window[1]) * span
        out.append(ScheduledFailure(t, ACTION, rng.choice(_busy(pool, plan_ends, t))))
    out.sort()
    return out


def _busy(pool: Sequence[str], plan_ends: Optional[Mapping[str, float]], t: float) -> List[str]:
    """The robots of ``pool`` a failure at ``t`` can hit (see :func:`failure_schedule`)."""
    if plan_ends is None:
        return list(pool)
    ends = {r: float(plan_ends.get(r) or 0.0) for r in pool}
    running = sorted(r for r in pool if ends[r] > t)
    if running:
        return running
    with_plan = sorted(r for r in pool if ends[r] > 0.0)
    return with_plan or sorted(pool)


class Dice:
    """Seeded draws for the planner and the central node."""

    def __init__(self, seed: int, replan_success: float = 1.0, central_failure: float = 0.0):
        self.rng = random.Random(int(seed) * 7919 + 1)
        self.replan_success = replan_success
        self.central_failure = central_failure

    def replan_succeeds(self) -> bool:
        return self.replan_success >= 1.0 or self.rng.random() < self.replan_success

    def central_node_fails(self) -> bool:
        return self.central_failure > 0.0 and self.rng.random() < self.central_failure


# ---------------------------------------------------------------------------
# Reallocation


@dataclass
class RobotSnapshot:
    """Where a robot is and what it has now (the coordinator's view)."""
    name: str
    position: Tuple[float, float, float]
    waypoint: str = ""             # its current waypoint, if at one
    makespan: float = 0.0          # accumulated makespan, s (mission time so far + what is left)
    travel: float = 0.0
    goals: List[str] = field(default_factory=list)   # its open goals, in order
    lost: bool = False


@dataclass
class ReallocationRequest:
    """Plain mirror of a GoalAllocation request (GA only, from ``initial_state``)."""
    robots: List[str]                                   # the capable robots still running
    goals: List[str]                                    # request goals: every robot's open goals + the lost ones
    to_reallocate: List[str]                            # the lost robot's open goals that someone can achieve
    initial_state: List[RobotSnapshot]
    unachievable: Dict[str, str] = field(default_factory=dict)   # goal -> reason

    @property
    def empty(self) -> bool:
        return not self.to_reallocate


def reallocation_request(mission: Mission, statuses: Mapping[str, str], robots: Mapping[str, RobotSnapshot],
                         lost: str, cause: str = "was lost") -> ReallocationRequest:
    """The Goal Allocation request for the open goals of ``lost``.

    ``statuses``: goal -> status (``achieved`` goals are never reallocated);
    ``robots``: every robot's snapshot (``lost=True`` for those out of the
    mission).  Every other robot keeps its own open goals (they go in its
    initial state, so GA continues from its accumulated makespan); the lost
    robot's open goals that no remaining robot has the capability for are
    unachievable.  ``cause``: why ``lost`` gives its goals away, for those reasons."""
    gone = {n for n, s in robots.items() if s.lost} | {lost}
    alive = [v.name for v in mission.vehicles if v.name not in gone and v.name in robots]
    lost_goals = [g for g in robots[lost].goals if statuses.get(g) != "achieved"] if lost in robots else []
    unach: Dict[str, str] = {}
    movable: List[str] = []
    for g in lost_goals:
        gt = mission.goal(g).type
        if any(gt in mission.vehicle(r).capabilities for r in alive):
            movable.append(g)
        else:
            unach[g] = ("robot %s %s and no other robot still running has the capability '%s'"
                        % (lost, cause, gt) if alive else "robot %s %s and no robot is left" % (lost, cause))
    init = []
    req_goals: List[str] = []
    for r in alive:
        s = robots[r]
        keep = [g for g in s.goals if statuses.get(g) != "achieved"]
        init.append(RobotSnapshot(r, s.position, s.waypoint, s.makespan, s.travel, keep))
        req_goals += keep
    req_goals += movable
    return ReallocationRequest(alive, req_goals, movable, init, unach)


def new_goals_from_response(request: ReallocationRequest, allocations: Mapping[str, Sequence[str]],
                            unallocated: Mapping[str, str]) -> Tuple[Dict[str, List[str]], Dict[str, str]]:
    """``allocations``: robot -> its goals in the response (GA keeps the initial
    goals first).  Returns (robot -> the reallocated goals it gains, only robots
    that gain some; goal -> reason for the goals nobody got: the request's
    unachievable ones plus the response's unallocated)."""
    moving = set(request.to_reallocate)
    gains: Dict[str, List[str]] = {}
    given: Set[str] = set()
    for r, goals in allocations.items():
        new = [g for g in goals if g in moving and g not in given]
        if new:
            gains[r] = new
            given.update(new)
    unach = dict(request.unachievable)
    for g in request.to_reallocate:
        if g not in given:
            unach[g] = unallocated.get(g) or "the reallocation gave it to no robot"
    return gains, unach


# ---------------------------------------------------------------------------
# One goal that sinks a robot's plan


#: planner calls :func:`isolate_goals` may make (beyond the failed plan it starts from)
ISOLATION_TRIES = 10


def isolate_goals(goals: Sequence[str], attempt: Callable[[List[str]], Tuple[bool, str]],
                  first_failure: str = "", max_tries: int = ISOLATION_TRIES
                  ) -> Tuple[List[str], List[Tuple[str, str]], int]:
    """Find the goals that make a robot's plan fail, by bisection.

    ``goals``: the robot's goals, in order, whose plan together failed (with
    ``first_failure``); ``attempt(subset)`` plans ``subset`` and says (ok, why).
    Goals are added to a kept set half by half: a part that plans together with
    what is kept is kept, a part that does not is split again, and a single goal
    that does not is a culprit (with the reason of its failed plan).  Planning the
    kept set together each time catches goals that fail only in combination.

    Returns (kept goals, [(culprit, why)], planner calls made); the last successful
    call was for exactly the kept goals.  After ``max_tries`` calls the goals not
    tried yet count as culprits too (they are given away, not lost)."""
    kept: List[str] = []
    culprits: List[Tuple[str, str]] = []
    tries = 0

    def walk(part: List[str], known_failure: Optional[str]) -> None:
        nonlocal tries, kept
        if known_failure is None:
            if tries >= max_tries:
                culprits.extend((g, "not isolated: the %d planner calls of the search were spent"
                                 % max_tries) for g in part)
                return
            tries += 1
            ok, why = attempt(kept + part)
            if ok:
                kept = kept + part
                return
        else:
            why = known_failure
        if len(part) == 1:
            culprits.append((part[0], why))
            return
        half = (len(part) + 1) // 2
        walk(part[:half], None)
        walk(part[half:], None)

    walk(list(goals), first_failure or "its plan failed")
    return kept, culprits, tries


# ---------------------------------------------------------------------------
# Restart


def load_status(path: str) -> Optional[dict]:
    """The goal status file ``path`` as a dict, or None when it is missing, not
    a whole JSON object, or has no ``goals`` mapping (a torn write can only
    happen to a temporary file, which is never read)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or not isinstance(data.get("goals"), dict):
        return None
    return data


class ResumeRefused(RuntimeError):
    """The goal status file may not be continued (the mission finished, or it is of
    another mission); the message says why and what to do."""


def goal_definition(mission: Mission, name: str) -> dict:
    """What a goal is: its task, where (the waypoint and its position), what it works on."""
    g = mission.goal(name)
    w = mission.waypoints[g.waypoint]
    return {"type": g.type, "waypoint": g.waypoint, "position": [w.x, w.y, w.z], "valve": g.valve,
            "structure": g.structure, "state": g.state}


def mission_fingerprint(mission: Mission) -> dict:
    """``{"file_sha256", "goals": {name: definition}}``: the mission file's content hash
    (empty when the mission has no file) and every goal's definition."""
    digest = ""
    if mission.source:
        try:
            with open(mission.source, "rb") as f:
                digest = hashlib.sha256(f.read()).hexdigest()
        except OSError:
            digest = ""
    return {"file_sha256": digest, "goals": {g.name: goal_definition(mission, g.name) for g in mission.goals}}


def resume_check(mission: Mission, status: Mapping, status_path: str) -> None:
    """Raise :class:`ResumeRefused` when ``status`` (a goal status file) may not be
    continued with ``mission``: it records a finished run, or its goals are not the
    mission's goals (added, removed or changed).  A file without a fingerprint
    (older writer) is checked by goal names only."""
    fresh = "run with --fresh (parameter ~fresh: true) to start again; the old report is kept"
    if status.get("finished"):
        goals = status.get("goals") or {}
        done = sum(1 for s in goals.values() if isinstance(s, dict) and s.get("status") == "achieved")
        raise ResumeRefused("%s: mission %s finished already (%d/%d goals achieved); %s"
                            % (status_path, status.get("mission"), done, len(goals), fresh))
    if status.get("mission") != mission.name:
        raise ResumeRefused("%s: is the status of mission %r, not %r; %s"
                            % (status_path, status.get("mission"), mission.name, fresh))
    names = {g.name for g in mission.goals}
    old = set(status.get("goals") or {})
    if old != names:
        diff = sorted(old ^ names)
        raise ResumeRefused("%s: the mission's goals differ from the recorded run (%s); %s"
                            % (status_path, ", ".join(diff[:5]), fresh))
    recorded = (status.get("fingerprint") or {}).get("goals")
    if isinstance(recorded, dict):
        now = mission_fingerprint(mission)["goals"]
        changed = [g for g in sorted(names) if recorded.get(g) != now[g]]
        if changed:
            g = changed[0]
            what = ", ".join("%s %r -> %r" % (k, (recorded.get(g) or {}).get(k), now[g][k])
                             for k in now[g] if (recorded.get(g) or {}).get(k) != now[g][k])
            raise ResumeRefused("%s: goal %s changed in the mission file since the recorded run (%s)%s; %s"
                                % (status_path, g, what, " and %d more" % (len(changed) - 1)
                                   if len(changed) > 1 else "", fresh))


@dataclass
class ResumeState:
    achieved: Dict[str, str]                 # goal -> robot that achieved it
    open_goals: Dict[str, List[str]]         # robot -> its open goals (assigned, not achieved)
    final: Dict[str, Tuple[str, str]]        # goal -> (status, reason) for failed/unachievable/unallocated
    lost: List[str]                          # robots lost before the restart
    plan_ids: Dict[str, int]                 # robot -> plan id it was executing
    events: List[dict]
    time: float = 0.0                        # mission time it had reached
    restarts: int = 0                        # restarts before this one


def resume_state(mission: Mission, status: Mapping) -> Optional[ResumeState]:
    """What a restarted coordinator continues from, or None when ``status`` is
    not a status file of ``mission`` with an allocation (then start afresh)."""
    if status.get("mission") != mission.name:
        return None
    goals = status.get("goals") or {}
    names = {g.name for g in mission.goals}
    if set(goals) != names:
        return None
    if not any(isinstance(s, dict) and s.get("status") in ("allocated", "achieved") for s in goals.values()):
        return None
    achieved = {g: str(s.get("robot") or "") for g, s in goals.items() if s.get("status") == "achieved"}
    final = {g: (s["status"], str(s.get("reason") or "")) for g, s in goals.items()
             if s.get("status") in ("failed", "unachievable", "unallocated")}
    robots = status.get("robots") or {}
    lost = [r for r, d in robots.items() if isinstance(d, dict) and d.get("lost")]
    open_goals: Dict[str, List[str]] = {v.name: [] for v in mission.vehicles}
    for g in mission.goals:
        s = goals[g.name]
        if s.get("status") in ("allocated", "pending") and s.get("robot") in open_goals:
            open_goals[s["robot"]].append(g.name)
    # keep each robot's own goal order when the file has it
    for r, d in robots.items():
        if r in open_goals and isinstance(d, dict) and isinstance(d.get("goals"), list):
            order = [g for g in d["goals"] if g in open_goals[r]]
            open_goals[r] = order + [g for g in open_goals[r] if g not in order]
    plan_ids = {r: int(d.get("plan_id") or 0) for r, d in robots.items() if isinstance(d, dict)}
    t = status.get("time")
    n = status.get("restarts")
    return ResumeState(achieved, open_goals, final, lost, plan_ids, list(status.get("events") or []),
                       float(t) if isinstance(t, (int, float)) and not isinstance(t, bool) else 0.0,
                       n if isinstance(n, int) and not isinstance(n, bool) else 0)


# ---------------------------------------------------------------------------
# New goals into a live knowledge base


def extension_updates(updates: Iterable, known_instances: Iterable[str], new_goal_atoms: Iterable[Tuple[str, ...]],
                      add_goal: int = 1, add_knowledge: int = 0) -> List:
    """From ``updates`` (the knowledge-base load of a robot's problem extended
    with new goals, :func:`dhrta.rosplan.kb.updates_from_problem`), the ones its
    live knowledge base lacks: the new objects, every fact or function value
    naming one of them, and the new goals.  What the robot already knows (its
    position, energy, data, achieved goals) is left alone."""
    known = set(known_instances)
    wanted_goals = {tuple(a) for a in new_goal_atoms}
    new_objs = set()
    for u in updates:
        k = u.knowledge
        if u.update_type == add_knowledge and k.instance_name and k.instance_name not in known:
            new_objs.add(k.instance_name)
    out = []
    for u in updates:
        k = u.knowledge
        if u.update_type == add_goal:
            if (k.attribute_name,) + tuple(k.args()) in wanted_goals:
                out.append(u)
        elif u.update_type == add_knowledge:
            if k.instance_name:
                if k.instance_name in new_objs:
                    out.append(u)
            elif new_objs & set(k.args()):
                out.append(u)
    return out


# ---------------------------------------------------------------------------
# Centralised baseline: one plan for the fleet, split per robot


def split_fleet_plan(actions: Sequence, robots: Sequence[str]) -> Dict[str, List]:
    """``actions`` (TimedAction of a whole-fleet plan) per robot: an action
    belongs to the robot its first argument names (every action of the domain
    takes the AUV first).  Robots without actions get an empty list."""
    parts: Dict[str, List] = {r: [] for r in robots}
    for a in actions:
        if a.args and a.args[0] in parts:
            parts[a.args[0]].append(a)
        else:
            raise ValueError("action %s of the fleet plan names no robot of %s" % (a.pddl(), list(robots)))
    return parts


def goals_of_parts(mission: Mission, parts: Mapping[str, Sequence], goal_names: Sequence[str],
                   action_of_predicate: Mapping[str, str]) -> Dict[str, List[str]]:
    """Which robot's part achieves each of ``goal_names`` (the action achieving
    its atom, ``?poi`` = second argument); robot -> goals, in plan order."""
    wanted = {(action_of_predicate[mission.goal(g).predicate], mission.goal(g).waypoint): g for g in goal_names}
    out: Dict[str, List[str]] = {r: [] for r in parts}
    taken: Set[str] = set()
    for r, acts in parts.items():
        for a in sorted(acts, key=lambda x: x.start):
            g = wanted.get((a.name, a.args[1] if len(a.args) > 1 else ""))
            if g is not None and g not in taken:
                out[r].append(g)
                taken.add(g)
    return out
