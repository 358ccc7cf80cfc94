"""Fleet launcher: one ``launch/auv.launch`` per AUV of a mission file.

roslaunch XML has no loops, so ``mission.launch`` starts this node, which reads
the mission's vehicle names and runs one child ``roslaunch --wait auv.launch
auv:=NAME ...`` per AUV (argv lists, never a shell; each child in its own process
group). A child that exits by itself is started again (at most ``max_restarts``
times: the nodes inside already respawn, so this is for a dead roslaunch); when
the launcher stops, every child gets SIGINT (roslaunch's clean shutdown), then
SIGTERM and SIGKILL after bounded waits.

:class:`Fleet` is plain Python (no rospy): ``fleet_launcher_main`` is the thin ROS
wrapper (parameters ``~mission`` (or ``/mission_file``), ``~launch_file``,
``~args`` (dict: arg -> value for every AUV), ``~auv_args`` (dict: AUV -> dict
merged over ``~args``, e.g. a ``machine`` per AUV), ``~vehicles`` (a subset,
default all), ``~log_dir`` (each child's output to ``LOG_DIR/<auv>.log``; default:
the launcher's own output), ``~max_restarts``).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence

from dhrta.util.process import stop_groups

__all__ = ["FleetError", "FleetConfig", "vehicle_names", "mission_planning", "child_argv", "Fleet", "Child"]


class FleetError(ValueError):
    """A bad mission file or launcher parameter; the message names it."""


def _valid_name(name: Any) -> bool:
    return (isinstance(name, str) and bool(name) and name[0].isascii() and name[0].isalpha()
            and all(c.isascii() and (c.isalnum() or c in "-_") for c in name))


def vehicle_names(data: Any, source: str = "mission") -> List[str]:
    """The ``vehicles[].name`` of a mission YAML (checked: valid identifiers, unique)."""
    if not isinstance(data, Mapping):
        raise FleetError("%s: the file is not a mapping" % source)
    vs = data.get("vehicles")
    if not isinstance(vs, list) or not vs:
        raise FleetError("%s: vehicles: a non-empty list is required" % source)
    names: List[str] = []
    for i, v in enumerate(vs):
        name = v.get("name") if isinstance(v, Mapping) else None
        if not _valid_name(name):
            raise FleetError("%s: vehicles[%d].name: a valid name (letter, then letters, digits, - or _) is "
                             "required, got %r" % (source, i, name))
        if name in names:
            raise FleetError("%s: vehicles[%d].name: duplicate vehicle %r" % (source, i, name))
        names.append(name)
    return names


def mission_planning(data: Any) -> Dict[str, Any]:
    """The mission's ``planning`` section ({} when absent)."""
    p = data.get("planning") if isinstance(data, Mapping) else None
    return dict(p) if isinstance(p, Mapping) else {}


def _arg_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def child_argv(command: Sequence[str], launch_file: str, auv: str, args: Mapping[str, Any]) -> List[str]:
    """``command + [launch_file, auv:=AUV, k:=v ...]`` (args sorted; ``auv`` from the fleet)."""
    argv = list(command) + [launch_file, "auv:=%s" % auv]
    for k in sorted(args):
        if k == "auv":
            continue
        if not isinstance(k, str) or not k or not all(c.isalnum() or c == "_" for c in k):
            raise FleetError("launch argument name %r is not valid" % (k,))
        argv.append("%s:=%s" % (k, _arg_value(args[k])))
    return argv


@dataclass
class Child:
    auv: str
    argv: List[str]
    proc: Any = None
    restarts: int = 0
    log: Any = None
    gave_up: bool = False


class Fleet:
    """One child process per AUV; ``start``, then ``poll`` now and then, then ``stop``."""

    def __init__(self, launch_file: str, vehicles: Sequence[str], args: Mapping[str, Any],
                 auv_args: Optional[Mapping[str, Mapping[str, Any]]] = None,
                 command: Sequence[str] = ("roslaunch", "--wait"), log_dir: str = "", max_restarts: int = 3,
                 log: Callable[[str], None] = lambda s: None, popen=subprocess.Popen):
        auv_args = dict(auv_args or {})
        unknown = sorted(set(auv_args) - set(vehicles))
        if unknown:
            raise FleetError("auv_args: %s not a vehicle of the mission (vehicles: %s)"
                             % (", ".join(unknown), ", ".join(vehicles)))
        self.children = []
        for auv in vehicles:
            extra = auv_args.get(auv, {})
            if not isinstance(extra, Mapping):
                raise FleetError("auv_args.%s must be a mapping of launch arguments, got %r" % (auv, extra))
            self.children.append(Child(auv, child_argv(command, launch_file, auv, {**args, **extra})))
        self.log_dir = log_dir
        self.max_restarts = max_restarts
        self.log = log
        self.popen = popen
        self.stopping = False

    def _spawn(self, c: Child) -> None:
        out = None
        if self.log_dir:
            os.makedirs(self.log_dir, exist_ok=True)
            if c.log is None:
                c.log = open(os.path.join(self.log_dir, "%s.log" % c.auv), "ab")
            out = c.log
        c.proc = self.popen(c.argv, stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT if out else None,
                            start_new_session=True)
        self.log("fleet: %s started (pid %d): %s" % (c.auv, c.proc.pid, " ".join(c.argv)))

    def start(self) -> None:
        for c in self.children:
            self._spawn(c)

    def poll(self) -> List[str]:
        """Restart children that exited by themselves; returns a line per event."""
        events = []
        if self.stopping:
            return events
        for c in self.children:
            if c.proc is None or c.gave_up:
                continue
            rc = c.proc.poll()
            if rc is None:
                continue
            if c.restarts >= self.max_restarts:
                c.gave_up = True
                events.append("fleet: %s's roslaunch exited with %d; not restarted again (%d restarts)"
                              % (c.auv, rc, c.restarts))
                continue
            c.restarts += 1
            events.append("fleet: %s's roslaunch exited with %d; restart %d of %d"
                          % (c.auv, rc, c.restarts, self.max_restarts))
            self._spawn(c)
        return events

    def running(self) -> List[str]:
        return [c.auv for c in self.children if c.proc is not None and c.proc.poll() is None]

    def stop(self, sigint_wait: float = 8.0, sigterm_wait: float = 4.0) -> Dict[str, Optional[int]]:
        """SIGINT to every child's process group, then SIGTERM, then SIGKILL, each
        after a bounded wall-time wait (in all under roslaunch's 15 s SIGINT grace, so a
        launcher that roslaunch stops never leaves its children behind); returns AUV -> exit status."""
        self.stopping = True
        auv = {id(c.proc): c.auv for c in self.children if c.proc is not None}
        stop_groups([c.proc for c in self.children if c.proc is not None],
                    ((signal.SIGINT, sigint_wait), (signal.SIGTERM, sigterm_wait), (signal.SIGKILL, 2.0)),
                    lambda live, sig: self.log("fleet: %s still running after %s"
                                               % (", ".join(auv[id(p)] for p in live), signal.Signals(sig).name)))
        for c in self.children:
            if c.log is not None:
                c.log.close()
                c.log = None
        return {c.auv: (c.proc.poll() if c.proc is not None else None) for c in self.children}


def load_yaml(path: str) -> Any:
    import yaml
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as exc:
        raise FleetError("cannot read the mission file %r: %s" % (path, exc.strerror)) from None
    except yaml.YAMLError as exc:
        raise FleetError("%s: not valid YAML: %s" % (path, exc)) from None


def fleet_args(mission: Mapping[str, Any], args: Mapping[str, Any]) -> Dict[str, Any]:
    """Launch args for every AUV: ``args`` with ``mission`` set, and an empty
    ``planner`` / a ``timeout`` <= 0 taken from the mission's ``planning`` section."""
    out = dict(args)
    plan = mission_planning(mission)
    if not str(out.get("planner", "") or "").strip():
        if "planner" in plan:
            out["planner"] = plan["planner"]
        else:
            out.pop("planner", None)  # auv.launch's default
    t = out.get("timeout", None)
    if t is None or (isinstance(t, (int, float)) and not isinstance(t, bool) and t <= 0) or str(t).strip() == "":
        if "timeout" in plan:
            out["timeout"] = plan["timeout"]
        else:
            out.pop("timeout", None)
    return out


@dataclass
class FleetConfig:
    """The fleet_launcher node's parameters, read once and checked (a wrong type
    is a FleetError naming the parameter)."""
    mission: str
    launch_file: str
    vehicles: List[str] = field(default_factory=list)     # [] = every vehicle of the mission
    args: Dict[str, Any] = field(default_factory=dict)
    auv_args: Dict[str, Any] = field(default_factory=dict)
    max_restarts: int = 3
    log_dir: str = ""

    @staticmethod
    def from_params(get: Callable[[str, Any], Any]) -> "FleetConfig":
        """``get(name, default)`` reads ``~name`` (``/mission_file`` for the mission when ``~mission`` is unset)."""
        def typed(name, default, kind, what):
            v = get(name, default)
            if isinstance(v, bool) and kind is not bool or not isinstance(v, kind):
                raise FleetError("parameter ~%s must be %s, got %r" % (name, what, v))
            return v

        mission = typed("mission", "", str, "a string") or typed("/mission_file", "", str, "a string")
        if not mission:
            raise FleetError("parameter ~mission (or /mission_file) is required")
        launch_file = typed("launch_file", "", str, "a string")
        if not os.path.isfile(launch_file):
            raise FleetError("parameter ~launch_file: no such file %r" % (launch_file,))
        vehicles = typed("vehicles", [], list, "a list of vehicle names")
        if not all(isinstance(v, str) for v in vehicles):
            raise FleetError("parameter ~vehicles must be a list of vehicle names, got %r" % (vehicles,))
        max_restarts = typed("max_restarts", 3, int, "an integer >= 0")
        if max_restarts < 0:
            raise FleetError("parameter ~max_restarts must be an integer >= 0, got %r" % (max_restarts,))
        return FleetConfig(os.path.abspath(os.path.expanduser(mission)), launch_file, list(vehicles),
                           dict(typed("args", {}, dict, "a dict of launch arguments")),
                           dict(typed("auv_args", {}, dict, "a dict: AUV -> its launch arguments")),
                           max_restarts, typed("log_dir", "", str, "a string"))


def fleet_launcher_main() -> None:
    """The ``fleet_launcher`` node (thin ROS wrapper)."""
    import rospy
    from dhrta.util import cli
    cli.node_cli("fleet_launcher", "Starts and watches one stack per AUV of the mission (auv.launch), restarts a\n"
                                   "crashed one, and stops them all at the end.")
    rospy.init_node("fleet_launcher")
    try:
        cfg = FleetConfig.from_params(lambda n, d: rospy.get_param(n if n.startswith("/") else "~" + n, d))
        data = load_yaml(cfg.mission)
        names = vehicle_names(data, cfg.mission)
        if cfg.vehicles:
            if not set(cfg.vehicles) <= set(names):
                raise FleetError("parameter ~vehicles: %r is not a list of the mission's vehicles (%s)"
                                 % (cfg.vehicles, ", ".join(names)))
            names = [n for n in names if n in cfg.vehicles]
        fleet = Fleet(cfg.launch_file, names, {**fleet_args(data, cfg.args), "mission": cfg.mission}, cfg.auv_args,
                      log_dir=cfg.log_dir, max_restarts=cfg.max_restarts, log=rospy.loginfo)
    except FleetError as exc:
        rospy.logfatal("fleet_launcher: %s", exc)
        sys.stderr.write("fleet_launcher: %s\n" % exc)
        sys.exit(1)
    fleet.start()
    rospy.loginfo("fleet_launcher: %d AUV stacks: %s", len(names), ", ".join(names))
    try:
        while not rospy.is_shutdown():
            for e in fleet.poll():
                rospy.logwarn(e)
            time.sleep(0.5)  # wall time: the ROS clock may not run yet (use_sim_time)
    finally:
        codes = fleet.stop()
        sys.stderr.write("fleet_launcher: stopped %s\n" % ", ".join("%s=%s" % kv for kv in codes.items()))
