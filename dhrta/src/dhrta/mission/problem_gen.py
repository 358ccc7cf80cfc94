"""Seeded PDDL2.1 problems for the dhrta_auv domain (pddl/dhrta_auv.pddl).

Plain Python, no rospy.  Two uses:

* ``write_problem(problem)`` turns a :class:`Problem` (robots, waypoints, goals,
  docks, surface points, valves, time windows) into PDDL text; the examples in
  ``pddl/examples`` are built this way (``make_examples``).
* ``generate_suite(out_dir, seed)`` writes a benchmark in the spirit of
  Experiment 2 of Carreno et al. (ICAPS 2020): 12 problems for the five
  heterogeneous AUVs of Table 1, 2..10 regions of BOP structures, about 15..90
  goals, docks, surface points, and energy levels that in some problems make a
  recharge necessary.

Every random choice comes from ``random.Random`` seeded from the suite seed and
the problem index, and every number is written with a fixed format, so the same
seed gives byte-identical files.
"""

import csv
import io
import json
import math
import os
import random
import shutil
import sys
from dataclasses import dataclass, field

from dhrta.pddl.numbers import pddl_number
from dhrta.util.paths import domain_file
from dhrta.util.fsutil import atomic_write
from dhrta.util.cli import EXIT_USAGE, add_out, make_parser, parse

# ---------------------------------------------------------------------------
# Table 1 of the paper: task types, durations, robot capability sets.

#: task type -> (goal predicate, capability predicate, device type, device prefix, duration)
TASKS = {
    "take-image": ("image_taken", "equipped_for_imaging", "robot_sensor", "camera", 10),
    "take-rock-sample": ("rock_sampled", "equipped_for_rock_sampling", "robot_sensor", "s_rock", 30),
    "take-soil-sample": ("soil_sampled", "equipped_for_soil_sampling", "robot_sensor", "s_soil", 30),
    "identify-structure": ("structure_identified", "equipped_for_structure_id", "robot_sensor", "sonar", 20),
    "inspect-valve": ("valve_inspected", "equipped_for_valve_inspection", "robot_sensor", "cad_model", 25),
    "manipulate-valve": ("valve_turned", "equipped_for_valve_turning", "robot_actuator", "arm", 30),
}
TASK_ORDER = list(TASKS)
GOAL_TO_TASK = {v[0]: k for k, v in TASKS.items()}

#: robot class -> capabilities (Table 1)
ROBOT_CLASSES = {
    "R1": tuple(TASK_ORDER),
    "R2": ("take-image", "identify-structure", "inspect-valve", "manipulate-valve"),
    "R3": ("take-image", "take-soil-sample", "inspect-valve", "manipulate-valve"),
    "R4": ("take-rock-sample", "take-soil-sample", "inspect-valve"),
    "R5": ("take-rock-sample", "take-soil-sample", "identify-structure"),
}

DOMAIN_NAME = "dhrta_auv"
VALVE_STATES = ("valve_open", "valve_closed")


def domain_path():
    """Path of the dhrta_auv domain: $DHRTA_DOMAIN, else $(find dhrta_pddl)/dhrta_auv.pddl."""
    env = os.environ.get("DHRTA_DOMAIN")
    if env:
        return env
    return domain_file()


# ---------------------------------------------------------------------------
# Problem model


@dataclass
class Robot:
    name: str
    klass: str                    # R1..R5
    start: str                    # waypoint name
    speed: float = 1.5            # m/s
    energy: float = 100.0
    energy_capacity: float = 100.0
    energy_per_metre: float = 0.01
    recharge_rate: float = 1.0
    data: int = 0
    data_capacity: int = 10

    @property
    def capabilities(self):
        return ROBOT_CLASSES[self.klass]

    def device(self, task):
        return "%s_%s" % (TASKS[task][3], self.name)


@dataclass
class Problem:
    name: str
    robots: list                                   # [Robot]
    waypoints: dict                                # name -> (x, y, z), insertion ordered
    goals: list                                    # [(goal predicate, poi)]
    docks: list = field(default_factory=list)      # recharge points
    surface: list = field(default_factory=list)    # surface (broadcast) points
    valves: dict = field(default_factory=dict)     # poi -> initial valve_state
    windows: dict = field(default_factory=dict)    # poi -> (t_open, t_close)
    regions: dict = field(default_factory=dict)    # poi -> region index (not written to PDDL)
    comment: str = ""

    @property
    def pois(self):
        seen = []
        for _, p in self.goals:
            if p not in seen:
                seen.append(p)
        return seen


#: positions, distances and times are written to 0.1 m (s)
DISTANCE_DIGITS = 1


def _metres(x) -> str:
    return pddl_number(x, DISTANCE_DIGITS)


def _param(x) -> str:
    """Robot parameters (e.g. 0.012 J/m) keep up to 4 decimals."""
    return pddl_number(x, 4)


def distance(a, b):
    """Euclidean 3-D distance, rounded to 0.1 m."""
    return round(math.sqrt(sum((p - q) ** 2 for p, q in zip(a, b))), 1)


def dock_distance(pb, wp):
    """Distance from ``wp`` to the nearest dock (0 when the problem has no dock:
    the return-to-dock reserve of the domain is then void)."""
    if not pb.docks:
        return 0.0
    return min(distance(pb.waypoints[wp], pb.waypoints[d]) for d in pb.docks)


def check_identifier(name):
    ok = bool(name) and name[0].isalpha() and all(c.isalnum() or c in "_-" for c in name)
    if not ok:
        raise ValueError("not a valid PDDL identifier: %r" % (name,))
    return name


def problem_model(pb):
    """The problem ``pb`` for the dhrta_auv domain, as a :class:`dhrta.pddl.model.Problem`
    (numbers as PDDL text, as the parser keeps them)."""
    from dhrta.pddl.model import Problem as PddlProblem
    for n in [pb.name] + [r.name for r in pb.robots] + list(pb.waypoints):
        check_identifier(n)
    for pred, poi in pb.goals:
        if pred not in GOAL_TO_TASK:
            raise ValueError("unknown goal predicate %r" % pred)
        if poi not in pb.waypoints:
            raise ValueError("goal %s at unknown waypoint %r" % (pred, poi))
    objects = {r.name: "auv" for r in pb.robots}
    names = list(pb.waypoints)
    objects.update((n, "waypoint") for n in names)
    objects.update((r.device(t), "robot_sensor") for r in pb.robots for t in r.capabilities
                   if TASKS[t][2] == "robot_sensor")
    objects.update((r.device(t), "robot_actuator") for r in pb.robots for t in r.capabilities
                   if TASKS[t][2] == "robot_actuator")
    objects.update((v, "valve_state") for v in VALVE_STATES)
    init = []
    for r in pb.robots:
        init += [("at", r.name, r.start), ("available", r.name)]
        init += [(TASKS[t][1], r.name, r.device(t)) for t in r.capabilities]
        for fn, val in (("speed", r.speed), ("energy", r.energy),
                        ("energy_capacity", r.energy_capacity),
                        ("energy_per_metre", r.energy_per_metre),
                        ("recharge_rate", r.recharge_rate), ("data", r.data),
                        ("data_capacity", r.data_capacity)):
            init.append(("=", (fn, r.name), _param(val)))
    init += [("valve_transition", VALVE_STATES[0], VALVE_STATES[1]),
             ("valve_transition", VALVE_STATES[1], VALVE_STATES[0])]
    init += [("recharge_at", d) for d in pb.docks]
    init += [("surface_at", s) for s in pb.surface]
    for p in pb.pois:
        if p in pb.windows:
            t0, t1 = pb.windows[p]
            init.append(("at", _metres(t0), ("poi_available", p)) if t0 > 0 else ("poi_available", p))
            init.append(("at", _metres(t1), ("not", ("poi_available", p))))
        else:
            init.append(("poi_available", p))
    for p, st in pb.valves.items():
        init += [("valve_at", p), ("valve_in_state", p, st)]
    init += [("=", ("dock_distance", a), _metres(dock_distance(pb, a))) for a in names]
    init += [("=", ("distance", a, b), _metres(distance(pb.waypoints[a], pb.waypoints[b])))
             for a in names for b in names if a != b]
    return PddlProblem(name=pb.name, domain_name=DOMAIN_NAME, requirements=(), objects=objects, init=tuple(init),
                       goal=("and",) + tuple((pred, poi) for pred, poi in pb.goals),
                       metric=("minimize", ("total-time",)))


def write_problem(pb):
    """PDDL text of the problem ``pb`` for the dhrta_auv domain (its comment first)."""
    from dhrta.pddl.writer import write_problem as write_pddl
    text = write_pddl(problem_model(pb))
    if pb.comment:
        text = "".join(";; %s\n" % line for line in pb.comment.splitlines()) + text
    return text


def waypoints_csv(pb):
    out = io.StringIO()
    wr = csv.writer(out, lineterminator="\n")
    wr.writerow(["name", "x", "y", "z"])
    for n, (x, y, z) in pb.waypoints.items():
        wr.writerow([n, _metres(x), _metres(y), _metres(z)])
    return out.getvalue()


def capable_robots(pb, pred):
    task = GOAL_TO_TASK[pred]
    return [r.name for r in pb.robots if task in r.capabilities]


def save_problem(pb, out_dir, stem=None):
    """Write ``<stem>.pddl`` and ``<stem>_waypoints.csv``; returns the two paths."""
    stem = stem or pb.name
    p = os.path.join(out_dir, stem + ".pddl")
    c = os.path.join(out_dir, stem + "_waypoints.csv")
    atomic_write(p, write_problem(pb))
    atomic_write(c, waypoints_csv(pb))
    return p, c


# ---------------------------------------------------------------------------
# Scenario building blocks

#: POI kinds and the goals each can carry, most likely first
POI_KINDS = {
    "valve": (("inspect-valve", "manipulate-valve"), ("inspect-valve",)),
    "structure": (("identify-structure",), ("identify-structure", "take-image")),
    "seabed": (("take-rock-sample",), ("take-soil-sample",),
               ("take-rock-sample", "take-soil-sample")),
    "pipeline": (("take-image",), ("take-image", "take-soil-sample")),
}


def _region_pois(rng, centre, n_goals, first_index, seabed_z):
    """POIs of one BOP cluster around ``centre``: returns [(name, xyz, kind, tasks)]."""
    pois = []
    left = n_goals
    k = first_index
    while left > 0:
        kind = rng.choice(("valve", "structure", "seabed", "pipeline", "valve"))
        options = [o for o in POI_KINDS[kind] if len(o) <= left]
        tasks = rng.choice(options) if options else POI_KINDS["pipeline"][0]
        ang = rng.uniform(0, 2 * math.pi)
        rad = rng.uniform(10.0, 120.0)
        x = round(centre[0] + rad * math.cos(ang), 1)
        y = round(centre[1] + rad * math.sin(ang), 1)
        z = round(seabed_z + (rng.uniform(2.0, 15.0) if kind in ("valve", "structure")
                              else rng.uniform(0.0, 2.0)), 1)
        pois.append(("poi%d" % k, (x, y, z), kind, tasks))
        left -= len(tasks)
        k += 1
    return pois


def _goals_from_pois(pois):
    goals, valves = [], {}
    for name, _, kind, tasks in pois:
        for t in tasks:
            goals.append((TASKS[t][0], name))
        if kind == "valve":
            valves[name] = VALVE_STATES[1]
    return goals, valves


def _region_centres(rng, n, half_side, min_sep):
    centres = []
    tries = 0
    while len(centres) < n:
        c = (round(rng.uniform(-half_side, half_side), 1), round(rng.uniform(-half_side, half_side), 1))
        tries += 1
        if all(math.hypot(c[0] - d[0], c[1] - d[1]) >= min_sep for d in centres) or tries > 5000:
            centres.append(c)
    return centres


# ---------------------------------------------------------------------------
# Experiment-2-style suite

SUITE_SIZE = 12
FLEET = (("auv1", "R1"), ("auv2", "R2"), ("auv3", "R3"), ("auv4", "R4"), ("auv5", "R5"))


def suite_params(i):
    """Size of problem i (0-based): regions 2..10, goals ~15..90."""
    frac = i / float(SUITE_SIZE - 1)
    regions = int(round(2 + 8 * frac))
    goals = int(round(15 + 75 * frac))
    low_energy = (i % 3 == 2)           # p03 p06 p09 p12: a recharge is necessary
    small_data = (i % 4 == 1)           # p02 p06 p10: broadcasts are necessary
    return regions, goals, low_energy, small_data


def make_suite_problem(seed, i):
    """Problem ``p{i+1:02d}`` of the suite with ``seed``."""
    rng = random.Random(seed * 1009 + i)
    n_regions, n_goals, low_energy, small_data = suite_params(i)
    return _build_problem(rng, "p%02d" % (i + 1), seed, n_regions, n_goals, FLEET, low_energy,
                          (lambda r: max(2, n_goals // 8 - r.randint(0, 1))) if small_data else None)


def make_sized_problem(seed, n_robots, n_goals):
    """One problem of any size: ``n_robots`` AUVs (classes R1..R5 in turn, so every
    goal has a capable robot), ``n_goals`` goals in about one region per 9 goals,
    and limits that bind: no robot's initial charge reaches the farthest POI (a
    recharge is needed), and each buffer holds fewer data than half a fair share
    of the goals (broadcasts are needed) once a robot has more than two goals."""
    if n_robots < 1 or n_goals < 1:
        raise ValueError("--robots and --goals must be at least 1")
    rng = random.Random(seed * 7919 + n_robots * 1009 + n_goals)
    n_regions = max(1, int(round(n_goals / 9.0)))
    fleet = [("auv%d" % (k + 1), "R%d" % (k % 5 + 1)) for k in range(n_robots)]
    cap = max(2, n_goals // (2 * n_robots))
    return _build_problem(rng, "r%d_g%d_s%d" % (n_robots, n_goals, seed), seed, n_regions, n_goals, fleet,
                          True, lambda r: cap, strict_energy=False)


def _build_problem(rng, pname, seed, n_regions, n_goals, fleet, low_energy, data_capacity,
                   strict_energy=True):
    """A problem of the suite's kind; ``data_capacity(rng)`` gives a small buffer, or None for 20."""
    small_data = data_capacity is not None
    half = 600.0 * math.sqrt(n_regions)            # area grows with the regions
    seabed = -100.0
    centres = _region_centres(rng, n_regions, half, min_sep=350.0)
    # goals per region: at least 3, the rest at random
    base = min(3, n_goals // n_regions)
    per = [base] * n_regions
    for _ in range(n_goals - base * n_regions):
        per[rng.randrange(n_regions)] += 1
    waypoints, regions, all_pois = {}, {}, []
    # the support ship: robots are deployed from it, at the centre, near the surface
    waypoints["deploy"] = (0.0, 0.0, -5.0)
    k = 1
    for ri, (c, ng) in enumerate(zip(centres, per)):
        pois = _region_pois(rng, c, ng, k, round(seabed + rng.uniform(-20, 20), 1))
        k += len(pois)
        for name, xyz, _, _ in pois:
            waypoints[name] = xyz
            regions[name] = ri + 1
        all_pois.extend(pois)
    goals, valves = _goals_from_pois(all_pois)
    # docks: one per ~3 regions, placed at region centres on the seabed; surface
    # points: one per ~3 regions, above a region centre
    n_docks = max(1, int(math.ceil(n_regions / 3.0)))
    docks, surface = [], []
    order = list(range(n_regions))
    rng.shuffle(order)
    for j in range(n_docks):
        # any-size problems: the first dock by the support ship, so that a charge
        # short of the farthest target always leaves the nearest dock in reach
        c = (0.0, 0.0) if (j == 0 and not strict_energy) else centres[order[j % n_regions]]
        waypoints["dock%d" % (j + 1)] = (round(c[0] + 30.0, 1), round(c[1] - 30.0, 1), seabed)
        docks.append("dock%d" % (j + 1))
    for j in range(n_docks):
        c = centres[order[(j + n_docks) % n_regions]]
        waypoints["surface%d" % (j + 1)] = (round(c[0] - 20.0, 1), round(c[1] + 20.0, 1), 0.0)
        surface.append("surface%d" % (j + 1))
    # energy: a robot goes ~ range_m metres on a full battery
    robots = []
    for rname, klass in fleet:
        speed = round(rng.uniform(1.2, 2.0), 1)
        epm = round(rng.uniform(0.008, 0.012), 4)
        cap = 100.0
        r = Robot(rname, klass, "deploy", speed=speed, energy=cap, energy_capacity=cap,
                  energy_per_metre=epm, recharge_rate=1.0, data=0,
                  data_capacity=data_capacity(rng) if small_data else 20)
        robots.append(r)
    pb = Problem(pname, robots, waypoints, goals, docks, surface, valves,
                 regions=regions)
    _set_energy(pb, low_energy, rng, strict=strict_energy)
    pb.comment = ("dhrta make_problems seed %d problem %s: %d goals, %d regions, %d robots,"
                  " %d docks, %d surface points%s%s"
                  % (seed, pb.name, len(goals), n_regions, len(robots), len(docks),
                     len(surface), ", low energy (recharge needed)" if low_energy else "",
                     ", small data capacity" if small_data else ""))
    return pb


def _set_energy(pb, low_energy, rng, strict=True):
    """Battery capacity that makes every problem solvable, and in ``low_energy``
    problems an initial charge that makes it infeasible without a refuel.

    Solvable: the range on a full battery covers the trip from the nearest dock
    to any POI or surface point and back, and every dock-to-dock hop, so a
    robot at a dock can reach any target, work there, and come back, one target
    at a time (the domain's return-to-dock reserve never blocks this); the
    initial charge reaches the nearest dock from the start.
    Infeasible without refuel (low energy): for the POI farthest from the start,
    every robot's initial charge is less than the straight-line trip there
    (distances are Euclidean, so no route is shorter); unless ``strict`` is
    False and the targets are too close to the dock for that (a robot then
    starts full).
    """
    wp = pb.waypoints
    need = 0.0
    for t in pb.pois + pb.surface:
        need = max(need, 2 * dock_distance(pb, t))
    for d in pb.docks:
        for e in pb.docks:
            need = max(need, distance(wp[d], wp[e]))
    for r in pb.robots:
        range_m = max(need * 1.2, rng.uniform(5000.0, 8000.0))
        r.energy_capacity = round(range_m * r.energy_per_metre, 1)
        lo = dock_distance(pb, r.start) * r.energy_per_metre * 1.05 + 0.1
        if low_energy:
            far = max(distance(wp[r.start], wp[p]) for p in pb.pois)
            hi = far * r.energy_per_metre * 0.95
            if hi <= lo and not strict:
                r.energy = r.energy_capacity  # the targets are too close to the dock to need a recharge
                continue
            r.energy = math.ceil(max(lo, hi * rng.uniform(0.6, 1.0)) * 10.0) / 10.0
            assert lo <= r.energy < far * r.energy_per_metre, "low-energy bounds"
        else:
            r.energy = r.energy_capacity
        r.recharge_rate = 1.0


def generate_suite(out_dir, seed):
    """Write the 12-problem suite to ``out_dir``; returns the suite summary dict."""
    os.makedirs(out_dir, exist_ok=True)
    src = domain_path()
    if not os.path.isfile(src):
        raise OSError("domain not found at %s (set DHRTA_DOMAIN)" % src)
    shutil.copyfile(src, os.path.join(out_dir, "domain.pddl"))
    entries = []
    for i in range(SUITE_SIZE):
        pb = make_suite_problem(seed, i)
        save_problem(pb, out_dir)
        regions, _, low_energy, small_data = suite_params(i)
        entries.append({
            "name": pb.name,
            "problem": pb.name + ".pddl",
            "waypoints": pb.name + "_waypoints.csv",
            "goals": len(pb.goals),
            "regions": regions,
            "robots": len(pb.robots),
            "pois": len(pb.pois),
            "docks": len(pb.docks),
            "surface_points": len(pb.surface),
            "valves": len(pb.valves),
            "low_energy": low_energy,
            "small_data_capacity": small_data,
        })
    suite = {"seed": seed, "domain": "domain.pddl", "problems": entries}
    atomic_write(os.path.join(out_dir, "suite.json"), json.dumps(suite, indent=2, sort_keys=True) + "\n")
    return suite


# ---------------------------------------------------------------------------
# The examples in pddl/examples


def make_small():
    """Two robots (R2, R4), six goals at four POIs of one BOP, one dock, one surface point."""
    wp = {
        "start": (0.0, 0.0, -5.0),
        "poi1": (120.0, 40.0, -90.0),
        "poi2": (150.0, 80.0, -92.0),
        "poi3": (90.0, 110.0, -100.0),
        "poi4": (200.0, 20.0, -100.0),
        "dock1": (60.0, -30.0, -100.0),
        "surface1": (100.0, 60.0, 0.0),
    }
    goals = [("valve_inspected", "poi1"), ("valve_turned", "poi1"),
             ("structure_identified", "poi2"), ("image_taken", "poi2"),
             ("rock_sampled", "poi3"), ("soil_sampled", "poi4")]
    robots = [Robot("auv1", "R2", "start", speed=1.5, energy=20.0, energy_capacity=20.0,
                    energy_per_metre=0.01, data_capacity=10),
              Robot("auv2", "R4", "start", speed=1.2, energy=20.0, energy_capacity=20.0,
                    energy_per_metre=0.01, data_capacity=10)]
    return Problem("small", robots, wp, goals, ["dock1"], ["surface1"],
                   {"poi1": VALVE_STATES[1]},
                   comment="dhrta example: 2 AUVs (classes R2, R4), 6 goals at 4 POIs of one BOP")


def make_time_window():
    """The small example plus a POI that can be imaged only during [600, 1400] s."""
    pb = make_small()
    pb.name = "time_window"
    pb.waypoints = dict(pb.waypoints)
    pb.waypoints["poi5"] = (300.0, 150.0, -95.0)
    pb.goals = pb.goals + [("image_taken", "poi5")]
    pb.windows = {"poi5": (600.0, 1400.0)}
    pb.comment = ("dhrta example: the small problem plus poi5, available only during"
                  " [600, 1400] s (timed initial literals)")
    return pb


def make_experiment1(seed=1):
    """Experiment 1 of the paper: AUVs R1..R4 at the centre, 17 goals in 5
    regions within ~5 km^2, needing 4 capability types (image, rock sample,
    structure id, valve inspection)."""
    rng = random.Random(seed)
    side = math.sqrt(5.0e6)                  # 5 km^2 square, centred at the origin
    half = side / 2.0 - 150.0
    centres = _region_centres(rng, 5, half, min_sep=700.0)
    needed = ["take-image", "take-rock-sample", "identify-structure", "inspect-valve"]
    per = [4, 3, 4, 3, 3]
    wp = {"centre": (0.0, 0.0, -5.0)}
    goals, regions, valves = [], {}, {}
    k = 1
    for ri, (c, n) in enumerate(zip(centres, per)):
        for j in range(n):
            task = needed[(ri + j) % 4]
            ang = rng.uniform(0, 2 * math.pi)
            rad = rng.uniform(20.0, 150.0)
            name = "poi%d" % k
            wp[name] = (round(c[0] + rad * math.cos(ang), 1),
                        round(c[1] + rad * math.sin(ang), 1),
                        round(-100.0 + rng.uniform(0.0, 10.0), 1))
            goals.append((TASKS[task][0], name))
            regions[name] = ri + 1
            if task == "inspect-valve":
                valves[name] = VALVE_STATES[1]
            k += 1
    wp["dock1"] = (round(centres[0][0] + 40.0, 1), round(centres[0][1], 1), -100.0)
    wp["dock2"] = (round(centres[3][0] + 40.0, 1), round(centres[3][1], 1), -100.0)
    wp["surface1"] = (50.0, 50.0, 0.0)
    robots = [Robot("auv%d" % (n + 1), "R%d" % (n + 1), "centre", speed=1.5,
                    energy=60.0, energy_capacity=60.0, energy_per_metre=0.01,
                    data_capacity=8) for n in range(4)]
    return Problem("experiment1", robots, wp, goals, ["dock1", "dock2"], ["surface1"], valves,
                   regions=regions,
                   comment=("dhrta example, Experiment 1 of Carreno et al. 2020: 4 AUVs (R1-R4)"
                            " at the centre, 17 goals in 5 regions, 4 capability types, ~5 km^2"))


def make_examples(out_dir):
    """(Re)write pddl/examples: small, time_window, experiment1."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for pb in (make_small(), make_time_window(), make_experiment1()):
        paths.extend(save_problem(pb, out_dir))
    return paths


# ---------------------------------------------------------------------------


def main(argv=None):
    ap = make_parser(
        "make_problems",
        "Write a seeded suite of 12 dhrta_auv problems (Experiment 2 style): "
        "DIR/domain.pddl, DIR/pNN.pddl, DIR/pNN_waypoints.csv, DIR/suite.json.",
        ((0, "the problems were written"),
         (2, "bad usage (--robots without --goals, counts < 1) or --out cannot be written")),
        json_help="print {out, problems: [PDDL files]} as one JSON object, the last line of stdout")
    add_out(ap, contents="domain.pddl, the problems and their waypoint CSVs (suite.json for the suite)")
    ap.add_argument("--seed", type=int, default=1, help="suite seed (default 1)")
    ap.add_argument("--examples", action="store_true",
                    help="write the pddl/examples problems to --out instead of the suite")
    ap.add_argument("--robots", type=int, help="with --goals: write one problem of this many AUVs "
                    "(DIR/rR_gG_sS.pddl + waypoints CSV + domain.pddl) instead of the suite")
    ap.add_argument("--goals", type=int, help="with --robots: the number of goals of that problem")
    args = parse(ap, argv)
    out = os.path.abspath(args.out)
    try:
        if args.examples:
            files = make_examples(args.out)
            for p in files:
                print(p)
            written = [p for p in files if p.endswith(".pddl")]
        elif args.robots is not None or args.goals is not None:
            if args.robots is None or args.goals is None:
                ap.error("--robots and --goals go together")
            if args.robots < 1 or args.goals < 1:
                ap.error("--robots and --goals must be at least 1")
            pb = make_sized_problem(args.seed, args.robots, args.goals)
            os.makedirs(args.out, exist_ok=True)
            shutil.copyfile(domain_path(), os.path.join(args.out, "domain.pddl"))
            path, _ = save_problem(pb, args.out)
            written = [path]
            print("%s: %d goals, %d robots, %d docks, %d surface points" % (
                path, len(pb.goals), len(pb.robots), len(pb.docks), len(pb.surface)))
        else:
            suite = generate_suite(args.out, args.seed)
            written = [os.path.join(out, e["name"] + ".pddl") for e in suite["problems"]]
            for e in suite["problems"]:
                print("%s: %3d goals, %2d regions, %d robots%s%s"
                      % (e["name"], e["goals"], e["regions"], e["robots"],
                         ", low energy" if e["low_energy"] else "",
                         ", small data capacity" if e["small_data_capacity"] else ""))
            print("wrote %d problems to %s" % (len(suite["problems"]), args.out))
    except OSError as e:
        print("make_problems: error: %s" % e, file=sys.stderr)
        sys.exit(EXIT_USAGE)
    if args.json:
        print(json.dumps({"out": out, "problems": [os.path.abspath(p) for p in written]}))
    return 0
