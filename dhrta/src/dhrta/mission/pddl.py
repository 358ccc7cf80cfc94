"""Mission + travel matrix -> PDDL problems for the dhrta_auv domain (no ROS).

The problem is built by :func:`dhrta.mission.problem_gen.problem_model` (the one builder of
problems for our domain); only the travel distances are then replaced by the
navigation service's path lengths for that vehicle (``(distance a b)``, metres,
and ``(dock_distance w)``, the path length to the nearest reachable dock).
Unreachable pairs get no ``distance`` value: a navigation between them is then
inapplicable (an undefined fluent), which is what the planner must see.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from dhrta.mission import problem_gen
from dhrta.mission.model import Mission, TASK_TYPES, Vehicle
from dhrta.pddl.model import Problem as PddlProblem
from dhrta.pddl.numbers import pddl_number
from dhrta.pddl.writer import write_problem as write_pddl

__all__ = ["TravelMatrix", "euclidean_matrix", "robot_problem", "fleet_problem", "fleet_state_problem", "problem_text",
           "goal_atoms", "ACTION_OF_PREDICATE"]

#: goal predicate -> the domain action that achieves it
ACTION_OF_PREDICATE = {
    "image_taken": "take_image", "rock_sampled": "rock_inspection", "soil_sampled": "soil_inspection",
    "structure_identified": "structure_id", "valve_inspected": "valve_inspection",
    "valve_turned": "turn_valve",
}


@dataclass
class TravelMatrix:
    """Path lengths (m) between named points for one vehicle; ``None`` = unreachable."""
    names: List[str]
    lengths: List[List[Optional[float]]]

    def index(self) -> Dict[str, int]:
        return {n: i for i, n in enumerate(self.names)}

    def length(self, a: str, b: str) -> Optional[float]:
        ix = self.index()
        return self.lengths[ix[a]][ix[b]]

    @staticmethod
    def from_row_major(names: Sequence[str], flat: Sequence[float]) -> "TravelMatrix":
        n = len(names)
        if len(flat) != n * n:
            raise ValueError("matrix of %d values for %d names" % (len(flat), n))
        rows = [[(None if flat[i * n + j] < 0 else float(flat[i * n + j])) for j in range(n)]
                for i in range(n)]
        for i in range(n):
            rows[i][i] = 0.0
        return TravelMatrix(list(names), rows)

    def unreachable(self) -> List[Tuple[str, str]]:
        return [(a, b) for i, a in enumerate(self.names) for j, b in enumerate(self.names)
                if i != j and self.lengths[i][j] is None]


def euclidean_matrix(mission: Mission, names: Optional[Sequence[str]] = None) -> TravelMatrix:
    """Straight-line distances (for tests and offline use)."""
    names = list(names or mission.relevant_waypoints())
    pos = [mission.waypoints[n].position for n in names]
    return TravelMatrix(names, [[round(math.dist(p, q), 1) for q in pos] for p in pos])


class _MissionRobot(problem_gen.Robot):
    """problem_gen's Robot with the mission's own capability list (not a Table 1 class)."""

    def __init__(self, caps: Sequence[str], **kw):
        super().__init__(**kw)
        self._caps = tuple(c for c in TASK_TYPES if c in caps)   # writer's (task table) order

    @property
    def capabilities(self):
        return self._caps


def _klass(caps: Sequence[str]) -> str:
    for k, v in problem_gen.ROBOT_CLASSES.items():
        if set(v) == set(caps):
            return k
    return "custom"


def _robot(mission: Mission, v: Vehicle) -> _MissionRobot:
    rates = [d.rate for d in mission.docks]
    return _MissionRobot(v.capabilities, name=v.name, klass=_klass(v.capabilities), start=v.start_waypoint,
                         speed=v.speed, energy=v.energy.initial, energy_capacity=v.energy.capacity,
                         energy_per_metre=v.energy.per_metre,
                         recharge_rate=min(rates) if rates else 1.0, data=0, data_capacity=v.data_capacity)


def goal_atoms(mission: Mission, goal_names: Iterable[str]) -> List[Tuple[str, str]]:
    return [mission.goal(g).atom for g in goal_names]


def _problem(mission: Mission, vehicles: Sequence[Vehicle], goal_names: Sequence[str],
             matrices: Mapping[str, TravelMatrix], name: str) -> PddlProblem:
    goals = [mission.goal(g) for g in goal_names]
    wps = problem_gen_waypoints(mission, vehicles, goals)
    valves = {}
    for val in mission.valves():
        if val.waypoint in wps:
            valves[val.waypoint] = "valve_open" if val.state == "open" else "valve_closed"
    docks = [w for w in mission.dock_waypoints() if w in wps]
    pb = problem_gen.Problem(name, [_robot(mission, v) for v in vehicles], wps,
                             [g.atom for g in goals], docks,
                             [w for w in mission.surface_waypoints() if w in wps], valves,
                             comment="dhrta mission %s: %s, goals %s" % (
                                 mission.name, ", ".join(v.name for v in vehicles),
                                 " ".join(goal_names) or "none"))
    return _with_matrix(problem_gen.problem_model(pb), vehicles, matrices, list(wps), docks)


def problem_gen_waypoints(mission: Mission, vehicles: Sequence[Vehicle], goals) -> Dict[str, tuple]:
    """Waypoints of a problem: its goals' waypoints, every dock and surface point,
    and the vehicles' starts (the pruning that keeps per-robot problems small)."""
    names: List[str] = []
    for n in ([g.waypoint for g in goals] + mission.dock_waypoints() + mission.surface_waypoints()
              + [v.start_waypoint for v in vehicles]):
        if n not in names:
            names.append(n)
    return {n: mission.waypoints[n].position for n in names}


def _fmt(x: float) -> str:
    return pddl_number(x, problem_gen.DISTANCE_DIGITS)


def _with_matrix(prob: PddlProblem, vehicles: Sequence[Vehicle], matrices: Mapping[str, TravelMatrix],
                 wps: List[str], docks: List[str]) -> PddlProblem:
    """Replace the writer's Euclidean distances by the vehicles' path lengths
    (several vehicles: the longest reachable length, unreachable when none reaches)."""
    def length(a: str, b: str) -> Optional[float]:
        vals = []
        for v in vehicles:
            m = matrices.get(v.name)
            if m is None:
                raise KeyError("no travel matrix for vehicle %s" % v.name)
            ix = m.index()
            if a not in ix or b not in ix:
                raise KeyError("travel matrix of %s lacks waypoint %s" % (v.name, a if a not in ix else b))
            vals.append(m.lengths[ix[a]][ix[b]])
        ok = [x for x in vals if x is not None]
        return max(ok) if ok else None

    init = []
    for e in prob.init:
        if isinstance(e, tuple) and len(e) == 3 and e[0] == "=" and isinstance(e[1], tuple) \
                and e[1][0] in ("distance", "dock_distance"):
            continue
        init.append(e)
    for a in wps:
        reach = [length(a, d) for d in docks]
        reach = [x for x in reach if x is not None]
        init.append(("=", ("dock_distance", a), _fmt(min(reach) if reach else 0.0)))
    for a in wps:
        for b in wps:
            if a != b:
                d = length(a, b)
                if d is not None:
                    init.append(("=", ("distance", a, b), _fmt(max(d, 0.1))))
    return PddlProblem(name=prob.name, domain_name=prob.domain_name, requirements=prob.requirements,
                       objects=dict(prob.objects), init=tuple(init), goal=prob.goal, metric=prob.metric)


def robot_problem(mission: Mission, robot: str, goal_names: Sequence[str],
                  matrices: Mapping[str, TravelMatrix], name: Optional[str] = None) -> PddlProblem:
    """The PDDL problem of ``robot`` alone with its allocated ``goal_names``."""
    v = mission.vehicle(robot)
    for g in goal_names:
        if mission.goal(g).type not in v.capabilities:
            raise ValueError("goal %s (%s) given to %s, which lacks the capability"
                             % (g, mission.goal(g).type, robot))
    return _problem(mission, [v], goal_names, matrices, name or "%s_%s" % (mission.name, robot))


def fleet_problem(mission: Mission, matrices: Mapping[str, TravelMatrix],
                  name: Optional[str] = None) -> PddlProblem:
    """The whole mission as one problem (every vehicle, every goal)."""
    return _problem(mission, mission.vehicles, [g.name for g in mission.goals], matrices,
                    name or mission.name)


def problem_text(prob: PddlProblem) -> str:
    return write_pddl(prob)


def fleet_state_problem(mission: Mission, vehicles: Sequence[Vehicle], goal_names: Sequence[str],
                        matrices: Mapping[str, TravelMatrix], data: Optional[Mapping[str, float]] = None,
                        valve_states: Optional[Mapping[str, str]] = None,
                        name: Optional[str] = None) -> PddlProblem:
    """The fleet problem from a state reached during execution (the centralised
    baseline's replanning): ``vehicles`` carry their current waypoint as
    ``start_waypoint`` and their current energy as ``energy.initial`` (copies of
    the mission's); ``data`` (robot -> data sets held) and ``valve_states``
    (valve waypoint -> ``valve_open``/``valve_closed``) override the mission's."""
    prob = _problem(mission, vehicles, goal_names, matrices, name or "%s_fleet" % mission.name)
    data = dict(data or {})
    valve_states = dict(valve_states or {})
    init = []
    for e in prob.init:
        if (isinstance(e, tuple) and len(e) == 3 and e[0] == "=" and isinstance(e[1], tuple)
                and e[1][0] == "data" and len(e[1]) == 2 and e[1][1] in data):
            init.append(("=", e[1], _fmt(float(data[e[1][1]]))))
        elif (isinstance(e, tuple) and len(e) == 3 and e[0] == "valve_in_state" and e[1] in valve_states):
            init.append(("valve_in_state", e[1], valve_states[e[1]]))
        else:
            init.append(e)
    return PddlProblem(name=prob.name, domain_name=prob.domain_name, requirements=prob.requirements,
                       objects=dict(prob.objects), init=tuple(init), goal=prob.goal, metric=prob.metric)


def with_position_waypoints(mission: Mission, matrices: Mapping[str, TravelMatrix],
                            points: Mapping[str, Tuple[float, float, float]]):
    """Copies of ``mission`` and ``matrices`` with extra waypoints ``points``
    (name -> position, e.g. where a navigation cut short left a robot), at
    straight-line lengths from every other point (the executor plans the real
    path from the real pose)."""
    import dataclasses
    from dhrta.mission.model import Waypoint
    if not points:
        return mission, dict(matrices)
    wps = dict(mission.waypoints)
    for n, p in points.items():
        wps[n] = Waypoint(n, float(p[0]), float(p[1]), float(p[2]), synthetic=True)
    out = {}
    for robot, m in matrices.items():
        names = list(m.names) + [n for n in points if n not in m.names]
        ix = m.index()
        rows = []
        for a in names:
            row = []
            for b in names:
                if a in ix and b in ix:
                    row.append(m.lengths[ix[a]][ix[b]])
                else:
                    row.append(round(math.dist(wps[a].position, wps[b].position), 1))
            rows.append(row)
        out[robot] = TravelMatrix(names, rows)
    return dataclasses.replace(mission, waypoints=wps), out
