"""The fleet's launch file: one ``auv.launch`` include per AUV of a mission.

roslaunch XML has no loops, so ``mission.launch`` runs ``fleet_launch`` while
roslaunch reads it, before any node starts (a ``<param command="...">``, which
roslaunch evaluates in document order), and includes the file it writes next:

    rosrun dhrta fleet_launch --mission FILE --auv-launch AUV.launch --out DIR \\
        [--vehicles a,b] [--auv-args YAML] [NAME:=VALUE ...]

writes ``DIR/fleet.launch`` (atomically): one ``<include file="AUV.launch">`` per
vehicle with ``auv:=NAME``, ``mission:=FILE``, the ``NAME:=VALUE`` arguments and
that vehicle's ``--auv-args`` entry (e.g. ``{auv2: {machine: pc2,
machine_address: 10.0.0.12}}``), and prints the vehicle names as a YAML list (the
parameter's value, ``/mission_vehicles``).  So a whole mission is one launch tree:
one roslaunch process, one process monitor (the nodes' respawn), one
``/roslaunch/uris`` entry, one clean shutdown.  An empty ``planner`` or a
``timeout`` <= 0 is taken from the mission's ``planning`` section.  The mission
file is checked whole first (:func:`dhrta.mission.model.load_mission`): a bad field
is exit status 2 with ``FILE:LINE: field: problem``, and roslaunch stops before any
node starts.

Everything but :func:`main` is plain Python (no rospy, no roslaunch).
"""
from __future__ import annotations

import argparse
import os
import sys
import xml.etree.ElementTree as ET
from typing import Any, Dict, List, Mapping, Optional, Sequence, TextIO

__all__ = ["FleetError", "vehicle_names", "mission_planning", "fleet_args", "launch_args", "fleet_launch_xml",
           "write_fleet_launch", "main", "FLEET_FILE"]

#: the file written into --out
FLEET_FILE = "fleet.launch"


class FleetError(ValueError):
    """A bad mission file or argument; the message names it."""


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


def fleet_args(mission: Mapping[str, Any], args: Mapping[str, Any]) -> Dict[str, Any]:
    """Launch args for every AUV: ``args`` with an empty ``planner`` / a ``timeout`` <= 0
    taken from the mission's ``planning`` section (or left to auv.launch's default)."""
    out = dict(args)
    plan = mission_planning(mission)
    if not str(out.get("planner", "") or "").strip():
        if "planner" in plan:
            out["planner"] = plan["planner"]
        else:
            out.pop("planner", None)  # auv.launch's default
    t = out.get("timeout", None)
    try:
        unset = t is None or str(t).strip() == "" or float(t) <= 0
    except (TypeError, ValueError):
        unset = False      # auv.launch's reader says what is wrong with it
    if unset:
        if "timeout" in plan:
            out["timeout"] = plan["timeout"]
        else:
            out.pop("timeout", None)
    return out


def launch_args(path: str) -> List[str]:
    """The ``<arg name=...>`` a launch file declares at its top level."""
    try:
        root = ET.parse(path).getroot()
    except OSError as exc:
        raise FleetError("cannot read the launch file %r: %s" % (path, exc.strerror)) from None
    except ET.ParseError as exc:
        raise FleetError("%s: not valid XML: %s" % (path, exc)) from None
    return [a.get("name") for a in root.findall("arg") if a.get("name")]


def fleet_launch_xml(auv_launch: str, vehicles: Sequence[str], args: Mapping[str, Any],
                     auv_args: Optional[Mapping[str, Any]] = None, declared: Optional[Sequence[str]] = None,
                     source: str = "") -> str:
    """The fleet's launch file: one include of ``auv_launch`` per vehicle, ``auv:=NAME``
    and ``args`` merged with that vehicle's ``auv_args`` entry.  ``declared``: the args
    ``auv_launch`` takes (an undeclared one is a FleetError naming it, not roslaunch's
    "unused args" later)."""
    auv_args = dict(auv_args or {})
    unknown = sorted(set(auv_args) - set(vehicles))
    if unknown:
        raise FleetError("auv_args: %s not a vehicle of the mission (vehicles: %s)"
                         % (", ".join(unknown), ", ".join(vehicles)))
    root = ET.Element("launch")
    root.text = "\n  "
    root.append(ET.Comment(" generated by fleet_launch%s: one %s per AUV; written again at every launch "
                           % ((" from " + source) if source else "", os.path.basename(auv_launch))))
    for auv in vehicles:
        extra = auv_args.get(auv, {})
        if not isinstance(extra, Mapping):
            raise FleetError("auv_args.%s must be a mapping of launch arguments, got %r" % (auv, extra))
        merged = {**args, **extra}
        inc = ET.SubElement(root, "include", file=auv_launch)
        for k in ["auv"] + sorted(k for k in merged if k != "auv"):
            if not isinstance(k, str) or not k or not all(c.isalnum() or c == "_" for c in k):
                raise FleetError("launch argument name %r is not valid" % (k,))
            if declared is not None and k not in declared:
                raise FleetError("launch argument %r: %s has no such arg (it takes %s)"
                                 % (k, auv_launch, ", ".join(declared)))
            ET.SubElement(inc, "arg", name=k, value=auv if k == "auv" else _arg_value(merged[k]))
    ET.indent(root, "  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def load_yaml(path: str) -> Any:
    import yaml
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as exc:
        raise FleetError("cannot read the mission file %r: %s" % (path, exc.strerror)) from None
    except yaml.YAMLError as exc:
        raise FleetError("%s: not valid YAML: %s" % (path, exc)) from None


def write_fleet_launch(mission: str, auv_launch: str, out: str, args: Mapping[str, Any],
                       auv_args: Optional[Mapping[str, Any]] = None,
                       vehicles: Sequence[str] = ()) -> List[str]:
    """Write ``out/fleet.launch`` for the mission file ``mission``; returns the vehicles in it.
    ``vehicles``: a subset of the mission's (default all)."""
    from dhrta.mission.model import MissionError, load_mission
    from dhrta.util.fsutil import atomic_write
    mission = os.path.abspath(mission)
    try:   # the whole file is checked here, so a bad field stops roslaunch before any node starts
        load_mission(mission)
    except MissionError as exc:
        raise FleetError(str(exc)) from None
    data = load_yaml(mission)
    names = vehicle_names(data, mission)
    if vehicles:
        missing = [v for v in vehicles if v not in names]
        if missing:
            raise FleetError("--vehicles: %s not a vehicle of %s (vehicles: %s)"
                             % (", ".join(missing), mission, ", ".join(names)))
        names = [n for n in names if n in vehicles]
    text = fleet_launch_xml(os.path.abspath(auv_launch), names, {**fleet_args(data, args), "mission": mission},
                            auv_args, launch_args(auv_launch), mission)
    try:
        atomic_write(os.path.join(out, FLEET_FILE), text, sync=False)
    except OSError as exc:
        raise FleetError("--out %s: cannot write %s: %s" % (out, FLEET_FILE, exc.strerror)) from None
    return names


def _name_value(word: str) -> tuple:
    if ":=" not in word:
        raise argparse.ArgumentTypeError("%r is not NAME:=VALUE" % word)
    k, v = word.split(":=", 1)
    return k, v


def build_parser() -> argparse.ArgumentParser:
    from dhrta.util import cli
    p = cli.make_parser("fleet_launch", (
        "Write the fleet's launch file: one include of auv.launch per vehicle of a mission, so that\n"
        "mission.launch is one launch tree for any number of vehicles (it runs this while roslaunch reads\n"
        "it, then includes DIR/%s). Prints the vehicle names as a YAML list." % FLEET_FILE),
        cli.exit_codes((cli.EXIT_OK, "written"),
                       (cli.EXIT_BAD_INPUT, "bad usage or bad input: the mission file (FILE: vehicles[i].name), an "
                                            "arg auv.launch\nlacks, --vehicles, --auv-args, an unwritable --out")),
        json_help="print {vehicles, launch_file} as one JSON object instead of the YAML list")
    p.add_argument("--mission", required=True, help="mission YAML file (its vehicles[].name)")
    p.add_argument("--auv-launch", required=True, metavar="FILE", help="the per-AUV launch file (auv.launch)")
    cli.add_out(p, contents=FLEET_FILE)
    p.add_argument("--vehicles", default="", help="comma-separated subset of the mission's vehicles (default all)")
    p.add_argument("--auv-args", default="", metavar="YAML",
                   help="per-vehicle launch args over the common ones, e.g. '{auv2: {machine: pc2}}'")
    p.add_argument("args", nargs="*", type=_name_value, metavar="NAME:=VALUE", help="an arg of every include")
    return p


def main(argv: Optional[Sequence[str]] = None, stdout: TextIO = sys.stdout, stderr: TextIO = sys.stderr) -> int:
    from dhrta.util import cli
    args = cli.parse(build_parser(), argv)
    try:
        auv_args: Any = {}
        if args.auv_args.strip():
            import yaml
            try:
                auv_args = yaml.safe_load(args.auv_args)
            except yaml.YAMLError as exc:
                raise FleetError("--auv-args: not valid YAML: %s" % exc) from None
            if auv_args is None:
                auv_args = {}
            if not isinstance(auv_args, Mapping):
                raise FleetError("--auv-args: a mapping AUV -> {arg: value} is required, got %r" % (auv_args,))
        names = write_fleet_launch(args.mission, args.auv_launch, args.out, dict(args.args), auv_args,
                                   [v for v in args.vehicles.split(",") if v.strip()])
    except FleetError as exc:
        stderr.write("fleet_launch: %s\n" % exc)
        return cli.EXIT_BAD_INPUT
    if args.json:
        import json
        stdout.write(json.dumps({"vehicles": names, "launch_file": os.path.join(os.path.abspath(args.out),
                                                                                 FLEET_FILE)}) + "\n")
    else:
        stdout.write("[%s]\n" % ", ".join(names))
    return cli.EXIT_OK
