"""Mission report: ``report.json`` and PNG plots, a plain function of the report
data (:meth:`dhrta.coordinator.tracker.MissionTracker.report_data`); no ROS.

Plots (matplotlib, Agg backend):

* ``allocation_map.png``: like Figure 5 of Carreno et al. (ICAPS 2020): the goals
  coloured by the robot they were allocated to (filled = achieved, x = failed,
  grey = unallocated), the paths the vehicles drove (pose samples), the
  structures, docks, surface points and starts;
* ``gantt.png``: the executed actions of every AUV over mission time;
* ``energy.png``: every AUV's battery over mission time.
"""
from __future__ import annotations

import os
import tempfile
from typing import Dict, List

from dhrta.coordinator.tracker import REPORT_KEYS, atomic_write_json

__all__ = ["write_report", "summary_lines", "REPORT_KEYS", "PLOTS"]

PLOTS = ("allocation_map.png", "gantt.png", "energy.png")

_ACTION_COLOURS = {
    "navigation": "#9ecae1", "take_image": "#31a354", "rock_inspection": "#8c6d31",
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


def plot_allocation_map(data: dict, path: str) -> None:
    plt = _pyplot()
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
            ax.plot(st[0], st[1], "*", color=col[r], markersize=13, markeredgecolor="black")
    for gname, g in data["goals"].items():
        x, y, _ = wps[g["waypoint"]]
        if g["status"] == "unallocated" or not g["robot"]:
            ax.plot(x, y, "o", color="#bbbbbb", markersize=7, markeredgecolor="black")
        elif g["status"] == "achieved":
            ax.plot(x, y, "o", color=col.get(g["robot"], "grey"), markersize=8, markeredgecolor="black")
        else:
            ax.plot(x, y, "X", color=col.get(g["robot"], "grey"), markersize=9, markeredgecolor="black")
    for r in robots:
        ax.plot([], [], "o", color=col[r], label="%s (%d goals)" % (r, len(data["robots"][r]["goals"])))
    ax.plot([], [], "X", color="grey", label="failed")
    ax.plot([], [], "s", color="black", markerfacecolor="gold", label="dock")
    ax.plot([], [], "^", color="black", markerfacecolor="cyan", label="surface point")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    t = data["totals"]
    ax.set_title("%s: allocation and paths driven (%d/%d goals achieved)"
                 % (data["mission"], t["achieved"], t["goals"]))
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    _save(fig, path)
    plt.close(fig)


def plot_gantt(data: dict, path: str) -> None:
    plt = _pyplot()
    robots = list(data["robots"])
    fig, ax = plt.subplots(figsize=(10, 1.0 + 0.6 * max(1, len(robots))))
    seen = set()
    for i, r in enumerate(robots):
        for a in data["robots"][r]["executed"]:
            if a["start"] is None:
                continue
            end = a["end"] if a["end"] is not None else a["start"] + a["duration"]
            c = _ACTION_COLOURS.get(a["name"], "#cccccc")
            lab = a["name"] if a["name"] not in seen else None
            seen.add(a["name"])
            ax.barh(i, max(end - a["start"], 0.5), left=a["start"], height=0.6, color=c,
                    edgecolor="red" if a["status"] == "failed" else "black", linewidth=0.4,
                    hatch="//" if a["status"] == "failed" else None, label=lab)
    ax.set_xlim(left=0.0)
    ax.set_yticks(range(len(robots)))
    ax.set_yticklabels(robots)
    ax.invert_yaxis()
    ax.set_xlabel("mission time (s)")
    ax.set_title("%s: executed actions per AUV (makespan %.0f s)" % (data["mission"], data["totals"]["makespan"]))
    if seen:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.grid(axis="x", alpha=0.3)
    _save(fig, path)
    plt.close(fig)


def plot_energy(data: dict, path: str) -> None:
    plt = _pyplot()
    robots = list(data["robots"])
    col = _robot_colours(robots)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for r in robots:
        e = data["traces"].get(r, {}).get("energy", [])
        if e:
            ax.step([p[0] for p in e], [p[1] for p in e], where="post", color=col[r], label=r)
    ax.set_xlabel("mission time (s)")
    ax.set_ylabel("battery (energy units)")
    ax.set_title("%s: energy over time" % data["mission"])
    if any(data["traces"].get(r, {}).get("energy") for r in robots):
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, path)
    plt.close(fig)


def write_report(data: dict, report_dir: str) -> Dict[str, str]:
    """Write ``report.json`` (atomically) and the three PNGs into ``report_dir``.
    Returns ``{"report": path, "<plot>": path, ...}``.  Raises KeyError when
    ``data`` lacks one of :data:`REPORT_KEYS`."""
    missing = [k for k in REPORT_KEYS if k not in data]
    if missing:
        raise KeyError("report data lacks %s" % ", ".join(missing))
    os.makedirs(report_dir, exist_ok=True)
    paths = {p: os.path.join(report_dir, p) for p in PLOTS}
    plot_allocation_map(data, paths["allocation_map.png"])
    plot_gantt(data, paths["gantt.png"])
    plot_energy(data, paths["energy.png"])
    out = dict(data)
    out["plots"] = {k: os.path.abspath(v) for k, v in paths.items()}
    out["execution_timing"] = execution_timing(data)
    rp = os.path.join(report_dir, "report.json")
    atomic_write_json(rp, out)   # last: its presence means the report is complete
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
