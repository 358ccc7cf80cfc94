"""``mission_coordinator`` node: runs a whole mission over the per-AUV stacks.

1. load and validate the mission (``~mission``): a bad field stops the node at
   once (exit status 2) with ``FILE:LINE: FIELD: problem``;
2. ``/navigation/distance_matrix`` per vehicle for the waypoints that matter
   (goals, docks, surface points, starts); unreachable pairs are reported;
3. ``/dhrta/goal_allocation`` (Robot Distribution + Goal Allocation);
4. every AUV's knowledge base (``/<auv>/knowledge_base/clear`` + ``update_array``)
   gets its initial state and goals (:func:`dhrta.mission.pddl.robot_problem`);
5. all AUVs plan in parallel (``problem_generation_server`` -> ``planning_server``
   -> ``parse_plan``, one thread each), then ``dispatch_plan`` on every AUV at once;
6. every goal is tracked to achieved or failed from the dispatchers' action
   feedback and, at the end of a dispatch, the knowledge base; progress lines are
   printed as it goes; goal status goes to ``~data_dir/goal_status.json``;
7. the report (``~report_dir``: report.json + plots) is written.

An AUV whose plan fails does not stop the others.  Failures (issue 6, see
pddl/missions/README.md "Failures"): the mission file's ``failures`` schedule
and the ``~inject_failure`` service (dhrta_msgs/InjectFailure) break an
action (the robot's dispatch is cancelled; only that robot replans from its
knowledge base, which holds what it achieved, up to ``~replan_attempts``
times, each succeeding with the mission's ``replan_success``), a vehicle
(``/sim/fail_vehicle``; its open goals are reallocated with GoalAllocation from
the others' current state, and only the robots that gain goals replan) or a
planner run.  A vehicle the simulator fails by itself is detected from its
failed action ("vehicle failed") and handled the same way.  Restart: when
``~data_dir/goal_status.json`` holds an unfinished run of the same mission, the
node resumes it (``~resume``, default true): achieved goals are kept, each
running robot's dispatch is cancelled, its knowledge base keeps only its open
goals, and it replans from its current state.

``coordination: centralised`` in the mission file runs the paper's baseline
instead (:meth:`run_centralised`): the coordinator is the central node, plans
the whole-fleet problem with the same planner, publishes each AUV's part on
its ``parsing_interface/complete_plan`` (plan ids from 100000) and dispatches
it; any failure cancels every dispatch and replans all remaining goals
together from the state in the KBs; ``central_node.failure_probability`` per
(re)planning fails the whole mission.

Parameters: ``~mission`` (required), ``~data_dir`` (default /tmp/dhrta/coordinator),
``~report_dir`` (default ``<data_dir>/report``), ``~planner`` and ``~timeout``
(default: the mission's ``planning``; the planner goes to each AUV's
``planning_server_params``; the timeout is the AUV planner_interface's own ``~timeout``,
which the launch sets; ``~timeout`` here is recorded in the report), ``~domain_path``
(default pddl/dhrta_auv.pddl), ``~robot_namespace`` (default ``/{robot}``),
``~wait_timeout`` (wall s to wait for every service, default 60),
``~distance_time_budget`` (s of sampling per pair that needs it, default 0.25; 0 = the navigation node's default),
``~speed_factor`` (mission seconds per ROS-clock second: 1 on the simulator's
/clock, the simulator's speed factor on wall time; mission.launch passes its
clock_factor), ``~replan_attempts`` (3), ``~resume`` (true), ``~exit_when_done`` (true: the node exits after the report,
status 0 when every goal was achieved, 3 otherwise; mission.launch marks it required,
so the launch ends with the mission).  ``~domain`` is accepted for ``~domain_path``.
"""
from __future__ import annotations

import math
import os
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple

from dhrta.coordinator.tracker import ACHIEVED_S, MissionTracker
from dhrta.util.lockstep import LockstepCounter
from dhrta.coordinator.recovery import (ACTION, KINDS, PLANNER, VEHICLE, Dice, RobotSnapshot, extension_updates, failure_schedule,
                       load_status, new_goals_from_response, reallocation_request, resume_state)
from dhrta.mission.model import Mission, MissionError, load_mission
from dhrta.mission.pddl import TravelMatrix, problem_text, robot_problem
from dhrta.pddl.parser import read_domain
from dhrta.pddl.sexpr import PddlError
from dhrta.pddl.writer import atomic_write
from dhrta.mission.problem_gen import domain_path as default_domain_path
from dhrta.coordinator.report import summary_lines, write_report

EXIT_OK, EXIT_INCOMPLETE, EXIT_BAD_MISSION = 0, 3, 2


class CoordinatorConfigError(ValueError):
    pass


@dataclass
class CoordinatorConfig:
    mission: str
    data_dir: str
    report_dir: str
    planner: str
    timeout: float
    domain_path: str
    robot_namespace: str
    wait_timeout: float
    distance_time_budget: float
    replan_attempts: int
    exit_when_done: bool
    speed_factor: float = 1.0
    resume: bool = True

    @staticmethod
    def from_params(get: Callable[[str, Any], Any]) -> "CoordinatorConfig":
        def s(name, default=""):
            v = get(name, default)
            if v is None:
                v = ""
            if not isinstance(v, str):
                raise CoordinatorConfigError("parameter ~%s must be a string, got %r" % (name, v))
            return v.strip()

        def num(name, default, allow_zero=True):
            v = get(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (v == 0 and not allow_zero):
                raise CoordinatorConfigError("parameter ~%s must be a number %s 0, got %r"
                                             % (name, ">=" if allow_zero else ">", v))
            return float(v)

        mission = s("mission")
        if not mission:
            raise CoordinatorConfigError("parameter ~mission is required (the mission YAML file)")
        data = os.path.abspath(os.path.expanduser(s("data_dir") or "/tmp/dhrta/coordinator"))
        report = os.path.abspath(os.path.expanduser(s("report_dir") or os.path.join(data, "report")))
        ns = s("robot_namespace", "/{robot}") or "/{robot}"
        if "{robot}" not in ns:
            raise CoordinatorConfigError("parameter ~robot_namespace must contain {robot}, got %r" % ns)
        ra = get("replan_attempts", 3)
        if isinstance(ra, bool) or not isinstance(ra, int) or ra < 0:
            raise CoordinatorConfigError("parameter ~replan_attempts must be an integer >= 0, got %r" % (ra,))
        ex = get("exit_when_done", True)
        if not isinstance(ex, bool):
            raise CoordinatorConfigError("parameter ~exit_when_done must be true or false, got %r" % (ex,))
        rs = get("resume", True)
        if not isinstance(rs, bool):
            raise CoordinatorConfigError("parameter ~resume must be true or false, got %r" % (rs,))
        return CoordinatorConfig(resume=rs, mission=os.path.abspath(os.path.expanduser(mission)), data_dir=data,
                                 report_dir=report, planner=s("planner"), timeout=num("timeout", 0.0),
                                 domain_path=s("domain_path") or s("domain") or default_domain_path(), robot_namespace=ns,
                                 wait_timeout=num("wait_timeout", 60.0, allow_zero=False),
                                 distance_time_budget=num("distance_time_budget", 0.25),
                                 replan_attempts=ra, exit_when_done=ex,
                                 speed_factor=num("speed_factor", 1.0, allow_zero=False))


def _emit(line: str) -> None:
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


class MissionCoordinatorNode:
    """The ROS side of the coordinator: every call to the graph lives here; the
    bookkeeping is :class:`dhrta.coordinator.tracker.MissionTracker`."""

    def __init__(self, cfg: CoordinatorConfig, mission: Mission, domain):
        self.cfg = cfg
        self.mission = mission
        self.domain = domain
        self.tracker: Optional[MissionTracker] = None
        self.matrices: Dict[str, TravelMatrix] = {}
        self.allocation: Dict[str, List[str]] = {}
        self.subs: List[Any] = []
        self.wall0 = time.monotonic()
        f = mission.failures
        self.dice = Dice(f.seed, f.replan_success, f.central_failure_probability)
        self.replan_attempts = cfg.replan_attempts if f.replan_attempts is None else f.replan_attempts
        self.flock = threading.RLock()
        self.dispatching: Dict[str, bool] = {}      # robot -> its dispatch_plan call is running
        self.active: Dict[str, bool] = {}           # robot -> its dispatch thread is running
        self.replan_wanted: Dict[str, str] = {}     # robot -> why it must replan (not a failure of its own)
        self.planner_failures: Dict[str, int] = {}  # robot -> injected planner-run failures pending
        self.handled_lost: set = set()
        self.threads: List[threading.Thread] = []
        self.schedule: List[Any] = []
        self.services: List[Any] = []
        # centralised baseline
        self.central = mission.coordination == "centralised"
        self.fleet_stop = threading.Event()
        self.central_dead = False
        self.plan_pubs: Dict[str, Any] = {}
        self.next_plan_id = 100000          # apart from the parsing interfaces' ids
        self.central_round = 0
        self.extra_wps: Dict[str, Tuple[float, float, float]] = {}   # positions where navigations were cut short
        # auv_sim's lock-step handshake (dhrta.util.lockstep); run() puts the ROS one in
        self.ls = LockstepCounter("mission_coordinator", lambda ack: None)
        self.start_pending: Optional[set] = None    # robots whose first dispatch_plan call is still to go out

    # -- helpers -------------------------------------------------------------------
    def ns(self, robot: str) -> str:
        return self.cfg.robot_namespace.format(robot=robot).rstrip("/")

    def call(self, name: str, srv, *args, **kw):
        import rospy
        rospy.wait_for_service(name, timeout=self.cfg.wait_timeout)
        return rospy.ServiceProxy(name, srv)(*args, **kw)

    # -- the mission ---------------------------------------------------------------
    def run(self) -> int:
        import rospy
        os.makedirs(self.cfg.data_dir, exist_ok=True)
        sf = self.cfg.speed_factor
        status_path = os.path.join(self.cfg.data_dir, "goal_status.json")
        previous = load_status(status_path) if self.cfg.resume else None   # before the tracker rewrites it
        resume = None
        if previous is not None and not previous.get("finished"):
            resume = resume_state(self.mission, previous)
        from dhrta.util import lockstep_ros
        self.ls = lockstep_ros.make()
        # no mission time passes before every robot's first dispatch_plan call went out
        # (release_start_hold), so mission time 0 is every plan's time 0 at any speed
        self.ls.hold_on()
        self.start_pending = None
        self.tracker = tr = MissionTracker(self.mission, lambda: rospy.get_time() * sf, _emit, status_path)
        tr.timing["planner"] = self.cfg.planner or self.mission.planning.planner
        tr.timing["planner_timeout_s"] = self.cfg.timeout or self.mission.planning.timeout
        self.subscribe()
        if resume is not None:
            # stop what the previous coordinator left running before anything else: every
            # robot then waits, in the state its knowledge base records, for its new plan
            for v in self.mission.vehicles:
                if v.name not in resume.lost and resume.open_goals.get(v.name):
                    self.cancel_dispatch(v.name)
        try:
            t = time.monotonic()
            self.distance_matrices()
            tr.timing["distance_matrix_s"] = round(time.monotonic() - t, 3)
            self.advertise()
            if self.mission.coordination == "centralised":
                self.run_centralised()
            elif resume is not None:
                planned = self.resume(resume)
            else:
                t = time.monotonic()
                self.allocate()
                tr.timing["allocation_s"] = round(time.monotonic() - t, 3)
                t = time.monotonic()
                loaded = self.load_knowledge_bases()
                tr.timing["kb_load_s"] = round(time.monotonic() - t, 3)   # includes waiting for the stacks
                t = time.monotonic()
                planned = self.plan_all(loaded)
                tr.timing["planning_s"] = round(time.monotonic() - t, 3)
            if self.mission.coordination != "centralised":
                self.schedule_failures()
                t = time.monotonic()
                self.dispatch_all(planned)
                tr.timing["execution_wall_s"] = round(time.monotonic() - t, 3)
        except (rospy.ROSException, rospy.ServiceException, RuntimeError, ValueError, KeyError) as exc:
            # reported, the goals still open failed, and the report written all the same
            _emit("[mission] ERROR: %s: %s" % (type(exc).__name__, exc))
            rospy.logerr("mission coordinator: %s", exc)
            for g in tr.open_goals():
                tr.goal_failed(g, tr.goals[g].robot, "coordinator error: %s" % exc)
        with self.flock:
            if self.start_pending is not None or self.ls.ack().hold:
                self.start_pending = set()
        self.release_start_hold(None)
        tr.finish()
        self.confirm_with_world()
        tr.timing["total_wall_s"] = round(time.monotonic() - self.wall0, 3)
        tr.timing["execution_sim_s"] = tr.finished_at
        data = tr.report_data()
        paths = write_report(data, self.cfg.report_dir)
        for line in summary_lines(data):
            _emit("[mission] " + line)
        _emit("[mission] report: %s" % paths["report"])
        return EXIT_OK if data["complete"] else EXIT_INCOMPLETE

    def subscribe(self) -> None:
        import rospy
        from dhrta_msgs.msg import ActionDispatch, ActionFeedback, VehicleStatus
        from nav_msgs.msg import Odometry
        tr = self.tracker

        sf = self.cfg.speed_factor

        def rel(stamp) -> float:
            t = stamp.to_sec() * sf
            return 0.0 if tr.t0 is None else max(0.0, t - tr.t0)

        for v in self.mission.vehicles:
            r, ns = v.name, self.ns(v.name)
            self.subs.append(rospy.Subscriber(
                ns + "/plan_dispatcher/action_dispatch", ActionDispatch,
                lambda m, r=r: tr.on_dispatch(r, m.action_id, m.plan_id, m.name,
                                              [(kv.key, kv.value) for kv in m.parameters],
                                              m.duration, m.dispatch_time), queue_size=200))
            self.subs.append(rospy.Subscriber(
                ns + "/plan_dispatcher/action_feedback", ActionFeedback,
                lambda m, r=r: tr.on_feedback(r, m.action_id, m.plan_id, m.status,
                                              "; ".join("%s=%s" % (kv.key, kv.value) for kv in m.information
                                                        if kv.key != "time"),
                                              at=feedback_time(m, sf)),
                queue_size=200))
            self.subs.append(rospy.Subscriber(
                "/%s/pose_gt" % r, Odometry,
                lambda m, r=r: tr.on_pose(r, rel(m.header.stamp), m.pose.pose.position.x,
                                          m.pose.pose.position.y, m.pose.pose.position.z), queue_size=50))
            self.subs.append(rospy.Subscriber(
                "/%s/status" % r, VehicleStatus,
                lambda m, r=r: tr.on_status(r, rel(m.header.stamp), m.battery, m.odometer), queue_size=50))

    def distance_matrices(self) -> None:
        from dhrta_msgs.srv import DistanceMatrix
        from geometry_msgs.msg import Point
        names = self.mission.relevant_waypoints()
        pts = [Point(*self.mission.waypoints[n].position) for n in names]
        for v in self.mission.vehicles:
            res = self.call("/navigation/distance_matrix", DistanceMatrix, vehicle=v.name, names=names,
                            points=pts, time_budget=self.cfg.distance_time_budget)
            if not res.success:
                raise RuntimeError("distance matrix for %s: %s" % (v.name, res.message))
            m = TravelMatrix.from_row_major(list(res.names) or names, list(res.lengths))
            self.matrices[v.name] = m
            bad = m.unreachable()
            self.tracker.unreachable[v.name] = [list(p) for p in bad]
            if bad:
                _emit("[mission] %s: %d unreachable pairs, e.g. %s" % (
                    v.name, len(bad), ", ".join("%s->%s" % p for p in bad[:5])))

    def allocation_request(self):
        from dhrta_msgs.msg import Goal, RechargePoint, Robot, WaypointDistances
        from geometry_msgs.msg import Point
        m = self.mission
        names = self.mission.relevant_waypoints()
        flat: List[float] = []
        for a in names:
            for b in names:
                vals = [mx.length(a, b) for mx in self.matrices.values()]
                ok = [x for x in vals if x is not None]
                flat.append(sum(ok) / len(ok) if ok else -1.0)
        robots = [Robot(name=v.name, capabilities=list(v.capabilities), start=Point(*v.position),
                        start_waypoint=v.start_waypoint, speed=v.speed, energy_capacity=v.energy.capacity,
                        energy_used=v.energy.capacity - v.energy.initial, energy_per_metre=v.energy.per_metre,
                        energy_per_action_second=v.energy.per_action_second) for v in m.vehicles]
        goals = [Goal(name=g.name, type=g.type, waypoint=g.waypoint, position=Point(*m.waypoints[g.waypoint].position),
                      capability=g.type, duration=g.duration) for g in m.goals]
        docks = [RechargePoint(name=d.name, position=Point(*m.waypoints[d.waypoint].position), rate=d.rate)
                 for d in m.docks]
        return robots, goals, WaypointDistances(names=names, metres=flat), docks

    def allocate(self) -> None:
        from dhrta_msgs.srv import GoalAllocation
        robots, goals, dist, docks = self.allocation_request()
        res = self.call("/dhrta/goal_allocation", GoalAllocation, robots=robots, goals=goals, distances=dist,
                        initial_state=[], recharge_points=docks)
        if not res.success:
            raise RuntimeError("goal allocation failed: %s" % res.message)
        self.allocation = {a.robot: list(a.goals) for a in res.allocations}
        for v in self.mission.vehicles:
            self.allocation.setdefault(v.name, [])
        import rospy
        node_gamma = rospy.get_param("/dhrta/allocation/gamma", None)
        if isinstance(node_gamma, (int, float)) and abs(node_gamma - self.mission.planning.gamma) > 1e-9:
            _emit("[mission] note: the allocation node uses gamma %g (its allocation.yaml); the mission file "
                  "says %g" % (node_gamma, self.mission.planning.gamma))
        unalloc = {u.goal: u.reason for u in res.unallocated}
        regions = {g.name: int(r) for g, r in zip(goals, res.goal_region)}
        self.tracker.set_allocation(self.allocation, unalloc, {
            "gamma_mission": self.mission.planning.gamma,
            "gamma_allocation_node": node_gamma,
            "estimated_makespan": res.makespan,
            "estimated_makespan_before_improvement": res.makespan_before_improvement,
            "goal_region": regions,
            "robots": {a.robot: {"goals": list(a.goals), "region": a.region, "first_goal": a.first_goal,
                                 "makespan": a.makespan, "travel": a.travel} for a in res.allocations},
            "unallocated": unalloc})
        for r, gs in self.allocation.items():
            _emit("[mission] allocation: %s <- %s" % (r, " ".join(gs) or "(nothing)"))

    def load_knowledge_bases(self) -> List[str]:
        """Load every AUV with goals; returns those loaded.  An AUV whose knowledge
        base is missing or refuses the state fails its own goals only."""
        import rospy
        from dhrta_msgs.srv import KnowledgeUpdateServiceArray
        from std_srvs.srv import Empty
        from dhrta.rosplan.convert_ros import knowledge_to_msg
        from dhrta.rosplan.kb import updates_from_problem
        loaded = []
        for robot, goals in self.allocation.items():
            if not goals:
                continue
            prob = robot_problem(self.mission, robot, goals, self.matrices)
            d = os.path.join(self.cfg.data_dir, robot)
            os.makedirs(d, exist_ok=True)
            atomic_write(os.path.join(d, "initial_problem.pddl"), problem_text(prob))
            self.tracker.robots[robot].problem_path = os.path.join(d, "initial_problem.pddl")
            ups = updates_from_problem(self.domain, prob)
            kb = self.ns(robot) + "/knowledge_base"
            try:
                self.call(kb + "/clear", Empty)
                res = self.call(kb + "/update_array", KnowledgeUpdateServiceArray,
                                update_type=[u.update_type for u in ups],
                                knowledge=[knowledge_to_msg(u.knowledge) for u in ups])
                why = "" if res.success else "refused the mission state: %s" % res.message
            except (rospy.ROSException, rospy.ServiceException) as exc:
                why = str(exc)
            if why:
                self.tracker.set_plan(robot, [], None, False, "knowledge base %s: %s" % (kb, why))
            else:
                loaded.append(robot)
        return loaded

    def plan_robot(self, robot: str) -> Tuple[bool, str, List[dict], float]:
        """Problem generation -> planning -> parsing on one AUV; (ok, message, plan, wall s)."""
        import rospy
        from dhrta_msgs.msg import CompletePlan
        from dhrta_msgs.srv import PlanningService
        from std_srvs.srv import Empty
        ns = self.ns(robot)
        t = time.monotonic()
        try:
            self.call(ns + "/problem_interface/problem_generation_server", Empty)
            planner = self.cfg.planner or self.mission.planning.planner
            res = self.call(ns + "/planner_interface/planning_server_params", PlanningService,
                            planner_command=planner)
            if not res.plan_found:
                return False, "no plan (%s): %s" % (planner, res.message), [], time.monotonic() - t
            self.call(ns + "/parsing_interface/parse_plan", Empty)
            msg = rospy.wait_for_message(ns + "/parsing_interface/complete_plan", CompletePlan,
                                         timeout=self.cfg.wait_timeout)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            return False, str(exc), [], time.monotonic() - t
        plan = [{"start": round(a.dispatch_time, 6), "name": a.name, "args": [kv.value for kv in a.parameters],
                 "duration": round(a.duration, 6)} for a in msg.plan]
        return True, "%d actions" % len(plan), plan, time.monotonic() - t

    def plan_all(self, robots: List[str]) -> List[str]:
        """Plan ``robots`` in parallel (a thread each); returns those with a plan."""
        results: Dict[str, Tuple] = {}
        threads = [threading.Thread(target=lambda r=r: results.__setitem__(r, self.plan_robot(r)),
                                    name="plan-" + r, daemon=True) for r in robots]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        ok = []
        for r in robots:
            good, msg, plan, dt = results[r]
            self.tracker.set_plan(r, plan, round(dt, 3), good, msg)
            _emit("[mission] planning %s: %s in %.2f s" % (r, msg if good else "FAILED: " + msg, dt))
            if good:
                ok.append(r)
        self.tracker.timing["planning_per_robot"] = {r: round(results[r][3], 3) for r in robots}
        return ok

    def kb_facts(self, robot: str):
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
        try:
            c = KnowledgeBaseClient(self.ns(robot) + "/knowledge_base", timeout=5.0)
            return [(k.attribute_name,) + tuple(k.args()) for k in c.propositions()]
        except KnowledgeBaseUnavailable:
            return None

    def dispatch_robot(self, robot: str, replan_first: bool = False) -> None:
        import rospy
        tr = self.tracker
        attempts = 0
        ok, msg = False, ""
        with self.flock:
            self.active[robot] = True
        while not rospy.is_shutdown():
            if replan_first:
                replan_first = False
                good, pmsg, _, _ = self.replan_robot(robot)
                if good and not tr.open_goals(robot):     # nothing left to do
                    if self.finish_robot(robot, True, pmsg):
                        return
                    replan_first = True
                    continue
                if not good:
                    ok, msg = False, "replanning failed: %s" % pmsg
                    if not self.planner_failed(robot, attempts):
                        if self.finish_robot(robot, ok, msg):
                            return
                        replan_first = True
                        continue
                    attempts += 1
                    replan_first = True
                    continue
            ok, msg, wanted = self.dispatch(robot)
            if self.is_lost(robot, msg):
                self.handle_lost(robot, msg)
                self.finish_robot(robot, False, msg, lost=True)
                return
            if wanted is not None:                 # new goals (a reallocation): not its own failure
                _emit("[mission] robot %s: replanning: %s" % (robot, wanted))
                replan_first = True
                continue
            if ok or attempts >= self.replan_attempts:
                if self.finish_robot(robot, ok, msg):
                    return
                replan_first = True                # it gained goals meanwhile
                continue
            attempts += 1
            tr.robots[robot].replans += 1
            tr.event("replan", robot, "attempt %d after: %s" % (attempts, msg))
            replan_first = True
        self.finish_robot(robot, ok, msg, lost=True)

    def finish_robot(self, robot: str, ok: bool, msg: str, lost: bool = False) -> bool:
        """End the robot's thread unless a reallocation gave it goals meanwhile
        (then False: replan).  Atomic with :meth:`handle_lost`'s check."""
        facts = self.kb_facts(robot)
        with self.flock:
            if not lost and self.replan_wanted.pop(robot, None) is not None and not self.tracker.robots[robot].lost:
                return False
            self.active[robot] = False
            self.tracker.robot_finished(robot, ok, msg, facts)
            resp = self.ns(robot) + "/plan_dispatcher/dispatch_plan/response"
            self.ls.settle({resp: self.ls.snapshot().get(resp, 0)})
            self.release_start_hold(robot)
            return True

    def planner_failed(self, robot: str, attempts: int) -> bool:
        """A replanning attempt failed: True when another attempt is allowed."""
        return attempts < self.replan_attempts

    # -- failures -------------------------------------------------------------------
    def advertise(self) -> None:
        import rospy
        from dhrta_msgs.srv import InjectFailure, InjectFailureResponse

        def handle(req):
            ok, msg = self.inject(req.robot.strip(), req.kind.strip(), req.reason.strip() or "injected")
            return InjectFailureResponse(success=ok, message=msg)
        self.services.append(rospy.Service("~inject_failure", InjectFailure, handle))

    def inject(self, robot: str, kind: str, reason: str) -> Tuple[bool, str]:
        """Break something on purpose (the service and the mission's schedule)."""
        tr = self.tracker
        if robot not in tr.robots:
            return False, "unknown robot %r" % robot
        if kind not in KINDS:
            return False, "kind must be one of %s, got %r" % (", ".join(KINDS), kind)
        if tr.robots[robot].lost:
            return False, "robot %s is lost already" % robot
        if kind == PLANNER:
            with self.flock:
                self.planner_failures[robot] = self.planner_failures.get(robot, 0) + 1
            tr.event("planner-failure-injected", robot, reason)
            return True, "the next planner run of %s fails" % robot
        if kind == ACTION:
            with self.flock:
                running = self.dispatching.get(robot, False)
            if not running:
                tr.event("action-failure-ignored", robot, "not executing a plan (%s)" % reason)
                return False, "robot %s is not executing a plan" % robot
            tr.event("action-failure", robot, reason)
            if self.central:
                self.stop_fleet(robot, "action failure of %s" % robot)
            else:
                self.cancel_dispatch(robot)
            return True, "the running action of %s fails" % robot
        return self.lose_vehicle(robot, reason)

    def lose_vehicle(self, robot: str, reason: str) -> Tuple[bool, str]:
        import rospy
        from dhrta_msgs.srv import SimFailVehicle
        try:
            res = self.call("/sim/fail_vehicle", SimFailVehicle, vehicle=robot, reason=reason)
            if not res.success:
                return False, "/sim/fail_vehicle: %s" % res.message
        except (rospy.ROSException, rospy.ServiceException) as exc:
            return False, "/sim/fail_vehicle: %s" % exc
        self.tracker.robot_lost(robot, reason)
        with self.flock:
            running = self.dispatching.get(robot, False)
        if self.central:
            self.stop_fleet(robot, "vehicle %s lost" % robot)
        elif running:
            self.cancel_dispatch(robot)     # its thread reallocates when the dispatch returns
        else:
            threading.Thread(target=self.handle_lost, args=(robot, reason), daemon=True).start()
        return True, "vehicle %s lost" % robot

    def cancel_dispatch(self, robot: str) -> None:
        import rospy
        from std_srvs.srv import Empty
        try:
            self.call(self.ns(robot) + "/plan_dispatcher/cancel_dispatch", Empty)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            _emit("[mission] robot %s: cancel_dispatch failed: %s" % (robot, exc))

    def is_lost(self, robot: str, message: str) -> bool:
        r = self.tracker.robots[robot]
        if r.lost:
            return True
        texts = [message] + [a.info for a in r.actions.values() if a.status == "failed"]
        if any("vehicle failed" in (t or "") for t in texts):
            self.tracker.robot_lost(robot, message)
            return True
        return False

    def schedule_failures(self) -> None:
        tr = self.tracker
        ends = {n: max([a["start"] + a["duration"] for a in r.plan], default=0.0) for n, r in tr.robots.items()}
        span = max(ends.values(), default=0.0)
        # random action failures hit only robots whose plan runs at that time (dhrta.coordinator.recovery.failure_schedule)
        self.schedule = failure_schedule(self.mission.failures, [v.name for v in self.mission.vehicles], span, ends)
        if not self.schedule:
            return
        tr.allocation["failure_schedule"] = [{"at": round(f.at, 3), "kind": f.kind, "robot": f.robot}
                                             for f in self.schedule]
        _emit("[mission] failure schedule: %s" % ", ".join("%s %s at %.1f s" % (f.kind, f.robot, f.at)
                                                           for f in self.schedule))

        def fire():
            import rospy
            from dhrta.util.lockstep_ros import wait_until
            started = threading.Event()
            while tr.t0 is None and not rospy.is_shutdown():
                started.wait(0.05)      # execution has not started: no mission time yet
            for f in self.schedule:
                at = tr.t0 / self.cfg.speed_factor + f.at / self.cfg.speed_factor   # ROS time
                self.ls.settle({}, wake=at)     # the simulator stops there for us
                if not wait_until(at) or tr.done():
                    self.ls.settle({}, wake=0.0)
                    return
                ok, msg = self.inject(f.robot, f.kind, "scheduled %s failure at %.1f s" % (f.kind, f.at))
                _emit("[mission] scheduled %s failure of %s: %s" % (f.kind, f.robot, msg))
                self.ls.settle({}, stamp=rospy.get_time(), wake=0.0)
        threading.Thread(target=fire, name="failures", daemon=True).start()

    # -- state of a robot now ----------------------------------------------------------
    def last_pose(self, robot: str) -> Tuple[float, float, float]:
        p = self.tracker.robots[robot].poses
        if p:
            return (p[-1][1], p[-1][2], p[-1][3])
        return self.mission.vehicle(robot).position

    def nearest_waypoint(self, robot: str, among) -> str:
        pos = self.last_pose(robot)
        return min(among, key=lambda w: math.dist(self.mission.waypoints[w].position, pos))

    def prepare_replan(self, robot: str) -> None:
        """Before replanning after a cancelled or failed action: wait until the
        failed action's effects are back in the knowledge base (the robot is
        ``available``); a navigation cut short leaves the robot at no waypoint,
        so it is put at the waypoint nearest to its real pose (its executor
        plans the next leg from the real pose)."""
        import rospy
        from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, Update
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
        try:
            c = KnowledgeBaseClient(self.ns(robot) + "/knowledge_base", timeout=5.0)
            end = time.monotonic() + 5.0
            while True:
                props = [(k.attribute_name,) + tuple(k.args()) for k in c.propositions()]
                if ("available", robot) in props or time.monotonic() > end or rospy.is_shutdown():
                    break
                time.sleep(0.1)
            ups = []
            if ("available", robot) not in props:
                ups.append(Update(ADD_KNOWLEDGE, Knowledge.fact("available", [robot])))
            if not any(p[0] == "at" and len(p) == 3 and p[1] == robot for p in props):
                wps = [n for n, t in c.instances("waypoint") if n in self.positions()]
                if wps:
                    ups += self.position_updates(robot, wps, props)
            if ups:
                ok, msg = c.update_array(ups)
                if not ok:
                    _emit("[mission] robot %s: knowledge base refused its state: %s" % (robot, msg))
        except KnowledgeBaseUnavailable as exc:
            _emit("[mission] robot %s: knowledge base unavailable: %s" % (robot, exc))

    def achieved_in_kb(self, robot: str) -> List[str]:
        """Goals of the robot whose atom already holds in its knowledge base are
        achieved (e.g. while the coordinator was down); returns those still open."""
        tr = self.tracker
        facts = self.kb_facts(robot)
        if facts is not None:
            held = set(tuple(f) for f in facts)
            for g in tr.open_goals(robot):
                if tr.goals[g].atom in held:
                    tr.goal_achieved(g, robot)
        return tr.open_goals(robot)

    def positions(self) -> Dict[str, Tuple[float, float, float]]:
        out = {n: w.position for n, w in self.mission.waypoints.items()}
        out.update(self.extra_wps)
        return out

    def position_updates(self, robot: str, wps: List[str], props) -> list:
        """Where a navigation cut short left the robot: the waypoint there when it
        is within reach of one (5 m), else a new waypoint at its real pose with
        straight-line distances to the others."""
        from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, Update
        pos = self.last_pose(robot)
        where = self.positions()
        near = min(wps, key=lambda w: math.dist(where[w], pos))
        if math.dist(where[near], pos) <= 5.0:
            self.tracker.event("position", robot, "navigation cut short at %s" % near)
            return [Update(ADD_KNOWLEDGE, Knowledge.fact("at", [robot, near]))]
        with self.flock:
            name = "%s_here%d" % (robot, len(self.extra_wps) + 1)
            self.extra_wps[name] = tuple(round(x, 2) for x in pos)
        ups = [Update(ADD_KNOWLEDGE, Knowledge.instance(name, "waypoint")),
               Update(ADD_KNOWLEDGE, Knowledge.fact("at", [robot, name]))]
        docks = [p[1] for p in props if p[0] == "recharge_at" and len(p) == 2 and p[1] in where]
        for w in wps:
            d = max(0.1, round(math.dist(where[w], pos), 1))
            ups.append(Update(ADD_KNOWLEDGE, Knowledge.function("distance", [name, w], d)))
            ups.append(Update(ADD_KNOWLEDGE, Knowledge.function("distance", [w, name], d)))
        ups.append(Update(ADD_KNOWLEDGE, Knowledge.function(
            "dock_distance", [name], min([round(math.dist(where[w], pos), 1) for w in docks], default=0.0))))
        self.tracker.event("position", robot, "navigation cut short: new waypoint %s at (%.1f, %.1f, %.1f)"
                           % ((name,) + tuple(pos)))
        return ups

    def snapshot(self, robot: str) -> RobotSnapshot:
        tr = self.tracker
        r = tr.robots[robot]
        open_goals = tr.open_goals(robot)
        known = self.mission.relevant_waypoints()
        if open_goals:       # GA continues from where the robot will be after its own goals
            wp = self.mission.goal(open_goals[-1]).waypoint
        else:
            wp = self.nearest_waypoint(robot, known)
        rest = sum(self.mission.goal(g).duration for g in open_goals)
        return RobotSnapshot(robot, self.mission.waypoints[wp].position, wp, tr.now() + rest, 0.0,
                             open_goals, r.lost)

    def handle_lost(self, robot: str, why: str) -> None:
        """Reallocate the lost robot's open goals (GoalAllocation, GA from the
        others' current state); the robots that gain goals replan."""
        import rospy
        from dhrta_msgs.msg import RobotAllocationState
        from dhrta_msgs.srv import GoalAllocation
        from geometry_msgs.msg import Point
        tr = self.tracker
        with self.flock:
            if robot in self.handled_lost:
                return
            self.handled_lost.add(robot)
        tr.robot_lost(robot, why)
        with tr.lock:
            snaps = {v.name: self.snapshot(v.name) for v in self.mission.vehicles}
            statuses = {g: s.status for g, s in tr.goals.items()}
        req = reallocation_request(self.mission, statuses, snaps, robot)
        allocations: Dict[str, List[str]] = {}
        unalloc: Dict[str, str] = {}
        if req.to_reallocate:
            robots, goals, dist, docks = self.allocation_request()
            robots = [r for r in robots if r.name in req.robots]
            goals = [g for g in goals if g.name in req.goals]
            init = [RobotAllocationState(robot=s.name, position=Point(*s.position), waypoint=s.waypoint,
                                         makespan=s.makespan, travel=s.travel, goals=s.goals)
                    for s in req.initial_state]
            try:
                res = self.call("/dhrta/goal_allocation", GoalAllocation, robots=robots, goals=goals,
                                distances=dist, initial_state=init, recharge_points=docks)
                if res.success:
                    allocations = {a.robot: list(a.goals) for a in res.allocations}
                    unalloc = {u.goal: u.reason for u in res.unallocated}
                else:
                    unalloc = {g: "reallocation failed: %s" % res.message for g in req.to_reallocate}
            except (rospy.ROSException, rospy.ServiceException) as exc:
                unalloc = {g: "reallocation failed: %s" % exc for g in req.to_reallocate}
        gains, unach = new_goals_from_response(req, allocations, unalloc)
        tr.event("reallocation", robot, "; ".join("%s <- %s" % (r, " ".join(g)) for r, g in gains.items())
                 or "nothing to reallocate")
        for g, reason in unach.items():
            tr.goal_unachievable(g, reason)
        for r, goals in gains.items():
            tr.reassign(goals, r)
            if not self.add_goals(r, goals):
                continue
            with self.flock:
                running = self.dispatching.get(r, False)
                active = self.active.get(r, False)
                if active:
                    self.replan_wanted[r] = "gained %s from %s" % (" ".join(goals), robot)
            if running:
                self.cancel_dispatch(r)
            elif not active:
                th = threading.Thread(target=self.dispatch_robot, args=(r, True), name="dispatch-" + r,
                                      daemon=True)
                with self.flock:
                    self.threads.append(th)
                th.start()

    def add_goals(self, robot: str, goals: List[str]) -> bool:
        """Add ``goals`` (and the waypoints they need) to the robot's live KB."""
        import rospy
        from dhrta_msgs.srv import KnowledgeUpdateServiceArray
        from dhrta.rosplan.convert_ros import knowledge_to_msg
        from dhrta.rosplan.kb import ADD_GOAL, ADD_KNOWLEDGE, updates_from_problem
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
        tr = self.tracker
        try:
            c = KnowledgeBaseClient(self.ns(robot) + "/knowledge_base", timeout=5.0)
            known = [n for n, _ in c.instances()]
            prob = robot_problem(self.mission, robot, list(tr.robots[robot].goals), self.matrices)
            ups = extension_updates(updates_from_problem(self.domain, prob), known,
                                    [self.mission.goal(g).atom for g in goals], ADD_GOAL, ADD_KNOWLEDGE)
            res = self.call(self.ns(robot) + "/knowledge_base/update_array", KnowledgeUpdateServiceArray,
                            update_type=[u.update_type for u in ups],
                            knowledge=[knowledge_to_msg(u.knowledge) for u in ups])
            if not res.success:
                raise RuntimeError(res.message)
            return True
        except (KnowledgeBaseUnavailable, rospy.ROSException, rospy.ServiceException, RuntimeError,
                ValueError, KeyError) as exc:
            for g in goals:
                tr.goal_failed(g, robot, "could not give it to %s: %s" % (robot, exc))
            return False

    # -- centralised baseline -----------------------------------------------------------
    def stop_fleet(self, robot: str, why: str) -> None:
        """Centralised: any failure stops every AUV (cancel every dispatch)."""
        if self.fleet_stop.is_set():
            return
        self.fleet_stop.set()
        self.tracker.event("fleet-stop", robot, why)
        for v in self.mission.vehicles:
            self.cancel_dispatch(v.name)

    def run_centralised(self) -> None:
        """One planner for the whole fleet (the coordinator is the central node):
        plan every open goal together, give each AUV its part, dispatch; any
        failure stops all and replans all remaining goals from the current state."""
        tr = self.tracker
        t = time.monotonic()
        parts = self.central_plan(first=True)
        tr.timing["planning_s"] = round(time.monotonic() - t, 3)
        self.schedule_failures()
        attempts = 0
        t = time.monotonic()
        started = False
        while parts is not None or not self.central_dead:
            if parts:
                if not started:
                    with self.flock:
                        self.start_pending = set(parts)
                    tr.start()
                    started = True
                self.fleet_stop.clear()
                threads = [threading.Thread(target=self.central_dispatch, args=(r,), daemon=True) for r in parts]
                for th in threads:
                    th.start()
                for th in threads:
                    th.join()
            with self.ls.hold():    # the fleet waits for its plan: no mission time passes
                self.ls.settle({k: n for k, n in self.ls.snapshot().items() if k.endswith("/dispatch_plan/response")})
                if self.central_dead or not tr.open_goals():
                    break
                if parts is not None and not self.fleet_stop.is_set():
                    break                                  # every plan ended without a failure
                if attempts >= self.replan_attempts:
                    break
                attempts += 1
                tr.event("fleet-replan", "", "attempt %d" % attempts)
                parts = self.central_plan(first=False)
        tr.timing["execution_wall_s"] = round(time.monotonic() - t, 3)
        why = ("central planning node failed" if self.central_dead else
               "centralised replanning gave up after %d attempts" % attempts)
        for v in self.mission.vehicles:
            facts = self.kb_facts(v.name)
            tr.robot_finished(v.name, not tr.open_goals(v.name), "" if not tr.open_goals(v.name) else why, facts)
        for g in tr.open_goals():
            tr.goal_failed(g, tr.goals[g].robot, why)

    def dispatch(self, robot: str):
        """Run the robot's plan through its dispatcher (blocks until it ends):
        (ok, message, the replanning reason a reallocation asked for meanwhile or None)."""
        import rospy
        from dhrta_msgs.srv import DispatchService
        with self.flock:
            self.dispatching[robot] = True
            self.replan_wanted.pop(robot, None)
        # lock-step: the call is a work message to the dispatcher, its answer one to us,
        # handled when this robot's thread calls again or ends (finish_robot); until
        # then the simulator's clock stands (a replan takes no mission time)
        srv = self.ns(robot) + "/plan_dispatcher/dispatch_plan"
        self.ls.declare([srv + "/response"])
        self.ls.settle({srv + "/response": self.ls.snapshot().get(srv + "/response", 0)}, sending=srv + "/request")
        self.release_start_hold(robot)
        try:
            res = self.call(srv, DispatchService)
            ok, msg = bool(res.success), res.message
        except (rospy.ROSException, rospy.ServiceException) as exc:
            ok, msg = False, str(exc)
        self.ls.receive(srv + "/response")
        with self.flock:
            self.dispatching[robot] = False
            wanted = self.replan_wanted.pop(robot, None)
        return ok, msg, wanted

    def central_dispatch(self, robot: str) -> None:
        ok, msg, _ = self.dispatch(robot)   # its answer is settled by run_centralised, under a hold
        self.achieved_in_kb(robot)
        if not ok:
            self.is_lost(robot, msg)
            self.stop_fleet(robot, "%s: %s" % (robot, msg))

    def robot_kb_state(self, robot: str):
        """(waypoint, energy, data, valve states) from the robot's knowledge base."""
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient
        c = KnowledgeBaseClient(self.ns(robot) + "/knowledge_base", timeout=5.0)
        props = [(k.attribute_name,) + tuple(k.args()) for k in c.propositions()]
        at = [p[2] for p in props if p[0] == "at" and len(p) == 3 and p[1] == robot]
        fl = {(k.attribute_name,) + tuple(k.args()): k.function_value for k in c.functions()}
        valves = {p[1]: p[2] for p in props if p[0] == "valve_in_state" and len(p) == 3}
        return (at[0] if at else ""), fl.get(("energy", robot)), fl.get(("data", robot)), valves

    def central_plan(self, first: bool):
        """Plan the whole fleet's open goals; returns the robots given a part
        ([] = nothing to do) or None when this (re)planning failed."""
        import dataclasses
        import rospy
        from dhrta_msgs.msg import CompletePlan
        from dhrta_msgs.srv import KnowledgeUpdateServiceArray
        from std_srvs.srv import Empty
        from dhrta.coordinator.recovery import goals_of_parts, split_fleet_plan
        from dhrta.mission.model import Energy
        from dhrta.mission.pddl import ACTION_OF_PREDICATE, fleet_state_problem
        from dhrta.planning import make_planner
        from dhrta.rosplan.convert_ros import dispatch_to_msg, knowledge_to_msg
        from dhrta.rosplan.kb import ADD_GOAL, ADD_KNOWLEDGE, REMOVE_GOAL, Update, updates_from_problem
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
        from dhrta.rosplan.plan_parser import dispatches_from_actions
        tr = self.tracker
        self.central_round += 1
        if self.dice.central_node_fails():
            self.central_dead = True
            tr.event("central-node-failure", "", "the central planning node failed (round %d)" % self.central_round)
            return None
        if not first and not self.dice.replan_succeeds():
            tr.event("planner-failure", "", "central replanning failed (replan_success %g)"
                     % self.mission.failures.replan_success)
            return None
        alive = [v for v in self.mission.vehicles if not tr.robots[v.name].lost]
        goals = [g.name for g in self.mission.goals if tr.goals[g.name].status in ("pending", "allocated")]
        for g in goals:
            if not any(self.mission.goal(g).type in v.capabilities for v in alive):
                tr.goal_unachievable(g, "no robot still running has the capability '%s'" % self.mission.goal(g).type)
        goals = [g for g in goals if tr.goals[g].status in ("pending", "allocated")]
        if not goals:
            return []
        vehicles, data, valves = [], {}, {}
        if first:
            vehicles = list(alive)
        else:
            for v in alive:
                self.prepare_replan(v.name)
                try:
                    wp, energy, d, vs = self.robot_kb_state(v.name)
                except KnowledgeBaseUnavailable as exc:
                    _emit("[mission] robot %s: knowledge base unavailable, left out: %s" % (v.name, exc))
                    continue
                en = v.energy if energy is None else Energy(v.energy.capacity, min(v.energy.capacity, energy),
                                                            v.energy.per_metre, v.energy.per_action_second)
                vehicles.append(dataclasses.replace(v, start_waypoint=wp or v.start_waypoint, energy=en))
                if d is not None:
                    data[v.name] = d
                for w, st in vs.items():     # a valve another robot turned: its KB has the new state
                    mv = [x for x in self.mission.valves() if x.waypoint == w]
                    init = ("valve_open" if mv and mv[0].state == "open" else "valve_closed")
                    if st != init or w not in valves:
                        valves[w] = st
        d = os.path.join(self.cfg.data_dir, "central")
        os.makedirs(d, exist_ok=True)
        from dhrta.mission.pddl import with_position_waypoints
        extra = {v.start_waypoint: self.extra_wps[v.start_waypoint] for v in vehicles
                 if v.start_waypoint in self.extra_wps}
        mission, matrices = with_position_waypoints(self.mission, self.matrices, extra)
        prob = fleet_state_problem(mission, vehicles, goals, matrices, data, valves,
                                   name="%s_fleet_%d" % (self.mission.name, self.central_round))
        path = os.path.join(d, "problem_%d.pddl" % self.central_round)
        atomic_write(path, problem_text(prob))
        planner_name = self.cfg.planner or self.mission.planning.planner
        timeout = self.cfg.timeout or self.mission.planning.timeout
        t = time.monotonic()
        res = make_planner(planner_name).solve(self.cfg.domain_path, path, d, timeout)
        dt = time.monotonic() - t
        _emit("[mission] central planning (round %d, %d robots, %d goals): %s in %.2f s"
              % (self.central_round, len(vehicles), len(goals), res.status, dt))
        if not res.solved:
            tr.event("planner-failure", "", "central planner: %s %s" % (res.status, res.message))
            return None
        parts = split_fleet_plan(res.actions, [v.name for v in vehicles])
        vs_by_name = {v.name: v for v in vehicles}
        goals_of = goals_of_parts(self.mission, parts, goals, ACTION_OF_PREDICATE)
        tr.set_allocation(goals_of, {}, {"mode": "centralised"} if first else None)
        out = []
        for r, acts in parts.items():
            if not acts:
                continue
            try:
                if first:
                    rp = robot_problem(mission, r, goals_of[r], matrices)
                    ups = updates_from_problem(self.domain, rp)
                    self.call(self.ns(r) + "/knowledge_base/clear", Empty)
                else:
                    c = KnowledgeBaseClient(self.ns(r) + "/knowledge_base", timeout=5.0)
                    known = [n for n, _ in c.instances()]
                    # its problem from where it is (so new waypoints get distances from there too)
                    rp = fleet_state_problem(mission, [vs_by_name[r]], goals_of[r], matrices)
                    ups = [Update(REMOVE_GOAL, k) for k in c.goals()]
                    ups += extension_updates(updates_from_problem(self.domain, rp), known,
                                             [self.mission.goal(g).atom for g in goals_of[r]], -1, ADD_KNOWLEDGE)
                    ups += [u for u in updates_from_problem(self.domain, rp) if u.update_type == ADD_GOAL]
                kr = self.call(self.ns(r) + "/knowledge_base/update_array", KnowledgeUpdateServiceArray,
                               update_type=[u.update_type for u in ups],
                               knowledge=[knowledge_to_msg(u.knowledge) for u in ups])
                if not kr.success:
                    raise RuntimeError(kr.message)
            except (KnowledgeBaseUnavailable, rospy.ROSException, rospy.ServiceException, RuntimeError) as exc:
                _emit("[mission] robot %s: knowledge base: %s" % (r, exc))
                continue
            self.next_plan_id += 1
            disp = dispatches_from_actions(acts, self.domain, plan_id=self.next_plan_id)
            pub = self.plan_pub(r)
            pub.publish(CompletePlan(plan=[dispatch_to_msg(x) for x in disp]))
            tr.set_plan(r, [{"start": round(a.start, 6), "name": a.name, "args": list(a.args),
                             "duration": round(a.duration, 6)} for a in acts], round(dt, 3), True,
                        "central plan round %d" % self.central_round)
            out.append(r)
        return out

    def plan_pub(self, robot: str):
        import rospy
        from dhrta_msgs.msg import CompletePlan
        if robot not in self.plan_pubs:
            self.plan_pubs[robot] = rospy.Publisher(self.ns(robot) + "/parsing_interface/complete_plan",
                                                    CompletePlan, queue_size=1)
        pub = self.plan_pubs[robot]
        end = time.monotonic() + self.cfg.wait_timeout
        while pub.get_num_connections() < 1 and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.05)
        time.sleep(0.2)    # the connection's handshake
        return pub

    # -- restart ---------------------------------------------------------------------
    def resume(self, rs) -> List[str]:
        """Continue an unfinished run from its goal status file."""
        import rospy
        from dhrta.rosplan.kb import ADD_GOAL, REMOVE_GOAL, Update
        from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
        tr = self.tracker
        tr.restore(rs.achieved, rs.open_goals, rs.final, rs.lost, rs.plan_ids, rs.events)
        _emit("[mission] resuming from %s: %d goals achieved before the restart"
              % (tr.status_path, len(rs.achieved)))
        self.handled_lost.update(rs.lost)
        todo = []
        for v in self.mission.vehicles:
            r = v.name
            goals = tr.open_goals(r)
            if tr.robots[r].lost or not goals:
                continue
            self.cancel_dispatch(r)
            goals = self.achieved_in_kb(r)
            if not goals:
                continue
            try:
                c = KnowledgeBaseClient(self.ns(r) + "/knowledge_base", timeout=self.cfg.wait_timeout)
                ups = [Update(REMOVE_GOAL, k) for k in c.goals()]
                from dhrta.rosplan.kb import Knowledge
                ups += [Update(ADD_GOAL, Knowledge.fact(*self._atom(g))) for g in goals]
                ok, msg = c.update_array(ups)
                if not ok:
                    raise RuntimeError(msg)
            except (KnowledgeBaseUnavailable, RuntimeError, rospy.ROSException) as exc:
                for g in goals:
                    tr.goal_failed(g, r, "resume: knowledge base: %s" % exc)
                continue
            todo.append(r)
        for r in todo:
            self.prepare_replan(r)
        return self.plan_all(todo)

    def _atom(self, goal: str):
        pred, wp = self.mission.goal(goal).atom
        return pred, [wp]

    def confirm_with_world(self) -> None:
        """Cross-check the goals with ``/sim/get_world_state`` (skipped when absent)."""
        import rospy
        from dhrta_msgs.srv import SimGetWorldState
        try:
            rospy.wait_for_service("/sim/get_world_state", timeout=5.0)
            st = rospy.ServiceProxy("/sim/get_world_state", SimGetWorldState)().state
        except (rospy.ROSException, rospy.ServiceException) as exc:
            _emit("[mission] world state not checked: %s" % exc)
            return
        self.tracker.confirm_with_world({
            "imaged": list(st.imaged), "rock_sampled": list(st.rock_sampled), "soil_sampled": list(st.soil_sampled),
            "identified": list(st.identified), "inspected": list(st.inspected), "manipulated": list(st.manipulated),
            "valves": {v.name: v.state for v in st.valves}})

    def replan_robot(self, robot: str) -> Tuple[bool, str, List[dict], float]:
        """Replan one robot from its knowledge base (its current state and the goals
        still in it): the same generate -> plan -> parse cycle; the plan is recorded."""
        self.prepare_replan(robot)
        if not self.achieved_in_kb(robot):
            return True, "every goal already holds", [], 0.0
        with self.flock:
            injected = self.planner_failures.get(robot, 0) > 0
            if injected:
                self.planner_failures[robot] -= 1
        if injected or not self.dice.replan_succeeds():
            why = "planner run failed (%s)" % ("injected" if injected else "replan_success %g"
                                               % self.mission.failures.replan_success)
            self.tracker.event("planner-failure", robot, why)
            return False, why, [], 0.0
        good, msg, plan, dt = self.plan_robot(robot)
        if good:
            self.tracker.set_plan(robot, plan, round(dt, 3), True, "replanned: " + msg)
        else:
            self.tracker.event("planner-failure", robot, msg)
        return good, msg, plan, dt

    def release_start_hold(self, robot: Optional[str]) -> None:
        """``robot`` has sent its first dispatch_plan call (or will not): when every
        robot of the first dispatch has, mission time may start."""
        with self.flock:
            if self.start_pending is None:
                return
            self.start_pending.discard(robot)
            if not self.start_pending:
                self.start_pending = None
                self.ls.hold_off()

    def dispatch_all(self, robots: List[str]) -> None:
        with self.flock:
            self.start_pending = set(robots)
        if not robots:
            self.release_start_hold(None)
        self.tracker.start()
        threads = [threading.Thread(target=self.dispatch_robot, args=(r,), name="dispatch-" + r, daemon=True)
                   for r in robots]
        with self.flock:
            self.threads.extend(threads)
        for th in threads:
            th.start()
        while True:       # reallocations start more threads while others run
            with self.flock:
                alive = [th for th in self.threads if th.is_alive()]
            if not alive:
                break
            for th in alive:
                th.join()


def feedback_time(msg, clock_factor: float) -> Optional[float]:
    """The executor's ``time`` entry of an ActionFeedback (ROS-clock s) on the
    tracker's clock, or None."""
    for kv in msg.information:
        if kv.key == "time":
            try:
                return float(kv.value) * clock_factor
            except ValueError:
                return None
    return None


def main(argv=None) -> None:
    import rospy
    rospy.init_node("mission_coordinator")
    try:
        cfg = CoordinatorConfig.from_params(lambda n, d: rospy.get_param("~" + n, d))
        mission = load_mission(cfg.mission)
        domain = read_domain(cfg.domain_path)
    except (CoordinatorConfigError, MissionError, PddlError, OSError) as exc:
        msg = "mission_coordinator: %s" % exc
        rospy.logfatal(msg)
        sys.stderr.write(msg + "\n")
        sys.stderr.flush()
        _emit("[mission] ERROR: %s" % exc)
        sys.exit(EXIT_BAD_MISSION)
    _emit("[mission] %s: %d vehicles, %d goals, %d waypoints (%s)"
          % (mission.name, len(mission.vehicles), len(mission.goals), len(mission.waypoints), cfg.mission))
    node = MissionCoordinatorNode(cfg, mission, domain)
    code = node.run()
    if cfg.exit_when_done:
        rospy.signal_shutdown("mission done")
        sys.exit(code)
    rospy.spin()
