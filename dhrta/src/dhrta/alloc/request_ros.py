"""The allocation dictionary (``dhrta_allocate``'s input, see
:mod:`dhrta.alloc.mission_input`) as the fields of a GoalAllocation request:
the one conversion between the offline and the ROS allocation."""
from __future__ import annotations

from typing import Dict, Optional, Sequence


def _point(p):
    from geometry_msgs.msg import Point
    p = list(p) + [0.0] * (3 - len(p))
    return Point(float(p[0]), float(p[1]), float(p[2]))


def goal_allocation_fields(mission: dict, robots: Optional[Sequence[str]] = None,
                           goals: Optional[Sequence[str]] = None) -> Dict:
    """Keyword arguments of a GoalAllocation request (all but ``initial_state``),
    optionally restricted to some robots and goals (a reallocation)."""
    from dhrta_msgs.msg import Goal, RechargePoint, Robot, RobotTravel, SurfacePoint, WaypointDistances
    from dhrta.alloc.request import request_settings
    wps = mission.get("waypoints") or {}

    def where(entry):
        if "position" in entry:
            return _point(entry["position"])
        return _point(wps[entry["waypoint"]])

    rs = [r for r in mission["robots"] if robots is None or r["name"] in robots]
    gs = [g for g in mission["goals"] if goals is None or g["name"] in goals]
    out_robots = []
    for r in rs:
        e = r.get("energy") or {}
        d = r.get("data") or {}
        cap = float(e.get("capacity", 0.0))
        init = float(e.get("initial", cap))
        start = r.get("start") or wps.get(r.get("start_waypoint", ""), [0, 0, 0])
        out_robots.append(Robot(name=r["name"], capabilities=list(r.get("capabilities") or []),
                                start=_point(start), start_waypoint=r.get("start_waypoint", ""),
                                speed=float(r.get("speed", 1.0)), energy_capacity=cap,
                                energy_used=max(0.0, cap - init) if cap > 0 else 0.0,
                                energy_per_metre=float(e.get("per_metre", 0.0)),
                                energy_per_action_second=float(e.get("per_action_second", 0.0)),
                                data_capacity=float(d.get("capacity", 0.0)),
                                data_initial=float(d.get("initial", 0.0))))
    out_goals = [Goal(name=g["name"], type=g.get("type", ""), waypoint=g.get("waypoint", ""),
                      position=where(g), capability=g.get("capability", ""),
                      duration=float(g.get("duration", 0.0)), data=float(g.get("data", 0.0)))
                 for g in gs]
    travel = mission.get("travel") or {}
    names = list(travel.get("waypoints") or [])
    flat = [float(v) for row in (travel.get("distance") or []) for v in row]
    per = [RobotTravel(robot=name, seconds=[float(v) for row in m for v in row])
           for name, m in (travel.get("durations") or {}).items()
           if robots is None or name in robots]
    settings = mission.get("settings") or {}
    return dict(robots=out_robots, goals=out_goals,
                distances=WaypointDistances(names=names, metres=flat),
                recharge_points=[RechargePoint(name=p["name"], position=where(p), rate=float(p["rate"]))
                                 for p in mission.get("recharge_points") or []],
                surface_points=[SurfacePoint(name=p["name"], position=where(p),
                                             duration=float(p.get("duration", 0.0)))
                                for p in mission.get("surface_points") or []],
                robot_travel=per, **request_settings(settings.get("gamma")))


def goal_allocation_request(mission, matrices, robots: Sequence[str], goals: Sequence[str],
                            initial_state: Sequence = (), data=None) -> Dict:
    """The whole GoalAllocation request of a mission for ``goals`` over ``robots``
    (:func:`dhrta.alloc.mission_input.mission_allocation_input` of the mission,
    its vehicles' path-length ``matrices`` and the domain's ``data`` model, a
    :class:`dhrta.alloc.resources.DomainDataModel`), with ``initial_state``
    (snapshots with name, position, waypoint, makespan, travel, goals) for a
    reallocation."""
    from dhrta_msgs.msg import RobotAllocationState
    from dhrta.alloc.mission_input import mission_allocation_input
    fields = goal_allocation_fields(mission_allocation_input(mission, matrices, data), robots, goals)
    fields["initial_state"] = [RobotAllocationState(robot=s.name, position=_point(s.position), waypoint=s.waypoint,
                                                    makespan=s.makespan, travel=s.travel, goals=list(s.goals))
                               for s in initial_state]
    return fields
