"""Mission files: load and validate the whole mission YAML (no ROS inside).

The file is the one auv_sim reads (see auv_sim/config/test_mission.yaml and
auv_sim/include/auv_sim/mission.h: ``mission``, ``vehicles``, ``waypoints``,
``structures`` with ``valves``, ``docks``, ``surface_points``), plus what the
mission coordinator needs:

* ``goals``: ``- {name: g1, type: take-image, waypoint: wp3}``; types are the
  six task names of Table 1 of Carreno et al. (ICAPS 2020).  Valve goals name
  the valve (``{type: manipulate-valve, valve: v1, state: open}``; ``state``
  must differ from the valve's initial state) or its waypoint; an
  identify-structure goal names its waypoint (``structure`` optional).
  ``name`` is optional (default ``g<k>``, 1-based position in the list).
* per vehicle (optional, ignored by auv_sim): ``data_capacity`` (data sets the
  vehicle stores before it must broadcast, default 20).
* per valve (optional): ``waypoint``, the waypoint beside the valve where a
  vehicle inspects and turns it (needed when a goal refers to the valve).
* ``planning`` (optional): ``{planner: portfolio, timeout: 30, gamma: G}`` (gamma: the allocator's default).
* ``coordination`` (optional): ``decentralised`` (default, DHRTA: each AUV
  plans its own goals) or ``centralised`` (one plan for the whole fleet).
* ``failures`` (optional, see pddl/missions/README.md "Failures"): seeded
  failure injection -- action failures, lost vehicles, replanning success
  probability, central-node failure probability.

Every wrong or missing field raises :class:`MissionError`, whose message is
``FILE:LINE: FIELD: problem`` like auv_sim's loader, with the field's path
(``goals[3].waypoint``) and the line of the offending node.  Names are checked
to be valid PDDL identifiers and unique across vehicles, waypoints, structures,
valves, docks and surface points (they share one namespace, as in auv_sim);
unknown keys are ignored, as auv_sim does.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import yaml

#: task type -> (goal predicate, duration s), Table 1 of the paper (the domain's durations)
TASK_TYPES: Dict[str, Tuple[str, float]] = {
    "take-image": ("image_taken", 10.0),
    "take-rock-sample": ("rock_sampled", 30.0),
    "take-soil-sample": ("soil_sampled", 30.0),
    "identify-structure": ("structure_identified", 20.0),
    "inspect-valve": ("valve_inspected", 25.0),
    "manipulate-valve": ("valve_turned", 30.0),
}
VALVE_GOALS = ("inspect-valve", "manipulate-valve")
DEFAULT_DATA_CAPACITY = 20

__all__ = ["MissionError", "Mission", "Vehicle", "Waypoint", "Structure", "Valve", "Dock",
           "SurfacePoint", "Goal", "Planning", "Failures", "FailureEvent", "RandomFailures",
           "COORDINATION_MODES", "TASK_TYPES", "load_mission", "parse_mission",
           "is_pddl_identifier"]


class MissionError(ValueError):
    """A wrong or missing field of a mission file.

    ``str(e)`` is ``FILE:LINE: FIELD: problem``; the parts are attributes."""

    def __init__(self, source: str, line: int, path: str, problem: str):
        self.source, self.line, self.path, self.problem = source, line, path, problem
        super().__init__("%s:%d: %s: %s" % (source, line, path or "<top>", problem))


def is_pddl_identifier(name) -> bool:
    """A letter, then letters, digits, '-' or '_' (as auv_sim's isPddlIdentifier)."""
    return (isinstance(name, str) and bool(name) and name[0].isascii() and name[0].isalpha()
            and all(c.isascii() and (c.isalnum() or c in "-_") for c in name))


# ---------------------------------------------------------------------------
# Model


@dataclass
class Energy:
    capacity: float = 1000.0
    initial: float = 1000.0
    per_metre: float = 0.1
    per_action_second: float = 0.05


@dataclass
class Vehicle:
    name: str
    capabilities: List[str]
    x: float
    y: float
    z: float = -10.0
    yaw: float = 0.0
    speed: float = 1.5
    turning_radius: float = 8.0
    energy: Energy = field(default_factory=Energy)
    data_capacity: int = DEFAULT_DATA_CAPACITY
    start_waypoint: str = ""     # a waypoint at the start pose, or "<name>_start" (added)
    line: int = 0

    @property
    def position(self) -> Tuple[float, float, float]:
        return (self.x, self.y, self.z)


@dataclass
class Waypoint:
    name: str
    x: float
    y: float
    z: float
    line: int = 0
    synthetic: bool = False      # a vehicle's start, not in the file

    @property
    def position(self) -> Tuple[float, float, float]:
        return (self.x, self.y, self.z)


@dataclass
class Valve:
    name: str
    structure: str
    state: str = "closed"
    waypoint: str = ""


@dataclass
class Structure:
    name: str
    x: float
    y: float
    radius: float = 3.0
    height: float = 10.0
    valves: List[Valve] = field(default_factory=list)


@dataclass
class Dock:
    name: str
    waypoint: str
    rate: float = 5.0


@dataclass
class SurfacePoint:
    name: str
    waypoint: str


@dataclass
class Goal:
    name: str
    type: str                  # one of TASK_TYPES
    waypoint: str              # where it is achieved
    valve: str = ""
    structure: str = ""
    state: str = ""            # manipulate-valve: target state
    line: int = 0

    @property
    def predicate(self) -> str:
        return TASK_TYPES[self.type][0]

    @property
    def duration(self) -> float:
        return TASK_TYPES[self.type][1]

    @property
    def atom(self) -> Tuple[str, str]:
        """The PDDL goal atom, e.g. ``("image_taken", "wp3")``."""
        return (self.predicate, self.waypoint)


@dataclass
class Planning:
    planner: str = "portfolio"
    timeout: float = 30.0
    #: Eq. 5 weight; None: the allocator's own default (one place: AllocationConfig)
    gamma: Optional[float] = None


COORDINATION_MODES = ("decentralised", "centralised")


@dataclass
class FailureEvent:
    """One scheduled failure of ``robot`` (``""``: a robot chosen with the
    seed).  Exactly one of ``at`` (simulated seconds since the start of
    execution) and ``fraction`` (of the planned makespan) is set."""
    kind: str                       # "action" | "vehicle"
    robot: str = ""
    at: Optional[float] = None
    fraction: Optional[float] = None


@dataclass
class RandomFailures:
    """``count`` action failures at uniform random times within ``window``
    (fractions of the planned makespan), each of a robot drawn from
    ``robots`` (empty: every vehicle), drawn with the failures' seed."""
    count: int = 0
    window: Tuple[float, float] = (0.2, 0.8)
    robots: List[str] = field(default_factory=list)


@dataclass
class Failures:
    seed: int = 0
    actions: List[FailureEvent] = field(default_factory=list)
    random_actions: RandomFailures = field(default_factory=RandomFailures)
    vehicles_lost: List[FailureEvent] = field(default_factory=list)
    replan_success: float = 1.0                 # P(a replanning attempt succeeds)
    replan_attempts: Optional[int] = None       # attempts per failure (None: the coordinator's ~replan_attempts)
    central_failure_probability: float = 0.0    # P(the central node fails), per (re)planning

    @property
    def any(self) -> bool:
        return bool(self.actions or self.random_actions.count or self.vehicles_lost
                    or self.replan_success < 1.0 or self.central_failure_probability > 0.0)


@dataclass
class Mission:
    name: str
    source: str
    seabed_z: float
    safety_margin: float
    vehicles: List[Vehicle]
    waypoints: Dict[str, Waypoint]          # file order, then the synthetic starts
    structures: List[Structure]
    docks: List[Dock]
    surface_points: List[SurfacePoint]
    goals: List[Goal]
    planning: Planning
    coordination: str = "decentralised"
    failures: Failures = field(default_factory=Failures)

    def vehicle(self, name: str) -> Vehicle:
        for v in self.vehicles:
            if v.name == name:
                return v
        raise KeyError(name)

    def goal(self, name: str) -> Goal:
        for g in self.goals:
            if g.name == name:
                return g
        raise KeyError(name)

    def valves(self) -> List[Valve]:
        return [v for s in self.structures for v in s.valves]

    def dock_waypoints(self) -> List[str]:
        return _unique(d.waypoint for d in self.docks)

    def surface_waypoints(self) -> List[str]:
        return _unique(s.waypoint for s in self.surface_points)

    def goal_waypoints(self) -> List[str]:
        return _unique(g.waypoint for g in self.goals)

    def relevant_waypoints(self) -> List[str]:
        """The waypoints that matter for planning: goal waypoints, docks, surface
        points and every vehicle's start, without repeats."""
        return _unique(self.goal_waypoints() + self.dock_waypoints() + self.surface_waypoints()
                       + [v.start_waypoint for v in self.vehicles])

    def capable(self, goal: Goal) -> List[str]:
        return [v.name for v in self.vehicles if goal.type in v.capabilities]


def _unique(items) -> List[str]:
    out: List[str] = []
    for x in items:
        if x not in out:
            out.append(x)
    return out


# ---------------------------------------------------------------------------
# YAML with line numbers


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader reading floats as YAML 1.2 (and yaml-cpp, so auv_sim) do:
    ``1e12`` and ``1.0e12`` are numbers, not strings (YAML 1.1 wants ``1.0e+12``)."""


_Loader.yaml_implicit_resolvers = {k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


class _Node:
    """A YAML value with the path and (1-based) line where it was written."""

    def __init__(self, value, path: str, line: int):
        self.value, self.path, self.line = value, path, line


def _convert(loader, node, path: str) -> _Node:
    line = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out: Dict[str, _Node] = {}
        for k, v in node.value:
            key = loader.construct_object(k, deep=True)
            if not isinstance(key, str):
                raise _Fail(path, k.start_mark.line + 1, "keys must be strings, got %r" % (key,))
            sub = "%s.%s" % (path, key) if path else key
            if key in out:
                raise _Fail(sub, k.start_mark.line + 1, "duplicate key")
            out[key] = _convert(loader, v, sub)
        return _Node(out, path, line)
    if isinstance(node, yaml.SequenceNode):
        return _Node([_convert(loader, v, "%s[%d]" % (path, i)) for i, v in enumerate(node.value)],
                     path, line)
    return _Node(loader.construct_object(node, deep=True), path, line)


class _Fail(Exception):
    def __init__(self, path: str, line: int, problem: str):
        super().__init__(problem)
        self.path, self.line, self.problem = path, line, problem


class _Reader:
    """Typed access to mapping entries, failing with the field's path and line."""

    def __init__(self):
        self.names: Dict[str, str] = {}   # name -> kind, shared by every named thing

    @staticmethod
    def fail(node: _Node, problem: str, path: Optional[str] = None):
        raise _Fail(node.path if path is None else path, node.line, problem)

    def mapping(self, node: _Node) -> Dict[str, _Node]:
        if not isinstance(node.value, dict):
            self.fail(node, "must be a mapping, got %s" % _kind(node.value))
        return node.value

    def sequence(self, node: _Node) -> List[_Node]:
        if not isinstance(node.value, list):
            self.fail(node, "must be a list, got %s" % _kind(node.value))
        return node.value

    def get(self, parent: _Node, key: str, required: bool = True) -> Optional[_Node]:
        m = self.mapping(parent)
        if key not in m or m[key].value is None:
            if required:
                self.fail(parent, "missing", _sub(parent.path, key))
            return None
        return m[key]

    def number(self, parent: _Node, key: str, default: Optional[float] = None,
               positive: bool = False, non_negative: bool = False) -> float:
        n = self.get(parent, key, required=default is None)
        if n is None:
            return float(default)
        v = n.value
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(n, "must be a number, got %r" % (v,))
        if positive and v <= 0:
            self.fail(n, "must be > 0, got %r" % (v,))
        if non_negative and v < 0:
            self.fail(n, "must be >= 0, got %r" % (v,))
        return float(v)

    def integer(self, parent: _Node, key: str, default: int, minimum: int = 0) -> int:
        n = self.get(parent, key, required=False)
        if n is None:
            return default
        if isinstance(n.value, bool) or not isinstance(n.value, int):
            self.fail(n, "must be an integer, got %r" % (n.value,))
        if n.value < minimum:
            self.fail(n, "must be >= %d, got %r" % (minimum, n.value))
        return n.value

    def string(self, parent: _Node, key: str, default: Optional[str] = None) -> str:
        n = self.get(parent, key, required=default is None)
        if n is None:
            return default  # type: ignore[return-value]
        if not isinstance(n.value, str) or not n.value.strip():
            self.fail(n, "must be a non-empty string, got %r" % (n.value,))
        return n.value.strip()

    def name(self, parent: _Node, kind: str) -> str:
        n = self.get(parent, "name")
        v = n.value
        if not is_pddl_identifier(v):
            self.fail(n, "%r is not a valid PDDL identifier (a letter, then letters, digits, '-' or '_')"
                      % (v,))
        if v.lower() in self.names:
            self.fail(n, "duplicate name '%s' (already a %s)" % (v, self.names[v.lower()]))
        self.names[v.lower()] = kind
        return v


def _structure_beside(structures: List[Structure], w: Waypoint, margin: float, reach: float = 5.0) -> str:
    """The structure nearest to waypoint ``w`` within the simulator's reach
    (``margin + reach`` of its surface), as auv_sim's World::structureOf; "" if none."""
    best, gap_best = "", margin + reach
    for s in structures:
        gap = math.hypot(w.x - s.x, w.y - s.y) - s.radius
        if gap <= gap_best:
            best, gap_best = s.name, gap
    return best


def _sub(path: str, key: str) -> str:
    return "%s.%s" % (path, key) if path else key


def _kind(v) -> str:
    if v is None:
        return "nothing"
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean"}.get(
        type(v), "a number" if isinstance(v, (int, float)) else type(v).__name__)


# ---------------------------------------------------------------------------
# Loading


def load_mission(path: str) -> Mission:
    """Read and check the mission file ``path``.  Raises MissionError (also for
    an unreadable file, at line 0)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as exc:
        raise MissionError(path, 0, "", "cannot read the file: %s" % (exc.strerror or exc))
    return parse_mission(text, path)


def parse_mission(text: str, source: str = "<mission>") -> Mission:
    """Check mission YAML ``text``; ``source`` names it in error messages."""
    try:
        loader = _Loader(text)
        try:
            root = loader.get_single_node()
            if root is None:
                raise MissionError(source, 1, "", "the file is empty")
            tree = _convert(loader, root, "")
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise MissionError(source, (mark.line + 1) if mark else 0, "",
                           "YAML syntax error: %s" % (exc.problem or exc))
    except yaml.YAMLError as exc:
        raise MissionError(source, 0, "", "YAML error: %s" % exc)
    except _Fail as exc:
        raise MissionError(source, exc.line, exc.path, exc.problem)
    try:
        return _build(tree, source)
    except _Fail as exc:
        raise MissionError(source, exc.line, exc.path, exc.problem)


def _build(root: _Node, source: str) -> Mission:
    r = _Reader()
    r.mapping(root)
    mn = r.get(root, "mission")
    r.mapping(mn)
    name_node = r.get(mn, "name")
    name = r.string(mn, "name")
    if not is_pddl_identifier(name):
        r.fail(name_node, "%r is not a valid PDDL identifier" % name)
    seabed = r.number(mn, "seabed_z", -100.0)
    if seabed >= 0:
        r.fail(r.get(mn, "seabed_z"), "must be < 0 (z up, surface z = 0)")
    margin = r.number(mn, "safety_margin", 2.0, non_negative=True)

    def depth(parent: _Node, key: str, default: Optional[float] = None) -> float:
        z = r.number(parent, key, default)
        if z > 0 or z < seabed:
            r.fail(r.get(parent, key, required=False) or parent,
                   "must lie between the seabed (%g) and the surface (0), got %g" % (seabed, z),
                   _sub(parent.path, key))
        return z

    # waypoints ------------------------------------------------------------
    waypoints: Dict[str, Waypoint] = {}
    wseq = r.get(root, "waypoints")
    for n in r.sequence(wseq):
        r.mapping(n)
        wname = r.name(n, "waypoint")
        waypoints[wname] = Waypoint(wname, r.number(n, "x"), r.number(n, "y"), depth(n, "z"), line=n.line)
    if not waypoints:
        r.fail(wseq, "at least one waypoint is required")

    def waypoint_ref(parent: _Node, key: str, required: bool = True) -> str:
        n = r.get(parent, key, required)
        if n is None:
            return ""
        w = r.string(parent, key)
        if w not in waypoints:
            r.fail(n, "unknown waypoint '%s'" % w)
        return w

    # vehicles --------------------------------------------------------------
    vehicles: List[Vehicle] = []
    vseq = r.get(root, "vehicles")
    for n in r.sequence(vseq):
        r.mapping(n)
        vname = r.name(n, "vehicle")
        cn = r.get(n, "capabilities")
        caps: List[str] = []
        for c in r.sequence(cn):
            if c.value not in TASK_TYPES:
                r.fail(c, "unknown capability %r (known: %s)" % (c.value, ", ".join(TASK_TYPES)))
            if c.value in caps:
                r.fail(c, "capability '%s' listed twice" % c.value)
            caps.append(c.value)
        if not caps:
            r.fail(cn, "at least one capability is required")
        st = r.get(n, "start")
        r.mapping(st)
        v = Vehicle(vname, caps, r.number(st, "x"), r.number(st, "y"), depth(st, "z", -10.0),
                    yaw=r.number(st, "yaw", 0.0), speed=r.number(n, "speed", 1.5, positive=True),
                    turning_radius=r.number(n, "turning_radius", 8.0, positive=True),
                    data_capacity=r.integer(n, "data_capacity", DEFAULT_DATA_CAPACITY, minimum=1),
                    line=n.line)
        for key in ("max_yaw_rate", "max_pitch", "max_depth_rate"):
            r.number(n, key, 0.5, positive=True)
        if r.number(n, "max_pitch", 0.5) >= math.pi / 2.0:      # auv_sim refuses it
            r.fail(r.get(n, "max_pitch"), "must be < pi/2 (Euler-angle singularity), got %g"
                   % r.number(n, "max_pitch", 0.5))
        en = r.get(n, "energy", required=False)
        if en is not None:
            r.mapping(en)
            cap = r.number(en, "capacity", 1000.0, positive=True)
            init = r.number(en, "initial", cap, non_negative=True)
            if init > cap:
                r.fail(r.get(en, "initial"), "must be <= capacity (%g)" % cap)
            if init <= 0:
                r.fail(r.get(en, "initial"), "must be > 0: vehicle %s could not move" % vname)
            v.energy = Energy(cap, init, r.number(en, "per_metre", 0.1, non_negative=True),
                              r.number(en, "per_action_second", 0.05, non_negative=True))
        vehicles.append(v)
    if not vehicles:
        r.fail(vseq, "at least one vehicle is required")

    # structures and valves -------------------------------------------------
    structures: List[Structure] = []
    sseq = r.get(root, "structures", required=False)
    valve_wps: Dict[str, str] = {}
    for n in (r.sequence(sseq) if sseq is not None else []):
        r.mapping(n)
        s = Structure(r.name(n, "structure"), r.number(n, "x"), r.number(n, "y"),
                      r.number(n, "radius", 3.0, positive=True), r.number(n, "height", 10.0, positive=True))
        vs = r.get(n, "valves", required=False)
        for vn in (r.sequence(vs) if vs is not None else []):
            r.mapping(vn)
            val = Valve(r.name(vn, "valve"), s.name, r.string(vn, "state", "closed"))
            if val.state not in ("open", "closed"):
                r.fail(r.get(vn, "state"), "must be 'open' or 'closed', got %r" % val.state)
            val.waypoint = waypoint_ref(vn, "waypoint", required=False)
            if val.waypoint:
                if val.waypoint in valve_wps:
                    r.fail(r.get(vn, "waypoint"), "waypoint '%s' is already the waypoint of valve %s"
                           % (val.waypoint, valve_wps[val.waypoint]))
                valve_wps[val.waypoint] = val.name
            s.valves.append(val)
        structures.append(s)

    # docks and surface points --------------------------------------------
    docks: List[Dock] = []
    dseq = r.get(root, "docks", required=False)
    for n in (r.sequence(dseq) if dseq is not None else []):
        r.mapping(n)
        docks.append(Dock(r.name(n, "dock"), waypoint_ref(n, "waypoint"), r.number(n, "rate", 5.0, positive=True)))
    surface: List[SurfacePoint] = []
    pseq = r.get(root, "surface_points", required=False)
    for n in (r.sequence(pseq) if pseq is not None else []):
        r.mapping(n)
        surface.append(SurfacePoint(r.name(n, "surface point"), waypoint_ref(n, "waypoint")))

    # vehicle starts: a waypoint at the start pose, else a synthetic one -----
    for v in vehicles:
        at = [w for w in waypoints.values()
              if not w.synthetic and math.dist(w.position, v.position) <= 0.5]
        if at:
            v.start_waypoint = at[0].name
        else:
            wname = "%s_start" % v.name
            if wname.lower() in r.names:
                raise _Fail("vehicles", v.line, "cannot name the start waypoint of %s '%s': the name is taken"
                            % (v.name, wname))
            r.names[wname.lower()] = "start waypoint"
            waypoints[wname] = Waypoint(wname, v.x, v.y, v.z, line=v.line, synthetic=True)
            v.start_waypoint = wname

    # planning ----------------------------------------------------------------
    planning = Planning()
    pn = r.get(root, "planning", required=False)
    if pn is not None:
        r.mapping(pn)
        planning = Planning(r.string(pn, "planner", planning.planner),
                            r.number(pn, "timeout", planning.timeout, positive=True),
                            r.number(pn, "gamma") if r.get(pn, "gamma", required=False) is not None else None)
        if planning.gamma is not None and not 0.0 <= planning.gamma <= 1.0:
            r.fail(r.get(pn, "gamma"), "must be in [0, 1], got %g" % planning.gamma)

    # goals -------------------------------------------------------------------
    valves = {val.name: val for s in structures for val in s.valves}
    valve_at = {val.waypoint: val for val in valves.values() if val.waypoint}
    struct_names = {s.name for s in structures}
    goals: List[Goal] = []
    gseq = r.get(root, "goals")
    goal_names: Dict[str, int] = {}
    atoms: Dict[Tuple[str, str], str] = {}
    for i, n in enumerate(r.sequence(gseq)):
        r.mapping(n)
        tn = r.get(n, "type")
        gtype = r.string(n, "type")
        if gtype not in TASK_TYPES:
            r.fail(tn, "unknown goal type %r (known: %s)" % (gtype, ", ".join(TASK_TYPES)))
        nn = r.get(n, "name", required=False)
        gname = "g%d" % (i + 1) if nn is None else nn.value
        if not is_pddl_identifier(gname):
            r.fail(nn or n, "%r is not a valid PDDL identifier" % (gname,), _sub(n.path, "name"))
        if gname in goal_names:
            r.fail(nn or n, "duplicate goal name '%s' (also goals[%d])" % (gname, goal_names[gname]),
                   _sub(n.path, "name"))
        goal_names[gname] = i
        g = Goal(gname, gtype, "", line=n.line)
        if gtype in VALVE_GOALS:
            vn = r.get(n, "valve", required=False)
            if vn is not None:
                g.valve = r.string(n, "valve")
                if g.valve not in valves:
                    r.fail(vn, "unknown valve '%s'" % g.valve)
                val = valves[g.valve]
                if not val.waypoint:
                    r.fail(vn, "valve %s has no waypoint (give it 'waypoint:' under structures)" % g.valve)
                g.waypoint = val.waypoint
                if r.get(n, "waypoint", required=False) is not None and waypoint_ref(n, "waypoint") != g.waypoint:
                    r.fail(r.get(n, "waypoint"), "valve %s is at waypoint %s" % (g.valve, val.waypoint))
            else:
                wn = r.get(n, "waypoint", required=False)
                if wn is None:
                    r.fail(n, "missing (a valve goal names its valve)", _sub(n.path, "valve"))
                g.waypoint = waypoint_ref(n, "waypoint")
                if g.waypoint not in valve_at:
                    r.fail(wn, "no valve is at waypoint '%s'" % g.waypoint)
                g.valve = valve_at[g.waypoint].name
            g.structure = valves[g.valve].structure
            if gtype == "manipulate-valve":
                g.state = r.string(n, "state", "")
                sn = r.get(n, "state", required=False)
                if sn is None:
                    r.fail(n, "missing (open or closed)", _sub(n.path, "state"))
                if g.state not in ("open", "closed"):
                    r.fail(sn, "must be 'open' or 'closed', got %r" % g.state)
                if g.state == valves[g.valve].state:
                    r.fail(sn, "valve %s is %s already" % (g.valve, g.state))
        else:
            g.waypoint = waypoint_ref(n, "waypoint")
            if gtype == "identify-structure" and r.get(n, "structure", required=False) is not None:
                g.structure = r.string(n, "structure")
                if g.structure not in struct_names:
                    r.fail(r.get(n, "structure"), "unknown structure '%s'" % g.structure)
            elif gtype == "identify-structure":
                g.structure = _structure_beside(structures, waypoints[g.waypoint], margin)
        if g.atom in atoms:
            r.fail(n, "same goal as %s (%s at %s)" % (atoms[g.atom], gtype, g.waypoint))
        atoms[g.atom] = gname
        if not any(gtype in v.capabilities for v in vehicles):
            r.fail(tn, "no vehicle has the capability '%s'" % gtype)
        goals.append(g)
    if not goals:
        r.fail(gseq, "at least one goal is required")
    _check_reach(r, gseq, vehicles, waypoints, docks, goals)

    # coordination and failures ------------------------------------------------
    coordination = "decentralised"
    cn = r.get(root, "coordination", required=False)
    if cn is not None:
        coordination = r.string(root, "coordination")
        if coordination not in COORDINATION_MODES:
            r.fail(cn, "must be one of %s, got %r" % (", ".join(COORDINATION_MODES), coordination))
    failures = _failures(r, root, [v.name for v in vehicles])

    return Mission(name, source, seabed, margin, vehicles, waypoints, structures, docks, surface,
                   goals, planning, coordination, failures)


def _reach(v: "Vehicle", w: Waypoint, docks: List["Dock"], waypoints: Dict[str, Waypoint]) -> float:
    """Energy left (a bound from above) when ``v`` reaches ``w`` straight from its
    start, or from a dock fully charged; negative when even that is not enough."""
    pm = v.energy.per_metre
    best = v.energy.initial - pm * math.dist(v.position, w.position)
    for d in docks:
        best = max(best, v.energy.capacity - pm * math.dist(waypoints[d.waypoint].position, w.position))
    return best


def _check_reach(r: _Reader, gseq: _Node, vehicles: List["Vehicle"], waypoints: Dict[str, Waypoint],
                 docks: List["Dock"], goals: List[Goal]) -> None:
    """Before planning: every goal's waypoint lies within the energy of a vehicle
    able to achieve it (straight-line distance, a lower bound on any path), and every
    vehicle with goals it could do can reach one of them or a dock."""
    by_line = {n.line: n for n in r.sequence(gseq)}
    for g in goals:
        able = [v for v in vehicles if g.type in v.capabilities]
        w = waypoints[g.waypoint]
        if able and all(_reach(v, w, docks, waypoints) < 0 for v in able):
            v = min(able, key=lambda x: math.dist(x.position, w.position))
            n = by_line.get(g.line, gseq)
            r.fail(n, "waypoint %s at (%g, %g, %g) is out of reach: it is %.6g m from the nearest vehicle "
                   "able to %s (%s, energy %g at %g per metre)%s"
                   % (w.name, w.x, w.y, w.z, math.dist(v.position, w.position), g.type, v.name,
                      v.energy.initial, v.energy.per_metre, " and from every dock" if docks else ""),
                   _sub(n.path, "waypoint"))
    for v in vehicles:
        mine = [g for g in goals if g.type in v.capabilities]
        if not mine or v.energy.per_metre <= 0:
            continue
        targets = [waypoints[g.waypoint] for g in mine] + [waypoints[d.waypoint] for d in docks]
        near = min(targets, key=lambda w: math.dist(v.position, w.position))
        need = v.energy.per_metre * math.dist(v.position, near.position)
        if need > v.energy.initial:
            raise _Fail("vehicles", v.line, "vehicle %s: energy.initial %g is too little to reach any of its "
                        "goals or a dock (the nearest, %s, needs %.4g)" % (v.name, v.energy.initial, near.name, need))


def _probability(r: _Reader, parent: _Node, key: str, default: float) -> float:
    p = r.number(parent, key, default)
    if not 0.0 <= p <= 1.0:
        r.fail(r.get(parent, key), "must be a probability in [0, 1], got %g" % p)
    return p


def _failure_event(r: _Reader, n: _Node, kind: str, robots: List[str]) -> FailureEvent:
    r.mapping(n)
    ev = FailureEvent(kind)
    rn = r.get(n, "robot", required=False)
    if rn is not None:
        ev.robot = r.string(n, "robot")
        if ev.robot not in robots:
            r.fail(rn, "unknown vehicle '%s'" % ev.robot)
    has_at = r.get(n, "at", required=False) is not None
    has_fr = r.get(n, "fraction", required=False) is not None
    if has_at == has_fr:
        r.fail(n, "give exactly one of 'at' (simulated s) and 'fraction' (of the planned makespan)")
    if has_at:
        ev.at = r.number(n, "at", non_negative=True)
    else:
        ev.fraction = r.number(n, "fraction")
        if not 0.0 <= ev.fraction <= 1.0:
            r.fail(r.get(n, "fraction"), "must be in [0, 1], got %g" % ev.fraction)
    return ev


def _failures(r: _Reader, root: _Node, robots: List[str]) -> Failures:
    fn = r.get(root, "failures", required=False)
    f = Failures()
    if fn is None:
        return f
    r.mapping(fn)
    f.seed = r.integer(fn, "seed", 0)
    an = r.get(fn, "actions", required=False)
    if an is not None and isinstance(an.value, list):
        f.actions = [_failure_event(r, e, "action", robots) for e in an.value]
    elif an is not None:
        r.mapping(an)
        f.random_actions.count = r.integer(an, "count", 0)
        wn = r.get(an, "window", required=False)
        if wn is not None:
            w = r.sequence(wn)
            vals = []
            for x in w:
                if isinstance(x.value, bool) or not isinstance(x.value, (int, float)):
                    r.fail(x, "must be a number, got %r" % (x.value,))
                vals.append(float(x.value))
            if len(vals) != 2 or not 0.0 <= vals[0] <= vals[1] <= 1.0:
                r.fail(wn, "must be [lo, hi] with 0 <= lo <= hi <= 1")
            f.random_actions.window = (vals[0], vals[1])
        rs = r.get(an, "robots", required=False)
        for x in (r.sequence(rs) if rs is not None else []):
            if x.value not in robots:
                r.fail(x, "unknown vehicle %r" % (x.value,))
            f.random_actions.robots.append(x.value)
    vn = r.get(fn, "vehicles_lost", required=False)
    for e in (r.sequence(vn) if vn is not None else []):
        ev = _failure_event(r, e, "vehicle", robots)
        f.vehicles_lost.append(ev)
    pn = r.get(fn, "planner", required=False)
    if pn is not None:
        r.mapping(pn)
        f.replan_success = _probability(r, pn, "replan_success", 1.0)
        if r.get(pn, "attempts", required=False) is not None:
            f.replan_attempts = r.integer(pn, "attempts", 0)
    cn = r.get(fn, "central_node", required=False)
    if cn is not None:
        r.mapping(cn)
        f.central_failure_probability = _probability(r, cn, "failure_probability", 0.0)
    return f
