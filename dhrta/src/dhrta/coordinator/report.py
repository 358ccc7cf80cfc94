"""Mission report: ``report.json`` and PNG plots, a plain function of the report
data (:meth:`dhrta.coordinator.tracker.MissionTracker.report_data`); no ROS.

Plots (matplotlib, Agg backend):

* ``allocation_map.png``: like Figure 5 of Carreno et al. (ICAPS 2020): the goals
  coloured by the robot they were allocated to, a marker per task type (red
  cross = failed, grey = unallocated), the paths the vehicles drove (pose
  samples), the structures, docks, surface points and starts;
* ``gantt.png``: planned vs executed actions of every AUV over mission time, a
  colour per action type, failures and replans marked;
* ``energy.png``: every AUV's battery over mission time from 0, capacities and
  refuels marked.
"""
from __future__ import annotations

import os
import tempfile
from typing import Dict, List, Tuple

from dhrta.coordinator.tracker import REPORT_KEYS, atomic_write_json

__all__ = ["write_report", "summary_lines", "REPORT_KEYS", "PLOTS"]

PLOTS = ("allocation_map.png", "gantt.png", "energy.png")

_ACTION_COLOURS = {
    "navigation": "#c7c7c7", "take_image": "#31a354", "rock_inspection": "#8c6d31",
    "soil_inspection": "#e6550d", "structure_id": "#756bb1", "valve_inspection": "#3182bd",
    "turn_valve": "#de2d26", "refuel": "#fdd0a2", "broadcast_data": "#636363",
}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path: str) -> None:
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _robot_colours(robots: List[str]) -> Dict[str, str]:
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
               "#17becf", "#bcbd22", "#7f7f7f"]
    return {r: palette[i % len(palette)] for i, r in enumerate(robots)}


#: fallback colours of action types a domain adds (deterministic: sorted names)
_EXTRA_COLOURS = ["#e7ba52", "#7b4173", "#a55194", "#ce6dbd", "#637939", "#8ca252", "#bd9e39", "#843c39",
                  "#5254a3", "#6b6ecf"]


def _action_colours(names) -> Dict[str, str]:
    """A distinct colour per action type: the domain's known ones, then the others in name order."""
    out = {}
    extra = 0
    for n in sorted(set(names)):
        if n in _ACTION_COLOURS:
            out[n] = _ACTION_COLOURS[n]
        else:
            out[n] = _EXTRA_COLOURS[extra % len(_EXTRA_COLOURS)]
            extra += 1
    return out


#: map marker of each goal (task) type; other types get a plain circle
_GOAL_MARKERS = {"take-image": "o", "take-rock-sample": "D", "take-soil-sample": "v", "identify-structure": "p",
                 "inspect-valve": "h", "manipulate-valve": "P"}


def _goal_marker(goal_type: str) -> str:
    return _GOAL_MARKERS.get((goal_type or "").replace("_", "-"), "o")


def allocation_map_figure(data: dict):
    """The allocation map: goals by task type (marker) and robot (colour; grey =
    unallocated; a red edge and cross = failed), the paths driven, structures, docks,
    surface points and the robots' starts, every kind in the legend."""
    plt = _pyplot()
    from matplotlib.lines import Line2D
    world = data["world"]
    wps = world["waypoints"]
    robots = list(data["robots"])
    col = _robot_colours(robots)
    fig, ax = plt.subplots(figsize=(8, 7))
    for s in world["structures"]:
        ax.add_patch(plt.Circle((s["x"], s["y"]), max(s["radius"], 1.0), color="#444444", alpha=0.6))
        ax.annotate(s["name"], (s["x"], s["y"]), fontsize=7, xytext=(4, 4), textcoords="offset points")
    for d in world["docks"]:
        x, y, _ = wps[d["waypoint"]]
        ax.plot(x, y, "s", color="black", markersize=9, markerfacecolor="gold")
        ax.annotate(d["name"], (x, y), fontsize=7, xytext=(5, -9), textcoords="offset points")
    for s in world["surface_points"]:
        x, y, _ = wps[s["waypoint"]]
        ax.plot(x, y, "^", color="black", markersize=9, markerfacecolor="cyan")
        ax.annotate(s["name"], (x, y), fontsize=7, xytext=(5, -9), textcoords="offset points")
    for r in robots:
        tr = data["traces"].get(r, {}).get("pose", [])
        if tr:
            ax.plot([p[1] for p in tr], [p[2] for p in tr], "-", color=col[r], linewidth=1.0, alpha=0.8)
        st = world["starts"].get(r)
        if st:
            ax.plot(st[0], st[1], "*", color=col[r], markersize=14, markeredgecolor="black")
    types, failed, unallocated = set(), False, False
    for gname, g in data["goals"].items():
        x, y, _ = wps[g["waypoint"]]
        m = _goal_marker(g.get("type"))
        types.add(g.get("type") or "goal")
        if g["status"] == "unallocated" or not g["robot"]:
            unallocated = True
            ax.plot(x, y, m, color="#bbbbbb", markersize=8, markeredgecolor="black")
        elif g["status"] == "achieved":
            ax.plot(x, y, m, color=col.get(g["robot"], "grey"), markersize=8, markeredgecolor="black")
        else:
            failed = True
            ax.plot(x, y, m, color=col.get(g["robot"], "grey"), markersize=9, markeredgecolor="red",
                    markeredgewidth=1.6)
            ax.plot(x, y, "x", color="red", markersize=6, markeredgewidth=1.6)
    handles = [Line2D([], [], ls="-", marker="o", markersize=7, color=col[r], markeredgecolor="black",
                      label="%s (%d goals)" % (r, len(data["robots"][r]["goals"]))) for r in robots]
    if any(world["starts"].get(r) for r in robots):
        handles.append(Line2D([], [], ls="", marker="*", markersize=11, color="white", markeredgecolor="black",
                              label="start (robot's colour)"))
    handles += [Line2D([], [], ls="", marker=_goal_marker(t), markersize=7, color="white", markeredgecolor="black",
                       label=t) for t in sorted(types)]
    if failed:
        handles.append(Line2D([], [], ls="", marker="x", markersize=7, color="red", markeredgewidth=1.6,
                              label="failed goal"))
    if unallocated:
        handles.append(Line2D([], [], ls="", marker="o", markersize=7, color="#bbbbbb", markeredgecolor="black",
                              label="unallocated goal"))
    handles += [Line2D([], [], ls="", marker="s", markersize=8, color="black", markerfacecolor="gold",
                       label="dock"),
                Line2D([], [], ls="", marker="^", markersize=8, color="black", markerfacecolor="cyan",
                       label="surface point")]
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    t = data["totals"]
    ax.set_title("%s: allocation and paths driven (%d/%d goals achieved)"
                 % (data["mission"], t["achieved"], t["goals"]))
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    return fig


def plot_allocation_map(data: dict, path: str) -> None:
    plt = _pyplot()
    fig = allocation_map_figure(data)
    _save(fig, path)
    plt.close(fig)


def _planned_actions(d: dict, timing: dict) -> List[dict]:
    """What the robot was planned to do, in mission time: the planned start and
    duration of every action it ran (a replan's plan starts when it was dispatched,
    see :func:`execution_timing`), and the actions of its last plan it never ran."""
    out = [{"name": a["name"], "start": a["planned_start"], "duration": a["planned_duration"]}
           for a in timing.get("actions", [])]
    ran = {(a["name"], tuple(a["args"]), round(a["planned_start"], 3)) for a in d.get("executed", [])
           if a.get("start") is not None}
    executed = [a for a in d.get("executed", []) if a.get("start") is not None]
    last = executed[-1].get("plan_id", 0) if executed else None
    if executed and any(a.get("plan_id", 0) == last for a in executed):
        first = next(a for a in executed if a.get("plan_id", 0) == last)
        offset = 0.0 if first is executed[0] else first["start"] - first["planned_start"]
    elif not executed:
        offset = 0.0
    else:
        offset = None
    if offset is not None:
        for a in d.get("plan") or []:
            if (a["name"], tuple(a.get("args") or ()), round(a["start"], 3)) not in ran:
                out.append({"name": a["name"], "start": a["start"] + offset, "duration": a["duration"]})
    return out


#: report events drawn on the Gantt chart: a failure (red cross) or a replan (triangle)
_FAILURE_EVENTS = ("action-failure", "vehicle-lost")
_REPLAN_EVENTS = ("replan", "fleet-replan")


def _gantt_marks(data: dict, robot: str) -> Tuple[List[float], List[float]]:
    """(failure times, replan times) of ``robot``: from the report's events (a fleet
    event counts for every robot), else failed actions and changes of plan id."""
    events = data.get("events")
    executed = [a for a in data["robots"][robot]["executed"] if a.get("start") is not None]
    if events is not None:
        mine = [e for e in events if e.get("robot") in (robot, "")]
        fails = [e["time"] for e in mine if e.get("kind") in _FAILURE_EVENTS and e.get("robot") == robot]
        replans = [e["time"] for e in mine if e.get("kind") in _REPLAN_EVENTS]
    else:
        fails, replans = [], []
        plans = []
        for a in executed:
            if a.get("plan_id", 0) not in plans:
                if plans:
                    replans.append(a["start"])
                plans.append(a.get("plan_id", 0))
    fails += [a["end"] if a.get("end") is not None else a["start"] + a["duration"] for a in executed
              if a["status"] == "failed"]
    return sorted(set(fails)), sorted(set(replans))


def gantt_figure(data: dict):
    """Planned (upper, pale) vs executed (lower) actions of every AUV over mission
    time, a colour per action type; failures (failed actions hatched) as red crosses,
    replans (a new plan dispatched) as black triangles over a dotted line."""
    plt = _pyplot()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    robots = list(data["robots"])
    timing = execution_timing(data)
    planned = {r: _planned_actions(data["robots"][r], timing.get(r, {})) for r in robots}
    colours = _action_colours([a["name"] for r in robots for a in data["robots"][r]["executed"]] +
                              [a["name"] for r in robots for a in planned[r]])
    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.9 * max(1, len(robots))))
    failed = replanned = False
    for i, r in enumerate(robots):
        y_plan, y_exec = 2 * i, 2 * i + 1
        for a in planned[r]:
            ax.barh(y_plan, max(a["duration"], 0.5), left=a["start"], height=0.5, color=colours[a["name"]],
                    alpha=0.45, edgecolor="#666666", linewidth=0.3)
        for a in data["robots"][r]["executed"]:
            if a["start"] is None:
                continue
            end = a["end"] if a["end"] is not None else a["start"] + a["duration"]
            bad = a["status"] == "failed"
            ax.barh(y_exec, max(end - a["start"], 0.5), left=a["start"], height=0.7, color=colours[a["name"]],
                    edgecolor="red" if bad else "black", linewidth=0.4, hatch="//" if bad else None)
        fails, replans = _gantt_marks(data, r)
        for t in fails:
            failed = True
            ax.plot(t, y_exec, "X", color="red", markersize=9, markeredgecolor="black", zorder=4)
        for t in replans:
            replanned = True
            ax.plot([t] * 2, [y_plan - 0.4, y_exec + 0.4], ":", color="black", linewidth=1.0)
            ax.plot(t, y_plan - 0.45, "v", color="black", markersize=7, zorder=4)
        if i:
            ax.axhline(2 * i - 0.5, color="#999999", linewidth=0.6)
    ax.set_xlim(left=0.0)
    ax.set_ylim(2 * max(1, len(robots)) - 0.4, -0.8)
    ax.set_yticks(range(2 * len(robots)))
    ax.set_yticklabels([lab for r in robots for lab in ("%s planned" % r, "%s executed" % r)], fontsize=8)
    ax.set_xlabel("mission time (s)")
    ax.set_title("%s: planned vs executed actions per AUV (makespan %.0f s, planned %.0f s)"
                 % (data["mission"], data["totals"]["makespan"], data["totals"].get("plan_makespan") or 0.0))
    handles = [Patch(facecolor=c, edgecolor="black", linewidth=0.4, label=n) for n, c in sorted(colours.items())]
    handles.append(Patch(facecolor="#dddddd", alpha=0.45, edgecolor="#666666", label="planned (upper row)"))
    if failed:
        handles.append(Line2D([], [], ls="", marker="X", color="red", markeredgecolor="black", markersize=8,
                              label="failure"))
    if replanned:
        handles.append(Line2D([], [], ls=":", marker="v", color="black", markersize=7, label="replan dispatched"))
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.grid(axis="x", alpha=0.3)
    return fig


def plot_gantt(data: dict, path: str) -> None:
    plt = _pyplot()
    fig = gantt_figure(data)
    _save(fig, path)
    plt.close(fig)


def _value_at(trace: List[List[float]], t: float) -> float:
    """The step trace's value at time ``t`` (the last sample at or before it)."""
    v = trace[0][1]
    for p in trace:
        if p[0] > t:
            break
        v = p[1]
    return v


def energy_figure(data: dict):
    """Every AUV's battery over mission time from 0, its capacity as a dashed line of
    its colour (one black line when all are the same), refuels as triangles.  The
    domain's return-to-dock reserve depends on where the AUV is, so it is no line."""
    plt = _pyplot()
    from matplotlib.lines import Line2D
    robots = list(data["robots"])
    col = _robot_colours(robots)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    caps = {r: data["robots"][r].get("energy_capacity") for r in robots}
    caps = {r: float(c) for r, c in caps.items() if isinstance(c, (int, float)) and c > 0}
    one_cap = len(set(caps.values())) == 1
    handles = []
    refuelled = False
    for r in robots:
        e = data["traces"].get(r, {}).get("energy", [])
        if e:
            ax.step([p[0] for p in e], [p[1] for p in e], where="post", color=col[r])
            handles.append(Line2D([], [], color=col[r], label=r))
            for a in data["robots"][r].get("executed", []):
                if a["name"] == "refuel" and a.get("start") is not None:
                    t = a["end"] if a.get("end") is not None else a["start"] + a["duration"]
                    refuelled = True
                    ax.plot(t, _value_at(e, t), "^", color=col[r], markersize=9, markeredgecolor="black", zorder=4)
        if r in caps and not one_cap:
            ax.axhline(caps[r], color=col[r], linestyle="--", linewidth=0.9)
    if one_cap:
        ax.axhline(next(iter(caps.values())), color="black", linestyle="--", linewidth=0.9)
    if caps:
        handles.append(Line2D([], [], color="black", linestyle="--", label="capacity"))
    if refuelled:
        handles.append(Line2D([], [], ls="", marker="^", color="white", markeredgecolor="black", label="refuel"))
    top = max(list(caps.values()) + [p[1] for r in robots for p in data["traces"].get(r, {}).get("energy", [])]
              + [1.0])
    ax.set_ylim(0.0, top * 1.06)
    ax.set_xlim(left=0.0)
    ax.set_xlabel("mission time (s)")
    ax.set_ylabel("battery (energy units)")
    ax.set_title("%s: energy over time" % data["mission"])
    if handles:
        ax.legend(handles=handles, fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)
    return fig


def plot_energy(data: dict, path: str) -> None:
    plt = _pyplot()
    fig = energy_figure(data)
    _save(fig, path)
    plt.close(fig)


def write_report(data: dict, report_dir: str, plots_first: bool = True, plots: bool = True) -> Dict[str, str]:
    """Write ``report.json`` (atomically) and the three PNGs into ``report_dir``.
    Returns ``{"report": path, "<plot>": path, ...}``.  Raises KeyError when
    ``data`` lacks one of :data:`REPORT_KEYS`. ``plots`` False: the JSON alone
    (``"plots": {}``; an experiment of thousands of missions reads only the JSON,
    and drawing is about a CPU second per mission).

    ``plots_first``: the JSON last, so its presence means the whole report is there
    (a runner waits for it). False (a stopped mission, whose stop may not wait for
    the plots): the JSON first, so the record survives a kill during plotting."""
    missing = [k for k in REPORT_KEYS if k not in data]
    if missing:
        raise KeyError("report data lacks %s" % ", ".join(missing))
    os.makedirs(report_dir, exist_ok=True)
    paths = {p: os.path.join(report_dir, p) for p in PLOTS} if plots else {}
    out = dict(data)
    out["plots"] = {k: os.path.abspath(v) for k, v in paths.items()}
    out["execution_timing"] = execution_timing(data)
    rp = os.path.join(report_dir, "report.json")
    if not plots_first or not plots:
        atomic_write_json(rp, out)
    if not plots:
        return {"report": rp}
    plot_allocation_map(data, paths["allocation_map.png"])
    plot_gantt(data, paths["gantt.png"])
    plot_energy(data, paths["energy.png"])
    if plots_first:
        atomic_write_json(rp, out)
    paths["report"] = rp
    return paths


def execution_timing(data: dict) -> Dict[str, dict]:
    """Planned vs executed, per robot and per action (mission seconds).

    Per robot: ``planned`` and ``executed`` makespan and ``error_pct``. Per executed
    action: ``start_lag`` (start minus planned start; for a replan's actions the
    planned start is taken from that plan's first action, as its plan time starts
    when it is dispatched) and ``duration_error`` (executed minus planned duration).
    """
    out: Dict[str, dict] = {}
    for r, d in data["robots"].items():
        offsets: Dict[int, float] = {}
        acts = []
        for a in d.get("executed", []):
            if a.get("start") is None:
                continue
            pid = a.get("plan_id", 0)
            if pid not in offsets:
                # the robot's first plan starts with the mission; a later one when its first action ran
                offsets[pid] = 0.0 if not offsets else a["start"] - a["planned_start"]
            row = {"name": a["name"], "args": a["args"], "plan_id": pid, "status": a["status"],
                   "planned_start": round(a["planned_start"] + offsets[pid], 3), "start": round(a["start"], 3),
                   "start_lag": round(a["start"] - a["planned_start"] - offsets[pid], 3),
                   "planned_duration": round(a["duration"], 3), "duration": None, "duration_error": None}
            if a.get("end") is not None:
                row["duration"] = round(a["end"] - a["start"], 3)
                row["duration_error"] = round(a["end"] - a["start"] - a["duration"], 3)
            acts.append(row)
        planned, executed = d.get("plan_makespan") or 0.0, d.get("makespan") or 0.0
        out[r] = {"planned": round(planned, 3), "executed": round(executed, 3),
                  "error_pct": round(100.0 * (executed - planned) / planned, 3) if planned > 0 else None,
                  "max_start_lag": max([a["start_lag"] for a in acts], default=0.0),
                  "actions": acts}
    return out


def timing_lines(data: dict, per_action: bool = False) -> List[str]:
    """Planned vs executed makespan per robot (and, with ``per_action``, every action)."""
    lines = []
    for r, t in execution_timing(data).items():
        if not t["actions"]:
            continue
        lines.append("  %-8s planned %7.1f s  executed %7.1f s  (%s)  largest start lag %.1f s"
                     % (r, t["planned"], t["executed"],
                        "-" if t["error_pct"] is None else "%+.2f%%" % t["error_pct"], t["max_start_lag"]))
        if per_action:
            for a in t["actions"]:
                lines.append("      %-18s %-28s start %8.1f (lag %+6.1f)  duration %6.1f (%s)  %s"
                             % (a["name"], " ".join(a["args"][1:]), a["start"], a["start_lag"],
                                a["planned_duration"],
                                "-" if a["duration_error"] is None else "%+.1f" % a["duration_error"],
                                a["status"]))
    return lines


def summary_lines(data: dict) -> List[str]:
    """A short human summary of a report."""
    t = data["totals"]
    tm = data.get("timing", {})
    lines = ["mission %s: %d/%d goals achieved%s, makespan %.1f s (sim), distance %.0f m, energy used %.1f"
             % (data["mission"], t["achieved"], t["goals"],
                "" if t["achieved"] == t["goals"] else " (%d failed, %d unallocated, %d unachievable)"
                % (t["failed"], t["unallocated"], t.get("unachievable", 0)),
                t["makespan"], t["distance"], t["energy_used"])]
    if t.get("plan_makespan"):
        lines[0] += " (planned %.1f s)" % t["plan_makespan"]
    if t.get("confirmed_by_sim") is not None:
        lines[0] += ", %d/%d confirmed by the simulator's world state" % (t["confirmed_by_sim"], t["goals"])
    parts = []
    for key, lab in (("distance_matrix_s", "distance matrices"), ("allocation_s", "allocation"),
                     ("planning_s", "planning"), ("execution_wall_s", "execution"), ("total_wall_s", "total")):
        if tm.get(key) is not None:
            parts.append("%s %.2f s" % (lab, tm[key]))
    if parts:
        lines.append("wall time: " + ", ".join(parts))
    for r, d in data["robots"].items():
        lines.append("  %-8s %2d goals (%2d achieved)  makespan %7.1f s  distance %7s m  energy %7s  %s"
                     % (r, len(d["goals"]), len(d["goals_achieved"]), d["makespan"],
                        "-" if d["distance"] is None else "%.0f" % d["distance"],
                        "-" if d["energy_used"] is None else "%.1f" % d["energy_used"],
                        d["dispatch_result"] or d["plan_status"]))
    timing = timing_lines(data)
    if timing:
        lines.append("planned vs executed (mission time; per action in report.json, execution_timing):")
        lines += timing
    for g, d in data["goals"].items():
        if d["status"] != "achieved":
            lines.append("  goal %s (%s at %s): %s %s" % (g, d["type"], d["waypoint"], d["status"], d["reason"]))
    return lines
