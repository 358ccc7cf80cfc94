"""Action executors, plain core (no ROS inside): PDDL action -> simulator request.

A dispatched action (ROSPlan's ActionDispatch: a name and parameters keyed by
the domain's parameter names) becomes one request to auv_sim:

* a :class:`NavigateRequest` -- plan a path on ``/navigation/plan_path`` from the
  vehicle's current pose to a waypoint's position, then drive it with
  ``/<auv>/follow_path``;
* a :class:`PerformRequest` -- a timed action on ``/<auv>/perform_action``
  (``take-image``, ``manipulate-valve``, ... with a target, an argument and a
  duration).

The table from domain action names to requests is data (:class:`ActionRule`),
so a user whose domain names its actions differently maps them with a YAML
parameter (``~action_map`` of the executor node, merged over
:data:`DEFAULT_RULES`, which cover ``pddl/dhrta_auv.pddl``)::

    action_map:
      goto:     {kind: navigate, robot: r, to: dest}
      snapshot: {kind: perform, action_type: take-image, robot: r, target: where}
      open_it:  {kind: perform, action_type: manipulate-valve, target: v, argument: "=open"}
      charge:   {kind: perform, action_type: recharge, target: d, duration: until_full}

``argument`` is the name of a parameter whose value is mapped through
``argument_map`` (values missing from the map are an error), or a literal
written ``=value``. ``duration`` is ``planned`` (the dispatch's PDDL duration),
``until_full`` (recharge until the battery is full) or a number of seconds.

Mapping failures are :class:`MappingError` with a message naming the action and
the parameter; the ROS wrapper reports them as ACTION_FAILED.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

__all__ = ["MappingError", "ActionRule", "ActionTable", "NavigateRequest", "PerformRequest", "RunningRecord",
           "DEFAULT_RULES", "SIM_ACTION_TYPES", "VALVE_STATES", "mission_places", "goal_yaw",
           "yaw_of_quaternion", "DispatchLedger", "wall_bound", "out_of_reach", "feedback_info", "ExecutorConfig",
           "load_mission"]

#: Action types auv_sim's ``perform_action`` server knows (dhrta_msgs/PerformAction.action).
SIM_ACTION_TYPES = ("take-image", "take-rock-sample", "take-soil-sample", "identify-structure",
                    "inspect-valve", "manipulate-valve", "recharge", "broadcast")

#: PDDL valve-state objects of our domain -> auv_sim's manipulate-valve argument.
VALVE_STATES = {"valve_open": "open", "valve_closed": "closed", "open": "open", "closed": "closed"}

KINDS = ("navigate", "perform")
DURATIONS = ("planned", "until_full")

Position = Tuple[float, float, float]


class MappingError(ValueError):
    """A dispatched action that cannot be turned into a simulator request, or a bad
    mapping table; the message says which action / parameter / entry."""


@dataclass(frozen=True)
class ActionRule:
    """How one domain action becomes a simulator request.

    :param kind: ``navigate`` or ``perform``.
    :param robot: the parameter naming the robot that executes the action.
    :param to: navigate: the parameter naming the destination waypoint.
    :param origin: navigate: the parameter naming the waypoint it leaves ("" = none);
        the path is planned from there when the vehicle is within reach of it.
    :param action_type: perform: one of :data:`SIM_ACTION_TYPES`.
    :param target: perform: the parameter whose value is the target ("" = none,
        e.g. recharge at the nearest dock).
    :param argument: perform: a parameter name (value mapped through
        ``argument_map``), ``=literal``, or "" (no argument).
    :param duration: ``planned``, ``until_full`` or seconds (> 0).
    :param valve_target: the target is a waypoint beside a valve: send the valve's
        name (from the mission's ``structures[].valves[].waypoint``), so only that
        valve is inspected/turned and not every valve of the structure.
    """
    kind: str
    robot: str = "auv"
    to: str = "to"
    origin: str = ""
    action_type: str = ""
    target: str = ""
    argument: str = ""
    argument_map: Mapping[str, str] = field(default_factory=dict)
    duration: Union[str, float] = "planned"
    valve_target: bool = False

    def __post_init__(self):
        if self.kind not in KINDS:
            raise MappingError("kind must be one of %s, got %r" % (", ".join(KINDS), self.kind))
        if not self.robot:
            raise MappingError("robot: the parameter naming the robot is required")
        if self.kind == "navigate" and not self.to:
            raise MappingError("to: the parameter naming the destination is required for navigate")
        if self.kind == "perform" and self.action_type not in SIM_ACTION_TYPES:
            raise MappingError("action_type must be one of %s, got %r" % (", ".join(SIM_ACTION_TYPES),
                                                                        self.action_type))
        d = self.duration
        if isinstance(d, bool) or not (d in DURATIONS or (isinstance(d, (int, float)) and math.isfinite(d)
                                                          and d > 0)):
            raise MappingError("duration must be 'planned', 'until_full' or seconds > 0, got %r" % (d,))

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "ActionRule":
        if not isinstance(d, Mapping):
            raise MappingError("an entry must be a mapping, got %r" % (d,))
        known = {"kind", "robot", "to", "origin", "action_type", "target", "argument", "argument_map", "duration",
                 "valve_target"}
        extra = sorted(set(d) - known)
        if extra:
            raise MappingError("unknown field(s) %s (known: %s)" % (", ".join(map(str, extra)),
                                                                    ", ".join(sorted(known))))
        kw: Dict[str, Any] = {}
        for k in ("kind", "robot", "to", "origin", "action_type", "target", "argument"):
            if k in d:
                if not isinstance(d[k], str):
                    raise MappingError("%s must be a string, got %r" % (k, d[k]))
                kw[k] = d[k].strip()
        if "argument_map" in d:
            m = d["argument_map"]
            if not isinstance(m, Mapping) or not all(isinstance(k, str) and isinstance(v, str)
                                                     for k, v in m.items()):
                raise MappingError("argument_map must map strings to strings, got %r" % (m,))
            kw["argument_map"] = dict(m)
        if "duration" in d:
            kw["duration"] = d["duration"]
        if "valve_target" in d:
            if not isinstance(d["valve_target"], bool):
                raise MappingError("valve_target must be true or false, got %r" % (d["valve_target"],))
            kw["valve_target"] = d["valve_target"]
        if "kind" not in kw:
            raise MappingError("kind is required (navigate or perform)")
        return ActionRule(**kw)


#: The actions of pddl/dhrta_auv.pddl (see pddl/README.md).
DEFAULT_RULES: Dict[str, ActionRule] = {
    "navigation": ActionRule("navigate", robot="auv", to="to", origin="from"),
    "take_image": ActionRule("perform", action_type="take-image", target="poi"),
    "rock_inspection": ActionRule("perform", action_type="take-rock-sample", target="poi"),
    "soil_inspection": ActionRule("perform", action_type="take-soil-sample", target="poi"),
    "structure_id": ActionRule("perform", action_type="identify-structure", target="poi"),
    "valve_inspection": ActionRule("perform", action_type="inspect-valve", target="poi", valve_target=True),
    "turn_valve": ActionRule("perform", action_type="manipulate-valve", target="poi", argument="s2",
                             argument_map=VALVE_STATES, valve_target=True),
    # energy := energy_capacity in the domain: charge until full, so the simulated
    # battery matches what the plan assumes (it may take longer than planned)
    "refuel": ActionRule("perform", action_type="recharge", target="wp", duration="until_full"),
    "broadcast_data": ActionRule("perform", action_type="broadcast", target="wp"),
}


@dataclass(frozen=True)
class NavigateRequest:
    """Drive ``robot`` to waypoint ``destination`` at ``position`` (ENU, m);
    ``origin``: the position of the waypoint the plan leaves from, if known."""
    robot: str
    destination: str
    position: Position
    planned_duration: float
    origin: Optional[Position] = None


@dataclass(frozen=True)
class PerformRequest:
    """auv_sim PerformAction goal for ``robot``; ``duration`` <= 0 = until full (recharge).

    ``approach``: for a valve named through the waypoint beside it, that waypoint
    and its position -- the simulator checks a valve action against the
    structure (within the action radius of its surface and top), and a vehicle
    that arrived within the acceptance radius of a waypoint near the limit may be
    just out of reach; the executor then closes in on the waypoint and retries."""
    robot: str
    action_type: str
    target: str
    argument: str
    duration: float
    approach: Optional[Tuple[str, Position]] = None


Request = Union[NavigateRequest, PerformRequest]


def _params(params: Union[Mapping[str, str], Iterable[Tuple[str, str]]]) -> Dict[str, str]:
    items = params.items() if isinstance(params, Mapping) else params
    return {str(k).strip().lstrip("?").lower(): str(v).strip() for k, v in items}


class ActionTable:
    """Domain action name -> :class:`ActionRule`; turns dispatches into requests."""

    def __init__(self, rules: Mapping[str, ActionRule], waypoints: Mapping[str, Position],
                 valves: Optional[Mapping[str, str]] = None):
        """:param valves: waypoint -> the valve beside it (see :func:`mission_places`)."""
        self.rules = {k.lower(): v for k, v in rules.items()}
        self.waypoints = {k.lower(): tuple(float(c) for c in v) for k, v in waypoints.items()}
        self.valves = {k.lower(): v for k, v in (valves or {}).items()}

    @staticmethod
    def from_config(overrides: Optional[Mapping[str, Any]], waypoints: Mapping[str, Position],
                    valves: Optional[Mapping[str, str]] = None,
                    defaults: Mapping[str, ActionRule] = DEFAULT_RULES) -> "ActionTable":
        """The defaults with ``overrides`` (a YAML dict: action name -> rule dict, or
        null to drop a default) merged over them."""
        rules = dict(defaults)
        if overrides is None:
            overrides = {}
        if not isinstance(overrides, Mapping):
            raise MappingError("action_map must be a mapping of action names to rules, got %r" % (overrides,))
        for name, d in overrides.items():
            if not isinstance(name, str) or not name.strip():
                raise MappingError("action_map: bad action name %r" % (name,))
            if d is None:
                rules.pop(name.strip(), None)
                continue
            try:
                rules[name.strip()] = ActionRule.from_dict(d)
            except MappingError as exc:
                raise MappingError("action_map.%s: %s" % (name, exc)) from None
        return ActionTable(rules, waypoints, valves)

    def robot_of(self, name: str, params) -> Optional[str]:
        """The robot that executes this action, or None if the action is unknown or
        lacks its robot parameter."""
        rule = self.rules.get(name.strip().lower())
        if rule is None:
            return None
        return _params(params).get(rule.robot.lower())

    def request(self, name: str, params, planned_duration: float) -> Request:
        """The simulator request for one dispatched action; :class:`MappingError` if
        the action is unknown or a parameter is missing or bad."""
        rule = self.rules.get(name.strip().lower())
        if rule is None:
            raise MappingError("unknown action %r: no simulator mapping (known: %s)"
                               % (name, ", ".join(sorted(self.rules))))
        p = _params(params)

        def need(key: str, what: str) -> str:
            v = p.get(key.lower(), "")
            if not v:
                raise MappingError("action %s: parameter %r (%s) is missing (got %s)"
                                   % (name, key, what, ", ".join(sorted(p)) or "no parameters"))
            return v

        robot = need(rule.robot, "the robot")
        if rule.kind == "navigate":
            dest = need(rule.to, "the destination waypoint")
            pos = self.waypoints.get(dest.lower())
            if pos is None:
                raise MappingError("action %s: unknown waypoint %r (not in the mission's waypoints)"
                                   % (name, dest))
            origin = self.waypoints.get(p.get(rule.origin.lower(), "").lower()) if rule.origin else None
            return NavigateRequest(robot, dest, pos, max(0.0, float(planned_duration)), origin)
        target = need(rule.target, "the target") if rule.target else ""
        approach = None
        if rule.valve_target and target.lower() in self.valves:
            if target.lower() in self.waypoints:
                approach = (target, self.waypoints[target.lower()])
            target = self.valves[target.lower()]
        argument = ""
        if rule.argument.startswith("="):
            argument = rule.argument[1:]
        elif rule.argument:
            raw = need(rule.argument, "the argument")
            if rule.argument_map:
                mapped = {k.lower(): v for k, v in rule.argument_map.items()}.get(raw.lower())
                if mapped is None:
                    raise MappingError("action %s: parameter %r = %r has no simulator argument (known: %s)"
                                       % (name, rule.argument, raw, ", ".join(sorted(rule.argument_map))))
                argument = mapped
            else:
                argument = raw
        if rule.duration == "planned":
            duration = float(planned_duration)
            if not math.isfinite(duration) or duration <= 0:
                raise MappingError("action %s: planned duration must be > 0, got %r" % (name, planned_duration))
        elif rule.duration == "until_full":
            duration = 0.0
        else:
            duration = float(rule.duration)
        return PerformRequest(robot, rule.action_type, target, argument, duration, approach)


def yaw_of_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (zyx Euler, rad) of a quaternion; 0 for the all-zero quaternion."""
    if x == y == z == w == 0.0:
        return 0.0
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def goal_yaw(start: Position, goal: Position, current_yaw: float, min_distance: float = 1e-3) -> float:
    """Heading to arrive with: the direction from start to goal in the horizontal
    plane (so a Dubins path needs no loop at the end); the current heading when the
    goal is (horizontally) where the vehicle is."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    if math.hypot(dx, dy) < min_distance:
        return current_yaw
    return math.atan2(dy, dx)


def out_of_reach(message: str) -> bool:
    """A simulator refusal because the vehicle is not close enough to the target
    (auv_sim's World::checkReach messages start with "not at")."""
    m = message.split(": ", 1)[-1] if message.startswith("perform_action: ") else message
    return m.startswith("not at ")


def wall_bound(sim_seconds: float, speed_factor: float, factor: float, slack: float) -> float:
    """Wall seconds to wait for a simulator task expected to take ``sim_seconds``
    when the simulator runs ``speed_factor`` sim s per wall s."""
    return slack + factor * max(0.0, sim_seconds) / max(speed_factor, 1e-9)


class DispatchLedger:
    """Remembers every (plan_id, action_id) accepted, so none runs twice.

    ROSPlan numbers the actions of each plan from 0, so the id is unique within a
    plan; a replan sends a new plan_id."""

    def __init__(self):
        self._seen = set()

    def accept(self, plan_id: int, action_id: int) -> bool:
        key = (int(plan_id), int(action_id))
        if key in self._seen:
            return False
        self._seen.add(key)
        return True

    def __len__(self) -> int:
        return len(self._seen)


class RunningRecord:
    """The action an executor is running, kept in a file (``path``; "" = none kept),
    so that an executor restarted after a crash reports it failed instead of
    leaving its dispatcher waiting for feedback that never comes.

    :meth:`start` before the action runs, :meth:`clear` after its feedback went
    out; :meth:`interrupted` on start-up gives what the previous process left
    (``None`` when it ended cleanly, the file is absent, or unreadable).

    ``run``: the identity of the graph (the master's ``/run_id``): a record left
    under another master is from a stack that is gone (its dispatcher, and its
    plan ids, with it), never reported to the new one."""

    def __init__(self, path: str, run: str = ""):
        self.path = path
        self.run = run

    def start(self, plan_id: int, action_id: int, name: str, parameters: Sequence[Tuple[str, str]]) -> None:
        if self.path:
            from dhrta.util.fsutil import atomic_write_json
            atomic_write_json(self.path, {"plan_id": int(plan_id), "action_id": int(action_id), "name": name,
                                          "parameters": [list(kv) for kv in parameters], "run": self.run})

    def clear(self) -> None:
        if self.path:
            try:
                os.unlink(self.path)
            except FileNotFoundError:
                pass

    def interrupted(self) -> Optional[Dict[str, Any]]:
        """The record left by a process of this graph that died while running an
        action, or None; any other file is ignored (and removed)."""
        if not self.path or not os.path.isfile(self.path):
            return None
        import json
        try:
            with open(self.path, encoding="utf-8") as fh:
                rec = json.load(fh)
            ok = (isinstance(rec, dict) and isinstance(rec.get("plan_id"), int)
                  and isinstance(rec.get("action_id"), int) and isinstance(rec.get("name"), str)
                  and rec.get("run", "") == self.run)
        except (OSError, ValueError):
            ok = False
        if not ok:
            self.clear()
            return None
        return rec


def feedback_info(reason: str, request: Optional[Request] = None, extra: Sequence[Tuple[str, str]] = ()) -> List[Tuple[str, str]]:
    """``information`` key/values of an ActionFeedback."""
    info = [("reason", reason)] if reason else []
    if isinstance(request, NavigateRequest):
        info.append(("destination", request.destination))
    elif isinstance(request, PerformRequest):
        info.append(("sim_action", (request.action_type + " " + request.target).strip()))
    info.extend(extra)
    return info


def mission_places(mission) -> Tuple[Dict[str, Position], Dict[str, str]]:
    """(waypoint -> (x, y, z), waypoint -> the valve beside it) of a checked mission
    (:class:`dhrta.mission.model.Mission`, which gives a waypoint one valve at most)."""
    return ({n: w.position for n, w in mission.waypoints.items()},
            {v.waypoint: v.name for v in mission.valves() if v.waypoint})


def load_mission(path: str) -> Tuple[Dict[str, Position], Dict[str, str]]:
    """:func:`mission_places` of the mission file ``path``, read and checked by
    :func:`dhrta.mission.model.load_mission` (MappingError ``FILE:LINE: FIELD: problem``)."""
    from dhrta.mission.model import MissionError, load_mission as read_mission
    try:
        return mission_places(read_mission(path))
    except MissionError as exc:
        raise MappingError(str(exc)) from None


def _robot_from_namespace(namespace: str) -> str:
    parts = [p for p in (namespace or "").split("/") if p]
    return parts[-1] if parts else ""


@dataclass
class ExecutorConfig:
    """Checked parameters of one AUV's action executor (read once by the node).

    Bounds are WALL seconds: the simulator may run thousands of times faster
    than real time (or fast-as-possible), where sim-time timeouts pass in ms."""
    robot: str
    mission: str
    dispatch_topic: str = "plan_dispatcher/action_dispatch"
    feedback_topic: str = "plan_dispatcher/action_feedback"
    plan_path_service: str = "/navigation/plan_path"
    pose_topic: str = ""
    follow_path_action: str = ""
    perform_action_action: str = ""
    speed_factor: float = 1.0        # sim s per wall s (only to bound waits)
    timeout_factor: float = 3.0      # wait up to factor * expected sim duration / speed_factor
    timeout_slack: float = 30.0      # + this many wall s
    server_timeout: float = 30.0     # wall s to wait for a service, action server or first pose
    plan_time_budget: float = 0.0    # plan_path time_budget (0: the node's default)
    acceptance_radius: float = 0.0   # follow_path acceptance radius (<= 0: the simulator's)
    close_acceptance: float = 0.5    # acceptance radius when closing in on a valve's waypoint
    action_map: Optional[Mapping[str, Any]] = None
    running_file: str = ""           # where the running action is kept (RunningRecord); "" = nowhere

    @staticmethod
    def from_params(get: Callable[[str, Any], Any], namespace: str,
                    global_get: Optional[Callable[[str, Any], Any]] = None) -> "ExecutorConfig":
        """``get(name, default)`` reads a private parameter; ``global_get`` reads
        ``/mission_file`` when ``~mission`` is not set."""
        def string(name, default):
            v = get(name, default)
            if not isinstance(v, str):
                raise MappingError("parameter ~%s must be a string, got %r" % (name, v))
            return v.strip()

        def number(name, default, allow_zero=False):
            v = get(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0 \
                    or (v == 0 and not allow_zero):
                raise MappingError("parameter ~%s must be a number %s 0, got %r"
                                   % (name, ">=" if allow_zero else ">", v))
            return float(v)

        robot = string("robot", "") or _robot_from_namespace(namespace)
        if not robot or not re.match(r"^[A-Za-z][A-Za-z0-9_\-]*$", robot):
            raise MappingError("parameter ~robot: %r is not a vehicle name (set ~robot or run the node "
                               "in the vehicle's namespace)" % robot)
        mission = string("mission", "")
        if not mission and global_get is not None:
            v = global_get("/mission_file", "")
            mission = v.strip() if isinstance(v, str) else ""
        if not mission:
            raise MappingError("parameter ~mission (or /mission_file) is required: the mission YAML "
                               "with the waypoints")
        mission = os.path.abspath(os.path.expanduser(mission))
        if not os.path.isfile(mission):
            raise MappingError("parameter ~mission: no such file %r" % mission)
        amap = get("action_map", None)
        if amap is not None and not isinstance(amap, Mapping):
            raise MappingError("parameter ~action_map must be a mapping, got %r" % (amap,))
        return ExecutorConfig(
            robot=robot, mission=mission,
            dispatch_topic=string("dispatch_topic", "plan_dispatcher/action_dispatch"),
            feedback_topic=string("feedback_topic", "plan_dispatcher/action_feedback"),
            plan_path_service=string("plan_path_service", "/navigation/plan_path"),
            pose_topic=string("pose_topic", "") or "/%s/pose_gt" % robot,
            follow_path_action=string("follow_path_action", "") or "/%s/follow_path" % robot,
            perform_action_action=string("perform_action_action", "") or "/%s/perform_action" % robot,
            speed_factor=number("speed_factor", 1.0),
            timeout_factor=number("timeout_factor", 3.0),
            timeout_slack=number("timeout_slack", 30.0, allow_zero=True),
            server_timeout=number("server_timeout", 30.0),
            plan_time_budget=number("plan_time_budget", 0.0, allow_zero=True),
            acceptance_radius=number("acceptance_radius", 0.0, allow_zero=True),
            close_acceptance=number("close_acceptance", 0.5),
            action_map=amap,
            running_file=os.path.abspath(os.path.expanduser(string("running_file", "")))
            if string("running_file", "") else "")
