"""The allocation input of a mission file (no ROS): the same dictionary
``dhrta_allocate`` reads (:func:`dhrta.alloc.allocator.build_mission` writes it
for PDDL problems), built from a :class:`dhrta.mission.model.Mission` and the
vehicles' path-length matrices.  The mission coordinator turns it into a
GoalAllocation request (:mod:`dhrta.alloc.request_ros`), the offline tools run
``dhrta_allocate`` on it: one model, so both allocate a mission identically.

What it holds: every vehicle with its capabilities, start, speed, energy model
and data buffer; every goal at its waypoint with its duration and the data it
records (from the domain's data model); the docks and the surface points (with
the domain's broadcast time); each vehicle's own travel times (its path
lengths over its speed) and the mean path lengths; the mission's gamma.
"""
from __future__ import annotations

from typing import Dict, Mapping, Optional, Sequence

from dhrta.alloc.resources import DomainDataModel


def mission_allocation_input(mission, matrices: Mapping[str, object],
                             data: Optional[DomainDataModel] = None,
                             names: Optional[Sequence[str]] = None) -> dict:
    """The allocation dictionary of ``mission`` (see the module doc).
    ``matrices`` maps each vehicle to a :class:`dhrta.mission.pddl.TravelMatrix`
    of path lengths (metres, None = unreachable) over ``names`` (default: the
    mission's relevant waypoints)."""
    from dhrta.mission.model import TASK_TYPES
    names = list(names or mission.relevant_waypoints())
    pos = {n: list(mission.waypoints[n].position) for n in names}
    durations: Dict[str, list] = {}
    for v in mission.vehicles:
        m = matrices.get(v.name)
        if m is None:
            continue
        ix = m.index()
        rows = []
        for a in names:
            row = []
            for b in names:
                d = m.lengths[ix[a]][ix[b]] if a in ix and b in ix else None
                row.append(-1.0 if d is None else float(d) / float(v.speed))
            rows.append(row)
        durations[v.name] = rows
    mean = []
    for a in names:
        row = []
        for b in names:
            vals = [m.length(a, b) for m in matrices.values() if a in m.index() and b in m.index()]
            ok = [x for x in vals if x is not None]
            row.append(sum(ok) / len(ok) if ok else -1.0)
        mean.append(row)
    robots = []
    for v in mission.vehicles:
        r = {"name": v.name, "capabilities": list(v.capabilities), "start": list(v.position),
             "start_waypoint": v.start_waypoint, "speed": float(v.speed),
             "energy": {"capacity": float(v.energy.capacity), "initial": float(v.energy.initial),
                        "per_metre": float(v.energy.per_metre),
                        "per_action_second": float(v.energy.per_action_second)}}
        if data is not None and v.data_capacity:
            r["data"] = {"capacity": float(v.data_capacity), "initial": 0.0}
        robots.append(r)
    goals = []
    for g in mission.goals:
        entry = {"name": g.name, "type": g.type, "waypoint": g.waypoint, "position": pos[g.waypoint],
                 "capability": g.type, "duration": float(g.duration)}
        units = data.units.get(TASK_TYPES[g.type][0], 0.0) if data is not None else 0.0
        if units > 0:
            entry["data"] = float(units)
        goals.append(entry)
    out = {"robots": robots, "goals": goals, "waypoints": pos,
           "recharge_points": [{"name": d.name, "waypoint": d.waypoint,
                                "rate": float(d.rate)} for d in mission.docks],
           "travel": {"waypoints": names, "distance": mean, "durations": durations},
           "settings": {}}
    if data is not None and mission.surface_points:
        out["surface_points"] = [{"name": s.name, "waypoint": s.waypoint,
                                  "duration": float(data.empty_duration)} for s in mission.surface_points]
    else:
        for r in robots:
            r.pop("data", None)
        for g in goals:
            g.pop("data", None)
    if getattr(mission.planning, "gamma", None) is not None:
        out["settings"]["gamma"] = float(mission.planning.gamma)
    return out
