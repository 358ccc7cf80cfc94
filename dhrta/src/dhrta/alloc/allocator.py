"""Python side of the DHRTA allocation: builds the mission the C++ core takes from
a PDDL problem's analysis, runs ``dhrta_allocate`` as a child process with a
hard deadline, and reads its result.  No ROS inside.

The binary is found through ``$DHRTA_ALLOCATE``, else ``lib/dhrta/dhrta_allocate``
beside each entry of ``$CMAKE_PREFIX_PATH`` (a sourced devel or install space), else the
source tree's ``devel/lib/dhrta`` (``make build``).
"""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from dhrta.alloc.capabilities import Capabilities
from dhrta.util import paths


class AllocationError(RuntimeError):
    """dhrta_allocate is missing, failed, or rejected its input."""


def find_allocator(env: Optional[Mapping[str, str]] = None) -> Optional[str]:
    """Path of the dhrta_allocate binary, or None when it is not built."""
    env = os.environ if env is None else env
    cand: List[str] = []
    if env.get("DHRTA_ALLOCATE"):
        cand.append(env["DHRTA_ALLOCATE"])
    for prefix in (env.get("CMAKE_PREFIX_PATH") or "").split(os.pathsep):
        if prefix:
            cand.append(os.path.join(prefix, "lib", "dhrta", "dhrta_allocate"))
            cand.append(os.path.join(prefix, "..", "lib", "dhrta", "dhrta_allocate"))
    devel = paths.source_devel()
    if devel:
        cand.append(os.path.join(devel, "lib", "dhrta", "dhrta_allocate"))
    for c in cand:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    return None


@dataclass
class RobotAllocation:
    name: str
    goals: List[str]                 # allocation goal names, in visiting order
    makespan: float = 0.0
    travel: float = 0.0
    region: Optional[int] = None


@dataclass
class Allocation:
    robots: Dict[str, RobotAllocation]
    unallocated: List[Dict[str, str]] = field(default_factory=list)  # {"goal", "reason"}
    estimated_makespan: float = 0.0
    estimated_makespan_before_improvement: float = 0.0
    allocation_s: float = 0.0
    raw: dict = field(default_factory=dict)

    def goal_robot(self) -> Dict[str, str]:
        return {g: r.name for r in self.robots.values() for g in r.goals}


def build_mission(caps: Capabilities, positions: Mapping[str, Sequence[float]],
                  starts: Mapping[str, Optional[str]], speeds: Mapping[str, float],
                  travel_names: Optional[Sequence[str]] = None,
                  travel_distance: Optional[Sequence[Sequence[Optional[float]]]] = None,
                  gamma: Optional[float] = None, improve: bool = True, energy=None, data=None,
                  improve_budget_s: Optional[float] = None, data_model: bool = True,
                  data_initial: Optional[Mapping[str, float]] = None,
                  travel_durations: Optional[Mapping[str, Sequence[Sequence[Optional[float]]]]] = None,
                  seed: Optional[int] = None, chains: Optional[Mapping[str, Mapping[str, object]]] = None):
    """The dhrta_allocate input for the goals of ``caps`` (dependent goals grouped
    into one allocation goal, named after its last member).

    Returns ``(mission, groups, skipped)``: ``groups`` maps each allocation goal
    name to its member goal names (dependency order); ``skipped`` lists
    ``{"goal", "reason"}`` for goals that cannot be sent (no capable robot, no position).
    ``energy`` (a :class:`dhrta.alloc.resources.EnergyInfo`) adds the robots' battery
    model and the recharge points, which the core's makespan estimate counts.
    ``data`` (a :class:`dhrta.alloc.resources.DataInfo`) with ``data_model`` (the
    default) gives the core the robots' buffers (capacity, ``data_initial``
    units at the start), each goal's data units and the surface points (with
    the emptying action's duration), so its estimate counts a broadcast detour
    wherever a robot's route overflows its buffer.  Without ``data_model`` it
    adds instead to each goal's duration its share of those detours: with ``U`` units of data over the ``n`` robots that record and mean
    capacity ``C``, a robot expects ``max(0, U/n/C - 1)`` offloads, each
    ``empty_duration + 2 * travel to the nearest emptying point`` (slowest capable
    robot), shared by its ``U/n`` units: 0 when the data fits in the buffers.

    ``chains`` (per goal and robot its :class:`dhrta.alloc.chains.Chain`) makes a
    goal whose chain starts at one place and ends at another (a passenger boarded
    at its origin and set down at its destination) a *trip*: the robot travels to
    the chain's first place, the goal's duration is the chain's work and its
    travel from there, and the robot is left at the chain's last place.  Each trip
    gets a waypoint of its own in the travel matrices (entering it costs the
    travel to the first place, leaving it the travel from the last), since the
    allocation core knows one place per goal.  Goals whose trips take every
    capable robot through the same places (and consume no unit store) are one
    allocation goal: one robot makes that trip once for all of them.  A goal that
    is where a robot must end (its position at the end: a parked vehicle, a final
    pointing) is marked ``final``: the core counts it after the robot's other goals.
    A robot with a wait in ``caps.ready`` (its helper's way to it) starts from a
    waypoint of its own whose travel times are its start's plus that wait.
    """
    import math

    idx = {n: i for i, n in enumerate(travel_names or [])}

    def dist(a: str, b: str) -> float:
        if travel_distance is not None and a in idx and b in idx:
            v = travel_distance[idx[a]][idx[b]]
            if v is not None:
                return float(v)
        if travel_durations:  # seconds: the slowest robot's view, as a distance at speed 1
            vals = [m[idx[a]][idx[b]] for m in travel_durations.values()
                    if a in idx and b in idx and m[idx[a]][idx[b]] is not None]
            if vals:
                return float(max(vals))
        return math.dist(positions[a], positions[b])

    # expected offloads per robot: a robot's share of the data, U/n, over its
    # capacity, less the first buffer (it starts empty); 0 when the data fits
    per_unit = 0.0
    if data is not None and not data_model:
        users = [r for r in caps.robots
                 if any(data.usage.get(g.name) and r in g.robots for g in caps.goals)]
        total = sum(data.usage.get(g.name, 0.0) for g in caps.goals if g.robots)
        if users and total > 0:
            u_r = total / len(users)
            cap_mean = sum(data.capacity.get(r, math.inf) for r in users) / len(users)
            if math.isfinite(cap_mean) and cap_mean > 0:
                per_unit = max(0.0, u_r / cap_mean - 1.0) / u_r

    def data_share(g, wp: str, robots_: Sequence[str]) -> float:
        if per_unit <= 0 or not data.usage.get(g.name):
            return 0.0
        pts = [p for p in data.points if p in positions]
        if not pts:
            return 0.0
        speed = min(float(speeds.get(r, 1.0) or 1.0) for r in robots_)
        detour = data.empty_duration + 2.0 * min(dist(wp, p) for p in pts) / speed
        return data.usage[g.name] * per_unit * detour
    trips = _trips(caps, chains, idx) if chains and travel_names is not None else {}

    def leg(r: str, a: str, b: str) -> float:
        """Robot r's travel time a -> b, in the allocation's units."""
        if a == b:
            return 0.0
        if travel_durations and r in travel_durations:
            v = travel_durations[r][idx[a]][idx[b]]
            return math.inf if v is None else float(v)
        return dist(a, b) / float(speeds.get(r, 1.0) or 1.0)

    skipped: List[Dict[str, str]] = []
    goals = []
    groups: Dict[str, List[str]] = {}
    trip_ends: Dict[str, Tuple[str, str]] = {}  # trip waypoint -> (first place, last place)
    for members in _merge_trips(caps.groups(), trips, chains):
        infos = [caps.goal(n) for n in members]
        bad = next((g for g in infos if not g.robots), None)
        if bad is not None:
            for g in infos:
                skipped.append({"goal": g.name, "reason": bad.reason if g is bad else
                                f"depends on {bad.name}: {bad.reason}"})
            continue
        wp = next((g.waypoint for g in infos if g.waypoint), None)
        if wp is None or wp not in positions:
            for g in infos:
                skipped.append({"goal": g.name, "reason": "cannot locate the goal: no waypoint "
                                "argument and no (at robot waypoint) precondition with a known position"})
            continue
        last = infos[-1]
        common = set(last.robots)
        trip = _group_trip(members, trips, common)
        if trip is not None:
            first, final, per = trip
            work = {r: sum(chains[m][r].work for m in members) for r in common}
            duration = min(work[r] + sum(leg(r, a, b) for a, b in zip(per[r], per[r][1:])) for r in common)
            duration += sum(data_share(g, final, sorted(common)) for g in infos)
            # a PDDL identifier (the allocator checks every name), unlike any place's
            wp = "%s__trip__%s__%s" % (last.name, first, final)
            while wp in positions or wp in trip_ends:
                wp += "_"
            trip_ends[wp] = (first, final)
            where = positions[final]
        else:
            duration = sum(min(g.durations[r] for r in common) + data_share(g, wp, sorted(common))
                           for g in infos)
            where = positions[wp]
        goals.append({"name": last.name, "type": last.predicate, "waypoint": wp,
                      "position": [float(v) for v in where],
                      "capability": last.capability, "duration": float(duration)})
        if chains and all(chains.get(last.name, {}).get(r) is not None and chains[last.name][r].final
                          for r in common):
            goals[-1]["final"] = True  # where the robot must end: counted after its other goals
        groups[last.name] = list(members)
    robots = []
    for r in caps.robots:
        entry = {"name": r, "capabilities": list(caps.robot_capabilities.get(r, [])),
                 "speed": float(speeds.get(r, 1.0) or 1.0)}
        s = starts.get(r)
        if s is not None and s in positions:
            entry["start"] = [float(v) for v in positions[s]]
            if travel_names is not None and s in travel_names:
                entry["start_waypoint"] = s
        else:
            entry["start"] = [0.0, 0.0, 0.0]
        if energy is not None and r in energy.robots:
            entry["energy"] = {k: float(v) for k, v in energy.robots[r].items()}
        robots.append(entry)
    surf_points: List[dict] = []
    if data is not None and data_model:
        surf_points = [{"name": p, "waypoint": p, "duration": float(data.empty_duration)}
                       for p in data.points if p in positions]
        if surf_points:
            usage = {name: sum(float(data.usage.get(m, 0.0)) for m in members)
                     for name, members in groups.items()}
            for gdict in goals:
                if usage.get(gdict["name"], 0.0) > 0:
                    gdict["data"] = usage[gdict["name"]]
            for r in robots:
                c = data.capacity.get(r["name"])
                if c is not None and c > 0 and math.isfinite(c):
                    r["data"] = {"capacity": float(c),
                                 "initial": float(max(0.0, (data_initial or {}).get(r["name"], 0.0) or 0.0))}
    waypoints = {n: [float(v) for v in p] for n, p in positions.items()}
    waypoints.update({t: waypoints[final] for t, (_, final) in trip_ends.items()})
    # a robot that cannot move before a helper reaches it (caps.ready: a truck
    # waiting for its driver) starts from a waypoint of its own, its start's row of
    # its travel times later by that wait
    late: Dict[str, Tuple[str, str, float]] = {}
    if travel_names is not None and (travel_durations or travel_distance is not None):
        for entry in robots:
            wait = float(caps.ready.get(entry["name"], 0.0) or 0.0)
            s = entry.get("start_waypoint")
            if wait > 0 and s in idx and (travel_distance is not None or entry["name"] in travel_durations):
                wp = "%s__ready" % entry["name"]
                while wp in waypoints:
                    wp += "_"
                late[wp] = (entry["name"], s, wait)
                entry["start_waypoint"] = wp
                waypoints[wp] = waypoints[s]
    mission = {"robots": robots, "goals": goals, "waypoints": waypoints,
               "settings": {"improve": bool(improve)}}
    if gamma is not None:
        mission["settings"]["gamma"] = float(gamma)
    if seed is not None:
        mission["settings"]["seed"] = int(seed)
    if surf_points:
        mission["surface_points"] = surf_points
    if improve_budget_s is not None:
        mission["settings"]["improve_time_budget_s"] = float(improve_budget_s)
    if energy is not None:
        points = [dict(p) for p in energy.recharge_points if p["waypoint"] in positions]
        if points:
            mission["recharge_points"] = points
        else:
            for r in robots:
                r.pop("energy", None)
    def rows(m):
        return [[-1.0 if v is None else float(v) for v in row] for row in m]

    if travel_names is not None and (travel_distance is not None or travel_durations):
        # a trip waypoint is its first place as a destination, its last place as an
        # origin; a late start is its robot's start both ways
        ends = dict(trip_ends)
        ends.update({wp: (start, start) for wp, (_, start, _) in late.items()})
        names = list(travel_names) + list(ends)
        to_ix = [idx[n] if n in idx else idx[ends[n][0]] for n in names]
        from_ix = [idx[n] if n in idx else idx[ends[n][1]] for n in names]

        def extend(m, robot=None):
            """``m`` over ``names``; a late start's row is later by its wait wherever it
            leaves its start: in its robot's durations, or (``robot`` None) in the
            distances, at its speed."""
            if len(names) == len(travel_names):
                return m
            out = [[0.0 if i == j else m[from_ix[i]][to_ix[j]] for j in range(len(names))]
                   for i in range(len(names))]
            for i, n in enumerate(names):
                if n not in late or (robot is not None and late[n][0] != robot):
                    continue
                add = late[n][2] if robot is not None else late[n][2] * float(speeds.get(late[n][0], 1.0) or 1.0)
                # staying where it starts needs no move: only leaving waits
                out[i] = [v if v is None or to_ix[j] == from_ix[i] else v + add for j, v in enumerate(out[i])]
            return out

        mission["travel"] = {"waypoints": names}
        if travel_distance is not None:
            mission["travel"]["distance"] = rows(extend(travel_distance))
        if travel_durations:
            mission["travel"]["durations"] = {r: rows(extend(m, r)) for r, m in travel_durations.items()}
    return mission, groups, skipped


def _trips(caps: Capabilities, chains, idx: Mapping[str, int]) -> Dict[str, Dict[str, List[str]]]:
    """Per goal whose chain (for each capable robot) starts at one known place and
    ends at another: the places of each robot's chain."""
    out: Dict[str, Dict[str, List[str]]] = {}
    for g in caps.goals:
        per = chains.get(g.name) or {}
        if not g.robots or any(r not in per or per[r].final for r in g.robots):
            continue
        places = {r: [p for i, p in enumerate(per[r].places) if i == 0 or p != per[r].places[i - 1]]
                  for r in g.robots}
        ends = {(ps[0], ps[-1]) for ps in places.values() if ps}
        if len(ends) == 1 and len(places) == len(g.robots):
            first, final = next(iter(ends))
            if first != final and first in idx and final in idx:
                out[g.name] = places
    return out


def _group_trip(members: Sequence[str], trips, common) -> Optional[Tuple[str, str, Dict[str, List[str]]]]:
    """(first place, last place, per robot its places) of a group of trips done
    one after the other by one robot (a trip that goes through the same places as
    the one before it is made with it), or None when a member is no trip."""
    if not members or any(m not in trips for m in members) or any(r not in trips[m] for m in members
                                                                   for r in common):
        return None
    per = {}
    for r in common:
        ps: List[str] = []
        for i, m in enumerate(members):
            if i and trips[m][r] == trips[members[i - 1]][r]:
                continue
            for p in trips[m][r]:
                if not ps or ps[-1] != p:
                    ps.append(p)
        per[r] = ps
    ends = {(ps[0], ps[-1]) for ps in per.values()}
    return (ends.pop() + (per,)) if len(ends) == 1 else None


def _merge_trips(groups: List[List[str]], trips, chains) -> List[List[str]]:
    """The dependency groups, with the single goals whose trips take every robot
    through the same places, consuming no unit store, merged into one group (one
    robot, one trip)."""
    out: List[List[str]] = []
    seen: Dict[Tuple, int] = {}
    for members in groups:
        key = None
        if (len(members) == 1 and members[0] in trips
                and not any(c.restores for c in chains[members[0]].values())):
            key = tuple(sorted((r, tuple(ps)) for r, ps in trips[members[0]].items()))
        if key is not None and key in seen:
            out[seen[key]].extend(members)
            continue
        if key is not None:
            seen[key] = len(out)
        out.append(list(members))
    return out


def run_allocator(mission: dict, binary: Optional[str] = None, timeout_s: float = 60.0,
                  workdir: Optional[str] = None) -> Allocation:
    """Run dhrta_allocate on ``mission`` (its settings travel inside it, once);
    AllocationError on any failure."""
    binary = binary or find_allocator()
    if binary is None:
        raise AllocationError("dhrta_allocate is not built: run `make build` (or set "
                              "DHRTA_ALLOCATE to the binary, or source a devel space)")
    if not mission.get("goals"):
        return Allocation(robots={r["name"]: RobotAllocation(r["name"], []) for r in mission["robots"]})
    with tempfile.TemporaryDirectory(prefix="dhrta_alloc_", dir=workdir) as tmp:
        inp = os.path.join(tmp, "mission.json")
        out = os.path.join(tmp, "allocation.json")   # --out DIR writes DIR/allocation.json
        with open(inp, "w", encoding="utf-8") as fh:
            json.dump(mission, fh)
        argv = [binary, "--mission", inp, "--json", "--out", tmp]
        try:
            proc = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  timeout=timeout_s, text=True)
        except subprocess.TimeoutExpired:
            raise AllocationError(f"dhrta_allocate did not finish in {timeout_s:g} s") from None
        except OSError as exc:
            raise AllocationError(f"cannot run {binary}: {exc}") from exc
        if proc.returncode != 0:
            tail = "\n".join(proc.stderr.strip().splitlines()[-10:])
            raise AllocationError(f"dhrta_allocate failed (exit {proc.returncode}): {tail}")
        try:
            with open(out, encoding="utf-8") as fh:
                raw = json.load(fh)
        except (OSError, ValueError) as exc:
            raise AllocationError(f"dhrta_allocate wrote no readable result: {exc}") from exc
    robots = {}
    for r in raw.get("robots", []):
        robots[r["name"]] = RobotAllocation(name=r["name"], goals=list(r.get("goals") or []),
                                            makespan=float(r.get("makespan") or 0.0),
                                            travel=float(r.get("travel") or 0.0),
                                            region=r.get("region"))
    for r in mission["robots"]:
        robots.setdefault(r["name"], RobotAllocation(r["name"], []))
    return Allocation(robots=robots, unallocated=list(raw.get("unallocated") or []),
                      estimated_makespan=float(raw.get("estimated_makespan") or 0.0),
                      estimated_makespan_before_improvement=float(
                          raw.get("estimated_makespan_before_improvement") or 0.0),
                      allocation_s=float(raw.get("allocation_s") or 0.0), raw=raw)
